"""The engines of Model.run: the interpreted copy of a compiled step (numerics.interpreted) gives the compiled
numbers bit for bit and compiles nothing; engine="auto" interprets short runs whose compiled loop is not built."""

import math

import numba
import numpy as np
import pytest
from click.testing import CliRunner
from numba.core import event

from dynstall import HarmonicMotion, SinusoidalPitch, simulate
from dynstall.cli import main
from dynstall.models import base
from dynstall.numerics import NO_JIT, inlined, interpreted, is_compiled, numba_power
from dynstall.registry import list_models
from dynstall.simulate import build_model, inputs_from_kinematics

MODEL_NAMES = [entry["name"] for entry in list_models()]

pytestmark = pytest.mark.skipif(NO_JIT, reason="DYNSTALL_NO_JIT=1: nothing is compiled")


@numba.njit
def _power(a, b):
    return a**b


#: a module constant read by ``_started`` (as a model's step reads ``models.base.STARTS``)
STARTS = True


@numba.njit
def _started(x):
    return 1.0 if STARTS and x <= 0.0 else 2.0


def test_inlined_copy_reads_the_module_constants_it_is_given():
    """``numerics.inlined(fn, NAME=value)``: the copy compiled into a caller reads the constant given, the
    function itself its module's; a name the function's module does not define is refused."""
    running = inlined(_started, STARTS=False)

    @numba.njit
    def call(x):
        return running(x)

    assert _started(-1.0) == 1.0 and _started(1.0) == 2.0
    assert call(-1.0) == 2.0 and call(1.0) == 2.0
    with pytest.raises(TypeError, match="NOT_A_GLOBAL"):
        inlined(_started, NOT_A_GLOBAL=False)


def test_numba_power_is_numbas_power():
    """Integer exponents by repeated squaring, as numba compiles them; float exponents with pow."""
    rng = np.random.default_rng(7)
    for a in rng.uniform(-3.0, 3.0, 200):
        for b in (-3, -1, 0, 1, 2, 3, 4, 7, np.int64(2)):
            assert numba_power(float(a), b) == _power(float(a), b), (a, b)
        assert numba_power(abs(a), 0.5) == _power(abs(a), 0.5)
        assert numba_power(np.float64(a), 2) == _power(a, 2)
    assert numba_power(3, 2) == 9 and isinstance(numba_power(3, 2), int)


class _Compilations(event.Listener):
    def __init__(self):
        self.names = []

    def on_start(self, ev):
        self.names.append(ev.data["dispatcher"].py_func.__name__)

    def on_end(self, ev):
        pass


@pytest.mark.parametrize("model", MODEL_NAMES)
def test_interpreted_step_equals_the_compiled_one(naca0012_polar, model):
    """Deep stall at time-varying Mach: every output of every step equal, and nothing compiled on the way (what
    lets ``engine="auto"`` choose either engine for any model)."""
    m = HarmonicMotion(
        frequency_hz=7.0, alpha_mean_deg=13, alpha_amp_deg=-7, mach_mean=0.3, mach_amp=0.1, chord_m=0.3, cycles=1,
        steps_per_cycle=400,
    )  # fmt: skip
    kin = m.sample()
    u = inputs_from_kinematics(kin)
    mdl = build_model(model, naca0012_polar, mach=0.3)
    compiled = mdl.run(u, kin.chord, engine="numba")
    listener = _Compilations()
    event.register("numba:compile", listener)
    try:
        plain = mdl.run(u, kin.chord, engine="interpreted")
    finally:
        event.unregister("numba:compile", listener)
    assert listener.names == []
    assert plain.engine == "python" and compiled.engine == "numba"
    assert np.array_equal(plain.y, compiled.y, equal_nan=True)
    step = interpreted(type(mdl).step)
    assert not hasattr(step, "py_func") and step.__name__ == type(mdl).step.py_func.__name__


def test_is_compiled_sees_this_process_and_the_disk_cache():
    fn = numba.njit(lambda x: x + 1.0)
    assert not is_compiled(fn, (1.0,))
    fn(1.0)
    assert is_compiled(fn, (2.0,)) and not is_compiled(fn, (np.zeros(2),))
    assert is_compiled(math.sqrt, (1.0,))  # not a compiled function: nothing to compile


def _motion(cycles=2):
    return SinusoidalPitch(
        mean_deg=12, amplitude_deg=9.9, reduced_frequency=0.098, mach=0.301, chord_m=0.61, cycles=cycles,
        steps_per_cycle=360,
    )  # fmt: skip


