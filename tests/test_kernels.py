"""Batch kernels (dynstall.kernels): the same numbers as simulate() on stall cases, inputs, packing, errors.

Reference values come from the readable per-section path (``simulate``, which runs the model's own loop over
``Motion.sample()`` + ``inputs_from_kinematics``), an independent computation of the same equations.
"""

import math

import numpy as np
import pytest

from conftest import synthetic_polar
from dynstall import HarmonicMotion, SinusoidalPitch, Tabulated, simulate
from dynstall.cases import shipped_data
from dynstall.errors import MotionError, SimulationError
from dynstall.kernels import Sections, run_batch
from dynstall.kernels.inputs import (
    GEN_SIZE,
    HAVE_SPEED,
    MP_DPSI,
    MP_PHA,
    MP_PHH,
    MP_PHM,
    array_row,
    harmonic_description,
    harmonic_row,
)
from dynstall.polar import Polar
from dynstall.registry import MODELS
from dynstall.simulate import build_model, inputs_from_kinematics

LB = "beddoes-leishman"
COEFFS = ("cn", "cc", "cl", "cd", "cm")
TOL = 1e-10


@pytest.fixture(scope="module")
def polar():
    return Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))


def deep_stall(**kw):
    """Frame 10022-like deep stall (alpha = 12 +- 9.9 deg, k = 0.098, M = 0.3), short."""
    d = dict(
        mean_deg=12.0,
        amplitude_deg=9.9,
        reduced_frequency=0.098,
        mach=0.301,
        chord_m=0.61,
        cycles=2,
        steps_per_cycle=360,
    )
    d.update(kw)
    return SinusoidalPitch(**d)


def oa209(**kw):
    """Time-varying Mach stall case (seed 002 OA209-type), short."""
    d = dict(
        frequency_hz=7.0,
        alpha_mean_deg=13.0,
        alpha_amp_deg=-7.0,
        mach_mean=0.3,
        mach_amp=0.1,
        chord_m=0.3,
        cycles=2,
        steps_per_cycle=360,
    )
    d.update(kw)
    return HarmonicMotion(**d)


def max_diff(batch_row, res, names=COEFFS):
    return max(float(np.max(np.abs(batch_row[name] - getattr(res, name)))) for name in names)


# ----------------------------------------------------------------------------- inputs generated in the kernel
@pytest.mark.parametrize(
    "motion",
    [
        deep_stall(),
        deep_stall(pitch_axis=0.4, plunge_amplitude=0.05, plunge_phase_deg=30.0),
        oa209(),
        oa209(alpha_phase_deg=20.0, mach_phase_deg=-45.0, pitch_axis=0.0),
    ],
    ids=["pitch", "pitch-axis-plunge", "oa209", "oa209-phases"],
)
def test_harmonic_rows_equal_motion_samples(motion):
    """Every generated input row equals Motion.sample() + inputs_from_kinematics (to rounding)."""
    expected = inputs_from_kinematics(motion.sample())
    mp = harmonic_description(motion)
    g = np.zeros(GEN_SIZE)
    tmp = np.zeros(8)
    u = np.zeros(7)
    rows = np.empty_like(expected)
    n = expected.shape[0]
    for i in range(n):
        harmonic_row(mp, g, i, n, u, tmp)
        rows[i] = u
    psi = np.arange(n) * mp[MP_DPSI]
    phases = np.concatenate([psi + mp[MP_PHA], psi + mp[MP_PHM], psi + mp[MP_PHH]])
    if _numpy_functions_are_the_c_librarys(phases):
        # both compute the same functions (dynstall.motion, reduced_pitch_rate, numpy.gradient's formula)
        np.testing.assert_array_equal(rows, expected)
    scale = np.maximum(np.abs(expected).max(axis=0), 1e-300)
    assert np.max(np.abs(rows - expected) / scale) < 1e-11


