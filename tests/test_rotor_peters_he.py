"""The Peters-He finite-state inflow against closed forms (docs/rotor.md, "Peters-He finite-state inflow").

Reference values come from theory, not from the code under test:

* the shape functions are the normalised associated Legendre functions ``Pbar_n^m(nu)/nu``: orthonormal with the
  weight ``nu x dx`` (``nu = sqrt(1 - x^2)``);
* axial flow (chi = 0): linearised actuator-disk theory gives the local momentum inflow ``w = Delta p/(2 V)`` at
  every radius (the wake of every annulus is a semi-infinite vortex cylinder, which induces half of the infinite
  cylinder's velocity on its end plane), so a pressure ``nu phi_n^m`` induces the states
  ``alpha_j = (1/(2V)) int phi_n^m phi_j^m (1 - x^2) x dx``: the hover L matrix in closed form;
* uniform loading in hover: momentum theory ``lambda = sqrt(C_T/2)``; in climb ``lambda_i (lambda_c + lambda_i)
  = C_T/2``;
* the Pitt & Peters (1981) matrices: ``M = diag(8/(3 pi), 16/(45 pi), 16/(45 pi))``, ``L`` with ``1/2``,
  ``15 pi X/64``, ``4 cos chi/(1 + cos chi)``, ``4/(1 + cos chi)``.
"""

import math

import numpy as np
import pytest
from numpy.polynomial.legendre import leggauss

from conftest import needs_shared, shared_dir
from dynstall.errors import CaseFileError, ParameterError
from dynstall.rotor import Inflow, load_rotor_case
from dynstall.rotor import peters_he as ph
from test_rotor import EXAMPLES

# Gauss-Legendre in theta with x = sin(theta): exact for the polynomial-times-nu integrands below
_T, _W = leggauss(60)
TH = 0.25 * math.pi * (_T + 1.0)
X_Q = np.sin(TH)
NU_Q = np.cos(TH)
W_Q = 0.25 * math.pi * _W * NU_Q  # dx = cos(theta) d theta


def integral(f):
    return float(np.sum(W_Q * f))


def test_state_count_of_the_truncation():
    """Highest radial power Q: 3, 6, 10, 15 states for Q = 1-4 (Peters & He 1991)."""
    for q, want in ((1, 3), (2, 6), (3, 10), (4, 15), (6, 28)):
        cos, sin = ph.state_indices(q)
        assert len(cos) + len(sin) == want
    assert ph.state_indices(1) == ([(0, 1), (1, 2)], [(1, 2)])


def test_shape_functions_are_orthonormal_legendre_functions():
    cos, _ = ph.state_indices(6)
    for m, n in cos:
        for mm, j in cos:
            if mm != m:
                continue
            got = integral(ph.shape_function(m, n, X_Q) * ph.shape_function(m, j, X_Q) * NU_Q * X_Q)
            assert got == pytest.approx(1.0 if n == j else 0.0, abs=1e-12)
    np.testing.assert_allclose(ph.shape_function(0, 1, X_Q), math.sqrt(3.0))  # the uniform state
    np.testing.assert_allclose(ph.shape_function(1, 2, X_Q), math.sqrt(7.5) * X_Q)  # the linear state


def test_hover_l_matrix_is_the_actuator_disk_closed_form():
    """chi = 0: L_jn^mm = int phi_n^m phi_j^m (1 - x^2) x dx (local momentum), zero between harmonics."""
    q = 6
    cos, sin = ph.state_indices(q)
    l_c, l_s = ph.l_matrices(q, 0.0)
    for lmat, idx in ((l_c, cos), (l_s, sin)):
        want = np.zeros_like(lmat)
        for a, (r, j) in enumerate(idx):
            for b, (m, n) in enumerate(idx):
                if r == m:
                    want[a, b] = integral(ph.shape_function(m, n, X_Q) * ph.shape_function(r, j, X_Q) * NU_Q**2 * X_Q)
        np.testing.assert_allclose(lmat, want, atol=1e-13)
        np.testing.assert_allclose(lmat, lmat.T, atol=1e-15)  # reciprocity in axial flow
    # diagonal in closed form: Gamma_nn^mm = (2n + 1)/(2 n (n + 1) H_n^m); 3/4 for the uniform state
    for a, (m, n) in enumerate(cos):
        assert l_c[a, a] == pytest.approx((2 * n + 1) / (2 * n * (n + 1) * ph.h_coefficient(n, m)), rel=1e-13)
    assert l_c[0, 0] == pytest.approx(0.75, rel=1e-14)


