"""Typical section with dynamic stall: energy balance, stall flutter limit cycle, pitch damping, case files."""

import math

import numpy as np
import pytest

from dynstall import simulate
from dynstall.aeroelastic import ATTACHED_FLOW, TypicalSection, limit_cycle, pitch_damping, simulate_section
from dynstall.cases import load_case
from dynstall.errors import CaseFileError, MotionError, SimulationError
from dynstall.kernels import codegen
from dynstall.linearize import OperatingPoint, linearize
from dynstall.registry import REGISTRY

DEG = math.pi / 180


def _energy_drift(res):
    e = res["energy"]
    return np.max(np.abs(e - e[0])) / e[0]


@pytest.mark.parametrize("coupling", ["monolithic", "staggered"])
def test_energy_is_conserved_without_aerodynamics_or_damping(naca0012_polar, coupling):
    """Structure alone (aero_factor 0, no damping, coupled through the static imbalance): no spurious damping."""
    sec = TypicalSection(
        mach=0.3, aero_factor=0.0, plunge_damping=0.0, pitch_damping=0.0, cg_offset=0.1, theta_init_deg=2.0,
        h_init=0.05, cycles=3, steps_per_cycle=360,
    )  # fmt: skip
    res = simulate_section("leishman-crouse", naca0012_polar, sec, coupling=coupling)
    assert _energy_drift(res) < 1e-7  # measured ~1e-10 (RK4 error)


def test_structural_damping_decays_at_the_theoretical_rate(naca0012_polar):
    """Uncoupled pitch (cg on the axis), zeta = 0.02: successive peaks fall by exp(-2 pi zeta / sqrt(1 - zeta^2))."""
    zeta = 0.02
    sec = TypicalSection(
        mach=0.3, aero_factor=0.0, pitch_damping=zeta, cg_offset=0.0, theta_init_deg=2.0, cycles=6,
        steps_per_cycle=360,
    )  # fmt: skip
    res = simulate_section("beddoes-leishman", naca0012_polar, sec)
    th = res["theta"] - sec.mean_deg * DEG
    peaks = th[1:-1][(th[1:-1] > th[:-2]) & (th[1:-1] >= th[2:])]
    ratio = peaks[1:] / peaks[:-1]
    assert np.allclose(ratio, math.exp(-2 * math.pi * zeta / math.sqrt(1 - zeta**2)), rtol=1e-5)
    assert np.all(np.abs(res["h"]) < 1e-12)  # no aerodynamic or inertial coupling into plunge


def test_stall_flutter_limit_cycle_and_attached_flow_decay(naca0012_polar):
    """Mean angle 14 deg (near C_N1): the torsion grows into a limit cycle of ~3.5 deg; the same section with the
    attached-flow aerodynamics, or at 4 deg, returns to rest."""
    kw = dict(mach=0.3, cycles=30, steps_per_cycle=720)
    stall = simulate_section(
        "leishman-crouse", naca0012_polar, TypicalSection(mean_deg=14.0, **kw), coupling="staggered"
    )
    lco = stall.metadata["limit_cycle"]
    assert 2.5 < lco["amplitude_deg"] < 5.0 and lco["growth"] == pytest.approx(1.0, abs=0.05)
    assert np.max(stall["cn_v"]) > 0.2  # dynamic stall with vortex shedding in every cycle
    attached = simulate_section(
        "leishman-crouse", naca0012_polar, TypicalSection(mean_deg=14.0, **kw), parameters=ATTACHED_FLOW,
        coupling="staggered",
    )  # fmt: skip
    low = simulate_section("leishman-crouse", naca0012_polar, TypicalSection(mean_deg=4.0, **kw), coupling="staggered")
    for res in (attached, low):
        assert res.metadata["limit_cycle"]["amplitude_deg"] < 1e-2  # from 1 deg initially
    # the discrete model shows the same instability
    lb = simulate_section("beddoes-leishman", naca0012_polar, TypicalSection(mean_deg=14.0, **kw))
    assert lb.metadata["limit_cycle"]["amplitude_deg"] > 2.5


