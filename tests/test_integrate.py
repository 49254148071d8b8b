"""dynstall.integrate: input interpolation, fixed-step RK4 and solve_ivp, switching events, errors."""

import math

import numba
import numpy as np
import pytest

from dynstall import SinusoidalPitch, simulate
from dynstall.errors import SimulationError
from dynstall.integrate import HybridSystem, input_at, integrate_model, solve
from dynstall.numerics import RK4_OPENFAST, RK4_TEXTBOOK, rk4_row_stages, rk4_step, rk4_ua_stages
from dynstall.simulate import build_model, inputs_from_kinematics


def test_hermite_inputs_reproduce_a_cubic_and_its_rate():
    t = np.array([0.0, 0.3, 0.7, 1.2])
    u = np.zeros((4, 7))

    def cubic(x):
        return 0.2 - x + 0.7 * x**2 - 0.4 * x**3

    def rate(x):
        return -1 + 1.4 * x - 1.2 * x**2

    u[:, 0], u[:, 1] = cubic(t), rate(t)
    u[:, 2], u[:, 3] = 2 * cubic(t), 2 * rate(t)
    u[:, 4] = [10.0, 20.0, 30.0, 50.0]
    out = np.zeros(7)
    for tq in (0.05, 0.45, 0.99, 1.2):
        input_at(tq, t, u, out)
        assert out[0] == pytest.approx(cubic(tq), abs=1e-14) and out[1] == pytest.approx(rate(tq), abs=1e-13)
        assert out[2] == pytest.approx(2 * cubic(tq), abs=1e-14) and out[3] == pytest.approx(2 * rate(tq), abs=1e-13)
    input_at(0.5, t, u, out)
    assert out[4] == pytest.approx(25.0)  # speed linear


class Relay(HybridSystem):
    """x' = +1 while the flag is up, -1 while down; the flag drops at x = 1 and rises at x = 0 (triangle wave).

    The exact solution has switches at t = 1, 2, 3, ... and x(t) = distance to the nearest even integer.
    """

    n = 1
    n_events = 2
    has_switch = True

    def __init__(self):
        self.up = True

    def deriv(self, t, x):
        return np.array([1.0 if self.up else -1.0])

    def output(self, t, x, y):
        y[0] = x[0]

    def event_values(self, t, x):
        return np.array([x[0] - 1.0, x[0]])

    def apply_switch(self, t, x):
        if x[0] >= 1.0 - 1e-9:
            self.up = False
        elif x[0] <= 1e-9:
            self.up = True
        return x


@pytest.mark.parametrize("method", ["rk4", "RK45", "LSODA", "BDF"])
def test_switches_are_located_inside_steps(method):
    t = np.linspace(0.0, 4.5, 8)  # samples 0.64 apart: switches fall inside the intervals
    y = np.zeros((t.size, 1))
    solve(Relay(), t, np.array([0.0]), y, method=method, rtol=1e-10, atol=1e-12, max_step=10.0)
    exact = np.abs(((t + 1.0) % 2.0) - 1.0)
    assert np.allclose(y[1:, 0], exact[1:], atol=1e-8), method


