"""Blade torsion coupled to stall and the trim with the stall model in the loop (docs/rotor.md).

* The rigid torsion degree of freedom obeys its equation of motion
  ``theta'' + 2 zeta nu theta' + nu^2 theta = M_pitch/(I_theta Omega^2)``: harmonic balance of the periodic
  solution, harmonic by harmonic, against the single-degree-of-freedom closed form.
* Bad torsion input (non-positive frequency or inertia) is a one-line error naming the value.
* The dynamic trim (Newton-Broyden on the periodic solution with the model) meets its targets with the model
  driving the loads, says "thrust-limited" only where the model's own thrust saturates and names that model, and
  reports a trim that does not converge as such (``converged`` and ``status`` agree).
"""

import json
import math

import numpy as np
import pytest

from dynstall.errors import CaseFileError
from dynstall.rotor import load_rotor_case
from test_rotor import EXAMPLES

TORSION = "\n[rotor.torsion]\nfrequency_per_rev = {nu}\ninertia_kg_m2 = {inertia}\ndamping_ratio = {zeta}\n"


def _with_torsion(text, nu=4.1, inertia=1.6, zeta=0.03):
    block = TORSION.format(nu=nu, inertia=inertia, zeta=zeta)
    return text.replace("\n[[airfoil]]", block + "\n[[airfoil]]", 1)


def _harmonic(y, psi_deg, n):
    ps = np.radians(psi_deg)
    return (1.0 if n == 0 else 2.0) * np.mean(y * np.exp(-1j * n * ps))


def test_torsion_obeys_its_equation_of_motion():
    """Each harmonic n of the periodic torsion equals F_n / (nu^2 - n^2 + 2 i zeta nu n), F = M_pitch/(I Omega^2).

    The closed form of a linear oscillator under periodic forcing (any dynamics text, e.g. Meirovitch 1967 ch. 3),
    applied to the blade's recorded pitching moment.  The integrator's error grows towards the resonance
    (Newmark's period error ~ (nu h)^2/12 shifts nu^2 by about 0.09 % at 1 deg steps, 0.2 % of ``nu^2 - n^2`` at
    n = 3), so the check stops at n = 3 with 1 % (measured: below 0.1 % up to n = 3; 1.5 % at n = 4, next to the
    4.1/rev resonance).
    """
    text = (EXAMPLES / "rotor_uh60a_low_thrust.toml").read_text().replace("stations = 40", "stations = 12")
    text = text.replace("max_revolutions = 30", "max_revolutions = 30\nmin_revolutions = 6")
    case = load_rotor_case(text=_with_torsion(text, nu=4.1, inertia=1.6, zeta=0.05), base=EXAMPLES)
    _, solver = case.solvers("static")
    res = solver.solve(case.initial)
    assert res.converged
    tor = case.rotor.blade.torsion
    om = case.rotor.omega_rad_s
    force = res.blade["pitch_moment_n_m"] / (tor.inertia_kg_m2 * om**2)
    theta = np.radians(res.blade["theta_el_deg"])
    nu, zeta = tor.frequency_per_rev, tor.damping_ratio
    assert abs(_harmonic(theta, res.psi_deg, 0)) > 0.005  # a real deflection (nose down, about 1 deg)
    for n in range(4):
        want = _harmonic(force, res.psi_deg, n) / (nu * nu - n * n + 2j * zeta * nu * n)
        got = _harmonic(theta, res.psi_deg, n)
        assert abs(got - want) <= 0.01 * abs(want) + 1e-6, (n, got, want)