def test_gamma_symmetry():
    """Gamma_jn^rm = Gamma_nj^mr for r + m even, = -Gamma_nj^mr for r + m odd (the sign of r - m)."""
    cos, _ = ph.state_indices(5)
    for r, j in cos:
        for m, n in cos:
            sign = 1.0 if (r + m) % 2 == 0 else -1.0
            assert ph.gamma(r, j, m, n) == pytest.approx(sign * ph.gamma(m, n, r, j), abs=1e-15)


def _pp_variables():
    """lambda = D alpha (D = diag(sqrt 3, sqrt 15/2)); (1/2) tau = E C (E = diag(sqrt(3)/4, sqrt(15/2)/2))."""
    return np.diag([math.sqrt(3.0), math.sqrt(7.5)]), np.diag([math.sqrt(3.0) / 4.0, math.sqrt(7.5) / 2.0])


def test_three_state_mass_matrix_is_pitt_peters():
    """M alpha' = (1/2) tau in Pitt-Peters' variables: E^-1 M D^-1 = diag(8/(3 pi), 16/(45 pi))."""
    d, e = _pp_variables()
    m_c, m_s = ph.mass_matrices(1)
    np.testing.assert_allclose(
        np.linalg.inv(e) @ m_c @ np.linalg.inv(d), np.diag([8 / (3 * math.pi), 16 / (45 * math.pi)])
    )
    assert m_s[0, 0] / (e[1, 1] * d[1, 1]) == pytest.approx(16 / (45 * math.pi))


@pytest.mark.parametrize("chi_deg", [0.0, 30.0, 75.0])
def test_three_state_l_matrix_against_pitt_peters(chi_deg):
    """Same variables (D L E): the X-dependence of every entry is Pitt and Peters'; the constants differ by
    9/8, 8/5 and 75/64 -- exactly the ratio of the inflow of Peters-He's lowest pressure modes (elliptic
    sqrt(3) nu, x nu) to that of Pitt-Peters' uniform and linear pressures (docs/rotor.md)."""
    chi = math.radians(chi_deg)
    x = math.tan(0.5 * chi)
    d, e = _pp_variables()
    l_c, l_s = ph.l_matrices(1, x)
    got = d @ l_c @ e
    pp = np.array([[0.5, -15 * math.pi * x / 64], [15 * math.pi * x / 64, 4 * math.cos(chi) / (1 + math.cos(chi))]])
    np.testing.assert_allclose(got, pp * np.array([[9 / 8, 8 / 5], [8 / 5, 75 / 64]]), rtol=1e-13, atol=1e-15)
    assert d[1, 1] * l_s[0, 0] * e[1, 1] == pytest.approx(75 / 64 * 4 / (1 + math.cos(chi)), rel=1e-13)
    # the hover factors from the actuator-disk closed form (V = 1): the elliptic pressure nu (C_T = 2 int nu x dx)
    # induces w = nu/2, whose weighted mean is int w nu x dx / int nu x dx; Pitt-Peters (uniform pressure): 1/2
    c_t = 2 * integral(NU_Q * X_Q)
    lam0 = integral(0.5 * NU_Q * NU_Q * X_Q) / integral(NU_Q * X_Q)
    assert (lam0 / c_t) / 0.5 == pytest.approx(9 / 8, rel=1e-12)
    # the pressure x nu cos(psi) (C_c = int x^3 nu dx) induces w = x nu cos(psi)/2, its linear state is
    # int w x nu x dx / int x^2 nu x dx; Pitt-Peters (pressure x cos(psi)): 2
    c_c = integral(X_Q**3 * NU_Q)
    lam_c = integral(0.5 * X_Q**3 * NU_Q**2) / integral(X_Q**3 * NU_Q)
    assert (lam_c / c_c) / 2.0 == pytest.approx(75 / 64, rel=1e-12)


def _load_vectors(q):
    """Pressure coefficients of Pitt-Peters' loads per unit C_T (uniform) and unit C_c (x cos psi)."""
    cos, sin = ph.state_indices(q)
    t0 = np.array([integral(ph.shape_function(m, n, X_Q) * X_Q) if m == 0 else 0.0 for m, n in cos])
    t1 = np.array([4 * integral(ph.shape_function(m, n, X_Q) * X_Q**2) if m == 1 else 0.0 for m, n in cos])
    t1s = np.array([4 * integral(ph.shape_function(m, n, X_Q) * X_Q**2) if m == 1 else 0.0 for m, n in sin])
    return cos, sin, t0, t1, t1s


