"""Three-DOF elastic section (OpenFAST UA driver SimMod 3): closed forms of free vibration and attached-flow flutter.

* aerodynamics off: a single damped DOF against ``e^{-zeta w t}(cos w_d t + ...)``; the coupled flap-torsion
  section against the matrix exponential of its state matrix, and ``modes()`` against the eigenvalues;
* attached flow (a polar exactly linear within +-20 deg, no drag or moment): the coupled section with ``hgm``
  against the linear stability analysis of the same equations (structure + the model's two Wagner lags): the flutter
  speed from the eigenvalues, the response below it (decaying) and above it (growing) against the matrix exponential;
* every registered model runs on the section; bad mass properties get one-line errors naming the value.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from dynstall import Polar, simulate
from dynstall.aeroelastic import ElasticSection
from dynstall.errors import MotionError
from dynstall.models.hgm import HGMParameters
from dynstall.registry import MODELS

C = 1.0
RHO = 1.225
B = C / 2
MASS = 20 * math.pi * RHO * B * B  # mass ratio 20
XCG = 0.2 * B  # centre of gravity aft of the reference point A (35 % chord)
I_A = MASS * (0.5 * B) ** 2
W_H, W_A = 5.0, 10.0
AQY = -0.10  # A -> Q (quarter chord) in chords; A -> T is AQY + 0.5
M3 = [[MASS, 0.0, MASS * XCG], [0.0, MASS, 0.0], [MASS * XCG, 0.0, I_A]]
K3 = [[MASS * W_H**2, 0.0, 0.0], [0.0, MASS * W_H**2, 0.0], [0.0, 0.0, I_A * W_A**2]]
TH0 = 0.5 * math.pi / 180


@pytest.fixture(scope="module")
def linear_polar():
    a = np.arange(-30.0, 30.01, 0.5)
    x = np.abs(a)
    f = np.where(x <= 20.0, 1.0, np.clip(1.0 - (x - 20.0) / 5.0, 0.0, 1.0))
    cl = 2 * np.pi * np.radians(a) * ((1 + np.sqrt(f)) / 2) ** 2
    return Polar(a, cl, np.zeros_like(a), np.zeros_like(a), name="linear-no-drag")


def _section(speed, **kw):
    base = dict(
        chord_m=C,
        mass_matrix=M3,
        stiffness_matrix=K3,
        active_dofs=(True, False, True),
        init_pos=(0.0, 0.0, TH0),
        inflow_m_s=(0.0, speed),
        vec_aq=(0.0, AQY),
        vec_at=(0.0, AQY + 0.5),
        air_density=RHO,
        duration_s=6.0,
        dt_s=0.002,
    )
    base.update(kw)
    return ElasticSection(**base)


def _state_matrix(speed, aero=True):
    """Linear equations of (x, theta, x', theta', X1, X2): structure, the quarter-chord kinematics of the section
    and hgm's attached flow (C_L = 2 pi alpha_E - pi T_u theta', C_M = (pi/2) T_u theta', Wagner lags X1, X2)."""
    p = HGMParameters()
    tu = C / (2 * speed)
    q = 0.5 * RHO * C * speed**2 if aero else 0.0
    r = AQY * C
    da34 = np.array([0.0, -1.0, -1.0 / speed, (-r - 0.5 * C) / speed, 0.0, 0.0])  # alpha_Q + q/2
    dae = (1 - p.a1 - p.a2) * da34 + np.array([0, 0, 0, 0, 1.0, 1.0])
    lift = q * (2 * np.pi * dae + np.array([0, 0, 0, -math.pi * tu, 0, 0]))
    tau_a = q * C * np.array([0, 0, 0, 0.5 * math.pi * tu, 0, 0]) - lift * r
    ms = np.array(M3)[np.ix_([0, 2], [0, 2])]
    ks = np.array(K3)[np.ix_([0, 2], [0, 2])]
    mi = np.linalg.inv(ms)
    a = np.zeros((6, 6))
    a[0, 2] = a[1, 3] = 1.0
    a[2:4, :] = mi @ np.vstack([lift, -tau_a])
    a[2:4, 0:2] -= mi @ ks
    a[4, :] = p.b1 / tu * p.a1 * da34
    a[4, 4] -= p.b1 / tu
    a[5, :] = p.b2 / tu * p.a2 * da34
    a[5, 5] -= p.b2 / tu
    return a