def test_elastic_torsion_mode():
    """The first elastic torsion mode (root_ratio 0.7): the section pitch carries phi(x) times the modal twist, with
    ``phi(s) = cos(gamma (1 - s))``, ``cos(gamma) = 0.7``, the mode of a uniform blade on a root spring with a free
    tip (written out here from the beam equation, not taken from the code); the recorded modal moment is
    ``sum phi(x) M_pitch dr`` of the stations' loads; and the modal coordinate obeys the oscillator equation with
    the generalized inertia ``I_theta sum phi^2 dx / sum dx`` (as in the rigid case above)."""
    text = (EXAMPLES / "rotor_uh60a_low_thrust.toml").read_text().replace("stations = 40", "stations = 12")
    text = text.replace("max_revolutions = 30", "max_revolutions = 60\nmin_revolutions = 6")
    runs = {}
    for name, block in (("none", None), ("modal", _with_torsion(text, 4.1, 1.6, 0.05) + "")):
        body = (
            text
            if block is None
            else block.replace("damping_ratio = 0.05\n", "damping_ratio = 0.05\nroot_ratio = 0.7\n")
        )
        case = load_rotor_case(text=body, base=EXAMPLES)
        _, solver = case.solvers("static")
        runs[name] = (case, solver.solve(case.initial))
    case, res = runs["modal"]
    assert res.converged
    blade, rotor = case.rotor.blade, case.rotor
    s = (blade.r - blade.hinge_offset) / (1.0 - blade.hinge_offset)
    phi = np.cos(math.acos(0.7) * (1.0 - s))
    q = np.radians(res.blade["theta_el_deg"])
    # kinematics: the pitch of every station is the rigid pitch plus phi(x) q (same prescribed controls; the two
    # runs' azimuths differ by the rounding of the azimuth summed over different numbers of revolutions, ~1e-9 deg)
    d_theta = np.radians(res.maps["theta_deg"] - runs["none"][1].maps["theta_deg"])
    assert np.max(np.abs(res.psi_deg - runs["none"][1].psi_deg)) < 1e-7
    assert np.max(np.abs(d_theta - phi[None, :] * q[:, None])) < 1e-9
    assert abs(_harmonic(q, res.psi_deg, 0)) > 0.005
    # the generalized force: sum over the stations of phi M_pitch dr, M_pitch = (rho/2) V^2 c^2 C_M
    rho = case.condition.density_kg_m3
    m_pitch = 0.5 * rho * res.maps["speed_m_s"] ** 2 * blade.chord_m[None, :] ** 2 * res.maps["cm"]
    gen = np.sum(phi[None, :] * m_pitch * blade.dr[None, :] * rotor.radius_m, axis=1)
    assert np.max(np.abs(gen - res.blade["pitch_moment_n_m"])) <= 1e-10 * np.max(np.abs(gen))
    # the modal equation with the generalized inertia
    inertia = 1.6 * np.sum(phi**2 * blade.dr) / np.sum(blade.dr)
    force = res.blade["pitch_moment_n_m"] / (inertia * rotor.omega_rad_s**2)
    nu, zeta = 4.1, 0.05
    for n in range(4):
        want = _harmonic(force, res.psi_deg, n) / (nu * nu - n * n + 2j * zeta * nu * n)
        got = _harmonic(q, res.psi_deg, n)
        assert abs(got - want) <= 0.01 * abs(want) + 1e-6, (n, got, want)


@pytest.mark.parametrize("value", [0.0, -0.2, 1.5, float("nan")])
def test_bad_torsion_root_ratio_is_a_one_line_error(value):
    text = (EXAMPLES / "rotor_uh60a_c9017.toml").read_text()
    assert "damping_ratio = 0.03" in text
    with pytest.raises(CaseFileError, match=r"torsion root_ratio .* must be in \(0, 1\], got") as err:
        load_rotor_case(text=text.replace("damping_ratio = 0.03", f"damping_ratio = 0.03\nroot_ratio = {value}"),
                        base=EXAMPLES)  # fmt: skip
    assert "\n" not in str(err.value)