def test_uniform_loading_gives_pitt_peters_skew_coupling():
    """The first-harmonic state of a uniformly loaded disk is Pitt-Peters' lambda_c = (15 pi X/64) C_T/V_T for
    every truncation from two harmonics on (the mean term is the 3-state one's, times 8/5 at one harmonic)."""
    for chi_deg in (20.0, 60.0):
        x = math.tan(0.5 * math.radians(chi_deg))
        for q in (2, 4, 8):
            cos, _, t0, _, _ = _load_vectors(q)
            alpha = ph.l_matrices(q, x)[0] @ (0.5 * t0)
            assert math.sqrt(7.5) * alpha[cos.index((1, 2))] == pytest.approx(15 * math.pi * x / 64, rel=1e-12)


def test_pitt_peters_loads_converge_to_pitt_peters_gains_with_more_harmonics():
    """With Pitt-Peters' uniform and linear pressures and their uniform and linear weights, the hover gains go to
    1/2 (momentum) and 2, and the skewed linear gains to 4 cos chi/(1 + cos chi), 4/(1 + cos chi)."""
    chi = math.radians(50.0)
    x = math.tan(0.5 * chi)
    want = (0.5, 2.0, 4 * math.cos(chi) / (1 + math.cos(chi)), 4 / (1 + math.cos(chi)))
    errors = []
    for q in (2, 4, 8, 12):
        cos, sin, t0, t1, t1s = _load_vectors(q)
        p0 = np.array([2 * integral(ph.shape_function(m, n, X_Q) * X_Q) if m == 0 else 0.0 for m, n in cos])
        p1 = t1
        hover = ph.l_matrices(q, 0.0)[0]
        l_c, l_s = ph.l_matrices(q, x)
        got = (p0 @ hover @ (0.5 * t0), p1 @ hover @ (0.5 * t1), p1 @ l_c @ (0.5 * t1), t1s @ l_s @ (0.5 * t1s))
        errors.append([abs(g / w - 1.0) for g, w in zip(got, want, strict=True)])
    errors = np.array(errors)
    assert np.all(np.diff(errors, axis=0) < 0)  # every gain converges monotonically
    assert np.all(errors[-1] < 0.02) and np.all(errors[-1] < 0.35 * errors[0])


def test_uniform_loading_in_axial_flow_gives_uniform_momentum_inflow():
    """Linearised about the mass flow V (V = 1 here): a uniform pressure C_T induces the uniform w = C_T/2
    (momentum theory) -- the mean state tends to it and the map flattens as the truncation grows."""
    xs = np.array([0.3, 0.5, 0.7])
    mean_err, map_err = [], []
    for q in (2, 4, 8, 12):
        cos, sin, t0, _, _ = _load_vectors(q)
        alpha = ph.l_matrices(q, 0.0)[0] @ (0.5 * t0)
        model = ph.PetersHe(q, xs, np.ones(3))
        st = ph.PetersHeState(alpha, np.zeros(len(sin)))
        mean_err.append(abs(model.first_harmonic(st)[0] - 0.5))
        map_err.append(np.max(np.abs(model.induced(st, [0.0])[0] - 0.5)))
    assert all(b < a for a, b in zip(mean_err, mean_err[1:], strict=False)) and mean_err[-1] < 5e-4
    assert map_err[-1] < 0.04 and map_err[-1] < 0.5 * map_err[0]


@pytest.mark.parametrize("lambda_c", [0.0, 0.03])
def test_mean_inflow_with_the_mass_flow_matrix_in_axial_flow(lambda_c):
    """The nonlinear steady solution.  One harmonic (only tau_1^0): lambda_m (lambda_c + lambda_m) = (9/8) C_T/2,
    the elliptic mode's gain.  Many harmonics in hover: the mean state keeps V_T = lambda while the corrections
    of the higher radial states see the perturbation mass flow V = 2 lambda, so the uniform load's gain 9/16 +
    (1/2 - 9/16)/2 = 17/32 gives lambda = sqrt(17 C_T/32), 3.1 % above momentum theory (docs/rotor.md)."""
    ct = 0.008
    cos, sin, t0, _, _ = _load_vectors(1)
    model = ph.PetersHe(1, X_Q, W_Q)
    lam_m = model.first_harmonic(model.steady(ct * t0, np.zeros(len(sin)), 0.0, lambda_c))[0]
    want = -0.5 * lambda_c + math.sqrt(0.25 * lambda_c**2 + 9 / 16 * ct)
    assert lam_m == pytest.approx(want, rel=1e-10)
    if lambda_c == 0.0:
        cos, sin, t0, _, _ = _load_vectors(12)
        model = ph.PetersHe(12, X_Q, W_Q)
        lam_m = model.first_harmonic(model.steady(ct * t0, np.zeros(len(sin)), 0.0, 0.0))[0]
        assert lam_m == pytest.approx(math.sqrt(17 / 32 * ct), rel=1e-4)