def _linear_theta(a, n, dt):
    p = HGMParameters()
    z = np.array([0.0, TH0, 0.0, 0.0, -p.a1 * TH0, -p.a2 * TH0])  # the model's steady initial state
    step = expm(a * dt)
    out = np.empty(n)
    for i in range(n):
        out[i] = z[1]
        z = step @ z
    return out


def _growth(speed):
    ev = np.linalg.eigvals(_state_matrix(speed))
    return ev[np.argmax(ev.real)]


def test_single_dof_free_vibration_closed_form(linear_polar):
    m, k, c = 10.0, 1000.0, 2.0
    sec = ElasticSection(
        mass_matrix=[[m, 0, 0], [0, 10, 0], [0, 0, 1]], stiffness_matrix=[[k, 0, 0], [0, 1, 0], [0, 0, 1]],
        damping_matrix=[[c, 0, 0], [0, 0, 0], [0, 0, 0]], active_dofs=(True, False, False),
        init_pos=(0.01, 0.0, 0.0), aero_factor=0.0, duration_s=3.0, dt_s=0.001,
    )  # fmt: skip
    res = simulate("oye", linear_polar, sec)
    w = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    wd = w * math.sqrt(1 - zeta**2)
    t = res.t
    ref = 0.01 * np.exp(-zeta * w * t) * (np.cos(wd * t) + zeta * w / wd * np.sin(wd * t))
    assert np.max(np.abs(res["x"] - ref)) < 1e-9  # RK4, 1000 steps per second (measured 2.5e-11 at 5 s)
    assert np.all(res["y"] == 0.0) and np.all(res["th"] == 0.0)  # inactive degrees of freedom stay put
    (mode,) = sec.modes()
    assert mode["natural_frequency_hz"] == pytest.approx(w / (2 * math.pi), rel=1e-12)
    assert mode["damping_ratio"] == pytest.approx(zeta, rel=1e-12)


def test_coupled_free_vibration_matches_the_matrix_exponential(linear_polar):
    res = simulate("hgm", linear_polar, _section(10.0, aero_factor=0.0, damping_matrix=np.diag([0.5, 0, 0.05])))
    a = np.zeros((4, 4))
    ms = np.array(M3)[np.ix_([0, 2], [0, 2])]
    ks = np.array(K3)[np.ix_([0, 2], [0, 2])]
    cs = np.diag([0.5, 0.05])
    a[:2, 2:] = np.eye(2)
    a[2:, :2] = -np.linalg.solve(ms, ks)
    a[2:, 2:] = -np.linalg.solve(ms, cs)
    z0 = np.array([0.0, TH0, 0.0, 0.0])
    ref = np.array([(expm(a * t) @ z0)[1] for t in res.t[::50]])
    assert np.max(np.abs(res["th"][::50] - ref)) < 1e-8 * TH0 * 1e3
    ev = np.linalg.eigvals(a)
    freqs = sorted(abs(e.imag) / (2 * math.pi) for e in ev if e.imag > 0)
    modes = res.metadata["modes"]
    assert [m["frequency_hz"] for m in modes] == pytest.approx(freqs, rel=1e-10)


