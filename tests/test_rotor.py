"""Rotor environment: case files, reverse flow, model coupling, torsion, outputs and the command line."""

import importlib.util
import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from dynstall.cli import main
from dynstall.errors import CaseFileError, DynstallWarning, PolarError, SimulationError
from dynstall.rotor import (
    Blade,
    Controls,
    FlightCondition,
    Inflow,
    Rotor,
    RotorSolver,
    SolverSettings,
    Torsion,
    load_rotor_case,
)

REPO = Path(__file__).resolve().parents[1]
EXAMPLES = REPO / "examples"
DEG = math.pi / 180


def small_case(name="rotor_uh60a_low_thrust.toml", stations=12, step=2.0, model=None, extra=""):
    """An example case with fewer stations and a coarser azimuth step (fast tests)."""
    text = (EXAMPLES / name).read_text()
    text = text.replace("stations = 40", f"stations = {stations}")
    text = text.replace("azimuth_step_deg = 1.0", f"azimuth_step_deg = {step}")
    if model is not None:
        text = text.replace('name = "beddoes-leishman"', f'name = "{model}"')
    return load_rotor_case(text=text + extra, base=EXAMPLES)


@pytest.fixture(scope="module")
def shipped_family():
    from dynstall.cases import shipped_data
    from dynstall.io import read_polar

    return read_polar(shipped_data("sc1095_genhel.c81"), max_mach=0.85)


def _rotor(family, n_stations=6, nb=2, torsion=None):
    x, dx = Blade.stations(n_stations, 0.2)
    blade = Blade(
        r=x, dr=dx, chord_m=0.5, twist_deg=-10 * x, airfoil=0, airfoils=[family], hinge_offset=0.05,
        flap_inertia_kg_m2=2000.0, flap_moment_kg_m=380.0, torsion=torsion,
    )  # fmt: skip
    return Rotor(blade, nb, 8.0, 27.0, tip_loss="b-factor")


def test_examples_load():
    for name in ("rotor_uh60a_c9017.toml", "rotor_uh60a_low_thrust.toml", "rotor_hart2_bl.toml"):
        case = load_rotor_case(EXAMPLES / name)
        assert case.rotor.n_blades == 4 and case.rotor.blade.n_stations == 40
    c9017 = load_rotor_case(EXAMPLES / "rotor_uh60a_c9017.toml")
    assert c9017.rotor.solidity == pytest.approx(4 * 0.527 / (math.pi * 8.178))
    assert c9017.condition.speed_of_sound_m_s == pytest.approx(27.0 * 8.178 / 0.665)
    assert c9017.target.ct_sigma == 0.13 and c9017.model == "beddoes-leishman"
    # twist interpolated from the GenHel table: -9.65 deg at 0.75 R, positive tip twist beyond 0.95 R
    b = c9017.rotor.blade
    assert b.twist_075_deg == pytest.approx(-9.65, abs=0.05)
    assert b.twist_deg[-1] > b.twist_deg[np.argmin(np.abs(b.r - 0.95))]


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (lambda t: t.replace("[condition]", "[conditions]"), r"unknown table \[conditions\].*did you mean 'condition'"),
        (lambda t: t.replace("blades = 4", "blade_count = 4"), "unknown key 'blade_count' in \\[rotor\\]"),
        (lambda t: t.replace("blades = 4", 'blades = "four"'), "blades must be an integer"),
        (lambda t: t.replace('file = "dynstall:sc1095_genhel.c81"', 'file = "nope.c81"'), "airfoil file not found"),
        (lambda t: t.replace('model = "drees"', 'model = "dreese"'), "unknown inflow model 'dreese'"),
        (lambda t: t.replace('mode = "thrust"', 'mode = "full"'), "trim mode must be"),
        (lambda t: t.replace('name = "beddoes-leishman"', 'name = "beddoes-leishman"\n[model.parameters]\ntq = 1.0'),
         "unknown parameter 'tq'"),
        (lambda t: t[: t.index("[[airfoil]]")] + t[t.index("[condition]") :], r"missing \[airfoil\]"),
    ],
)  # fmt: skip
def test_case_file_errors_name_the_problem(edit, match):
    text = edit((EXAMPLES / "rotor_uh60a_c9017.toml").read_text())
    with pytest.raises((CaseFileError, Exception), match=match):
        load_rotor_case(text=text, base=EXAMPLES)


def test_airfoil_must_span_the_full_circle(shipped_family):
    from dynstall.polar import Polar

    a = np.arange(-20.0, 20.5, 0.5)
    short = Polar(a, 0.1 * a, 0.01 + 0 * a, 0 * a, mach=0.3)
    with pytest.raises(PolarError, match=r"needs \+-180 deg .*extrapolate_360"):
        _rotor(short)