def test_auto_engine_interprets_short_runs_that_are_not_compiled(naca0012_polar, monkeypatch):
    ref = simulate("beddoes-leishman", naca0012_polar, _motion())
    assert simulate("beddoes-leishman", naca0012_polar, _motion(), engine="auto").metadata["engine"] == "numba"
    monkeypatch.setattr(base, "is_compiled", lambda fn, args: False)  # as on a fresh install
    monkeypatch.setattr(base, "is_loaded", lambda fn, args: False)
    res = simulate("beddoes-leishman", naca0012_polar, _motion(), engine="auto")
    assert res.metadata["engine"] == "python"
    for c in ("cn", "cc", "cl", "cd", "cm", "f"):
        assert np.array_equal(getattr(res, c), getattr(ref, c)), c
    monkeypatch.setattr(base, "AUTO_INTERPRETED_STEPS", 100)  # a long run is compiled
    assert simulate("beddoes-leishman", naca0012_polar, _motion(), engine="auto").metadata["engine"] == "numba"


def test_auto_engine_interprets_short_runs_quicker_than_loading_the_compiled_loop(naca0012_polar, monkeypatch):
    """Built but not loaded in this process: interpreted while its steps take less than loading the compiled loop
    would, then compiled for the rest; the same numbers in every case."""
    motion = _motion(cycles=4)  # 1441 rows: a chunk of 1000 interpreted, then the rest
    ref = simulate("beddoes-leishman", naca0012_polar, motion)
    monkeypatch.setattr(base, "_INTERPRETED_INSTEAD_OF_LOADING", [0.0])
    monkeypatch.setattr(base, "is_loaded", lambda fn, args: False)
    monkeypatch.setattr(base, "is_compiled", lambda fn, args: True)
    monkeypatch.setattr(base, "AUTO_LOAD_SECONDS", 3600.0)  # loading always slower (not the machine's load)
    quick = simulate("beddoes-leishman", naca0012_polar, motion, engine="auto")
    assert (quick.metadata["engine"], quick.metadata["engine_reason"]) == ("python", "loading")
    monkeypatch.setattr(base, "_INTERPRETED_INSTEAD_OF_LOADING", [0.0])
    monkeypatch.setattr(base, "AUTO_LOAD_SECONDS", 1e-9)  # loading is always quicker: on compiled after a chunk
    both = simulate("beddoes-leishman", naca0012_polar, motion, engine="auto")
    assert (both.metadata["engine"], both.metadata["engine_reason"]) == ("python+numba", "")
    for res in (quick, both):
        for c in ("cn", "cc", "cl", "cd", "cm", "f"):
            assert np.array_equal(getattr(res, c), getattr(ref, c)), c
    monkeypatch.setattr(base, "is_loaded", lambda fn, args: True)  # loaded: compiled from the start
    assert simulate("beddoes-leishman", naca0012_polar, motion, engine="auto").metadata["engine"] == "numba"


def test_auto_engine_loads_the_compiled_loop_once_a_process_has_interpreted_long_enough(naca0012_polar, monkeypatch):
    """Many short runs in one process (a sweep): interpreted until their time together would exceed loading the
    compiled loop, then compiled."""
    motion = _motion(cycles=4)
    monkeypatch.setattr(base, "is_loaded", lambda fn, args: False)
    monkeypatch.setattr(base, "is_compiled", lambda fn, args: True)
    monkeypatch.setattr(base, "_INTERPRETED_INSTEAD_OF_LOADING", [0.0])
    monkeypatch.setattr(base, "AUTO_LOAD_SECONDS", 3600.0)
    first = simulate("beddoes-leishman", naca0012_polar, motion, engine="auto")
    assert first.metadata["engine"] == "python" and base._INTERPRETED_INSTEAD_OF_LOADING[0] > 0.0
    monkeypatch.setattr(base, "AUTO_LOAD_SECONDS", base._INTERPRETED_INSTEAD_OF_LOADING[0])
    assert simulate("beddoes-leishman", naca0012_polar, motion, engine="auto").metadata["engine"] == "numba"


