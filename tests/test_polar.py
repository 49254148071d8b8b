"""Static polars: readers, derived quantities (documented rules), and clear errors for bad input."""

import math
import warnings

import numpy as np
import pytest

from conftest import needs_shared, synthetic_polar
from dynstall.errors import DynstallWarning, FileFormatError, PolarError
from dynstall.io import read_polar
from dynstall.io.openfast import read_airfoil_file, write_airfoil_file
from dynstall.polar import Polar, kirchhoff_f

DEG = math.pi / 180


def test_linear_quantities_recovered_from_an_analytic_polar():
    polar, _ = synthetic_polar(alpha0_deg=-1.5, slope=6.0)
    assert polar.alpha0 / DEG == pytest.approx(-1.5, abs=0.02)
    assert polar.cn_alpha == pytest.approx(6.0, rel=2e-3)
    lo, hi = polar.attached_range
    assert lo < -5 * DEG and hi > 4 * DEG


def test_cn_projection_removes_cd0_exactly():
    polar, f = synthetic_polar()
    assert polar.cd0 == pytest.approx(0.008, abs=1e-12)
    expected = 6.2 * polar.alpha * ((1 + np.sqrt(f)) / 2) ** 2
    assert np.max(np.abs(polar.cn - expected)) < 1e-12


def test_kirchhoff_inversion_round_trip_V13():
    f = np.linspace(0, 1, 101)
    c_att = 1.3
    c = c_att * ((1 + np.sqrt(f)) / 2) ** 2
    assert np.max(np.abs(kirchhoff_f(c, c_att) - f)) < 1e-12
    # below a quarter of the attached value the inversion clips to fully separated (documented)
    assert kirchhoff_f(0.2 * c_att, c_att) == 0.0
    assert kirchhoff_f(1.2 * c_att, c_att) == 1.0


def test_separation_table_reproduces_static_coefficient_V13(naca0012_polar):
    for basis, c in (("cn", naca0012_polar.cn), ("cl", naca0012_polar.cl)):
        t = naca0012_polar.separation(basis)
        assert np.all((t.f >= 0) & (t.f <= 1))
        part = t.f < 1
        assert np.max(np.abs(t.f * t.c_att + (1 - t.f) * t.c_fs - c)[part]) < 1e-12
        assert np.all(c[~part] / t.c_att[~part] >= 1 - 1e-12)


def test_separation_point_matches_analytic_curve_beyond_attached_range():
    polar, f_true = synthetic_polar()
    lo, hi = polar.attached_range
    out = (polar.alpha > hi + 1 * DEG) & (polar.alpha < 28 * DEG)
    assert np.max(np.abs(polar.f_st[out] - f_true[out])) < 0.02


def test_alpha1_and_cn1_follow_the_f07_rule():
    polar, f_true = synthetic_polar()
    a = polar.alpha_deg
    i = np.flatnonzero((a > 0) & (f_true <= 0.7))[0]
    t = (f_true[i - 1] - 0.7) / (f_true[i - 1] - f_true[i])
    expected = a[i - 1] + t * (a[i] - a[i - 1])
    assert polar.alpha1 / DEG == pytest.approx(expected, abs=0.3)
    assert polar.cn1 == pytest.approx(np.interp(polar.alpha1, polar.alpha, polar.cn), rel=1e-12)
    assert polar.alpha2 / DEG == pytest.approx(-expected, abs=0.3)  # symmetric polar


def test_exponential_fit_recovers_known_constants_V14():
    a1, s1, s2 = 15.0 * DEG, 2.5 * DEG, 1.8 * DEG
    a = np.arange(-25, 25.01, 0.25) * DEG
    x = np.abs(a)
    f = np.where(x <= a1, 1 - 0.3 * np.exp((x - a1) / s1), 0.04 + 0.66 * np.exp((a1 - x) / s2))
    slope = 6.3
    cn = slope * a * ((1 + np.sqrt(f)) / 2) ** 2
    polar = Polar(a / DEG, cn, np.full_like(a, 0.01), name="exp")
    fit = polar.fit_f_exponential(+1)
    assert fit.alpha1 / DEG == pytest.approx(15.0, abs=0.2)
    assert fit.s2 / DEG == pytest.approx(1.8, rel=0.1)
    # identities of LC89 Eq. (21): both branches give 0.7 at alpha1, 0.04 at infinity
    assert 1 - 0.3 * math.exp(0) == pytest.approx(0.7)
    assert 0.04 + 0.66 * math.exp(0) == pytest.approx(0.7)


def test_center_of_pressure_fit_recovers_known_constants():
    polar, _ = synthetic_polar(cm_k=(0.01, -0.12, 0.03))
    fit = polar.fit_center_of_pressure()
    assert fit.k0 == pytest.approx(0.01, abs=3e-3)
    assert fit.k1 == pytest.approx(-0.12, abs=0.02)
    assert fit.rms < 0.01