def test_reverse_flow_sections_bypass_the_model(shipped_family):
    """At mu = 0.35 the reverse-flow circle x < -mu sin(psi) reaches 0.35 R: those sections take the +-180 table."""
    rotor = _rotor(shipped_family, n_stations=8)
    s = SolverSettings(azimuth_step_deg=2.0, max_revolutions=4, min_revolutions=2)
    cond = FlightCondition(advance_ratio=0.35, shaft_tilt_deg=-6.0, density_kg_m3=1.0)
    res = RotorSolver(rotor, cond, Inflow("uniform"), model="beddoes-leishman", settings=s).solve(Controls(8, 0, -8))
    m = res.maps
    psi = np.radians(res.psi_deg)[:, None]
    beta = np.radians(res.blade["beta_deg"])[:, None]
    e, x = rotor.blade.hinge_offset, rotor.blade.r[None, :]
    u_t = e + (x - e) * np.cos(beta) + 0.35 * np.sin(psi)  # spec §2.2, exact rigid-blade kinematics
    assert np.array_equal(m["reverse"], u_t < 0)
    assert m["reverse"].any() and not np.any(m["ds_active"] & m["reverse"])
    assert np.all(np.abs(m["alpha_deg"][m["ds_active"]]) <= 45.0)
    assert np.all(m["speed_m_s"][m["ds_active"]] >= 0.1 * rotor.tip_speed)
    assert np.all(np.isnan(m["f"][~m["ds_active"]])) and np.all(np.isfinite(m["f"][m["ds_active"]]))
    for k in ("cn", "cm", "cnm2", "cmm2"):
        assert np.all(np.isfinite(m[k]))


def test_compiled_and_interpreted_model_steps_agree(shipped_family):
    rotor = _rotor(shipped_family, n_stations=3)
    s = dict(azimuth_step_deg=2.0, max_revolutions=1, min_revolutions=1)
    cond = FlightCondition(advance_ratio=0.3, shaft_tilt_deg=-5.0)
    out = {}
    for engine in ("numba", "python"):
        solver = RotorSolver(
            rotor, cond, Inflow("drees"), model="beddoes-leishman", settings=SolverSettings(engine=engine, **s)
        )
        out[engine] = solver.solve(Controls(10, 1, -8))
    for k in ("cn", "cc", "cm", "alpha_deg"):
        assert np.max(np.abs(out["numba"].maps[k] - out["python"].maps[k])) < 1e-10, k


def test_batch_stepper_gives_the_same_sections(shipped_family):
    """The batch stepping interface of dynstall.kernels (issue 5) and the generated loops run the same equations."""
    rotor = _rotor(shipped_family, n_stations=4)
    cond = FlightCondition(advance_ratio=0.35, shaft_tilt_deg=-6.0)  # with reverse flow: restarts are exercised
    out = {}
    for loops in ("generated", "batch-stepper"):
        s = SolverSettings(azimuth_step_deg=2.0, max_revolutions=2, min_revolutions=2, section_loops=loops)
        solver = RotorSolver(rotor, cond, Inflow("drees"), model="beddoes-leishman", settings=s)
        assert (solver.bank.stepper is not None) == (loops == "batch-stepper")
        out[loops] = solver.solve(Controls(9, 1, -8))
    assert out["generated"].maps["reverse"].any()
    for k in ("cn", "cc", "cm", "f"):
        np.testing.assert_allclose(out["generated"].maps[k], out["batch-stepper"].maps[k], atol=1e-12, rtol=0)


def test_torsion_follows_the_pitching_moment(shipped_family):
    """A stiff torsion spring (nu = 25/rev) deflects quasi-statically: theta_el = M_pitch / (I Omega^2 nu^2)."""
    tor = Torsion(frequency_per_rev=25.0, inertia_kg_m2=0.5, damping_ratio=0.3)
    rotor = _rotor(shipped_family, torsion=tor)
    s = SolverSettings(azimuth_step_deg=2.0, max_revolutions=12)
    res = RotorSolver(
        rotor, FlightCondition(advance_ratio=0.2, shaft_tilt_deg=-4.0), Inflow("drees"), settings=s
    ).solve(Controls(8, 0, -6))
    stiff = tor.inertia_kg_m2 * rotor.omega_rad_s**2 * tor.frequency_per_rev**2
    expected = np.degrees(res.blade["pitch_moment_n_m"].mean() / stiff)
    assert abs(expected) > 1e-3
    assert res.blade["theta_el_deg"].mean() == pytest.approx(expected, rel=0.01)
    # and the blade's pitch (theta map) carries that deflection
    np.testing.assert_allclose(
        res.maps["theta_deg"][:, 0] - res.maps["theta_deg"][:, 1],
        (rotor.blade.twist_deg[0] - rotor.blade.twist_deg[1]) * np.ones(res.psi_deg.size),
        atol=1e-9,
    )