def _numpy_functions_are_the_c_librarys(x) -> bool:
    """Whether numpy's vectorised sin, cos and arctan give the C library's numbers (which compiled code calls) at
    the motion's phases ``x``: then a row generated in the kernel must equal the sampled row to the last bit; else
    (other CPUs, other numpy builds) to rounding."""
    return all(
        np.array_equal(f(x), np.array([g(v) for v in x]))
        for f, g in ((np.sin, math.sin), (np.cos, math.cos), (np.arctan, math.atan))
    )


def test_array_rows_equal_tabulated_inputs():
    t = np.arange(401) * 2.0**-11
    alpha_deg = 10 + 8 * np.sin(2 * np.pi * 7 * t) + 2 * np.sin(2 * np.pi * 19 * t)
    speed = 80 + 10 * np.cos(2 * np.pi * 7 * t)
    tab = Tabulated(t_s=tuple(t), alpha_deg=tuple(alpha_deg), speed_m_s=tuple(speed), chord_m=0.4)
    expected = inputs_from_kinematics(tab.sample())
    alpha = np.radians(alpha_deg)[None, :]
    zero = np.zeros((1, 1))
    u = np.zeros(7)
    rows = np.empty_like(expected)
    n = t.size
    for i in range(n):
        array_row(alpha, zero, zero, zero, speed[None, :], zero, HAVE_SPEED, 0, i, n, t[1] - t[0], 0.4, 340.3, True, u)
        rows[i] = u
    scale = np.abs(expected).max(axis=0)
    assert np.max(np.abs(rows - expected) / np.maximum(scale, 1e-300)) < 1e-13


# ----------------------------------------------------------------------------- batch == simulate on stall cases
@pytest.mark.parametrize("parallel", [False, True], ids=["serial", "parallel"])
def test_batch_equals_simulate_on_stall_cases(polar, parallel):
    """Three sections with different motions, chords and parameters, each equal to its own simulate() run."""
    synth = synthetic_polar(stall_deg=13.0)[0]
    motions = [deep_stall(), oa209(), deep_stall(chord_m=0.3, mean_deg=15.0, amplitude_deg=10.0, mach=0.2)]
    polars = [polar, polar, synth]
    params = [None, {"tf": 2.5, "time_constants": "lb89"}, {"tv": 5.0, "f_mode": "exponential"}]
    res = run_batch(LB, polars, motions, parameters=params, outputs=COEFFS + ("f", "alpha"), parallel=parallel)
    for i, (m, p, pars) in enumerate(zip(motions, polars, params, strict=True)):
        ref = simulate(LB, p, m, parameters=pars)
        row = {name: res.columns[name][i] for name in COEFFS + ("f", "alpha")}
        assert max_diff(row, ref, COEFFS + ("f", "alpha")) < TOL, i
        assert np.allclose(res.t[i], ref.t, rtol=1e-12, atol=1e-15)
    # a real stall case: the vortex lifts C_N well above the static maximum over the motion's range
    static_max = float(np.max(polar.interp("cn", np.radians(np.arange(2.1, 21.9, 0.1)))))
    assert res.cn[0].max() > static_max + 0.2


def test_keep_every_and_last_cycle(polar):
    m = deep_stall(cycles=3)
    ref = simulate(LB, polar, m)
    s = Sections(LB, polar, n=2, chord=m.chord_m, mach=m.mach)
    every = s.run_motions([m, m], keep_every=7)
    assert every.steps.tolist() == list(range(0, ref.n, 7))
    assert np.max(np.abs(every.cm[1] - ref.cm[::7])) < TOL
    last = s.run_motions([m, m], last_cycle=True, outputs=("cl", "cm"))
    cyc = ref.last_cycle()
    assert last.cl.shape == (2, cyc.n)
    assert np.max(np.abs(last.cl[0] - cyc.cl)) < TOL and np.max(np.abs(last.cm[1] - cyc.cm)) < TOL
    both = s.run_motions([m, m], last=100, keep_every=10)
    assert both.steps[0] == ref.n - 100 and np.max(np.abs(both.cn[0] - ref.cn[ref.n - 100 :: 10])) < TOL