def test_attached_flow_flutter_speed_and_growth_rates(linear_polar):
    """Flutter speed from the linear analysis (bisection on the largest real part), then the coupled time response
    at 0.9 and 1.1 times it against the matrix exponential of the same linear equations."""
    lo, hi = 2.0, 40.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if _growth(mid).real > 0 else (mid, hi)
    u_f = 0.5 * (lo + hi)
    assert 1.5 < u_f / (B * W_A) < 2.5  # classical bending-torsion flutter of this section (measured 2.07)
    for factor, grows in ((0.9, False), (1.1, True)):
        sec = _section(factor * u_f)
        res = simulate("hgm", linear_polar, sec)
        lin = _linear_theta(_state_matrix(factor * u_f), res.n, sec.dt_s)
        small = np.cumsum(np.abs(lin) > 4 * TH0) == 0  # the linear range (up to 2 deg)
        err = np.max(np.abs(res["th"][small] - lin[small])) / np.max(np.abs(lin[small]))
        assert err < 2e-3, (factor, err)
        tail = np.max(np.abs(res["th"][-500:]))
        assert bool(tail > TH0) is grows, (factor, tail / TH0)


def test_static_deflection_under_steady_aerodynamics(linear_polar):
    """Springs only (no damping needed long term): the section settles where K q = G f_A of the steady loads."""
    sec = _section(8.0, damping_matrix=np.diag([5.0, 0.0, 0.5]), init_pos=(0.0, 0.0, 0.0), twist_deg=-3.0,
                   duration_s=40.0, dt_s=0.005)  # fmt: skip
    res = simulate("hgm", linear_polar, sec)
    q = np.array([res["x"][-1], 0.0, res["th"][-1]])
    gf = np.array([res["GFx"][-1], 0.0, res["GFM"][-1]])
    assert np.allclose(np.array(K3) @ q, gf, rtol=1e-4, atol=1e-6)
    assert res["x"][-1] > 0 and res["L"][-1] > 0  # positive lift (twist -3 deg: alpha about 3 deg) lifts the section


@pytest.mark.parametrize("cls", MODELS, ids=lambda c: c.name)
def test_every_model_runs_on_the_elastic_section(naca0012_polar, cls):
    sec = ElasticSection(chord_m=0.5, inflow_m_s=(0.0, 30.0), twist_deg=-10.0, init_pos=(0.0, 0.0, 0.02),
                         mass_matrix=np.diag([50.0, 50.0, 1.0]), stiffness_matrix=np.diag([2e4, 2e4, 2e3]),
                         damping_matrix=np.diag([10.0, 10.0, 0.5]), duration_s=0.5, dt_s=0.001)  # fmt: skip
    res = simulate(cls.name, naca0012_polar, sec)
    for c in ("cn", "cl", "cd", "cm", "x", "y", "th"):
        assert np.all(np.isfinite(res[c] if c in ("x", "y", "th") else getattr(res, c))), (cls.name, c)
    assert res.metadata["engine"] == "elastic-section:numba"


def test_engines_give_the_same_numbers_with_an_inflow_table(naca0012_polar):
    """The compiled coupled loop and the interpreted one (the model's plain step) agree to the last bit, with the
    free stream from a table (its rate in the input row); ``metadata["engine"]`` names the engine that ran."""
    sec = ElasticSection(chord_m=0.5, inflow_table=((0.0, 0.0, 40.0), (0.1, 4.0, 60.0), (0.3, 0.0, 50.0)),
                         twist_deg=8.0, init_pos=(0.0, 0.0, 0.02), mass_matrix=np.diag([50.0, 50.0, 1.0]),
                         stiffness_matrix=np.diag([2e4, 2e4, 2e3]), duration_s=0.3, dt_s=0.002)  # fmt: skip
    a = simulate("beddoes-leishman", naca0012_polar, sec)
    b = simulate("beddoes-leishman", naca0012_polar, sec, engine="python")
    assert a.metadata["engine"] == "elastic-section:numba" and b.metadata["engine"] == "elastic-section:python"
    for c in ("x", "th", "dth", "GFx", "GFM", "phi_Q"):
        assert np.array_equal(a[c], b[c]), c
    assert np.array_equal(a.cl, b.cl) and np.array_equal(a.alpha, b.alpha)
    assert np.all(a.speed[sec.time_grid() >= 0.3] == 50.0)  # held beyond the table's end
    assert a.speed[0] == pytest.approx(40.0, rel=1e-3)  # |U| at Q at rest: the table's first row