@pytest.mark.parametrize(
    ("key", "value", "match"),
    [
        ("frequency_per_rev", 0.0, r"torsion frequency_per_rev must be a positive number \[/rev\], got 0.0"),
        ("frequency_per_rev", -4.1, r"torsion frequency_per_rev must be a positive number \[/rev\], got -4.1"),
        ("inertia_kg_m2", 0.0, r"torsion inertia_kg_m2 must be a positive number \[kg m\^2\], got 0.0"),
        ("inertia_kg_m2", -1.6, r"torsion inertia_kg_m2 must be a positive number \[kg m\^2\], got -1.6"),
    ],
)
def test_bad_torsion_input_is_a_one_line_error(key, value, match):
    text = (EXAMPLES / "rotor_uh60a_c9017.toml").read_text()
    old = {"frequency_per_rev": "frequency_per_rev = 4.1", "inertia_kg_m2": "inertia_kg_m2 = 1.6"}[key]
    assert old in text
    with pytest.raises(CaseFileError, match=match) as err:
        load_rotor_case(text=text.replace(old, f"{key} = {value}"), base=EXAMPLES)
    assert "\n" not in str(err.value)


def test_unknown_trim_method_is_named():
    text = (EXAMPLES / "rotor_uh60a_c9017.toml").read_text().replace('method = "dynamic"', 'method = "dynamc"')
    with pytest.raises(CaseFileError, match=r"trim method must be one of \['quasi-static', 'dynamic'\], got 'dynamc'"):
        load_rotor_case(text=text, base=EXAMPLES)


@pytest.fixture(scope="module")
def dynamic_trim():
    """Low-thrust UH-60A case (C_T/sigma 0.07), torsion on, LB in the trim loop, coarse grid."""
    text = _with_torsion((EXAMPLES / "rotor_uh60a_low_thrust.toml").read_text())
    text = text.replace("stations = 40", "stations = 12").replace("azimuth_step_deg = 1.0", "azimuth_step_deg = 2.0")
    text = text.replace("beta1s_deg = 0.0\n", 'beta1s_deg = 0.0\nmethod = "dynamic"\n', 1)
    case = load_rotor_case(text=text, base=EXAMPLES)
    return case, case.run()


def test_dynamic_trim_meets_the_targets_with_the_model_driving_the_loads(dynamic_trim):
    case, res = dynamic_trim
    t = res.trim
    assert t["method"] == "dynamic" and t["status"] == "converged" and t["converged"] is True
    assert res.metadata["model"] == "beddoes-leishman" and res.converged
    # the targets, met by the periodic solution with the model (not by a quasi-static one)
    assert abs(res.coefficients["ct_sigma"] - 0.07) <= case.target.tolerance_ct_sigma
    assert abs(res.flapping["beta1c_deg"][0]) <= case.target.tolerance_flap_deg
    assert abs(res.flapping["beta1s_deg"][0]) <= case.target.tolerance_flap_deg
    assert t["log"][-1]["stage"] == "dynamic" and t["limited_by"] is None
    # the torsion deflects the blade nose down under the SC1095's nose-down moment, and the trim compensates
    assert res.blade["theta_el_deg"].mean() < -0.05