def test_elliptic_loading_in_hover_gives_the_local_momentum_distribution():
    """A pressure sqrt(1 - x^2) induces w = sqrt(1 - x^2)/(2V) (actuator disk); the map converges to it."""
    err = []
    xs = np.array([0.2, 0.5, 0.8])
    for q in (2, 4, 8):
        cos, sin = ph.state_indices(q)
        tau = np.array([integral(NU_Q * ph.shape_function(m, n, X_Q) * X_Q) if m == 0 else 0.0 for m, n in cos])
        alpha = ph.l_matrices(q, 0.0)[0] @ (0.5 * tau)  # V = 1
        model = ph.PetersHe(q, xs, np.ones(3))
        w = model.induced(ph.PetersHeState(alpha, np.zeros(len(sin))), [0.0])[0]
        err.append(np.max(np.abs(w - 0.5 * np.sqrt(1 - xs**2))))
    assert err[0] > err[1] > err[2] and err[2] < 2e-3


def test_pressure_coefficients_from_blade_loads():
    """Many blades with a uniform pressure: tau_1^0 = (sqrt 3/2) C_T, and x cos psi loads give the m = 1 term."""
    nb, x = 64, np.linspace(0.0125, 0.9875, 40)
    dx = np.full(40, 0.025)
    model = ph.PetersHe(2, x, dx)
    psi = (2 * math.pi * np.arange(nb) / nb)[None, :]
    # pressure Delta p (per rho Omega^2 R^2): blade load per unit span = 2 pi x Delta p / nb
    lift = np.broadcast_to(2 * math.pi * x / nb, (1, nb, 40))
    tau_c, tau_s = model.pressure_coefficients(lift, psi)
    c_t = np.sum(2 * x * dx)  # (1/pi) sum_q int L_q dx: 1 up to the midpoint sum
    assert tau_c[0] == pytest.approx(math.sqrt(3) / 2 * c_t, rel=1e-12)
    lift = (2 * math.pi * x / nb)[None, None, :] * x[None, None, :] * np.cos(psi)[:, :, None]
    tau_c, tau_s = model.pressure_coefficients(lift, psi)
    c_c = np.sum(x**3 * dx)  # (1/pi) sum_q int L_q x cos(psi_q) dx
    assert tau_c[model.cos_idx.index((1, 2))] == pytest.approx(math.sqrt(7.5) * c_c, rel=1e-12)
    assert abs(tau_c[0]) < 1e-14 and abs(tau_s[0]) < 1e-14


def _short_case(inflow_lines):
    text = (EXAMPLES / "rotor_uh60a_low_thrust.toml").read_text()
    text = text.replace("stations = 40", "stations = 12").replace("azimuth_step_deg = 1.0", "azimuth_step_deg = 5.0")
    text = text.replace('mode = "thrust"', 'mode = "prescribed"').replace(
        'name = "beddoes-leishman"', 'name = "static"'
    )
    assert 'model = "drees"\n' in text
    return text.replace('model = "drees"\n', inflow_lines)


def test_rotor_inflow_converges_with_the_number_of_harmonics():
    """Forward flight (mu = 0.236 at low thrust, prescribed controls, 12 stations): every solution is periodic,
    and the changes of the mean inflow, its first-harmonic gradient and the thrust between successive even
    truncations shrink (the odd and even truncations alternate, so they are compared two harmonics apart)."""
    out = []
    for q in (2, 4, 6, 8):
        res = load_rotor_case(text=_short_case(f'model = "peters-he"\nharmonics = {q}\n'), base=EXAMPLES).run()
        assert res.converged
        out.append((res.inflow.lambda_0, res.inflow.lambda_c, res.coefficients["ct_sigma"]))
    steps = np.abs(np.diff(np.array(out), axis=0))
    assert np.all(np.diff(steps, axis=0) < 0)
    assert steps[-1, 0] / out[-1][0] < 3e-3 and steps[-1, 2] / out[-1][2] < 5e-3