def test_bad_mass_properties_name_the_value():
    with pytest.raises(MotionError, match=r"mass_matrix must be positive definite, got \[\[1.0, 0.0, 0.0\], "
                       r"\[0.0, -1.0, 0.0\].*smallest eigenvalue -1"):  # fmt: skip
        ElasticSection(mass_matrix=np.diag([1.0, -1.0, 1.0]))
    with pytest.raises(MotionError, match="mass_matrix must be symmetric"):
        ElasticSection(mass_matrix=[[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    with pytest.raises(MotionError, match=r"stiffness_matrix must be a 3 x 3 matrix, got shape \(2, 2\)"):
        ElasticSection(stiffness_matrix=np.eye(2))
    with pytest.raises(MotionError, match="active_dofs must be three booleans"):
        ElasticSection(active_dofs=(1, 0, 1))
    with pytest.raises(MotionError, match="gives 0 time step"):
        ElasticSection(duration_s=0.001, dt_s=0.01)


# ----------------------------------------------------------------------------------------------- OpenFAST driver files
ELASTIC_LINES = """---------- AERO-ELASTIC SIMULATION [used only when SimMod=3] ------------------
     {tmax}      TMax
      0.01    DT
T, T, F       ActiveDOF
0.0, 0, 0.0   InitPos
0,   0, 0.0   InitVel
 1.0,   0.00,  0.00   GFScalingL1
 0.00,  1.,    0.000  GFScalingL2
 0.00,  0.00,  1.     GFScalingL3
        {m11},          0,          0   MassMatrixL1   - Mass matrix
          0,        100,          0   MassMatrixL2
          0,          0,        100   MassMatrixL3
          3,          0,          0   DampMatrixL1   - Damping matrix
          0,          3,          0   DampMatrixL2
          0,          0,          3   DampMatrixL3
        100,          0,          0   StifMatrixL1   - Stiffness matrix
          0,        100,          0   StifMatrixL2
          0,          0,        100   StifMatrixL3
0             Twist
{inflowmod}             InflowMod
0, 10         Inflow
"inflow.csv"   InflowTSFile
{motionmod}             MotionMod
"MotionFile.csv"   MotionTSFile
"""


def _elastic_dvr(tmp_path, airfoil, uamod=4, tmax=2.0, m11=100, inflowmod=1, motionmod=1):
    from test_openfast_parity import _write_dvr

    extra = ELASTIC_LINES.format(tmax=tmax, m11=m11, inflowmod=inflowmod, motionmod=motionmod)
    return _write_dvr(tmp_path / f"e{uamod}.dvr", airfoil, simmod=3, uamod=uamod, extra=extra)


@pytest.mark.usefixtures("shared")
def test_simmod3_driver_file_runs_the_section(shared, tmp_path):
    """The r-test case ua_elast/UA4.dvr (30 s, x and y active): read into an ElasticSection with its matrices, run
    with OpenFAST's HGM configuration; the structure obeys M q'' + C q' + K q = G f at every sample."""
    from dynstall.io.openfast_driver import driver_section, read_driver_file
    from dynstall.openfast_ua import run_driver

    path = shared / "reference/openfast_ua/rtest/ua_elast/UA4.dvr"
    sec = driver_section(read_driver_file(path))
    assert sec.active_dofs == (True, True, False) and sec.n_steps == 3000 and sec.inflow_m_s == (0.0, 10.0)
    assert np.array_equal(np.array(sec.mass_matrix), 100 * np.eye(3))
    res = run_driver(path, tmp_path / "out")
    assert res.metadata["model"] == "hgm" and res.metadata["parameters"]["kinematics"] == "openfast"
    q = np.column_stack([res["x"], res["y"], res["th"]])
    qd = np.column_stack([res["dx"], res["dy"], res["dth"]])
    qdd = np.column_stack([res["ddx"], res["ddy"], res["ddth"]])
    gf = np.column_stack([res["GFx"], res["GFy"], res["GFM"]])
    lhs = 100 * qdd + 3 * qd + 100 * q
    assert np.allclose(lhs[:, :2], gf[:, :2], atol=1e-9)
    assert np.all(res["th"] == 0.0) and abs(res["x"][-1]) > 0.1  # the lift deflects the flap spring
    header = (tmp_path / "out" / "UA4.UA.csv").read_text().splitlines()[0]
    names = header.split(",")
    assert names[:8] == ["Time", "Alpha", "Vrel", "Cn", "Cc", "Cl", "Cd", "Cm"]  # OpenFAST's common channels
    assert "alphaE" in names and "x4" in names  # the model's states (UAMod 4)
    assert names[-12:] == "x,y,th,dx,dy,dth,L,D,M,GFx,GFy,GFM".split(",")  # then the section's


@pytest.mark.usefixtures("shared")
@pytest.mark.parametrize("case", ["caseA_r-test_UA2_config/A_UAMod0", "caseB_deepstall/B_UAMod0"])
def test_uamod0_steady_matches_openfast(shared, case):
    """UAMod 0: the static tables at the 3/4-chord angle, to OpenFAST's printed digits (6 significant)."""
    from dynstall.io.openfast_driver import read_openfast_output
    from dynstall.openfast_ua import run_driver

    base = shared / "reference/openfast_ua/generated" / case
    res = run_driver(base.with_suffix(".dvr"))
    ref = read_openfast_output(base.with_suffix(".UA.out"))
    assert res.n == ref["Time"].size
    for c in ("cl", "cd", "cm", "cn", "cc"):
        scale = max(1.0, np.max(np.abs(ref[c.capitalize()])))
        assert np.max(np.abs(getattr(res, c) - ref[c.capitalize()])) <= 5e-6 * scale, c  # measured 5.0e-6
    assert np.max(np.abs(res.alpha_deg - ref["Alpha"])) < 5e-5


@pytest.mark.usefixtures("shared")
def test_simmod3_steady_aero_inflow_table_and_errors(shared, tmp_path):
    from dynstall.errors import FileFormatError
    from dynstall.io.openfast_driver import read_driver_file
    from dynstall.openfast_ua import run_driver

    af = shared / "reference/openfast_ua/rtest/ua_redfreq/DU21_A17.dat"
    res = run_driver(_elastic_dvr(tmp_path, af, uamod=0))
    assert res.metadata["model"] == "openfast-steady" and res.n == 200
    (tmp_path / "inflow.csv").write_text("Time,Ux,Uy\n0,0,10\n1,0,12\n5,0,12\n")
    res = run_driver(_elastic_dvr(tmp_path, af, uamod=6, inflowmod=2))
    assert res.speed[150] > res.speed[10] > 9.9  # the inflow ramps from 10 to 12 m/s over the first second
    with pytest.raises(FileFormatError, match=r"mass_matrix must be positive definite, got \[\[-5.0"):
        run_driver(_elastic_dvr(tmp_path, af, m11=-5))
    with pytest.raises(FileFormatError, match="MotionMod = 2 is not supported"):
        read_driver_file(_elastic_dvr(tmp_path, af, motionmod=2))


@pytest.mark.usefixtures("shared")
def test_cli_runs_a_simmod3_driver_file(shared, tmp_path):
    from click.testing import CliRunner

    from dynstall.cli import main

    path = shared / "reference/openfast_ua/rtest/ua_elast/UA4.dvr"
    r = CliRunner().invoke(main, ["run", "--openfast-driver", str(path), "--out", str(tmp_path / "o"), "--no-plot"])
    assert r.exit_code == 0, r.output
    assert "hgm (OpenFAST UAMod 4) on UA4.dvr: 3000 steps" in r.output
    data = np.genfromtxt(tmp_path / "o" / "UA4.UA.csv", delimiter=",", names=True)
    assert data["x"].size == 3000 and np.all(data["th"] == 0.0)