def test_limit_cycle_amplitude_converges_with_time_step(naca0012_polar):
    """Monolithic RK4 (with located switches) at 300 and 450 steps per cycle; the staggered coupling (first-order
    switch timing) is close at 1440."""
    amps = []
    for n in (300, 450):
        sec = TypicalSection(mean_deg=14.0, mach=0.3, cycles=20, steps_per_cycle=n)
        res = simulate(
            "leishman-crouse", naca0012_polar, sec
        )  # simulate() dispatches the coupled motion (monolithic for a continuous model)
        assert res.metadata["engine"] == "typical-section:monolithic:rk4"
        lco = res.metadata["limit_cycle"]
        assert lco["growth"] == pytest.approx(1.0, abs=0.02)  # on the limit cycle (measured 0.995)
        amps.append(lco["amplitude_deg"])
    assert amps[0] > 2.5
    assert abs(amps[1] - amps[0]) / amps[1] < 1e-3  # measured 3.5825 / 3.5827 deg (300 / 600 steps)
    sec = TypicalSection(mean_deg=14.0, mach=0.3, cycles=20, steps_per_cycle=1440)
    stag = simulate_section("leishman-crouse", naca0012_polar, sec, coupling="staggered")
    assert stag.metadata["limit_cycle"]["amplitude_deg"] == pytest.approx(amps[1], rel=0.015)


def test_aerodynamic_work_balances_structural_dissipation_on_the_limit_cycle(naca0012_polar):
    """Over the last cycles of the limit cycle the aerodynamic work equals the energy the dampers take out."""
    sec = TypicalSection(mean_deg=14.0, mach=0.3, cycles=30, steps_per_cycle=720)
    res = simulate_section("leishman-crouse", naca0012_polar, sec, coupling="staggered")
    t = res.t
    tail = t > t[-1] - 5 * res.metadata["limit_cycle"]["period_s"]
    q = 0.5 * sec.air_density * sec.speed**2
    lift = q * sec.chord_m * res.cl
    moment = q * sec.chord_m**2 * (res.cm + res.cn * (sec.pitch_axis - 0.25))
    hd, td = res["h_dot"], res["theta_dot"]
    ch = 2 * sec.plunge_damping * sec.mass_kg_m * sec.omega_h
    ct = 2 * sec.pitch_damping * sec.inertia_kg_m * sec.omega_t
    eq = res.metadata["equilibrium"]  # the energy is that of the motion about the static equilibrium
    power_aero = -(lift - eq["lift_n_m"]) * hd + (moment - eq["moment_nm_m"]) * td
    power_damp = ch * hd**2 + ct * td**2
    w_aero = np.trapezoid(power_aero[tail], t[tail])
    w_damp = np.trapezoid(power_damp[tail], t[tail])
    de = res["energy"][tail][-1] - res["energy"][tail][0]
    assert w_aero > 0  # the flow feeds the oscillation
    assert w_aero - w_damp == pytest.approx(de, abs=0.02 * w_damp)


def test_pitch_damping_attached_matches_linear_theory_and_turns_negative_in_stall(naca0012_polar):
    """Attached: Xi = -Im H_theta (moment per unit pitch, from the linearization) within 1% (V4); stall: negative."""
    k = 0.1
    xi = pitch_damping("leishman-crouse", naca0012_polar, 2.0, 0.5, k, mach=0.3, chord_m=0.5)
    lin = linearize("leishman-crouse", naca0012_polar, OperatingPoint(alpha_deg=2.0, mach=0.3, chord_m=0.5))
    h = lin.transfer("cm", "alpha", k=[k])[0] + 2j * k * lin.transfer("cm", "q", k=[k])[0]  # q = 2 i k theta
    assert xi > 0
    assert xi == pytest.approx(-h.imag, rel=0.01)
    for name in ("leishman-crouse", "beddoes-leishman"):
        assert pitch_damping(name, naca0012_polar, 14.0, 1.0, k, mach=0.3, chord_m=0.5) < -0.2  # measured ~ -0.4