def test_bad_peters_he_settings_are_errors():
    with pytest.raises(CaseFileError, match=r"harmonics must be an integer in \[1, 12\], got 0"):
        load_rotor_case(text=_short_case('model = "peters-he"\nharmonics = 0\n'), base=EXAMPLES)
    with pytest.raises(CaseFileError, match=r"harmonics apply to 'peters-he' only, not to 'drees'"):
        load_rotor_case(text=_short_case('model = "drees"\nharmonics = 4\n'), base=EXAMPLES)
    with pytest.raises(ParameterError, match=r"kappa applies to the momentum-based models, not to 'peters-he'"):
        Inflow("peters-he", kappa=1.15)
    assert Inflow("peters-he").harmonics == 4


@needs_shared
def test_hart2_mean_loading_with_peters_he():
    """HART II BL with the Peters-He inflow (4 harmonics, the example's b-factor tip loss): trimmed, periodic, mean
    C_N M^2 at 0.87 R within 10 % of the measured 0.090 (the check of the other inflows; docs/rotor.md)."""
    meas = np.loadtxt(shared_dir() / "data/rotor/hart2_opencopter/CnM2_BL_ca.tec", skiprows=3)
    text = (EXAMPLES / "rotor_hart2_bl.toml").read_text().replace("stations = 40", "stations = 20")
    assert 'model = "drees"' in text
    res = load_rotor_case(text=text.replace('model = "drees"', 'model = "peters-he"'), base=EXAMPLES).run()
    assert res.trim["status"] == "converged" and res.converged
    assert res.coefficients["ct_sigma"] == pytest.approx(0.05937, abs=2e-4)
    assert res.at_radius("cnm2", 0.87).mean() == pytest.approx(meas.mean(), rel=0.10)


# ----------------------------------------------------------------------------- the periodic dynamic solution
def _nonlinear_rates(model, mu, lambda_free, tau_of_t):
    """The state equations ``[M] x' + [V][L]^-1 x = tau/2`` written out from the module docstring, with ``V_T``,
    ``V`` and ``X = tan(chi/2)`` at the instantaneous inflow (an independent assembly of the nonlinear model)."""
    m_c, m_s = ph.mass_matrices(model.harmonics)
    mass = np.concatenate([np.diag(m_c), np.diag(m_s)])
    sc = len(model.cos_idx)

    def rates(t, x):
        lam_m = math.sqrt(3.0) * x[model.mean_index]
        lam = lambda_free + lam_m
        vt = math.hypot(mu, lam)
        v = (mu * mu + lam * (lam + lam_m)) / vt
        l_c, l_s = ph.l_matrices(model.harmonics, math.tan(0.5 * math.atan2(mu, lam)))
        d_c = np.array([vt if mn == (0, 1) else v for mn in model.cos_idx])
        r = np.concatenate([d_c * np.linalg.solve(l_c, x[:sc]), v * np.linalg.solve(l_s, x[sc:])])
        return (0.5 * tau_of_t(t) - r) / mass

    return rates


def _forcing(model, eps):
    """Mean loading near C_T = 0.008 and blade-passage harmonics (4/rev and 8/rev) of relative size ``eps``."""
    rng = np.random.default_rng(7)
    n = model.n_states
    mean = 0.1 * 0.008 * rng.standard_normal(n)
    mean[model.mean_index] = math.sqrt(3.0) / 2.0 * 0.008
    c4, s4, c8 = (eps * 0.008 * rng.standard_normal(n) for _ in range(3))

    def tau(t):
        return mean + c4 * np.cos(4 * t) + s4 * np.sin(4 * t) + c8 * np.cos(8 * t)

    return tau