def test_arrays_equal_simulate_and_chunks_continue(polar):
    """Input arrays (time-varying speed, rates estimated) == simulate(Tabulated); chunked runs == one run."""
    t = np.arange(1025) * 2.0**-12  # exactly uniform: numpy.gradient (simulate) uses its uniform formulas too
    alpha_deg = 12 + 10 * np.sin(2 * np.pi * 6 * t)
    speed = 100 + 15 * np.sin(2 * np.pi * 6 * t + 0.5)
    tab = Tabulated(t_s=tuple(t), alpha_deg=tuple(alpha_deg), speed_m_s=tuple(speed), chord_m=0.5)
    ref = simulate(LB, polar, tab)
    s = Sections(LB, polar, n=2, chord=0.5, mach=float(np.mean(speed / 340.3)))
    a = np.radians(alpha_deg)
    res = s.run_arrays(np.vstack([a, a]), speed=speed, dt=t[1] - t[0], parallel=False)
    assert max_diff({k: res.columns[k][1] for k in COEFFS}, ref) < TOL
    # with the rates given, chunks are exact continuations of the whole run
    u = inputs_from_kinematics(tab.sample())
    kw = dict(speed=u[:, 4], alpha_dot=u[:, 1], q=u[:, 2], q_dot=u[:, 3], dt=t[1] - t[0])
    whole = s.run_arrays(u[:, 0], **kw)
    first = s.run_arrays(u[:600, 0], **{k: (v[:600] if np.ndim(v) else v) for k, v in kw.items()})
    rest = s.run_arrays(u[600:, 0], x0=first.states, **{k: (v[600:] if np.ndim(v) else v) for k, v in kw.items()})
    joined = np.hstack([first.cm, rest.cm])
    assert np.max(np.abs(joined - whole.cm)) < 1e-13
    assert max_diff({k: whole.columns[k][0] for k in COEFFS}, ref) < TOL


# ----------------------------------------------------------------------------- packing
def test_packing_shares_tables_and_rebuilds_each_kernel_tuple(polar):
    synth = synthetic_polar()[0]
    s = Sections(LB, [polar] * 6 + [synth] * 4, chord=np.linspace(0.2, 1.0, 10), parameters={"tf": [3.0] * 9 + [4.0]})
    assert len(s.models) == 3  # (polar, tf 3), (synth, tf 3), (synth, tf 4)
    one = build_model(LB, polar).kp
    table_size = sum(getattr(one, f).size for f in one._fields if isinstance(getattr(one, f), np.ndarray))
    # the two polars' tables are stored once each, although ten sections use them
    assert s.packed.tbuf.size < 2 * table_size + 1
    for i in (0, 5, 6, 9):
        got = s.packed.unpack(i)
        want = s.model(i).kp._replace(chord=float(s.chord[i]))
        for name in want._fields:
            assert np.array_equal(np.asarray(getattr(got, name)), np.asarray(getattr(want, name))), (i, name)
    assert s.model(9).parameters.tf == 4.0 and s.model(8).parameters.tf == 3.0


# ----------------------------------------------------------------------------- every registered model
@pytest.mark.parametrize("cls", [c for c in MODELS if c.name != LB], ids=lambda c: c.name)
def test_every_model_batch_equals_simulate(polar, cls):
    """The batch layer is generic over the model contract: each registered model gives simulate()'s numbers."""
    m = deep_stall(cycles=1, steps_per_cycle=720)
    ref = simulate(cls.name, polar, m)
    res = run_batch(cls.name, polar, [m], parallel=False)
    assert max_diff({k: res.columns[k][0] for k in COEFFS}, ref) < TOL