def test_cli_records_the_engine_and_is_quiet_about_a_quicker_interpreted_run(tmp_path, monkeypatch):
    import json

    monkeypatch.setattr(base, "_INTERPRETED_INSTEAD_OF_LOADING", [0.0])
    monkeypatch.setattr(base, "is_loaded", lambda fn, args: False)
    monkeypatch.setattr(base, "is_compiled", lambda fn, args: True)
    monkeypatch.setattr(base, "AUTO_LOAD_SECONDS", 3600.0)
    r = CliRunner().invoke(main, ["run", "--no-plot", "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    assert "interpreted" not in r.output
    assert json.loads((tmp_path / "o" / "metrics.json").read_text())["engine"] == "python"
    r = CliRunner().invoke(main, ["run", "--no-plot", "--engine", "numba", "--out", str(tmp_path / "o")])
    assert json.loads((tmp_path / "o" / "metrics.json").read_text())["engine"] == "numba"


def test_cli_says_when_it_ran_interpreted(tmp_path, monkeypatch):
    monkeypatch.setattr(base, "is_compiled", lambda fn, args: False)
    monkeypatch.setattr(base, "is_loaded", lambda fn, args: False)
    r = CliRunner().invoke(main, ["run", "--no-plot", "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    assert "ran the interpreted loop: beddoes-leishman's compiled loop is not built yet" in r.output
    r = CliRunner().invoke(main, ["run", "--no-plot", "--engine", "numba", "--out", str(tmp_path / "o")])
    assert r.exit_code == 0 and "interpreted" not in r.output


def test_power_detection_reads_the_bytecode():
    """The interpreted copy is rebuilt from source only for functions that evaluate a power (numerics._has_power):
    ``**``, ``**=`` and a power inside a nested comprehension are found, multiplications are not."""
    from dynstall.numerics import _has_power

    def square(x):
        return x**2

    def double(x):
        return x * 2

    def cube_in_place(x):
        x **= 3
        return x

    def squares(xs):
        return [v**2 for v in xs]

    assert _has_power(square.__code__)
    assert not _has_power(double.__code__)
    assert _has_power(cube_in_place.__code__)
    assert _has_power(squares.__code__)


@pytest.mark.parametrize("model", MODEL_NAMES)
def test_the_kernel_tuple_holds_its_arrays_read_only(naca0012_polar, model):
    """Every array of a kernel tuple has one numba type (read-only), so that a helper called with a polar table
    and with an array computed by ``pack`` is compiled once."""
    mdl = build_model(model, naca0012_polar, mach=0.3)
    arrays = {name: v for name, v in mdl.kp._asdict().items() if isinstance(v, np.ndarray)}
    assert arrays
    assert [name for name, v in arrays.items() if v.flags.writeable] == []
    with pytest.raises(ValueError, match="read-only"):
        next(iter(arrays.values()))[...] = 0.0


_ONE_COMPILATION = """
import gc
import sys

import numba
from dynstall import SinusoidalPitch, simulate
from dynstall.aeroelastic import ElasticSection, TypicalSection, simulate_section
from dynstall.cases import shipped_data
from dynstall.polar import Polar

polar = Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))
motion = SinusoidalPitch(mean_deg=10.0, amplitude_deg=10.0, reduced_frequency=0.1, mach=0.3, chord_m=0.1, cycles=1,
                         steps_per_cycle=200)
for model in sys.argv[1:]:
    simulate(model, polar, motion)
    simulate_section(model, polar, TypicalSection(mean_deg=14.0, mach=0.3), coupling="staggered")
for model in ("snel", "sheng"):  # the elastic section's structure: one signature per helper (no literal offsets)
    simulate_section(model, polar, ElasticSection(duration_s=0.05))
twice = sorted(f"{d.py_func.__module__}.{d.py_func.__qualname__}: {[str(s) for s in d.signatures]}"
               for d in gc.get_objects()
               if isinstance(d, numba.core.registry.CPUDispatcher) and d.py_func.__module__.startswith("dynstall")
               and len(d.signatures) > 1)
print("\\n".join(twice))
"""


def test_a_first_run_compiles_every_function_once():
    """The simulate and coupled runs of the models whose helpers were compiled twice (a literal flag, read-only
    tables beside writeable arrays, a literal offset) add one signature per compiled function, in a fresh
    process; the elastic section's structure as well."""
    import subprocess
    import sys

    models = ["snel", "iag", "larsen", "leishman-crouse", "beddoes-leishman", "hgm"]
    done = subprocess.run([sys.executable, "-c", _ONE_COMPILATION, *models], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == ""


@pytest.mark.skipif(NO_JIT, reason="compiled code only")
def test_a_function_compiled_for_compiled_callers_runs_interpreted_from_python():
    """``numerics.jit_callee``: its machine code has no entry for Python (no CPython wrapper), so a call from
    Python runs the interpreted copy, with the numbers of the compiled call and without compiling anything."""
    from dynstall.aeroelastic import elastic_accelerations

    assert elastic_accelerations.targetoptions["no_cpython_wrapper"]
    rng = np.random.default_rng(7)
    sp, mat, z, gf = rng.normal(size=9), rng.normal(size=(4, 3, 3)), rng.normal(size=15), rng.normal(size=3)

    @numba.njit
    def compiled_caller(sp, mat, z, gf, out):
        elastic_accelerations(sp, mat, z, gf, out)

    from_compiled, from_python = np.empty(3), np.empty(3)
    compiled_caller(sp, mat, z, gf, from_compiled)
    signatures = list(elastic_accelerations.signatures)
    listener = _Compilations()
    event.register("numba:compile", listener)
    try:
        elastic_accelerations(sp, mat, z, gf, from_python)
    finally:
        event.unregister("numba:compile", listener)
    assert listener.names == [] and list(elastic_accelerations.signatures) == signatures
    assert np.array_equal(from_python, from_compiled) and np.all(np.isfinite(from_python))