def test_naca0012_derived_quantities(naca0012_polar):
    p = naca0012_polar
    assert p.is_360
    assert 6.0 < p.cn_alpha < 7.5  # measured slope near 2 pi / beta = 6.59 /rad at M 0.3
    assert abs(p.alpha0 / DEG) < 0.5
    assert 12.0 < p.alpha1 / DEG < 15.0  # static stall of NACA 0012 at M 0.3 is about 13.5 deg
    assert 1.2 < p.cn1 < 1.5


def test_extrapolate_360_covers_circle_and_is_continuous():
    polar, _ = synthetic_polar()
    full = polar.extrapolate_360()
    assert full.is_360 and not polar.is_360
    # unchanged inside the table, continuous at its ends
    inside = (full.alpha >= polar.alpha[0]) & (full.alpha <= polar.alpha[-1])
    assert np.allclose(np.interp(full.alpha[inside], polar.alpha, polar.cl), full.cl[inside])
    assert abs(full.interp("cl", polar.alpha[-1] + 0.5 * DEG) - polar.cl[-1]) < 0.05
    assert abs(full.interp("cl", math.pi - 1e-6)) < 0.05  # flat plate: no lift at 180 deg


# ----------------------------------------------------------------------------- readers
def test_csv_reader_comments_case_and_metadata(tmp_path):
    polar, _ = synthetic_polar()
    lines = ["# a comment", "# Mach = 0.3", "# Re: 2e6", "ALPHA_DEG, CL, Cd, CM"]
    lines += [
        f"{a:g},{cl:.6f},{cd:.6f},{cm:.6f}"
        for a, cl, cd, cm in zip(polar.alpha_deg, polar.cl, polar.cd, polar.cm, strict=True)
    ]
    f = tmp_path / "p.csv"
    f.write_text("\n".join(lines))
    p = Polar.from_csv(f)
    assert p.mach == 0.3 and p.re == 2e6
    assert p.alpha.size == polar.alpha.size
    assert read_polar(f).cn_alpha == pytest.approx(p.cn_alpha)


def test_read_polar_refuses_an_unknown_option_by_name(tmp_path):
    """A misspelt option is an error naming it and the options there are, whatever the file's format."""
    polar, _ = synthetic_polar()
    f = tmp_path / "p.csv"
    rows = (f"{a:g},{c:.6f},0.01" for a, c in zip(polar.alpha_deg, polar.cl, strict=True))
    f.write_text("alpha_deg,cl,cd\n" + "\n".join(rows))
    for reader in (read_polar, Polar.from_file):
        with pytest.raises(TypeError, match=r"\['max_mac'\].*angle_unit.*max_mach"):
            reader(f, max_mac=0.8)


def _write(tmp_path, text, name="bad.csv"):
    f = tmp_path / name
    f.write_text(text)
    return f


def test_csv_errors_name_problem_and_line(tmp_path):
    with pytest.raises(FileFormatError, match=r"bad.csv, line 4: .*not increasing"):
        Polar.from_csv(_write(tmp_path, "alpha_deg,cl,cd\n0,0,0.01\n2,0.2,0.01\n1,0.1,0.01\n3,0.3,0.01\n"))
    with pytest.raises(FileFormatError, match=r"line 3: .*duplicated"):
        Polar.from_csv(_write(tmp_path, "alpha_deg,cl,cd\n0,0,0.01\n0,0.2,0.01\n1,0.1,0.01\n"))
    with pytest.raises(FileFormatError, match=r"line 3: non-numeric value 'abc'"):
        Polar.from_csv(_write(tmp_path, "alpha_deg,cl,cd\n0,0,0.01\nabc,0.2,0.01\n"))
    with pytest.raises(FileFormatError, match=r"line 3: column cl is not finite"):
        Polar.from_csv(_write(tmp_path, "alpha_deg,cl,cd\n0,0,0.01\n1,nan,0.01\n2,0.2,0.01\n"))
    with pytest.raises(FileFormatError, match=r"missing column 'cd'"):
        Polar.from_csv(_write(tmp_path, "alpha_deg,cl\n0,0\n1,0.1\n"))
    with pytest.raises(FileFormatError, match=r"line 2: row has 2 fields but the header has 3"):
        Polar.from_csv(_write(tmp_path, "alpha_deg,cl,cd\n0,0\n"))