def test_prescribed_pitch_harmonics_enter_the_pitch(shipped_family):
    rotor = _rotor(shipped_family)
    s = SolverSettings(azimuth_step_deg=3.0, max_revolutions=2, min_revolutions=1)
    cond = FlightCondition(advance_ratio=0.2)
    base = RotorSolver(rotor, cond, Inflow("uniform"), settings=s).solve(Controls(8, 1, -5))
    hhc = RotorSolver(rotor, cond, Inflow("uniform"), settings=s).solve(Controls(8, 1, -5, ((3, 0.5, -0.25),)))
    psi = np.radians(hhc.psi_deg)
    np.testing.assert_allclose(
        hhc.maps["theta_deg"][:, 2] - base.maps["theta_deg"][:, 2], 0.5 * np.cos(3 * psi) - 0.25 * np.sin(3 * psi),
        atol=1e-9,
    )  # fmt: skip


def test_azimuth_step_beyond_the_model_limit(shipped_family):
    rotor = _rotor(shipped_family)
    with pytest.raises(SimulationError, match=r"azimuth step too large for beddoes-leishman.*semichords"):
        RotorSolver(rotor, FlightCondition(advance_ratio=0.3), model="beddoes-leishman",
                    settings=SolverSettings(azimuth_step_deg=6.0))  # fmt: skip
    case = small_case(step=6.0, model="beddoes-leishman")
    with pytest.warns(DynstallWarning, match="azimuth step reduced from 6 to"):
        _, final = case.solvers()
    assert final.settings.azimuth_step_deg < 6.0


@pytest.fixture(scope="module")
def static_result():
    return small_case(model="static", stations=10, step=3.0).run()