def test_case_file_and_errors(naca0012_polar, tmp_path):
    from dynstall.cases import shipped_data

    polar_file = shipped_data("naca0012_m03_static_polar.csv")
    text = f"""
[airfoil]
polar = "{polar_file}"
[model]
name = "beddoes-leishman"
[motion]
type = "typical-section"
mean_deg = 14.0
mach = 0.3
cycles = 3
steps_per_cycle = 360
"""
    case = load_case(text=text, base=tmp_path)
    assert isinstance(case.motion, TypicalSection)
    res = case.run()
    assert res.n == 3 * 360 + 1 and "theta" in res.states
    with pytest.raises(CaseFileError, match=r"unknown key 'mass' in \[motion\] for type 'typical-section'"):
        load_case(text=text.replace("cycles = 3", "mass = 3.0"), base=tmp_path)
    with pytest.raises(MotionError, match="mass matrix is not positive definite"):
        TypicalSection(mach=0.3, cg_offset=2.0)
    with pytest.raises(MotionError, match="response to the aerodynamic loads"):
        TypicalSection(mach=0.3).sample()
    with pytest.raises(SimulationError, match="discrete-time model: it has no right-hand side for a monolithic"):
        simulate_section("beddoes-leishman", naca0012_polar, TypicalSection(mach=0.3), coupling="monolithic")
    assert limit_cycle(res)["mean_deg"] > 10.0


def test_shipped_example_case():
    from pathlib import Path

    case = load_case(Path(__file__).resolve().parents[1] / "examples" / "typical_section_stall_flutter.toml")
    assert case.model == "leishman-crouse" and case.integrator == "rk4"
    assert case.motion.mean_deg == 14.0 and case.motion.reduced_frequency == pytest.approx(0.1, rel=0.01)


#: The models whose step guards its steady start by ``models.base.STARTS``: the compiled coupled loop runs the step
#: without it (``numerics.inlined(step, STARTS=False)``), the python engine the plain step.
_STARTS_GUARDED = sorted(name for name, cls in REGISTRY.items() if codegen._guards_start(cls))


def test_the_steps_that_start_on_their_own_guard_it():
    """Every step with an ``init`` call or deficiencies zeroed on the row with dt <= 0 reads ``STARTS``."""
    assert {"snel", "iag", "larsen", "onera", "leishman-crouse", "sheng", "johnson", "gangwani"} <= set(_STARTS_GUARDED)


@pytest.mark.parametrize("model", ["beddoes-leishman", *_STARTS_GUARDED])
def test_staggered_coupling_engines_give_the_same_numbers(naca0012_polar, model):
    """The compiled coupled loop and the same loop interpreted around the model's plain step (``engine="python"``,
    the readable reference) give the same response to the last bit; ``auto`` runs one of them.  For the models
    whose compiled loop runs the step without its steady start, the plain step still has it: the start is then
    shown to change nothing on the loop's rows."""
    sec = TypicalSection(mean_deg=14.0, mach=0.3, cycles=2, steps_per_cycle=180)
    engines = ("numba", "python", "auto")
    runs = [simulate_section(model, naca0012_polar, sec, coupling="staggered", engine=e) for e in engines]
    for res in runs[1:]:
        for c in ("cn", "cl", "cm"):
            assert np.array_equal(getattr(res, c), getattr(runs[0], c)), (model, c)
        for s in ("h", "theta", "theta_dot"):
            assert np.array_equal(res[s], runs[0][s]), (model, s)
    assert np.ptp(runs[0]["theta"]) > 0.5 * DEG  # the section moves (a 1 deg release)


def test_coupled_loop_refuses_a_time_grid_that_does_not_increase(naca0012_polar, monkeypatch):
    """The loop's step has no steady start (every row must have dt > 0): a repeated time is refused, not run."""
    sec = TypicalSection(mach=0.3, cycles=1, steps_per_cycle=60)
    grid = sec.time_grid()
    monkeypatch.setattr(TypicalSection, "time_grid", lambda self: np.concatenate([grid[:10], grid[9:]]))
    with pytest.raises(SimulationError, match="strictly increasing time grid"):
        simulate_section("snel", naca0012_polar, sec, coupling="staggered")