@pytest.mark.parametrize("mu, lambda_free", [(0.0, 0.0), (0.2, 0.01)])
def test_periodic_solution_matches_the_time_marched_equations(mu, lambda_free):
    """The periodic solution equals a direct time integration of the nonlinear state equations to second order in
    the forcing harmonics (halving them divides the error by about four), and the harmonics it adds matter (the
    steady solution alone is off by first order)."""
    from scipy.integrate import solve_ivp

    x = np.linspace(0.0125, 0.9875, 40)
    model = ph.PetersHe(2, x, np.full(40, 0.025))
    sc = len(model.cos_idx)
    psi = 2 * math.pi * np.arange(72) / 72
    errors, steady_errors = [], []
    for eps in (0.1, 0.05):
        tau = _forcing(model, eps)
        hist = np.array([tau(t) for t in psi])
        per = model.periodic(hist[:, :sc], hist[:, sc:], psi, [4, 8], mu, lambda_free)
        x0 = np.concatenate([per.alpha, per.beta])
        rates = _nonlinear_rates(model, mu, lambda_free, tau)
        sol = solve_ivp(rates, (0.0, 12 * 2 * math.pi), x0, rtol=1e-11, atol=1e-14, dense_output=True)
        ref = sol.sol(11 * 2 * math.pi + psi).T  # the twelfth revolution: periodic to far below the errors
        a, b = per.at(psi)
        errors.append(np.max(np.abs(np.concatenate([a, b], axis=1) - ref)))
        steady_errors.append(np.max(np.abs(x0[None, :] - ref)))
    assert errors[0] < 0.05 * steady_errors[0]
    assert 3.0 < errors[0] / errors[1] < 5.0


def test_periodic_solution_of_steady_loads_is_the_steady_solution():
    x = np.linspace(0.0125, 0.9875, 40)
    model = ph.PetersHe(4, x, np.full(40, 0.025))
    sc = len(model.cos_idx)
    tau = _forcing(model, 0.0)
    psi = 2 * math.pi * np.arange(72) / 72
    hist = np.array([tau(t) for t in psi])
    per = model.periodic(hist[:, :sc], hist[:, sc:], psi, [4, 8], 0.236, 0.02)
    steady = model.steady(hist[:, :sc].mean(axis=0), hist[:, sc:].mean(axis=0), 0.236, 0.02)
    assert np.array_equal(per.alpha, steady.alpha) and np.array_equal(per.beta, steady.beta)
    assert np.max(np.abs(per.alpha_k)) < 1e-15 and np.max(np.abs(per.beta_k)) < 1e-15
    assert np.allclose(model.induced(per, psi, psi), model.induced(steady, psi), rtol=0.0, atol=1e-15)
    with pytest.raises(Exception, match="time harmonics"):
        model.periodic(hist[:, :sc], hist[:, sc:], psi, [36], 0.236, 0.02)


def test_pressure_history_means_are_the_pressure_coefficients():
    x = np.linspace(0.0125, 0.9875, 20)
    model = ph.PetersHe(3, x, np.full(20, 0.05))
    rng = np.random.default_rng(3)
    psi = (2 * math.pi * np.arange(36) / 36)[:, None] + 0.5 * math.pi * np.arange(4)[None, :]
    lift = rng.random((36, 4, 20))
    hc, hs = model.pressure_history(lift, psi)
    tc, ts = model.pressure_coefficients(lift, psi)
    assert np.allclose(hc.mean(axis=0), tc, rtol=1e-14, atol=1e-16)
    assert np.allclose(hs.mean(axis=0), ts, rtol=1e-14, atol=1e-16)


def test_rotor_with_the_periodic_dynamic_solution():
    """Two harmonics (states up to m = 2) on four blades: the steady solution gives the reference blade an inflow
    with harmonics up to 2/rev only; the dynamic one adds the 4/rev response of the states, seen by the blade at
    2 to 6/rev.  The run is periodic and its thrust close to the steady one (states below m = b/2 carry no
    blade-fixed loading)."""
    runs = {}
    for d in (0, 1):
        text = _short_case(f'model = "peters-he"\nharmonics = 2\ndynamic_harmonics = {d}\n')
        runs[d] = load_rotor_case(text=text, base=EXAMPLES).run()
        assert runs[d].converged
    spectra = {d: np.abs(np.fft.rfft(r.map("inflow"), axis=0)) / r.map("inflow").shape[0] for d, r in runs.items()}
    assert np.max(spectra[0][3:8]) < 1e-12  # steady: nothing above 2/rev
    assert np.max(spectra[1][4]) > 1e-5 and np.max(spectra[1][3:8]) > 100 * np.max(spectra[0][3:8])
    assert runs[1].coefficients["ct_sigma"] == pytest.approx(runs[0].coefficients["ct_sigma"], rel=0.02)
    with pytest.raises(ParameterError, match=r"dynamic_harmonics must be an integer in \[0, 8\]"):
        Inflow("peters-he", dynamic_harmonics=9)
    with pytest.raises(ParameterError, match=r"dynamic_harmonics apply to 'peters-he' only"):
        Inflow("drees", dynamic_harmonics=1)