def test_models_sharing_a_step_share_one_kernel_module_and_keep_their_own_results(polar):
    """hgm, hgm-vortex and oye run one step function: one generated module, each model still its own numbers.

    Also the one-thread path: parallel=False runs the prange kernel on one thread and gives the same numbers as
    the threaded run, and numba's thread count is restored afterwards.
    """
    import numba

    mods = {name: Sections(name, polar, n=2, chord=0.3).module for name in ("hgm", "hgm-vortex", "oye")}
    assert mods["hgm"] is mods["oye"] is mods["hgm-vortex"]
    assert Sections(LB, polar, n=2, chord=0.3).module is not mods["hgm"]
    m = deep_stall(cycles=1, steps_per_cycle=720)
    threads = numba.get_num_threads()
    results = {}
    for name in ("hgm", "oye"):
        ref = simulate(name, polar, m)
        one = run_batch(name, polar, [m, m], parallel=False)
        assert numba.get_num_threads() == threads
        both = run_batch(name, polar, [m, m], parallel=True)
        for res in (one, both):
            assert max_diff({k: res.columns[k][1] for k in COEFFS}, ref) < TOL, name
        assert np.array_equal(one.cn, both.cn)
        results[name] = one.cn[0]
    assert np.max(np.abs(results["hgm"] - results["oye"])) > 0.05  # the variant flag reaches the shared kernel


# ----------------------------------------------------------------------------- errors
def test_errors_name_what_was_received(polar):
    s = Sections(LB, polar, n=2, chord=0.5)
    with pytest.raises(SimulationError, match="unknown output 'cmm'.*did you mean 'cm'"):
        s.run_motions(deep_stall(), outputs=("cmm",))
    with pytest.raises(MotionError, match="same number of samples"):
        s.run_motions([deep_stall(), deep_stall(cycles=3)])
    with pytest.raises(SimulationError, match="time step too large.*section 0"):
        s.run_motions(deep_stall(steps_per_cycle=8))
    with pytest.raises(SimulationError, match=r"alpha has shape \[3, 10\]"):
        s.run_arrays(np.zeros((3, 10)), speed=50.0, dt=1e-3)
    with pytest.raises(MotionError, match="give speed"):
        s.run_arrays(np.zeros((2, 10)), dt=1e-3)
    with pytest.raises(SimulationError, match="chord must be positive"):
        Sections(LB, polar, n=2, chord=[0.5, -1.0])
    with pytest.raises(SimulationError, match="3 entries for 2 sections"):
        Sections(LB, [polar] * 3, n=2)
    with pytest.raises(MotionError, match="HarmonicMotion.*got Tabulated"):
        harmonic_description(Tabulated(t_s=(0, 1, 2), alpha_deg=(0, 1, 2), speed_m_s=10.0))
    assert math.isfinite(s.max_step())


def test_bench_command_json_record():
    """`dynstall bench --json`: the last line is one JSON object with the documented fields (no speed asserted)."""
    import json

    from click.testing import CliRunner

    from dynstall.cli import main

    out = CliRunner().invoke(main, ["bench", "--sections", "2", "--steps", "1000", "--repeats", "1", "--json"])
    assert out.exit_code == 0, out.output
    rec = json.loads(out.output.strip().splitlines()[-1])
    for key in ("us_per_section_step", "compile_s", "sections", "steps", "model", "machine"):
        assert key in rec
    assert (rec["sections"], rec["steps"], rec["model"]) == (2, 1000, LB)
    assert rec["us_per_section_step"] > 0 and rec["finite"] and rec["machine"]["cores"] >= 1


def test_polar_family_over_mach_in_the_batch():
    """Mach-scheduled kernels (2-D tables [n_mach, n_alpha]) pack and run: batch == simulate with Mach varying."""
    from dynstall.polar import PolarFamily

    lo = synthetic_polar(stall_deg=15.0, slope=6.0)[0]
    hi = synthetic_polar(stall_deg=11.0, slope=7.0, step=0.25)[0]
    fam = PolarFamily([lo, hi], machs=[0.3, 0.5])
    m = oa209(mach_mean=0.4, mach_amp=0.1, chord_m=0.3)
    ref = simulate(LB, fam, m)
    res = run_batch(LB, [fam, lo], [m, m], parallel=False)
    assert max_diff({k: res.columns[k][0] for k in COEFFS}, ref) < TOL
    # the family really matters: the single polar gives other loads
    assert np.max(np.abs(res.cn[1] - res.cn[0])) > 0.05
    kp = Sections(LB, fam, chord=0.3).packed.unpack(0)
    assert kp.f_value.ndim == 2 and kp.f_value.shape[0] == 2