def test_rk4_is_fourth_order_on_a_smooth_case(naca0012_polar):
    """Attached oscillation, no switch crosses: RK4 errors fall 16x per halving (vs a tight LSODA reference)."""
    params = {"vortex": False, "time_constants": "fixed"}
    mdl = build_model("leishman-crouse", naca0012_polar, parameters=params)
    errs = []
    ref = None
    for n in (1440, 720, 1440):
        m = SinusoidalPitch(
            mean_deg=2.0,
            amplitude_deg=3.0,
            reduced_frequency=0.1,
            mach=0.3,
            chord_m=0.61,
            cycles=1,
            steps_per_cycle=n,
        )
        kin = m.sample()
        u = inputs_from_kinematics(kin)
        if ref is None:
            ref = integrate_model(mdl, u, 0.61, method="LSODA", t=kin.t, rtol=1e-12, atol=1e-14).y[:, 0]
            continue
        y = integrate_model(mdl, u, 0.61, method="rk4", t=kin.t).y[:, 0]
        errs.append(np.max(np.abs(y - ref[:: 1440 // n])))
    assert errs[0] / errs[1] == pytest.approx(16.0, rel=0.2)


def test_errors(naca0012_polar):
    m = SinusoidalPitch(mean_deg=12, amplitude_deg=5, reduced_frequency=0.1, mach=0.3, chord_m=0.61, cycles=1)
    with pytest.raises(SimulationError, match=r"unknown integrator 'rk5' \(did you mean 'rk4'\?\); valid: rk4, RK45"):
        simulate("leishman-crouse", naca0012_polar, m, integrator="rk5")
    assert simulate("leishman-crouse", naca0012_polar, m, integrator="lsoda").metadata["engine"] == "integrate:lsoda"
    with pytest.raises(SimulationError, match="discrete-time model: it has no right-hand side"):
        simulate("beddoes-leishman", naca0012_polar, m, integrator="rk4")
    coarse = SinusoidalPitch(
        mean_deg=12, amplitude_deg=5, reduced_frequency=0.1, mach=0.3, chord_m=0.61, cycles=1, steps_per_cycle=100
    )
    with pytest.raises(SimulationError, match=r"RK4 step too large .* use substeps >= \d+"):
        simulate("leishman-crouse", naca0012_polar, coarse, integrator="rk4")
    kin = m.sample()
    u = inputs_from_kinematics(kin)
    u[5:, 0] -= 2 * math.pi
    mdl = build_model("leishman-crouse", naca0012_polar)
    with pytest.raises(SimulationError, match=r"jumps by -?360.0 deg between samples 4 and 5"):
        integrate_model(mdl, u, 0.61, method="LSODA", t=kin.t)
    with pytest.raises(SimulationError, match="substeps must be a positive integer, got 0"):
        integrate_model(mdl, inputs_from_kinematics(kin), 0.61, method="rk4", t=kin.t, substeps=0)


def _lc_case_text(integrator: str, parameters: str = "") -> str:
    """A leishman-crouse case file with ``[simulation] integrator`` (and optional ``[model.parameters]`` lines)."""
    from dynstall.cases import shipped_data

    extra = f"[model.parameters]\n{parameters}\n" if parameters else ""
    return f"""
[airfoil]
polar = "{shipped_data("naca0012_m03_static_polar.csv")}"
[model]
name = "leishman-crouse"
{extra}[motion]
type = "sinusoidal-pitch"
mean_deg = 10.0
amplitude_deg = 5.0
reduced_frequency = 0.1
mach = 0.3
chord_m = 0.61
cycles = 1
[simulation]
integrator = "{integrator}"
"""


def test_case_file_integrator_key(tmp_path):
    from dynstall.cases import load_case
    from dynstall.errors import CaseFileError

    text = _lc_case_text("LSODA")
    case = load_case(text=text, base=tmp_path)
    assert case.integrator == "LSODA"
    assert case.run().metadata["engine"] == "integrate:LSODA"
    with pytest.raises(CaseFileError, match=r"integrator must be one of rk4, RK45.*got 'RK5'"):
        load_case(text=text.replace('"LSODA"', '"RK5"'), base=tmp_path)


def test_case_integrator_and_parameters_apply_to_the_case_model_only(tmp_path):
    """Case.run with another model drops the case's integrator and parameters (simulate would refuse the
    integrator for a discrete model); overrides passed to run apply to whichever model runs."""
    from dynstall.cases import load_case

    text = _lc_case_text("rk4", "tp = 2.2")
    case = load_case(text=text, base=tmp_path)
    own = case.run(engine="python")
    assert own.metadata["engine"] == "integrate:rk4" and own.metadata["parameters"]["tp"] == 2.2
    other = case.run(model="beddoes-leishman", engine="python", parameters={"tf": 3.5})
    assert other.metadata["model"] == "beddoes-leishman" and other.metadata["engine"] == "python"
    assert other.metadata["parameters"]["tf"] == 3.5 and other.metadata["parameters"]["tp"] != 2.2
    with pytest.raises(SimulationError, match="integrator"):  # an explicit integrator is still checked
        case.run(model="beddoes-leishman", engine="python", integrator="rk4")


# ----------------------------------------------------------------------------- the one compiled RK4 (numerics.rk4_step)
@numba.njit
def _linear_rhs(p, x, f, dx):
    """``x0' = p[0] x0 + f[0]``, ``x1' = x0`` (a linear system with an input)."""
    dx[0] = p[0] * x[0] + f[0]
    dx[1] = x[0]


def test_rk4_step_is_the_fourth_order_taylor_polynomial_of_a_linear_system():
    """For ``x' = lambda x`` one classical RK4 step multiplies by ``1 + z + z^2/2 + z^3/6 + z^4/24``, ``z = lambda h``
    (its stability function); the second state, not advanced (``n_adv = 1``), is left as it was."""
    lam, h = -3.0, 0.2
    z = lam * h
    x = np.array([1.5, 7.0])
    zero = np.zeros(1)
    rk4_step(_linear_rhs, np.array([lam]), x, h, zero, zero, zero, 1)
    assert x[0] == pytest.approx(1.5 * (1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24), rel=1e-15)
    assert x[1] == 7.0


def test_rk4_step_integrates_an_input_linear_in_time_exactly_and_converges_at_fourth_order():
    """With ``lambda = 0`` the step is Simpson's rule on the input: exact for ``f`` linear over the step.  With
    ``lambda != 0`` and ``f(t) = sin t`` the error at ``t = 1`` falls 16-fold per halving of the step (order 4),
    against the closed form ``x(t) = (1 + 1/(lambda^2 + 1)) e^{lambda t} - (lambda sin t + cos t)/(lambda^2 + 1)``
    of ``x(0) = 1``."""
    x = np.array([0.25, 0.0])
    rk4_step(_linear_rhs, np.array([0.0]), x, 0.4, np.array([1.0]), np.array([2.0]), np.array([3.0]), 2)
    assert x[0] == pytest.approx(0.25 + 0.4 * 2.0, rel=1e-15)  # integral of 1 + 5 t over [0, 0.4]

    lam = -2.0

    def exact(t):  # x' = lam x + sin t, x(0) = 1
        a = (-lam * math.sin(t) - math.cos(t)) / (lam * lam + 1.0)
        return (1.0 - (-1.0) / (lam * lam + 1.0)) * math.exp(lam * t) + a

    errors = []
    for n in (10, 20, 40):
        h = 1.0 / n
        x = np.array([1.0, 0.0])
        for k in range(n):
            t0 = k * h
            f = [np.array([math.sin(t0 + s * h)]) for s in (0.0, 0.5, 1.0)]
            rk4_step(_linear_rhs, np.array([lam]), x, h, f[0], f[1], f[2], 2)
        errors.append(abs(x[0] - exact(1.0)))
    assert 14.0 < errors[0] / errors[1] < 18.0 and 14.0 < errors[1] / errors[2] < 18.0


@numba.njit
def _row_of(aux, c):
    """The input row of a stage from ``aux = (f0, fm, f1)`` (a ``stage_input`` of ``rk4_ua_stages``)."""
    if c == 0.0:
        return aux[0]
    if c == 1.0:
        return aux[2]
    return aux[1]


def _written_out(x, lam, h, f, openfast):
    """One RK4 step of ``_linear_rhs`` written out in Python, in either operation order (the reference)."""

    def rhs(z, fi):
        return np.array([lam * z[0] + fi[0], z[0]])

    if openfast:  # OpenFAST UA_RK4: k = h F, x + 0.5 k, x + k, x + (k1 + 2 k2 + 2 k3 + k4) / 6
        k1 = h * rhs(x, f[0])
        k2 = h * rhs(x + 0.5 * k1, f[1])
        k3 = h * rhs(x + 0.5 * k2, f[1])
        k4 = h * rhs(x + k3, f[2])
        return x + (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
    k1 = rhs(x, f[0])
    k2 = rhs(x + (0.5 * h) * k1, f[1])
    k3 = rhs(x + (0.5 * h) * k2, f[1])
    k4 = rhs(x + h * k3, f[2])
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@pytest.mark.parametrize("order", [RK4_TEXTBOOK, RK4_OPENFAST])
def test_rk4_stages_is_the_written_out_step_bit_for_bit_in_both_orders(order):
    """The one RK4 in both of its specializations, over offsets of one flat array (state, stage state and stages
    side by side, as the HGM step keeps them in its state vector), gives the written-out step of its operation
    order to the last bit: ``rk4_ua_stages`` (OpenFAST's order, inputs from a ``stage_input`` function) and
    ``rk4_row_stages`` (textbook order, input rows given); ``rk4_step`` is the latter on whole arrays."""
    rng = np.random.default_rng(3)
    for _ in range(50):
        lam, h = rng.uniform(-5.0, 1.0), rng.uniform(0.01, 0.5)
        x0 = rng.normal(size=2)
        f = tuple(np.array([v]) for v in rng.normal(size=3))
        w = np.full(3 + 2 + 4 * 2, np.nan)
        w[1:3] = x0  # the state at offset 1, the stage state at 3, the stages at 5 .. 12
        if order == RK4_OPENFAST:
            rk4_ua_stages(_linear_rhs, _row_of, np.array([lam]), f, w, 1, w, 3, 5, 2, 2, h)
        else:
            rk4_row_stages(_linear_rhs, None, np.array([lam]), f, w, 1, w, 3, 5, 2, 2, h)
        assert np.array_equal(w[1:3], _written_out(x0, lam, h, f, order))
        if order == RK4_TEXTBOOK:
            x = x0.copy()
            rk4_step(_linear_rhs, np.array([lam]), x, h, f[0], f[1], f[2], 2)
            assert np.array_equal(x, w[1:3])