def test_outputs_csv_and_plots(tmp_path, static_result):
    res = static_result
    files = res.to_csv(tmp_path)
    names = sorted(p.name for p in files)
    assert names == ["blade.csv", "history.csv", "maps.csv", "summary.json"]
    header = (tmp_path / "maps.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["psi_deg", "r_R", "alpha_deg", "mach"] and "cnm2" in header and "cmm2" in header
    rows = np.loadtxt(tmp_path / "maps.csv", delimiter=",", skiprows=1)
    assert rows.shape == (res.psi_deg.size * res.r.size, len(header))
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["trim"]["status"] == "converged"
    assert summary["coefficients"]["ct_sigma"] == pytest.approx(0.07, abs=2e-4)
    res.plot_disk("cmm2", mean_removed=True, path=tmp_path / "d.png")
    assert (tmp_path / "d.png").stat().st_size > 1000
    with pytest.raises(KeyError, match="unknown map 'cnm3'"):
        res.map("cnm3")


@pytest.mark.skipif(
    any(importlib.util.find_spec(m) is None for m in ("xarray", "h5netcdf", "h5py")),
    reason="the netcdf extra (xarray, h5netcdf, h5py) is not installed",
)
def test_netcdf_round_trip(tmp_path, static_result):
    import xarray as xr

    res = static_result
    p = res.to_netcdf(tmp_path / "rotor.nc")
    ds = xr.open_dataset(p, engine="h5netcdf")
    np.testing.assert_allclose(ds["cnm2"].values, res.maps["cnm2"])
    np.testing.assert_allclose(ds["psi_deg"].values, res.psi_deg)
    assert ds.attrs["model"] == "static" and ds.attrs["coef_ct_sigma"] == pytest.approx(res.coefficients["ct_sigma"])
    # written without xarray: xarray reads back the dataset that its own writer gives
    res.to_xarray().to_netcdf(tmp_path / "by_xarray.nc", engine="h5netcdf")
    with xr.open_dataset(tmp_path / "by_xarray.nc", engine="h5netcdf") as ref:
        xr.testing.assert_identical(ds, ref)
        assert all(ds[k].encoding.get("_FillValue") is not None for k in ds.variables)
    ds.close()


def test_cli_rotor_command(tmp_path):
    text = (EXAMPLES / "rotor_uh60a_low_thrust.toml").read_text()
    text = text.replace("stations = 40", "stations = 10").replace("azimuth_step_deg = 1.0", "azimuth_step_deg = 3.0")
    assert 'file = "dynstall:sc1095_genhel.c81"' in text  # the shipped table, found from any folder
    case = tmp_path / "case.toml"
    case.write_text(text)
    out = tmp_path / "out"
    r = CliRunner().invoke(main, ["rotor", str(case), "--model", "static", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "trim converged; C_T/sigma 0.0700" in r.output
    for f in ("maps.csv", "blade.csv", "summary.json", "disk_cnm2.png", "disk_cmm2.png"):
        assert (out / f).is_file(), f
    bad = CliRunner().invoke(main, ["rotor", str(tmp_path / "missing.toml")])
    assert bad.exit_code == 2 and "rotor case file not found" in bad.output


def test_low_thrust_models_stay_near_the_static_tables():
    """No stall at C_T/sigma = 0.07: Leishman-Beddoes follows the tables within its attached-flow dynamics."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DynstallWarning)
        static = small_case(stations=10, step=2.0, model="static").run()
        lb = small_case(stations=10, step=2.0, model="beddoes-leishman").run()
    assert static.trim["status"] == lb.trim["status"] == "converged"
    assert lb.coefficients["ct_sigma"] == pytest.approx(0.07, abs=2e-4)
    # no section separates: f'' stays near 1 wherever the model runs
    f = lb.maps["f"][lb.maps["ds_active"]]
    assert np.min(f) > 0.85
    # the controls differ by the attached-flow lags only (fractions of a degree)
    assert abs(lb.controls.theta75_deg - static.controls.theta75_deg) < 0.5


def _result_arrays(res):
    out = {}
    for group in ("maps", "blade", "hub", "coefficients", "flapping"):
        for k, v in getattr(res, group).items():
            out[f"{group}.{k}"] = np.asarray(v, dtype=float)
    out["history"] = np.array([[h[k] for k in sorted(h)] for h in res.history], dtype=float)
    return out


@pytest.mark.parametrize(
    "inflow, aerodynamics, kinematics",
    [("drees", "tables", "exact"), ("peters-he", "tables", "small-angle"), ("drees", "linear", "exact")],
)
def test_compiled_revolution_equals_the_step_by_step_path(
    shipped_family, monkeypatch, inflow, aerodynamics, kinematics
):
    """The static tables and the linear mode march a revolution in one compiled loop (RotorSolver.compiled_march);
    it gives the numbers of the step-by-step path of RotorSolver._advance (torsion included), cold and warm."""
    rotor = _rotor(shipped_family, n_stations=5, nb=3, torsion=Torsion(4.1, 1.6, 0.03))
    cond = FlightCondition(advance_ratio=0.35, shaft_tilt_deg=-6.0)  # with reverse flow
    s = SolverSettings(
        azimuth_step_deg=5.0, max_revolutions=4, min_revolutions=2, aerodynamics=aerodynamics, kinematics=kinematics
    )
    out = {}
    for compiled in (True, False):
        monkeypatch.setattr(RotorSolver, "compiled_march", compiled)
        solver = RotorSolver(rotor, cond, Inflow(inflow), model=None, settings=s)
        a = _result_arrays(solver.solve(Controls(9, 1, -8), warm=False))
        b = _result_arrays(solver.solve(Controls(9.5, 1.2, -7.5)))
        out[compiled] = (a, b)
    assert out[True][0]["maps.reverse"].any()
    for got, want in zip(out[True], out[False], strict=True):
        assert got.keys() == want.keys()
        for k in want:
            np.testing.assert_allclose(got[k], want[k], rtol=1e-12, atol=1e-12, err_msg=k)


@pytest.mark.parametrize("inflow", ["drees", "rigid-wake"])
def test_compiled_model_revolution_equals_the_step_by_step_path(shipped_family, monkeypatch, inflow):
    """With a dynamic stall model and the batch stepper, a revolution is one call of a generated compiled loop
    (RotorSolver.compiled_march); the maps, loads and histories are those of the step-by-step path, cold and warm,
    with reverse flow, restarts of the model sections and torsion."""
    from dynstall.rotor.solver import _model_march

    rotor = _rotor(shipped_family, n_stations=5, nb=3, torsion=Torsion(4.1, 1.6, 0.03))
    cond = FlightCondition(advance_ratio=0.35, shaft_tilt_deg=-6.0)
    s = SolverSettings(azimuth_step_deg=2.0, max_revolutions=3, min_revolutions=2)
    out = {}
    for compiled in (True, False):
        monkeypatch.setattr(RotorSolver, "compiled_march", compiled)
        solver = RotorSolver(rotor, cond, Inflow(inflow), model="beddoes-leishman", settings=s)
        assert _model_march(solver.bank) is not None
        a = _result_arrays(solver.solve(Controls(9, 1, -8), warm=False))
        b = _result_arrays(solver.solve(Controls(9.5, 1.2, -7.5)))
        out[compiled] = (a, b)
    assert out[True][0]["maps.reverse"].any() and not out[True][0]["maps.ds_active"].all()
    for got, want in zip(out[True], out[False], strict=True):
        assert got.keys() == want.keys()
        for k in want:
            np.testing.assert_allclose(got[k], want[k], rtol=1e-12, atol=1e-12, err_msg=k)