def test_a_trim_that_does_not_converge_says_so(tmp_path):
    text = _with_torsion((EXAMPLES / "rotor_uh60a_low_thrust.toml").read_text())
    text = text.replace("stations = 40", "stations = 10").replace("azimuth_step_deg = 1.0", "azimuth_step_deg = 3.0")
    text = text.replace("beta1s_deg = 0.0\n", 'beta1s_deg = 0.0\nmethod = "dynamic"\nmax_iterations = 1\n', 1)
    text = text.replace('name = "beddoes-leishman"', 'name = "static"')
    res = load_rotor_case(text=text, base=EXAMPLES).run()
    assert res.trim["status"] == "not-converged" and res.trim["converged"] is False and res.trim["missed"]
    res.to_csv(tmp_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["converged"] is False and summary["trim"]["status"] == "not-converged"


def test_thrust_limited_only_where_the_models_thrust_saturates():
    """A target far beyond the rotor (C_T/sigma 0.2): the dynamic trim stops at the collective of maximum thrust
    of the model's own periodic solution and names the model; one degree of collective either way (flapping
    trimmed again) gives no more thrust."""
    text = (EXAMPLES / "rotor_uh60a_c9017.toml").read_text()
    text = text.replace("stations = 40", "stations = 10").replace("azimuth_step_deg = 1.0", "azimuth_step_deg = 3.0")
    text = text.replace("ct_sigma = 0.13", "ct_sigma = 0.2").replace('name = "beddoes-leishman"', 'name = "static"')
    case = load_rotor_case(text=text, base=EXAMPLES)
    res = case.run()
    assert res.trim["status"] == "thrust-limited" and res.trim["limited_by"] == "static"
    assert res.trim["converged"] is False and any("C_T/sigma" in m for m in res.trim["missed"])
    ct = res.coefficients["ct_sigma"]
    assert ct < 0.2 - 0.02
    from dynstall.rotor.trim import TrimTarget, trim

    _, final = case.solvers()
    flap = TrimTarget("fixed-collective", method="quasi-static")
    for d in (-1.0, 1.0):
        c = case.initial.with_values(res.controls.as_array() + np.array([d, 0.0, 0.0]))
        other = trim(final, flap, c)
        assert other.trim["status"] == "converged"
        assert other.coefficients["ct_sigma"] <= ct + 2e-4, (d, other.coefficients["ct_sigma"], ct)
    assert math.isfinite(ct)


def test_maximum_thrust_search_falls_back_to_the_plain_start(monkeypatch):
    """The maximum-thrust search starts each collective's flapping trim from a carried Jacobian and a predicted
    cyclic; when such a trim fails (here: made to fail), that collective is trimmed again from the plain start
    (the cyclic given, the state on arrival, a fresh Jacobian), and the maximum is the one found without a carried
    Jacobian."""
    import importlib

    trim_mod = importlib.import_module("dynstall.rotor.trim")  # the module (dynstall.rotor.trim is also a function)

    text = (EXAMPLES / "rotor_uh60a_c9017.toml").read_text()
    text = text.replace("stations = 40", "stations = 8").replace("azimuth_step_deg = 1.0", "azimuth_step_deg = 5.0")
    case = load_rotor_case(text=text.replace('name = "beddoes-leishman"', 'name = "static"'), base=EXAMPLES)
    solver, _ = case.solvers()
    target = trim_mod.TrimTarget("thrust", ct_sigma=0.2)
    make = case.initial.with_values
    u = np.array([11.0, 2.0, -8.0])
    newton = trim_mod._newton
    calls = {"guided": 0, "plain": 0}

    def failing_when_guided(solver, make, target, u, res, note, jac=None, **kw):
        if jac is not None:
            calls["guided"] += 1
            return u, res, target.residual(res), jac, "not-converged", 0
        calls["plain"] += 1
        return newton(solver, make, target, u, res, note, jac=jac, **kw)

    out = {}
    for name, jac in (("plain", None), ("guided", np.array([[0.2, -0.1, 0.0], [0.3, 0.16, -1.5], [0.1, 1.0, 0.13]]))):
        if name == "guided":
            monkeypatch.setattr(trim_mod, "_newton", failing_when_guided)
        res = solver.solve(make(u), warm=False)
        v, res1, r, _ = trim_mod._max_thrust(solver, make, target, u, res, lambda *a: None, jac=jac)
        assert trim_mod._flap_only(target).satisfied(res1), (name, r)
        out[name] = (v, res1.coefficients["ct_sigma"])
    assert calls["guided"] >= 1 and calls["plain"] >= calls["guided"]
    assert abs(out["guided"][1] - out["plain"][1]) < 2e-4
    assert abs(out["guided"][0][0] - out["plain"][0][0]) < 0.3
