"""The batch kernels with a trailing-edge flap input: the same numbers as simulate() for ateflap, refusals.

Reference values come from the readable per-section path (``simulate``: ``Motion.sample()`` with the flap schedule
of :mod:`dynstall.flap`, ``inputs_from_kinematics`` and the model's own loop), an independent computation of the
same equations, compared to the tolerance of the other batch-versus-simulate tests (``tests/test_kernels.py``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dynstall import HarmonicMotion, SinusoidalPitch, Tabulated, simulate
from dynstall.errors import MotionError, PolarError, SimulationError
from dynstall.flap import FlappedMotion, SinusoidalFlap, TabulatedFlap
from dynstall.kernels import Sections, run_batch
from dynstall.kernels.codegen import render, row_width
from dynstall.kernels.inputs import GEN_SIZE, HAVE_SPEED, array_row, flap_table, harmonic_description, harmonic_row
from dynstall.models.ateflap import theodorsen_flap_functions
from dynstall.polar import FlapFamily, Polar
from dynstall.registry import get_model
from dynstall.simulate import inputs_from_kinematics
from helpers import flapped_case_text

DEG = math.pi / 180
COEFFS = ("cn", "cc", "cl", "cd", "cm")
TOL = 1e-10  # as tests/test_kernels.py


@pytest.fixture(scope="module")
def family(naca0012_polar):
    """The NACA 0012 polar and two flapped versions on its angle grid (the stall moved by the thin-airfoil flap
    effectiveness, C_m by Theodorsen's quasi-steady flap moment, 10 % flap): a plausible flap family, not data."""
    p = naca0012_polar
    t = theodorsen_flap_functions(0.1)
    polars = []
    for b in (-10.0, 0.0, 10.0):
        cl = np.interp(p.alpha + t["T10"] / np.pi * b * DEG, p.alpha, p.cl)
        cm = p.cm - 0.5 * (t["T4"] + t["T10"]) * b * DEG
        polars.append(Polar(p.alpha_deg, cl, p.cd, cm, name=f"naca0012 flap {b:g}"))
    return FlapFamily(polars, (-10.0, 0.0, 10.0), name="naca0012 flapped")


def _pitch(**kw):
    d = dict(mean_deg=15.0, amplitude_deg=10.0, reduced_frequency=0.1, mach=0.3, chord_m=0.61, cycles=2,
             steps_per_cycle=360)  # fmt: skip
    d.update(kw)
    return SinusoidalPitch(**d)


def _oa209(**kw):
    d = dict(frequency_hz=7.0, alpha_mean_deg=13.0, alpha_amp_deg=-7.0, mach_mean=0.3, mach_amp=0.1, chord_m=0.3,
             cycles=2, steps_per_cycle=360)  # fmt: skip
    d.update(kw)
    return HarmonicMotion(**d)


def _motions():
    """Three flapped stall cases: a flap 45 deg ahead of the pitch; a flap at its own frequency (11 Hz) about a
    3 deg mean on a pitch about 35 % chord; a time-varying Mach (OA209-type) motion with a flap of opposite sign."""
    return [
        FlappedMotion(_pitch(), SinusoidalFlap(amplitude_deg=6.0, phase_deg=45.0)),
        FlappedMotion(
            _pitch(chord_m=0.4, pitch_axis=0.35), SinusoidalFlap(amplitude_deg=4.0, mean_deg=3.0, frequency_hz=11.0)
        ),
        FlappedMotion(_oa209(), SinusoidalFlap(amplitude_deg=-8.0, phase_deg=-30.0)),
    ]


def _diff(batch, i, ref, names=COEFFS):
    return max(float(np.max(np.abs(batch.columns[c][i] - getattr(ref, c)))) for c in names)


# ----------------------------------------------------------------------------- the rows
@pytest.mark.parametrize("k", range(3))
def test_harmonic_flap_rows_equal_the_sampled_schedule(k):
    """Every generated ten-column row equals FlappedMotion.sample() + inputs_from_kinematics (to rounding)."""
    motion = _motions()[k]
    expected = inputs_from_kinematics(motion.sample())
    assert expected.shape[1] == 10
    mp = harmonic_description(motion)
    g, tmp, u = np.zeros(GEN_SIZE), np.zeros(8), np.zeros(10)
    rows = np.empty_like(expected)
    n = expected.shape[0]
    for i in range(n):
        harmonic_row(mp, g, i, n, u, tmp, mp)
        rows[i] = u
    scale = np.maximum(np.abs(expected).max(axis=0), 1e-300)
    assert np.max(np.abs(rows - expected) / scale) < 1e-11
    # without the flap argument (models without flap terms) the row is the seven columns, unchanged
    u7 = np.zeros(7)
    harmonic_row(mp, g, 0, n, u7, tmp)
    assert np.array_equal(u7, rows[0, :7])


def test_array_flap_rows_equal_a_tabulated_flap():
    """Array rows with a flap table equal a Tabulated motion with a TabulatedFlap on its samples: the deflection,
    and its rates by numpy.gradient (second order) of the deflection, as TabulatedFlap gives them."""
    t = np.arange(401) * 2.0**-11
    alpha_deg = 10 + 8 * np.sin(2 * np.pi * 7 * t)
    flap_deg = 4 * np.sin(2 * np.pi * 9 * t + 0.3) + 1.5 * np.cos(2 * np.pi * 23 * t)
    tab = Tabulated(t_s=tuple(t), alpha_deg=tuple(alpha_deg), speed_m_s=80.0, chord_m=0.4)
    expected = inputs_from_kinematics(FlappedMotion(tab, TabulatedFlap(tuple(t), tuple(flap_deg))).sample())
    dt = t[1] - t[0]
    table = flap_table(np.radians(flap_deg)[None, :], None, None, np.array([dt]))
    alpha, speed, zero = np.radians(alpha_deg)[None, :], np.full((1, 1), 80.0), np.zeros((1, 1))
    u = np.zeros(10)
    rows = np.empty_like(expected)
    for i in range(t.size):
        array_row(alpha, zero, zero, zero, speed, zero, HAVE_SPEED, 0, i, t.size, dt, 0.4, 340.3, True, u, table)
        rows[i] = u
    scale = np.maximum(np.abs(expected).max(axis=0), 1e-300)
    assert np.max(np.abs(rows - expected) / scale) < 1e-13


def _render(name, polar):
    s = Sections(name, polar, n=1)
    return render(s.model_cls, s.packed)


def test_models_without_flap_terms_keep_seven_column_rows(naca0012_polar, family):
    """The generated kernels of models without flap terms read seven-column rows with no flap argument; ateflap's
    read ten, their flap columns from the motion descriptions (mode 0) and the flap table (mode 1)."""
    for name in ("hgm", "beddoes-leishman", "oye", "ateflap"):
        assert row_width(get_model(name)) == (10 if name == "ateflap" else 7)
    hgm = _render("hgm", naca0012_polar)
    assert "w[ny : ny + 7]" in hgm and "ub, tmb)" in hgm and "restart, ub\n" in hgm
    ate = _render("ateflap", family)
    assert "w[ny : ny + 10]" in ate and "ub, tmb, mb[i])" in ate and "restart, ub, mb\n" in ate


# ----------------------------------------------------------------------------- batch == simulate
@pytest.mark.parametrize("parallel", [False, True], ids=["serial", "parallel"])
def test_batch_over_flapped_motions_equals_simulate(family, parallel):
    """One and three sections (different motions, flaps, chords and parameters), each equal to its simulate() run."""
    motions = _motions()
    params = [None, {"flap_chord": 0.2}, {"tf": 4.0, "flap_noncirculatory": False}]
    one = run_batch("ateflap", family, motions[:1], outputs=COEFFS + ("beta",), parallel=parallel)
    ref0 = simulate("ateflap", family, motions[0])
    assert _diff(one, 0, ref0) < TOL
    assert np.max(np.abs(one.beta[0] - ref0.states["beta"])) < TOL
    res = run_batch("ateflap", family, motions, parameters=params, outputs=COEFFS + ("beta",), parallel=parallel)
    for i, (m, p) in enumerate(zip(motions, params, strict=True)):
        ref = simulate("ateflap", family, m, parameters=p)
        assert _diff(res, i, ref) < TOL, i
        assert np.max(np.abs(res.beta[i] - ref.states["beta"])) < TOL
    # the flap changes the loads (the comparison is not one of two unflapped runs)
    plain = simulate("ateflap", family, motions[0].motion)
    assert np.max(np.abs(res.cl[0] - plain.cl)) > 0.05


@pytest.mark.parametrize("parallel", [False, True], ids=["serial", "parallel"])
def test_batch_over_flap_arrays_equals_simulate(family, parallel):
    """Input arrays with a flap (one shared, or one per section; rates estimated or given) equal simulate() on the
    tabulated motion with a tabulated flap."""
    t = np.arange(1201) * 2.0**-12
    dt = t[1] - t[0]
    alpha_deg = 12 + 8 * np.sin(2 * np.pi * 7 * t)
    flaps_deg = [6 * np.sin(2 * np.pi * 7 * t + 0.5), 3 + 5 * np.sin(2 * np.pi * 13 * t)]
    refs = []
    for fd in flaps_deg:
        tab = Tabulated(t_s=tuple(t), alpha_deg=tuple(alpha_deg), mach=0.3, chord_m=0.5)
        refs.append(simulate("ateflap", family, FlappedMotion(tab, TabulatedFlap(tuple(t), tuple(fd)))))
    s1 = Sections("ateflap", family, n=1, chord=0.5)
    one = s1.run_arrays(np.radians(alpha_deg), dt=dt, mach=0.3, flap=np.radians(flaps_deg[0]), parallel=parallel)
    assert _diff(one, 0, refs[0]) < TOL
    s2 = Sections("ateflap", family, n=2, chord=0.5)
    both = s2.run_arrays(np.radians(alpha_deg), dt=dt, mach=0.3, flap=np.radians(flaps_deg), parallel=parallel)
    for i in range(2):
        assert _diff(both, i, refs[i]) < TOL, i
    kin = FlappedMotion(Tabulated(t_s=tuple(t), alpha_deg=tuple(alpha_deg), mach=0.3, chord_m=0.5),
                        TabulatedFlap(tuple(t), tuple(flaps_deg[1]))).sample()  # fmt: skip
    given = s1.run_arrays(np.radians(alpha_deg), dt=dt, mach=0.3, flap=kin.flap, flap_dot=kin.flap_rate,
                          flap_ddot=kin.flap_acc, parallel=parallel)  # fmt: skip
    assert _diff(given, 0, refs[1]) < TOL


def test_zero_flap_batch_is_hgm(naca0012_polar, family):
    """Without a flap, or with a zero flap schedule, ateflap's batch run is hgm's (bit for bit, as in simulate)."""
    m = _pitch(cycles=1)
    hgm = run_batch("hgm", naca0012_polar, [m, m])
    ate = run_batch("ateflap", family, [m, FlappedMotion(m, SinusoidalFlap(amplitude_deg=0.0))])
    for c in COEFFS:
        assert np.array_equal(ate.columns[c], hgm.columns[c]), c
    # a model without flap terms runs a zero flap schedule as the motion without it
    still = run_batch("hgm", naca0012_polar, [FlappedMotion(m, SinusoidalFlap()), m])
    assert np.array_equal(still.cl, hgm.cl)


# ----------------------------------------------------------------------------- refusals
def _same_refusal(error, model, polar, motion) -> str:
    """``simulate`` and a batch run with ``motion`` beside a plain pitch both raise ``error``, with one message
    (returned)."""
    with pytest.raises(error) as want:
        simulate(model, polar, motion)
    with pytest.raises(error) as got:
        run_batch(model, polar, [_pitch(cycles=1), motion])
    assert str(got.value) == str(want.value)
    return str(got.value)


def test_models_without_flap_terms_refuse_a_deflected_flap(naca0012_polar):
    """The batch kernels refuse a flap for hgm with simulate()'s own one-line error, over motions and arrays."""
    m = FlappedMotion(_pitch(cycles=1), SinusoidalFlap(amplitude_deg=3.0))
    message = _same_refusal(SimulationError, "hgm", naca0012_polar, m)
    assert "\n" not in message
    s = Sections("hgm", naca0012_polar, n=2, chord=0.61)
    with pytest.raises(SimulationError, match=r"hgm has no trailing-edge flap terms, but the input arrays deflect"):
        s.run_arrays(np.full(100, 0.1), dt=1e-4, speed=100.0, flap=np.linspace(0.0, 0.02, 100))
    s.run_arrays(np.full(100, 0.1), dt=1e-4, speed=100.0, flap=0.0)  # a zero flap is no flap


def test_flap_outside_the_flap_polars_is_refused(family):
    m = FlappedMotion(_pitch(cycles=1), SinusoidalFlap(amplitude_deg=12.0))
    _same_refusal(PolarError, "ateflap", family, m)
    s = Sections("ateflap", family, n=2, chord=0.5)
    flap = np.zeros((2, 50))
    flap[1, 20] = 11 * DEG
    with pytest.raises(PolarError, match=r"input flap angle of section 1 reaches 11 deg \(sample 20\).*-10\.\.10 deg"):
        s.run_arrays(np.full(50, 0.1), dt=1e-4, speed=100.0, flap=flap)
    shifted = FlapFamily(family.polars[1:], (5.0, 10.0))
    with pytest.raises(PolarError, match=r"reaches 0 deg .* cover 5\.\.10 deg"):
        run_batch("ateflap", shifted, [_pitch(cycles=1)])


def test_flap_input_errors_are_one_line(family):
    m = _pitch(cycles=1)
    tab = FlappedMotion(m, TabulatedFlap((0.0, 10.0), (1.0, 1.0)))
    with pytest.raises(MotionError, match=r"got TabulatedFlap; sample the motion .*run_arrays"):
        run_batch("ateflap", family, [tab])
    s = Sections("ateflap", family, n=1)
    with pytest.raises(MotionError, match="flap_dot and flap_ddot need the flap deflection"):
        s.run_arrays(np.full(50, 0.1), dt=1e-4, speed=100.0, flap_dot=0.1)
    with pytest.raises(SimulationError, match=r"flap has shape \[3, 50\]"):
        s.run_arrays(np.full(50, 0.1), dt=1e-4, speed=100.0, flap=np.zeros((3, 50)))


# ----------------------------------------------------------------------------- the flap in the outputs
def test_dynstall_run_writes_the_flap_of_a_flapped_case(tmp_path, family):
    """`dynstall run` on a case with a flap: timeseries.csv gets flap_deg and flap_rate_deg_s, the schedule's
    beta = 6 sin(omega t + 90 deg) and its rate 6 omega cos(omega t + 90 deg) [deg, deg/s]."""
    import csv

    from click.testing import CliRunner

    from dynstall.cli import main

    case = flapped_case_text(family, tmp_path)
    (tmp_path / "case.toml").write_text(case)
    r = CliRunner().invoke(main, ["run", str(tmp_path / "case.toml"), "--out", str(tmp_path / "o"), "--no-plot"])
    assert r.exit_code == 0, r.output
    with (tmp_path / "o" / "timeseries.csv").open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t_s", "alpha_deg", "cn", "cc", "cl", "cd", "cm", "flap_deg", "flap_rate_deg_s"]
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (361, 9)
    m = _pitch(cycles=1)
    w = m.omega
    t = data[:, 0]
    assert np.max(np.abs(data[:, 7] - 6.0 * np.sin(w * t + math.pi / 2))) < 1e-8  # 10 significant digits
    assert np.max(np.abs(data[:, 8] - 6.0 * w * np.cos(w * t + math.pi / 2))) < 1e-8 * 6.0 * w
    # the same numbers as the Result of simulate(): its flap, and the loads
    res = simulate("ateflap", family, FlappedMotion(m, SinusoidalFlap(amplitude_deg=6.0, phase_deg=90.0)))
    assert np.allclose(res.flap_deg, data[:, 7], rtol=0, atol=1e-8)
    assert np.max(np.abs(data[:, 4] - res.cl)) < 1e-6  # the CSV polars carry 9 decimals


def test_results_without_a_flap_write_the_columns_they_always_wrote(tmp_path, naca0012_polar, family):
    """A run without a flap input has no flap series, and its timeseries.csv is the seven columns, byte for byte
    as written with them named explicitly; thinning and cycles keep a flap."""
    res = simulate("hgm", naca0012_polar, _pitch(cycles=2))
    assert res.flap is None and res.flap_deg is None and "flap_deg" not in res.to_dict()
    res.to_csv(tmp_path / "default.csv")
    res.to_csv(tmp_path / "named.csv", columns=("t_s", "alpha_deg", "cn", "cc", "cl", "cd", "cm"))
    assert (tmp_path / "default.csv").read_bytes() == (tmp_path / "named.csv").read_bytes()
    flapped = simulate("ateflap", family, FlappedMotion(_pitch(cycles=2), SinusoidalFlap(amplitude_deg=2.0)))
    last = flapped.last_cycle()
    assert last.flap.shape == last.t.shape and np.array_equal(last.flap, flapped.flap[-last.n :])
    assert np.array_equal(flapped.thin(every=3).flap_rate, flapped.flap_rate[::3])
    assert np.array_equal(flapped["flap"], flapped.states["beta"])  # the input the model read