def test_polar_errors():
    a = np.arange(-10, 11.0)
    with pytest.raises(PolarError, match="at least 5 are needed"):
        Polar([0, 1, 2], [0, 0.1, 0.2], [0.01] * 3)
    with pytest.raises(PolarError, match="strictly increasing; not increasing at table rows 2-3"):
        Polar([0, 2, 1, 3, 4], [0] * 5, [0.01] * 5)
    with pytest.raises(PolarError, match=r"cl is not finite \(got nan\) at table row 3"):
        Polar(a, np.where(a == -8, np.nan, 0.1 * a), np.full_like(a, 0.01))
    rad = np.radians(a)
    with pytest.raises(PolarError, match="look like radians"):
        Polar(rad, 2 * np.pi * rad, np.full_like(a, 0.01))
    assert Polar(rad, 2 * np.pi * rad, np.full_like(a, 0.01), angle_unit="rad").cl_alpha == pytest.approx(
        2 * np.pi, rel=1e-9
    )
    with pytest.raises(PolarError, match="no attached range|not positive"):
        Polar(a, np.full_like(a, 0.3), np.full_like(a, 0.01))


def test_polar_warnings():
    a = np.arange(-10, 11.0)
    with pytest.warns(DynstallWarning, match="negative drag"):
        Polar(a, 0.1 * a, np.where(a == 3, -0.02, 0.01))
    with pytest.warns(DynstallWarning, match="exceeds 4"):
        Polar(a, 0.5 * a, np.full_like(a, 0.01))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Polar(a, 0.1 * a, np.where(a == 3, -0.003, 0.01))  # within digitizing noise: no warning


@needs_shared
def test_openfast_du21_loads_with_ua_coefficients(shared):
    af = read_airfoil_file(shared / "reference/openfast_ua/rtest/ua_redfreq/DU21_A17.dat")
    t = af.tables[0]
    assert t.re == pytest.approx(0.75e6)
    assert t.include_ua
    assert t.ua["C_nalpha"] == pytest.approx(6.2047)
    assert t.ua["Cn1"] == pytest.approx(1.4144)
    assert t.ua["UACutout"] is None  # DEFAULT
    p = t.polar
    assert p.alpha.size == 142 and p.is_360
    # OpenFAST computes C_lalpha = 7.33245/rad for this polar (spec/OPENFAST_UA_NOTES.md §3); our generic rule
    # (documented in Polar.attached_range) uses a slightly different range, so the slope agrees to 1 %
    assert p.cl_alpha == pytest.approx(7.33245, rel=0.01)


def test_openfast_write_read_round_trip_and_errors(tmp_path):
    polar, _ = synthetic_polar()
    f = write_airfoil_file(tmp_path / "af.dat", polar, ua={"T_f0": 3.0, "alpha0": None}, rel_thickness=0.12)
    af = read_airfoil_file(f)
    assert af.rel_thickness == 0.12
    assert af.tables[0].ua["T_f0"] == 3.0 and af.tables[0].ua["alpha0"] is None
    assert np.allclose(af.polars[0].cl, polar.cl, atol=1e-6)
    text = f.read_text().splitlines()
    bad = [ln for ln in text]
    n_alf_line = next(i for i, ln in enumerate(bad) if "NumAlf" in ln)
    bad[n_alf_line + 3] = "   1.0  abc  0.01  0.0"
    (tmp_path / "bad.dat").write_text("\n".join(bad))
    with pytest.raises(FileFormatError, match=rf"bad.dat, line {n_alf_line + 4}: non-numeric table row"):
        read_airfoil_file(tmp_path / "bad.dat")
    (tmp_path / "short.dat").write_text("\n".join(text[: n_alf_line + 5]))
    with pytest.raises(FileFormatError, match="file ends early"):
        read_airfoil_file(tmp_path / "short.dat")


XFOIL_TEXT = """
       XFOIL         Version 6.99

 Calculated polar for: NACA 0012

 1 1 Reynolds number fixed          Mach number fixed

 xtrf =   1.000 (top)        1.000 (bottom)
 Mach =   0.200     Re =     1.000 e 6     Ncrit =   9.000

   alpha    CL        CD       CDp       CM     Top_Xtr  Bot_Xtr
  ------ -------- --------- --------- -------- -------- --------
"""


def test_xfoil_reader(tmp_path):
    rows = []
    for a in list(np.arange(0, 12.5, 0.5)) + list(np.arange(-0.5, -12.5, -0.5)):
        cl = 0.11 * a if abs(a) < 11 else 0.11 * 11 * np.sign(a)
        rows.append(f"  {a:6.3f}  {cl:7.4f}   0.00600   0.00200  -0.0010   0.5000   0.5000")
    f = tmp_path / "xf.pol"
    f.write_text(XFOIL_TEXT + "\n".join(rows) + "\n")
    p = read_polar(f)
    assert p.mach == 0.2 and p.re == 1e6 and p.name == "NACA 0012"
    assert p.alpha_deg[0] == -12.0 and np.all(np.diff(p.alpha) > 0)
    assert p.cl_alpha == pytest.approx(0.11 / DEG, rel=1e-3)
    f.write_text(XFOIL_TEXT + rows[0] + "\n  1.000  oops\n")
    with pytest.raises(FileFormatError, match="non-numeric polar row"):
        read_polar(f)
