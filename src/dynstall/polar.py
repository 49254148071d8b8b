"""Static airfoil polars and the quantities the dynamic stall models derive from them.

A :class:`Polar` holds one table of lift, drag and pitching moment (about the quarter chord,
nose-up positive) against angle of attack.  Angles are stored in radians; the ``_deg``
suffix marks degrees at the edges of the API.

Derived quantities follow documented rules (see each property):

* ``cd0``, ``cn``, ``cc``: OpenFAST ``CalculateUACoeffs`` steps 1-2 [OF]:
  ``C_N = C_L cos(a) + (C_D - C_D0) sin(a)``, ``C_C = C_L sin(a) - (C_D - C_D0) cos(a)``.
  The models add ``C_D0`` back when they form ``C_D``.
* ``attached_range``: the smoothed-slope 90 % rule of OpenFAST (``CalculateUACoeffs`` step 3 [OF]).
* ``cn_alpha``, ``cl_alpha``, ``alpha0``: least squares over the inner 60 % of the attached range
  (``CalculateUACoeffs`` step 4 [OF]).
* ``separation("cn")``: Kirchhoff inversion, Leishman & Crouse (1989) Eq. (20); fully separated coefficient as
  OpenFAST forms it (``CalculateUACoeffs`` [OF]).
* ``fit_f_exponential()``: Leishman & Crouse (1989) Eq. (21) by least squares.
* ``fit_center_of_pressure()``: Leishman & Crouse (1989) Eq. (22) by linear least squares.
* ``cn1``: static ``C_N`` at ``alpha1`` where ``f = 0.7`` (Leishman & Crouse 1989, text after Eq. 21;
  OpenFAST ``Cn1`` default).

References
----------
* [LC89] J. G. Leishman and G. L. Crouse, "State-space model for unsteady airfoil behavior and
  dynamic stall", AIAA 89-1319, 1989.
* [OF] OpenFAST AeroDyn ``AirfoilInfo.f90`` (``CalculateUACoeffs``); its rules step by step are in
  :mod:`dynstall.openfast_ua`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import cache, cached_property
from pathlib import Path

import numpy as np

from .errors import DynstallWarning, PolarError

DEG = math.pi / 180.0

#: Minimum number of table points a polar must have.
MIN_POINTS = 5
#: Tolerance on negative drag before a warning is issued (digitizing noise).
CD_NOISE = 0.005
#: Smallest normal-force slope accepted as an attached range [1/rad].
MIN_SLOPE = 0.5
#: Absolute lift coefficient above which a warning is issued.
CL_SUSPICIOUS = 4.0


@dataclass(frozen=True)
class SeparationTable:
    """Static separation point and fully separated coefficient on the polar's angle grid.

    Attributes
    ----------
    alpha : ndarray
        Angles of attack [rad].
    f : ndarray
        Static separation point ``f_st`` (1 attached, 0 fully separated) [-].
    c_fs : ndarray
        Fully separated coefficient, such that ``c_st = f c_att + (1 - f) c_fs`` at every point [-].
    c_att : ndarray
        Fully attached (linear) coefficient ``slope (alpha - alpha0)`` [-].
    slope : float
        Slope used for the inversion [1/rad].
    alpha0 : float
        Zero-lift angle [rad].
    """

    alpha: np.ndarray
    f: np.ndarray
    c_fs: np.ndarray
    c_att: np.ndarray
    slope: float
    alpha0: float


#: Bump when :func:`_exponential_fit` changes (its results are kept on disk under a key that includes this).
_EXPONENTIAL_FIT_VERSION = 1


@cache
def _scipy_version() -> str:
    """scipy's version (part of the key of the kept fits), read from the package metadata once per process (each
    read takes milliseconds)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("scipy")
    except PackageNotFoundError:  # pragma: no cover - scipy is a dependency
        return "?"


def _exponential_fit(xs: np.ndarray, fs: np.ndarray, a1_guess: float) -> tuple[float, float, float, float]:
    """``(a1, s1, s2, rms)`` of the bounded least-squares fit of :meth:`Polar.fit_f_exponential` to the points
    ``(xs, fs)`` (offsets from the zero-lift angle [rad], separation points) from the start ``a1_guess``.

    The fit is a pure function of its inputs and of scipy's version, and importing scipy's optimizer takes longer
    than a short run takes, so its numbers are kept on disk (:func:`dynstall.kernels.cache.cached_numbers`) and
    read back exactly: the optimizer is imported only for a polar not fitted before.
    """
    from .kernels.cache import cached_numbers

    scipy_version = _scipy_version()
    xs = np.ascontiguousarray(xs, dtype=float)
    fs = np.ascontiguousarray(fs, dtype=float)
    key = b"|".join(
        (
            f"exponential-f-fit {_EXPONENTIAL_FIT_VERSION} scipy {scipy_version} {a1_guess!r} {xs.size}".encode(),
            xs.tobytes(),
            fs.tobytes(),
        )
    )

    def fit() -> tuple[float, float, float, float]:
        from scipy.optimize import least_squares

        def model(p, xx):
            a1, s1, s2 = p
            return np.where(
                xx <= a1,
                1.0 - 0.3 * np.exp(np.minimum((xx - a1) / s1, 50.0)),
                0.04 + 0.66 * np.exp(np.minimum((a1 - xx) / s2, 50.0)),
            )

        res = least_squares(
            lambda p: model(p, xs) - fs,
            x0=[a1_guess, 2.0 * DEG, 2.0 * DEG],
            bounds=([0.5 * DEG, 0.05 * DEG, 0.05 * DEG], [45 * DEG, 20 * DEG, 20 * DEG]),
        )
        a1, s1, s2 = res.x
        return float(a1), float(s1), float(s2), float(np.sqrt(np.mean(res.fun**2)))

    a1, s1, s2, rms = cached_numbers("fits", key, fit, 4)
    return a1, s1, s2, rms


@dataclass(frozen=True)
class ExponentialFit:
    """Leishman & Crouse (1989) Eq. (21) fit of the separation point, one side of ``alpha0``.

    ``f = 1 - 0.3 exp((|a - a0| - a1)/S1)`` for ``|a - a0| <= a1`` and
    ``f = 0.04 + 0.66 exp((a1 - |a - a0|)/S2)`` above, with ``a1 = |alpha1 - alpha0|``.
    ``alpha1``, ``s1``, ``s2`` are in radians, :attr:`alpha1_deg`, :attr:`s1_deg`, :attr:`s2_deg` in degrees
    (the units of the models' ``alpha1_deg``, ``s1_deg``, ``s2_deg`` parameters).  ``rms`` is the root-mean-square
    residual of the fit in ``f``.
    """

    alpha1: float
    s1: float
    s2: float
    rms: float

    @property
    def alpha1_deg(self) -> float:
        """Break angle ``alpha1`` [deg]."""
        return self.alpha1 / DEG

    @property
    def s1_deg(self) -> float:
        """Constant ``S1`` [deg]."""
        return self.s1 / DEG

    @property
    def s2_deg(self) -> float:
        """Constant ``S2`` [deg]."""
        return self.s2 / DEG


@dataclass(frozen=True)
class CenterOfPressureFit:
    """Leishman & Crouse (1989) Eq. (22): ``(C_M - C_M0)/C_N = K0 + K1 (1 - f) + K2 sin(pi f^m)``."""

    k0: float
    k1: float
    k2: float
    m: float
    rms: float


def _as_float_array(name: str, values) -> np.ndarray:
    arr = np.asarray(values, dtype=float)
    if arr.ndim != 1:
        raise PolarError(f"{name} must be a one-dimensional sequence, got an array of shape {arr.shape}")
    return arr


def kirchhoff_f(c: np.ndarray | float, c_att: np.ndarray | float) -> np.ndarray:
    """Invert the Kirchhoff relation ``c = c_att ((1 + sqrt f)/2)^2`` for ``f``.

    Leishman & Crouse (1989) Eq. (20).  The ratio ``c/c_att`` is clipped to
    ``[0.25, 1]`` so that ``f`` lies in ``[0, 1]`` (a ratio below 1/4 means fully separated flow).
    Where ``c_att`` is zero the flow is taken as attached (``f = 1``).
    """
    c = np.asarray(c, dtype=float)
    c_att = np.asarray(c_att, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(np.abs(c_att) > 1e-12, c / c_att, 1.0)
    ratio = np.clip(ratio, 0.25, 1.0)
    return (2.0 * np.sqrt(ratio) - 1.0) ** 2


#: Tables with more points than this within +-20 deg (dense tables, e.g. 10^5-10^6 rows) take the O(n) forms of
#: the attached-range rule (:func:`triweight_smooth`, :func:`_grow_line_running`); below it the direct sums are used
#: (the values of every normal polar are unchanged, bit for bit).  Both forms compute the same rule; on a dense table
#: they differ by rounding (relative 1e-12 in the smoothed slope).
EXACT_MAX_POINTS = 4096


def triweight_smooth(x: np.ndarray, y: np.ndarray, h: float) -> np.ndarray:
    """Kernel smoothing ``sum_i w_i y_i / sum_i w_i`` at every ``x_j``, ``w_i = (1 - u^2)^3`` for ``|u| < 1``,
    ``u = (x_i - x_j)/h`` (``x`` increasing).

    Up to :data:`EXACT_MAX_POINTS` points the sums are taken directly (O(n^2)).  Beyond, in O(n): the kernel is the
    polynomial ``1 - 3u^2 + 3u^4 - u^6``, so each sum is a combination of the moments ``sum t_i^k y_i`` (``k`` up to
    6) over the points within ``h``, taken from prefix sums; the moments are centred per block of ``x`` one ``h``
    wide (``t = (x_i - c)/h`` within (-1, 2)), which keeps the cancellation at a few digits.
    """
    n = x.size
    out = np.empty(n)
    if n <= EXACT_MAX_POINTS:
        for j, xj in enumerate(x):
            u = (x - xj) / h
            wt = np.where(np.abs(u) < 1.0, (1.0 - u * u) ** 3, 0.0)
            out[j] = np.sum(wt * y) / np.sum(wt)
        return out
    p = np.array([1.0, 0.0, -3.0, 0.0, 3.0, 0.0, -1.0])  # (1 - u^2)^3 = sum p_m u^m
    binom = np.array([[math.comb(m, k) for k in range(7)] for m in range(7)], dtype=float)
    lo_all = np.searchsorted(x, x - h, side="right")
    hi_all = np.searchsorted(x, x + h, side="left")
    j0 = 0
    while j0 < n:
        c = x[j0]
        j1 = int(np.searchsorted(x, c + h, side="left"))
        j1 = max(j1, j0 + 1)
        i0, i1 = int(lo_all[j0]), int(hi_all[j1 - 1])
        t = (x[i0:i1] - c) / h
        powers = np.empty((7, i1 - i0))  # t^k, one row per k (contiguous rows for the running sums)
        powers[0] = 1.0
        for k in range(1, 7):
            np.multiply(powers[k - 1], t, out=powers[k])
        qw = np.zeros((7, i1 - i0 + 1))
        np.cumsum(powers, axis=1, out=qw[:, 1:])
        powers *= y[i0:i1]
        q = np.zeros((7, i1 - i0 + 1))
        np.cumsum(powers, axis=1, out=q[:, 1:])
        s = (x[j0:j1] - c) / h
        # coefficient of t^k in P(t - s): sum over m >= k of p_m C(m, k) (-s)^(m - k)
        neg = np.empty((7, j1 - j0))
        neg[0] = 1.0
        for k in range(1, 7):
            np.multiply(neg[k - 1], -s, out=neg[k])
        coef = np.zeros((7, j1 - j0))
        for k in range(7):
            for m in range(k, 7):
                if p[m]:
                    coef[k] += (p[m] * binom[m, k]) * neg[m - k]
        lo = lo_all[j0:j1] - i0
        hi = hi_all[j0:j1] - i0
        num = np.sum(coef * (q[:, hi] - q[:, lo]), axis=0)
        den = np.sum(coef * (qw[:, hi] - qw[:, lo]), axis=0)
        out[j0:j1] = num / den
        j0 = j1
    return out


def _grow_line_running(a, cn, lo: int, hi: int, i0: int, i1: int, noise: float) -> tuple[int, int]:
    """:meth:`Polar._grow_linear_range`'s loop with the line fit from running sums (O(1) per point, dense tables).

    Sums of the centred ``a - a_c`` and ``cn - cn_c`` over ``lo..hi``: the least-squares line and its rms residual
    without refitting, so that growing over many points of a dense table costs O(n) in all.
    """
    ac, cc = float(a[(lo + hi) // 2]), float(cn[(lo + hi) // 2])
    xs = a[lo : hi + 1] - ac
    ys = cn[lo : hi + 1] - cc
    s0, sx, sy = float(xs.size), float(xs.sum()), float(ys.sum())
    sxx, sxy, syy = float(xs @ xs), float(xs @ ys), float(ys @ ys)

    def add(i, sign):
        nonlocal s0, sx, sy, sxx, sxy, syy
        x, y = float(a[i]) - ac, float(cn[i]) - cc
        s0 += sign
        sx += sign * x
        sy += sign * y
        sxx += sign * x * x
        sxy += sign * x * y
        syy += sign * y * y

    while True:
        det = s0 * sxx - sx * sx
        slope = (s0 * sxy - sx * sy) / det if det > 0 else 0.0
        icpt = (sy - slope * sx) / s0
        if hi - lo >= 2:
            rss = syy - 2.0 * slope * sxy - 2.0 * icpt * sy + slope * slope * sxx + 2.0 * slope * icpt * sx
            rss += icpt * icpt * s0
            rms = math.sqrt(max(rss, 0.0) / s0)
        else:
            rms = 0.0
        tol = max(0.02, 3.0 * rms, 3.0 * noise)

        def on_line(idx, slope=slope, icpt=icpt, tol=tol) -> bool:
            return all(i0 <= i <= i1 and abs(slope * (a[i] - ac) + icpt - (cn[i] - cc)) < tol for i in idx)

        grew = False
        if on_line([hi + 1, hi + 2]):
            hi += 1
            add(hi, 1.0)
            grew = True
        if on_line([lo - 1, lo - 2]):
            lo -= 1
            add(lo, 1.0)
            grew = True
        if not grew:
            return lo, hi


class Polar:
    """A static polar: C_L, C_D, C_M against angle of attack.

    Parameters
    ----------
    alpha_deg : array_like
        Angles of attack [deg], strictly increasing.
    cl, cd : array_like
        Lift and drag coefficients [-].
    cm : array_like, optional
        Pitching moment about the quarter chord, nose-up positive [-]; zeros if omitted (then
        :attr:`has_cm` is False and simulations warn that their C_M is not meaningful).
    re : float, optional
        Reynolds number [-].
    mach : float, optional
        Mach number of the measurement [-].
    name, source : str
        Label and provenance (file path, citation).
    angle_unit : {"deg", "rad"}
        Unit of ``alpha_deg``; ``"rad"`` accepts radians explicitly.
    attached_range_deg : (float, float), optional
        The linear range of ``C_N`` [deg], given explicitly instead of found by the smoothed-slope rule of
        :attr:`attached_range` (for tables where that rule fails, e.g. a coarse grid over a curved lift slope).

    Raises
    ------
    PolarError
        If the table is too short, not strictly increasing, contains NaN, looks like radians
        given as degrees, or has no attached (linear) range.
    """

    def __init__(
        self,
        alpha_deg,
        cl,
        cd,
        cm=None,
        *,
        re: float | None = None,
        mach: float | None = None,
        name: str = "",
        source: str = "",
        angle_unit: str = "deg",
        attached_range_deg: tuple[float, float] | None = None,
    ):
        alpha = _as_float_array("alpha", alpha_deg)
        cl = _as_float_array("cl", cl)
        cd = _as_float_array("cd", cd)
        #: False when the table has no ``cm`` column (C_M is then read as zero and the models' C_M is not meaningful)
        self.has_cm = cm is not None
        cm = np.zeros_like(alpha) if cm is None else _as_float_array("cm", cm)
        self.name = name
        self.source = source
        self._separation_tables: dict = {}
        where = f" in polar '{name or source}'" if (name or source) else ""
        for label, arr in (("cl", cl), ("cd", cd), ("cm", cm)):
            if arr.shape != alpha.shape:
                raise PolarError(f"column {label} has {arr.size} values but alpha has {alpha.size}{where}")
        if alpha.size < MIN_POINTS:
            raise PolarError(f"polar{where} has {alpha.size} points; at least {MIN_POINTS} are needed")
        for label, arr in (("alpha", alpha), ("cl", cl), ("cd", cd), ("cm", cm)):
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                i = int(bad[0])
                raise PolarError(
                    f"{label} is not finite (got {arr[i]}) at table row {i + 1}"
                    f" (alpha = {alpha[i]:g}){where}; {bad.size} non-finite value(s) in all"
                )
        d = np.diff(alpha)
        if np.any(d <= 0):
            i = int(np.flatnonzero(d <= 0)[0])
            kind = "duplicated" if d[i] == 0 else "not increasing"
            raise PolarError(
                f"angles of attack must be strictly increasing; {kind} at table rows {i + 1}-{i + 2}"
                f" (alpha {alpha[i]:g} then {alpha[i + 1]:g}){where}"
            )
        if angle_unit == "deg":
            self._check_not_radians(alpha, cl, where)
            alpha = alpha * DEG
        elif angle_unit != "rad":
            raise PolarError(f"angle_unit must be 'deg' or 'rad', got '{angle_unit}'")
        if np.any(cd < -CD_NOISE):
            i = int(np.argmin(cd))
            warnings.warn(
                f"negative drag beyond digitizing noise{where}: cd = {cd[i]:g} at alpha = "
                f"{alpha[i] / DEG:g} deg (tolerance {-CD_NOISE})",
                DynstallWarning,
                stacklevel=2,
            )
        if np.any(np.abs(cl) > CL_SUSPICIOUS):
            i = int(np.argmax(np.abs(cl)))
            warnings.warn(
                f"|cl| = {abs(cl[i]):g} at alpha = {alpha[i] / DEG:g} deg exceeds {CL_SUSPICIOUS:g}"
                f"{where}: check the columns and units",
                DynstallWarning,
                stacklevel=2,
            )
        for arr in (alpha, cl, cd, cm):
            arr.setflags(write=False)
        self.alpha = alpha
        self.cl = cl
        self.cd = cd
        self.cm = cm
        self.re = None if re is None else float(re)
        self.mach = None if mach is None else float(mach)
        if self.mach is not None and not (0.0 <= self.mach < 1.0):
            raise PolarError(f"polar Mach number must be in [0, 1), got {self.mach}{where}")
        self._attached_range_deg = None
        if attached_range_deg is not None:
            lo, hi = (float(x) for x in attached_range_deg)
            inside = np.count_nonzero((alpha >= lo * DEG) & (alpha <= hi * DEG))
            if not (lo < hi and inside >= 3):
                raise PolarError(
                    f"attached_range_deg must be (lower, upper) with lower < upper holding at least 3 table points, "
                    f"got ({lo:g}, {hi:g}) with {inside} point(s){where}"
                )
            self._attached_range_deg = (lo, hi)
            self.__dict__["attached_range"] = (lo * DEG, hi * DEG)
        # Fail early, with a clear message, if there is no attached range.
        _ = self.attached_range

    # ------------------------------------------------------------------ construction helpers
    @staticmethod
    def _check_not_radians(alpha_deg: np.ndarray, cl: np.ndarray, where: str) -> None:
        """Reject a degrees column that holds radians.

        Rule: all angles within +-3.2 and a lift slope steeper than 0.5 per unit near the
        smallest ``|alpha|`` (a degrees polar has about 0.11/deg; radians read as degrees give ~6/deg).
        """
        if np.max(np.abs(alpha_deg)) > 3.2:
            return
        i = int(np.argmin(np.abs(alpha_deg)))
        lo, hi = max(i - 2, 0), min(i + 2, alpha_deg.size - 1)
        if hi == lo:
            return
        slope = (cl[hi] - cl[lo]) / (alpha_deg[hi] - alpha_deg[lo])
        if abs(slope) > 0.5:
            raise PolarError(
                f"angles look like radians in a degrees column{where}: all |alpha| <= "
                f"{np.max(np.abs(alpha_deg)):.3g} and the lift slope is {slope:.3g} per unit "
                "(a degrees polar has about 0.1 per deg); give degrees, or pass angle_unit='rad'"
            )

    @classmethod
    def from_csv(cls, path: str | Path, **kwargs) -> Polar:
        """Read a CSV polar (``alpha_deg, cl, cd, cm``); see :func:`dynstall.io.csv.read_polar_csv`."""
        from .io._csv_format import parse_polar_csv

        return _polar_from_columns(parse_polar_csv(path, **kwargs))

    @classmethod
    def from_openfast(cls, path: str | Path, table: int = 0) -> Polar:
        """Read table ``table`` of an OpenFAST AirfoilInfo ``.dat`` file."""
        return _read_airfoil_file(path).polars[table]

    @classmethod
    def from_xfoil(cls, path: str | Path) -> Polar:
        """Read an XFOIL polar save file."""
        from .io._xfoil_format import parse_xfoil_polar

        return _polar_from_columns(parse_xfoil_polar(path))

    @classmethod
    def from_file(cls, path: str | Path, **kwargs) -> Polar:
        """Read a polar from any supported file (CSV, OpenFAST ``.dat``, XFOIL; a C81 file gives a
        :class:`PolarFamily`), choosing the reader from the file's content and suffix.

        ``kwargs`` are those of :func:`dynstall.io.read_polar` (``angle_unit`` of a CSV table, ``max_mach`` and
        ``on_invalid`` of a C81 file).
        """
        from .errors import FileFormatError
        from .io._c81_format import looks_like_c81, parse_c81
        from .io._openfast_format import looks_like_openfast
        from .io._xfoil_format import looks_like_xfoil

        angle_unit = kwargs.pop("angle_unit", None)
        unknown = sorted(set(kwargs) - {"machs", "max_mach", "on_invalid"})
        if unknown:
            raise TypeError(
                f"unknown option(s) {unknown} for reading a polar file; the options are angle_unit (of a CSV table) "
                "and machs, max_mach, on_invalid (of a C81 table, see C81Airfoil.to_family)"
            )
        p = Path(path)
        if not p.is_file():
            raise FileFormatError(f"polar file not found (looked for '{p}')", path=None)
        head = p.read_text(errors="replace")[:20000]
        fmt = None
        if looks_like_openfast(head):
            fmt = "an OpenFAST AirfoilInfo file"
        elif looks_like_xfoil(head):
            fmt = "an XFOIL polar"
        elif p.suffix.lower() == ".c81" or looks_like_c81(head):
            fmt = "a C81 table"
        if fmt is not None and angle_unit == "rad":
            raise FileFormatError(f"angle_unit = 'rad' is for CSV tables; {fmt} gives its angles in degrees", path=p)
        if fmt == "an OpenFAST AirfoilInfo file":
            return cls.from_openfast(p)
        if fmt == "an XFOIL polar":
            return cls.from_xfoil(p)
        if fmt == "a C81 table":
            return _c81_family(parse_c81(p), **kwargs)
        return cls.from_csv(p, angle_unit=angle_unit)

    # ------------------------------------------------------------------ basic properties
    @property
    def alpha_deg(self) -> np.ndarray:
        """Angles of attack [deg]."""
        return self.alpha / DEG

    @cached_property
    def is_360(self) -> bool:
        """True when the table spans the full circle (-180..180 deg within 1 deg)."""
        return bool(self.alpha[0] <= -math.pi + DEG and self.alpha[-1] >= math.pi - DEG)

    def __repr__(self) -> str:
        return (
            f"Polar(name={self.name!r}, n={self.alpha.size}, alpha=[{self.alpha_deg[0]:g}, "
            f"{self.alpha_deg[-1]:g}] deg, mach={self.mach}, re={self.re})"
        )

    def interp(self, column: str, alpha) -> np.ndarray:
        """Linear interpolation of a column (``cl``, ``cd``, ``cm``, ``cn``, ``cc``) at ``alpha`` [rad].

        For a full-circle polar, angles are wrapped to [-pi, pi); otherwise values beyond the table
        are held at the end values.
        """
        values = getattr(self, column)
        a = np.asarray(alpha, dtype=float)
        if self.is_360:
            a = (a + math.pi) % (2.0 * math.pi) - math.pi
        return np.interp(a, self.alpha, values)

    # ------------------------------------------------------------------ derived: drag and projections
    @cached_property
    def _window(self) -> np.ndarray:
        """Indices of table points with |alpha| <= 20 deg (OpenFAST's window)."""
        idx = np.flatnonzero(np.abs(self.alpha) <= 20.0 * DEG)
        if idx.size < 3:
            raise PolarError(
                f"polar '{self.name}' has fewer than 3 points within +-20 deg "
                f"(range {self.alpha_deg[0]:g}..{self.alpha_deg[-1]:g} deg): no attached range"
            )
        return idx

    @cached_property
    def cd0(self) -> float:
        """Minimum drag over ``|alpha| <= 20`` deg (OpenFAST ``Cd0`` rule) [-]."""
        w = self._window
        return float(np.min(self.cd[w]))

    @cached_property
    def alpha_cd0(self) -> float:
        """Angle of the minimum drag ``cd0`` [rad] (of several equal minima, the one nearest 0 deg)."""
        w = self._window
        cands = w[self.cd[w] <= self.cd0 + 1e-12]
        return float(self.alpha[cands[np.argmin(np.abs(self.alpha[cands]))]])

    @cached_property
    def cn(self) -> np.ndarray:
        """Static normal force ``C_L cos a + (C_D - C_D0) sin a`` [-] (OpenFAST ``CalculateUACoeffs`` step 2)."""
        return self.cl * np.cos(self.alpha) + (self.cd - self.cd0) * np.sin(self.alpha)

    @cached_property
    def cc(self) -> np.ndarray:
        """Static chord force, positive toward the leading edge, ``C_L sin a - (C_D - C_D0) cos a`` [-]."""
        return self.cl * np.sin(self.alpha) - (self.cd - self.cd0) * np.cos(self.alpha)

    # ------------------------------------------------------------------ derived: attached range and slopes
    @cached_property
    def attached_range(self) -> tuple[float, float]:
        """(alpha_lower, alpha_upper) [rad]: ends of the linear range of ``C_N``.

        Rule (after OpenFAST ``CalculateUACoeffs``, step 3): slopes of ``C_N`` on segment
        mid-points, smoothed with a triweight kernel of half-width 2 deg (at least three table spacings);
        stepping away from the minimum-drag angle (or from the steepest point when the minimum drag lies where
        the slope is below half its maximum), the range ends at the last mid-point before the smoothed slope
        falls below 90 % of the running maximum and stays below over the next 1 deg and at least three
        mid-points (so that digitizing noise does not end it); the range then grows over neighbouring points that
        stay on its straight line (:meth:`_grow_linear_range`).  If that range misses the upward zero crossing of
        ``C_N`` (noisy or unusual drag), the walk restarts from the crossing.
        """
        a = self.alpha
        w = self._window
        i0, i1 = int(w[0]), int(w[-1])
        am = 0.5 * (a[i0:i1] + a[i0 + 1 : i1 + 1])
        raw = np.diff(self.cn[i0 : i1 + 1]) / np.diff(a[i0 : i1 + 1])
        # smoothing half-width: 2 deg, widened on dense tables so that at least ~3 segments take part
        spacing = float(np.median(np.diff(a[i0 : i1 + 1])))
        h = max(2.0 * DEG, 3.0 * spacing)
        smooth = triweight_smooth(am, raw, h)
        start = int(np.argmin(np.abs(am - self.alpha_cd0)))
        if smooth[start] < 0.5 * np.max(smooth):
            # minimum drag outside the linear range (noisy or unusual drag): start at the steepest point
            start = int(np.argmax(smooth))
        if smooth[start] < MIN_SLOPE:
            raise PolarError(
                f"polar '{self.name}': the normal-force slope at the minimum-drag angle "
                f"({self.alpha_cd0 / DEG:g} deg) is {smooth[start]:.3g}/rad, below {MIN_SLOPE}/rad "
                "(a lifting airfoil has about 2 pi/rad): no attached range"
            )
        # a drop must last over 1 deg and at least 3 mid-points to end the range (digitizing-noise tolerance)
        persist = max(3, int(math.ceil(1.0 * DEG / spacing)))

        def walk(step: int, start: int) -> int:
            j = start
            best = smooth[start]
            while 0 <= j + step < am.size:
                nxt = j + step
                best = max(best, smooth[nxt])
                if smooth[nxt] < 0.9 * best:
                    ahead = smooth[nxt : nxt + step * persist : step] if step > 0 else smooth[nxt::-1][:persist]
                    if np.all(ahead < 0.9 * best):
                        break
                j = nxt
            return j

        upper = am[walk(+1, start)]
        lower = am[walk(-1, start)]
        lower, upper = self._grow_linear_range(lower, upper, i0, i1)
        zero = self._zero_lift_crossing(i0, i1)
        if zero is not None and not lower <= zero <= upper:
            # the range found from the minimum drag misses the zero-lift angle (noisy or unusual drag):
            # walk again from the zero-lift crossing, which lies in the linear range of any lifting airfoil
            start = int(np.argmin(np.abs(am - zero)))
            upper = am[walk(+1, start)]
            lower = am[walk(-1, start)]
            lower, upper = self._grow_linear_range(lower, upper, i0, i1)
        n_inside = np.count_nonzero((a >= lower) & (a <= upper))
        if n_inside < 3 or upper - lower < 1.0 * DEG:
            raise PolarError(
                f"polar '{self.name}': no attached range found (linear range "
                f"{lower / DEG:.3g}..{upper / DEG:.3g} deg holds {n_inside} table points; need 3 and 1 deg)"
            )
        return float(lower), float(upper)

    def _zero_lift_crossing(self, i0: int, i1: int) -> float | None:
        """The angle nearest 0 deg within the window where ``C_N`` crosses zero upward (None if there is none)."""
        a, cn = self.alpha[i0 : i1 + 1], self.cn[i0 : i1 + 1]
        idx = np.flatnonzero((cn[:-1] <= 0.0) & (cn[1:] > 0.0))
        if idx.size == 0:
            return None
        j = int(idx[np.argmin(np.abs(a[idx]))])
        return float(a[j] - cn[j] * (a[j + 1] - a[j]) / (cn[j + 1] - cn[j]))

    def _grow_linear_range(self, lower: float, upper: float, i0: int, i1: int) -> tuple[float, float]:
        """Extend the slope-rule range over neighbouring table points that stay on its straight line.

        Rule: fit a line to ``C_N`` over the range; a neighbouring point joins while it and the point after it lie
        within ``max(0.02, 3 rms, 3 sigma)`` of the line (0.02: digitizing noise; rms: the fit's own scatter;
        sigma: the table's scatter estimated from the median absolute second difference).  Noisy
        tables, whose smoothed slope can dip below the 90 % threshold by chance, keep their true linear range.
        """
        a, cn = self.alpha, self.cn
        # scatter of the table from its second differences (robust: median absolute deviation)
        d2 = np.diff(cn[i0 : i1 + 1], 2)
        noise = 1.4826 * float(np.median(np.abs(d2 - np.median(d2)))) / math.sqrt(6.0) if d2.size else 0.0
        inside = np.flatnonzero((a >= lower) & (a <= upper))
        if inside.size < 5:  # too few points for a line that noise does not tilt: start from 5 around the centre
            j = int(np.argmin(np.abs(a - 0.5 * (lower + upper))))
            inside = np.arange(max(j - 2, i0), min(j + 2, i1) + 1)
        lo, hi = int(inside[0]), int(inside[-1])
        if i1 - i0 + 1 > EXACT_MAX_POINTS:  # a dense table: the same rule with running sums (O(n))
            lo, hi = _grow_line_running(a, cn, lo, hi, i0, i1, noise)
            return min(lower, float(a[lo])), max(upper, float(a[hi]))
        while True:
            sel = slice(lo, hi + 1)
            coef = np.polyfit(a[sel], cn[sel], 1)
            rms = float(np.sqrt(np.mean((np.polyval(coef, a[sel]) - cn[sel]) ** 2))) if hi - lo >= 2 else 0.0
            tol = max(0.02, 3.0 * rms, 3.0 * noise)

            def on_line(idx: list[int], coef=coef, tol=tol) -> bool:
                return all(i0 <= i <= i1 and abs(np.polyval(coef, a[i]) - cn[i]) < tol for i in idx)

            grew = False
            if on_line([hi + 1, hi + 2]):
                hi += 1
                grew = True
            if on_line([lo - 1, lo - 2]):
                lo -= 1
                grew = True
            if not grew:
                break
        return min(lower, float(a[lo])), max(upper, float(a[hi]))

    def _linear_fit(self, values: np.ndarray) -> tuple[float, float]:
        lo, hi = self.attached_range
        span = hi - lo
        sel = (self.alpha >= lo + 0.2 * span) & (self.alpha <= hi - 0.2 * span)
        if np.count_nonzero(sel) < 2:
            sel = (self.alpha >= lo) & (self.alpha <= hi)
        slope, intercept = np.polyfit(self.alpha[sel], values[sel], 1)
        return float(slope), float(intercept)

    @cached_property
    def cn_alpha(self) -> float:
        """Normal-force slope by least squares over the inner 60 % of the attached range [1/rad]."""
        return self._linear_fit(self.cn)[0]

    @cached_property
    def alpha0(self) -> float:
        """Zero-lift angle from the ``C_N`` least-squares line [rad] (OpenFAST rule)."""
        slope, intercept = self._linear_fit(self.cn)
        return -intercept / slope

    @cached_property
    def cl_alpha(self) -> float:
        """Lift slope by least squares over the inner 60 % of the attached range [1/rad]."""
        return self._linear_fit(self.cl)[0]

    @cached_property
    def alpha0_cl(self) -> float:
        """Zero-lift angle from the ``C_L`` least-squares line [rad]."""
        slope, intercept = self._linear_fit(self.cl)
        return -intercept / slope

    @cached_property
    def cm0(self) -> float:
        """Pitching moment at the zero-lift angle, by linear interpolation [-]."""
        return float(np.interp(self.alpha0, self.alpha, self.cm))

    # ------------------------------------------------------------------ derived: separation
    def _basis(self, basis: str) -> tuple[np.ndarray, float, float]:
        """(coefficient, slope, zero-lift angle) for a separation ``basis`` of ``"cn"`` or ``"cl"``."""
        if basis == "cn":
            return self.cn, self.cn_alpha, self.alpha0
        if basis == "cl":
            return self.cl, self.cl_alpha, self.alpha0_cl
        raise PolarError(f"separation basis must be 'cn' or 'cl', got '{basis}'")

    def separation(self, basis: str = "cn") -> SeparationTable:
        """Static separation point by Kirchhoff inversion of ``C_N`` (``basis="cn"``) or ``C_L``.

        Rules: ``f = (2 sqrt(c/c_att) - 1)^2`` with the ratio clipped to [0.25, 1]
        (Leishman & Crouse 1989 Eq. 20); ``f = 1`` inside the attached range; the fully separated
        coefficient is ``c_fs = (c - f c_att)/(1 - f)``, and ``c/2`` where ``f = 1``; then ``f`` is
        recomputed as ``(c - c_fs)/(c_att - c_fs)`` clipped to [0, 1] and ``c_fs`` recomputed from it, so that
        ``c = f c_att + (1 - f) c_fs`` holds at every table point with ``f < 1`` (as OpenFAST's
        ``CalculateUACoeffs`` steps 6-7); ``f = 1`` remains only where ``c >= c_att``.
        """
        c, slope, a0 = self._basis(basis)
        if basis not in self._separation_tables:
            self._separation_tables[basis] = self._build_separation(c, slope, a0)
        return self._separation_tables[basis]

    def _build_separation(self, c, slope, a0) -> SeparationTable:
        a = self.alpha
        c_att = slope * (a - a0)
        f = kirchhoff_f(c, c_att)
        lo, hi = self.attached_range
        f[(a >= lo) & (a <= hi)] = 1.0
        near = np.abs(a - a0) < 1e-6
        f[near] = 1.0
        with np.errstate(divide="ignore", invalid="ignore"):
            c_fs = np.where(f < 1.0, (c - f * c_att) / np.where(f < 1.0, 1.0 - f, 1.0), 0.5 * c)
            den = c_att - c_fs
            f2 = np.where(np.abs(den) > 1e-12, (c - c_fs) / den, 1.0)
        f2 = np.clip(f2, 0.0, 1.0)
        # c_fs consistent with the final f, so the identity holds wherever f < 1 (f = 1 only where c >= c_att)
        with np.errstate(divide="ignore", invalid="ignore"):
            c_fs = np.where(f2 < 1.0, (c - f2 * c_att) / np.where(f2 < 1.0, 1.0 - f2, 1.0), 0.5 * c)
        for arr in (f2, c_fs, c_att):
            arr.setflags(write=False)
        return SeparationTable(alpha=a, f=f2, c_fs=c_fs, c_att=c_att, slope=slope, alpha0=a0)

    def f_kirchhoff(self, basis: str = "cn") -> np.ndarray:
        """Separation point by Kirchhoff inversion alone (Leishman & Crouse 1989 Eq. 20).

        ``f = (2 sqrt(c/c_att) - 1)^2`` with the ratio clipped to [0.25, 1] and ``f = 1`` inside the attached
        range.  ``c_att ((1 + sqrt f)/2)^2`` reproduces ``c`` at every table point where ``0 < f < 1``.  This is
        the curve the Kirchhoff-flow models (Leishman-Beddoes family) look up; :meth:`separation` gives the
        blend-consistent curve of the Risø/Øye type models.
        """
        c, slope, a0 = self._basis(basis)
        key = "kirchhoff-" + basis
        if key not in self._separation_tables:
            f = kirchhoff_f(c, slope * (self.alpha - a0))
            lo, hi = self.attached_range
            f[(self.alpha >= lo) & (self.alpha <= hi)] = 1.0
            f.setflags(write=False)
            self._separation_tables[key] = f
        return self._separation_tables[key]

    @cached_property
    def f_st(self) -> np.ndarray:
        """Static separation point from ``C_N`` by Kirchhoff inversion, on the table grid (:meth:`f_kirchhoff`)."""
        return self.f_kirchhoff("cn")

    def _f_crossing(self, side: int, level: float = 0.7) -> float:
        """Angle beyond the attached range (side +1 above, -1 below) where ``f_st`` first falls to ``level``."""
        a, f = self.alpha, self.f_st
        lo, hi = self.attached_range
        if side > 0:
            idx = np.flatnonzero(a >= hi)
        else:
            idx = np.flatnonzero(a <= lo)[::-1]
        for j_prev, j in zip(idx[:-1], idx[1:], strict=False):
            if f[j] <= level < f[j_prev] or f[j] <= level:
                if f[j_prev] == f[j]:
                    return float(a[j])
                t = (f[j_prev] - level) / (f[j_prev] - f[j])
                return float(a[j_prev] + t * (a[j] - a[j_prev]))
        edge = "above" if side > 0 else "below"
        raise PolarError(
            f"polar '{self.name}': the separation point never falls to {level} {edge} the attached range "
            f"(table ends at {a[idx[-1]] / DEG if idx.size else float('nan'):g} deg): the polar does not reach stall; "
            "give a table that reaches stall on both sides, or extend it with a flat plate: extrapolate_360 = true in "
            "[airfoil] of a case file, Polar.extrapolate_360() in Python"
        )

    @cached_property
    def alpha1(self) -> float:
        """Angle above the attached range where ``f_st = 0.7`` (static stall) [rad]."""
        return self._f_crossing(+1)

    @cached_property
    def alpha2(self) -> float:
        """Angle below the attached range where ``f_st = 0.7`` (negative stall) [rad]."""
        return self._f_crossing(-1)

    @cached_property
    def cn1(self) -> float:
        """Critical normal force for leading-edge separation: static ``C_N(alpha1)`` [-]."""
        return float(self.interp("cn", self.alpha1))

    @cached_property
    def cn2(self) -> float:
        """Negative-side critical normal force: static ``C_N(alpha2)`` [-]."""
        return float(self.interp("cn", self.alpha2))

    @cached_property
    def cn_max(self) -> float:
        """Maximum static normal force within +-30 deg [-]."""
        sel = np.abs(self.alpha) <= 30 * DEG
        return float(np.max(self.cn[sel]))

    @cached_property
    def cl_max(self) -> float:
        """Maximum static lift within +-30 deg [-]."""
        sel = np.abs(self.alpha) <= 30 * DEG
        return float(np.max(self.cl[sel]))

    @cached_property
    def alpha_cl_max(self) -> float:
        """Angle of ``cl_max`` [rad] (static stall angle)."""
        sel = np.flatnonzero(np.abs(self.alpha) <= 30 * DEG)
        return float(self.alpha[sel][np.argmax(self.cl[sel])])

    # ------------------------------------------------------------------ derived: fits
    def fit_f_exponential(self, side: int = +1, max_offset_deg: float = 30.0) -> ExponentialFit:
        """Least-squares fit of Leishman & Crouse (1989) Eq. (21) to the static ``f`` curve.

        Parameters
        ----------
        side : {+1, -1}
            Fit above (+1) or below (-1) the zero-lift angle.
        max_offset_deg : float
            Points with ``0 < side (alpha - alpha0) <= max_offset_deg`` take part.

        Returns
        -------
        ExponentialFit
            ``alpha1`` is returned as an angle (not an offset), with the sign of ``side``; the angles are in radians
            (``alpha1``, ``s1``, ``s2``) and in degrees (``alpha1_deg``, ``s1_deg``, ``s2_deg``).
        """
        a0 = self.alpha0
        x = side * (self.alpha - a0)
        sel = (x > 0) & (x <= max_offset_deg * DEG)
        if np.count_nonzero(sel) < 4:
            raise PolarError(
                f"polar '{self.name}': too few points ({np.count_nonzero(sel)}) on the "
                f"{'positive' if side > 0 else 'negative'} side for the exponential f fit"
            )
        xs, fs = x[sel], self.f_st[sel]
        a1_guess = side * ((self.alpha1 if side > 0 else self.alpha2) - a0)
        a1_guess = min(max(a1_guess, 0.6 * DEG), 44.0 * DEG)
        a1, s1, s2, rms = _exponential_fit(xs, fs, a1_guess)
        return ExponentialFit(alpha1=float(a0 + side * a1), s1=float(s1), s2=float(s2), rms=rms)

    def fit_center_of_pressure(
        self, m: float = 2.0, max_offset_deg: float = 25.0, min_offset_deg: float = 2.0
    ) -> CenterOfPressureFit:
        """Linear least-squares fit of Leishman & Crouse (1989) Eq. (22).

        ``(C_M - C_M0)/C_N = K0 + K1 (1 - f) + K2 sin(pi f^m)`` with ``f = f_st``, over table points with
        ``min_offset_deg < |alpha - alpha0| <= max_offset_deg`` (small angles are left out because
        ``C_N`` -> 0 there).
        """
        d = np.abs(self.alpha - self.alpha0)
        sel = (d > min_offset_deg * DEG) & (d <= max_offset_deg * DEG) & (np.abs(self.cn) > 0.05)
        if np.count_nonzero(sel) < 4:
            raise PolarError(f"polar '{self.name}': too few points for the centre-of-pressure fit")
        f = self.f_st[sel]
        y = (self.cm[sel] - self.cm0) / self.cn[sel]
        design = np.column_stack([np.ones_like(f), 1.0 - f, np.sin(math.pi * f**m)])
        coef, *_ = np.linalg.lstsq(design, y, rcond=None)
        rms = float(np.sqrt(np.mean((design @ coef - y) ** 2)))
        return CenterOfPressureFit(k0=float(coef[0]), k1=float(coef[1]), k2=float(coef[2]), m=m, rms=rms)

    def center_of_pressure_table(self) -> tuple[np.ndarray, np.ndarray]:
        """Tabulated static centre of pressure against separation point (Doosttalab et al., App. 6, Eq. 33).

        Returns ``(f, x_cp)`` with ``x_cp = (C_M - C_M0)/C_N`` for the positive side of the polar, from
        2 deg above ``alpha0`` up to the angle where ``f_st`` reaches its minimum, sorted by ``f``
        (repeated ``f`` values averaged).  ``x_cp`` at ``f = 1`` is the attached-flow value.
        """
        a, f = self.alpha, self.f_st
        sel = (a > self.alpha0 + 2 * DEG) & (a <= 30 * DEG) & (np.abs(self.cn) > 0.05)
        idx = np.flatnonzero(sel)
        if idx.size < 3:
            raise PolarError(f"polar '{self.name}': too few points for the centre-of-pressure table")
        # keep points up to the first minimum of f
        jmin = idx[np.argmin(f[idx])]
        idx = idx[idx <= jmin]
        xs = (self.cm[idx] - self.cm0) / self.cn[idx]
        fs = f[idx]
        # means over repeated f (O(n log n)): groups in table order, as xs[fs == u].mean() would take them
        order = np.argsort(fs, kind="stable")
        sf, sx = fs[order], xs[order]
        starts = np.flatnonzero(np.r_[True, sf[1:] != sf[:-1]])
        counts = np.diff(np.r_[starts, sf.size])
        xcp = sx[starts].copy()  # a value of its own: its mean
        for g in np.flatnonzero(counts > 1):  # repeated f (few groups): numpy's mean, summed as before
            xcp[g] = sx[starts[g] : starts[g] + counts[g]].mean()
        return sf[starts], xcp

    # ------------------------------------------------------------------ transformations
    def extrapolate_360(self, cd90: float = 2.0, blend_deg: float = 10.0, step_deg: float = 2.5) -> Polar:
        """Return a full-circle polar: the table, extended to +-180 deg with flat-plate values.

        Beyond the table's ends the coefficients blend linearly, over ``blend_deg``, into the flat plate
        ``C_N = cd90 sin a`` (``C_L = C_N cos a``, ``C_D = C_N sin a + C_D0``) with the centre of
        pressure moving from the quarter chord at 0 deg to mid-chord at 90 deg and to 3/4 chord at
        180 deg (``C_M = -C_N (x_cp - 1/4)``).  A polar that already spans the circle is returned as is.
        """
        if self.is_360:
            return self
        a_tab = self.alpha

        def plate(a):
            a = np.asarray(a, dtype=float)
            cn = cd90 * np.sin(a)
            x = np.abs(a)
            xcp = 0.25 + 0.5 * x / math.pi  # 0.25 at 0, 0.5 at 90 deg, 0.75 at 180 deg
            cm = -cn * (xcp - 0.25)
            return cn * np.cos(a), cn * np.sin(a) + self.cd0, cm

        lo_new = np.arange(-180.0, self.alpha_deg[0] - 1e-9, step_deg) * DEG
        hi_new = np.arange(180.0, self.alpha_deg[-1] + 1e-9, -step_deg)[::-1] * DEG
        blend = blend_deg * DEG

        def extend(a_new, edge_index):
            cl_p, cd_p, cm_p = plate(a_new)
            dist = np.abs(a_new - a_tab[edge_index])
            wgt = np.clip(dist / blend, 0.0, 1.0)  # 0 at the table edge, 1 beyond the blend
            cl = (1 - wgt) * self.cl[edge_index] + wgt * cl_p
            cd = (1 - wgt) * self.cd[edge_index] + wgt * cd_p
            cm = (1 - wgt) * self.cm[edge_index] + wgt * cm_p
            return cl, cd, cm

        cl_lo, cd_lo, cm_lo = extend(lo_new, 0)
        cl_hi, cd_hi, cm_hi = extend(hi_new, -1)
        alpha = np.concatenate([lo_new, a_tab, hi_new]) / DEG
        out = Polar(
            alpha,
            np.concatenate([cl_lo, self.cl, cl_hi]),
            np.concatenate([cd_lo, self.cd, cd_hi]),
            np.concatenate([cm_lo, self.cm, cm_hi]),
            re=self.re,
            mach=self.mach,
            name=self.name,
            source=f"{self.source} (extrapolated to +-180 deg, flat plate cd90={cd90})",
            attached_range_deg=self._attached_range_deg,
        )
        out.has_cm = self.has_cm
        return out

    def summary(self) -> dict:
        """The derived quantities as a plain dictionary (degrees where the key says so)."""
        lo, hi = self.attached_range
        out = {
            "name": self.name,
            "mach": self.mach,
            "re": self.re,
            "cd0": self.cd0,
            "alpha0_deg": self.alpha0 / DEG,
            "cn_alpha_per_rad": self.cn_alpha,
            "cl_alpha_per_rad": self.cl_alpha,
            "cm0": self.cm0,
            "alpha_lower_deg": lo / DEG,
            "alpha_upper_deg": hi / DEG,
        }
        for key, fn in (
            ("alpha1_deg", lambda: self.alpha1 / DEG),
            ("cn1", lambda: self.cn1),
            ("alpha2_deg", lambda: self.alpha2 / DEG),
            ("cn2", lambda: self.cn2),
        ):
            try:
                out[key] = fn()
            except PolarError:
                out[key] = None
        return out


class PolarFamily:
    """Static polars of one airfoil at several Mach numbers, interpolated linearly in Mach.

    The models look up a family through 2-D tables ``[n_mach, n_alpha]`` on a common angle grid (the union of
    the polars' grids; each polar is resampled onto it by linear interpolation) and through per-Mach arrays of
    their polar-derived parameters (:meth:`dynstall.models.base.Model.schedule`).  Outside the Mach range the
    end polars are used (held, not extrapolated).  A single :class:`Polar` behaves as a family of one.

    Parameters
    ----------
    polars : list of Polar
        At least one polar.
    machs : list of float, optional
        Mach number of each polar (default: each polar's ``mach``); must be distinct.
    name : str
    """

    def __init__(self, polars, machs=None, name: str = ""):
        polars = list(polars)
        if not polars:
            raise PolarError("a polar family needs at least one polar")
        if machs is None:
            machs = [p.mach for p in polars]
            if any(m is None for m in machs):
                raise PolarError("every polar of a family needs a Mach number (give machs=... or polar.mach)")
        machs = [float(m) for m in machs]
        if len(machs) != len(polars):
            raise PolarError(f"{len(polars)} polars but {len(machs)} Mach numbers")
        order = np.argsort(machs)
        machs = [machs[i] for i in order]
        if np.any(np.diff(machs) <= 0):
            raise PolarError(f"Mach numbers of a polar family must be distinct, got {machs}")
        for m in machs:
            if not 0.0 <= m < 1.0:
                raise PolarError(f"Mach numbers of a polar family must be in [0, 1), got {m}")
        self.polars = [polars[i] for i in order]
        self.machs = np.array(machs)
        self.name = name or self.polars[0].name

    @classmethod
    def of(cls, polar) -> PolarFamily:
        """``polar`` itself if it is a family, else a family of one (Mach 0 if the polar has none)."""
        if isinstance(polar, PolarFamily):
            return polar
        return cls([polar], [polar.mach if polar.mach is not None else 0.0])

    def __len__(self) -> int:
        return len(self.polars)

    @property
    def has_cm(self) -> bool:
        """True when every polar of the family has a ``cm`` column."""
        return all(getattr(p, "has_cm", True) for p in self.polars)

    def __repr__(self) -> str:
        return f"PolarFamily(name={self.name!r}, machs={self.machs.tolist()})"

    def nearest(self, mach: float | None) -> Polar:
        """The polar whose Mach number is closest to ``mach`` (the first one when ``mach`` is None)."""
        if mach is None:
            return self.polars[0]
        return self.polars[int(np.argmin(np.abs(self.machs - mach)))]

    @cached_property
    def alpha_grid(self) -> np.ndarray:
        """Common angle grid [rad]: the union of the polars' grids."""
        grid = np.unique(np.concatenate([p.alpha for p in self.polars]))
        grid.setflags(write=False)
        return grid

    def table(self, values) -> np.ndarray:
        """A 2-D table ``[n_mach, n_alpha]`` on :attr:`alpha_grid`.

        ``values`` is a column name (``"cl"``, ``"cn"``, ...) or a callable ``polar -> array on polar.alpha``.
        """
        rows = []
        for p in self.polars:
            v = getattr(p, values) if isinstance(values, str) else values(p)
            rows.append(np.interp(self.alpha_grid, p.alpha, v))
        out = np.ascontiguousarray(np.array(rows))
        out.setflags(write=False)
        return out

    def interp(self, column: str, alpha, mach: float) -> np.ndarray:
        """A column interpolated in angle and then linearly in Mach (held outside the Mach range)."""
        vals = np.array([p.interp(column, alpha) for p in self.polars])
        if len(self.polars) == 1:
            return vals[0]
        m = float(np.clip(mach, self.machs[0], self.machs[-1]))
        j = int(np.clip(np.searchsorted(self.machs, m) - 1, 0, len(self.machs) - 2))
        w = (m - self.machs[j]) / (self.machs[j + 1] - self.machs[j])
        return (1.0 - w) * vals[j] + w * vals[j + 1]


class FlapFamily(PolarFamily):
    """Static polars of one airfoil at several trailing-edge flap deflections, interpolated linearly in the flap angle.

    The data of a flapped section for :class:`dynstall.models.ateflap.ATEFlap` (Bergami & Gaunaa, Risø-R-1792, 2012:
    the model takes its steady flap effect from polars over the flap angle).  The tables are built as for a
    :class:`PolarFamily` (2-D ``[n_flap, n_alpha]`` on the union of the angle grids), with the flap angle in place
    of the Mach number.  Nothing is extrapolated: a flap angle outside ``[flaps[0], flaps[-1]]`` is refused by the
    model before it runs (:meth:`check_flap`).

    Parameters
    ----------
    polars : list of Polar
        At least one polar (one polar: the section at that flap angle only).
    flaps_deg : list of float
        Flap deflection of each polar [deg], positive trailing edge down; distinct.
    name : str

    Notes
    -----
    :meth:`from_openfast` reads an AeroDyn airfoil file with one table per flap angle, the angle given by each
    table's ``UserProp`` (OpenFAST's AirfoilInfo: ``UserProp`` is a user property that AeroDyn interpolates between
    tables with ``AFTabMod = 3``, which trailing-edge-flap studies set to the flap angle).
    """

    def __init__(self, polars, flaps_deg, name: str = ""):
        polars = list(polars)
        if not polars:
            raise PolarError("a flap family needs at least one polar")
        flaps = [float(b) for b in flaps_deg]
        if len(flaps) != len(polars):
            raise PolarError(f"{len(polars)} polars but {len(flaps)} flap angles")
        for b in flaps:
            if not (math.isfinite(b) and abs(b) < 90.0):
                raise PolarError(f"flap angles must be finite and within +-90 deg, got {b:g} deg")
        order = np.argsort(flaps)
        flaps = [flaps[i] for i in order]
        if np.any(np.diff(flaps) <= 0):
            raise PolarError(f"flap angles of a flap family must be distinct, got {flaps} deg")
        self.polars = [polars[i] for i in order]
        #: flap angle of each polar [rad], increasing
        self.flaps = np.radians(np.array(flaps))
        self.flaps.setflags(write=False)
        self.name = name or self.polars[0].name

    @classmethod
    def of(cls, polar) -> FlapFamily:
        """``polar`` itself if it is a flap family; a single :class:`Polar` is the section at zero flap angle."""
        if isinstance(polar, FlapFamily):
            return polar
        if isinstance(polar, PolarFamily):
            if len(polar) > 1:
                raise PolarError(
                    f"expected polars over the flap angle (a FlapFamily), got a polar family over Mach "
                    f"({len(polar)} polars): the flap model schedules its data on the flap angle only"
                )
            polar = polar.polars[0]
        return cls([polar], [0.0])

    @classmethod
    def from_openfast(cls, path: str | Path, name: str = "") -> FlapFamily:
        """The tables of an AeroDyn (AirfoilInfo) file, each at the flap angle [deg] of its ``UserProp`` value."""
        af = _read_airfoil_file(path)
        props = [t.user_prop for t in af.tables]
        if len(set(props)) != len(props):
            raise PolarError(
                f"{path}: the tables' UserProp values {props} repeat; a flap family needs one table per flap angle "
                "(UserProp = flap angle in deg)"
            )
        return cls(af.polars, props, name=name or Path(path).stem)

    @property
    def flaps_deg(self) -> np.ndarray:
        """Flap angles [deg]."""
        return np.degrees(self.flaps)

    def __repr__(self) -> str:
        return f"FlapFamily(name={self.name!r}, flaps_deg={self.flaps_deg.round(6).tolist()})"

    def nearest(self, mach: float | None = None) -> Polar:
        """The polar nearest zero flap angle (the reference polar; ``mach`` is not used)."""
        return self.polars[int(np.argmin(np.abs(self.flaps)))]

    def interp(self, column: str, alpha, flap: float) -> np.ndarray:
        """A column interpolated in angle of attack and then linearly in the flap angle ``flap`` [rad].

        Raises
        ------
        PolarError
            For a flap angle outside the tabulated range.
        """
        self.check_flap(np.atleast_1d(flap))
        vals = np.array([p.interp(column, alpha) for p in self.polars])
        if len(self.polars) == 1:
            return vals[0]
        j = int(np.clip(np.searchsorted(self.flaps, flap) - 1, 0, len(self.flaps) - 2))
        w = (flap - self.flaps[j]) / (self.flaps[j + 1] - self.flaps[j])
        return (1.0 - w) * vals[j] + w * vals[j + 1]

    def check_flap(self, flap, what: str = "the flap angle") -> None:
        """Raise :class:`PolarError` (one line, naming the value) when ``flap`` [rad] leaves the tabulated range."""
        b = np.asarray(flap, dtype=float)
        if b.size == 0:
            return
        bad = np.flatnonzero(~np.isfinite(b))
        if bad.size:
            raise PolarError(f"{what} is not finite ({b[bad[0]]}) at sample {int(bad[0])}")
        lo, hi = float(self.flaps[0]), float(self.flaps[-1])
        tol = 1e-9
        out = np.flatnonzero((b < lo - tol) | (b > hi + tol))
        if out.size:
            i = int(out[np.argmax(np.abs(b[out]))])
            have = (
                f"{math.degrees(lo):.4g} deg only"
                if lo == hi
                else f"{math.degrees(lo):.4g}..{math.degrees(hi):.4g} deg"
            )
            raise PolarError(
                f"{what} reaches {math.degrees(b[i]):.4g} deg (sample {i}) but the flap polars of "
                f"'{self.name}' cover {have}; flap data are not extrapolated (add polars at larger flap angles)"
            )


# ---------------------------------------------------------------------------------------------- from files
# The readers of dynstall.io parse their formats into numbers (the private dynstall.io._*_format modules, which
# never import this one); the polars are built here, so that the Polar.from_* constructors and the public readers
# of dynstall.io (which call them) share one definition.
def _polar_from_columns(columns) -> Polar:
    """The :class:`Polar` of a table's parsed columns (a ``dynstall.io._records.PolarColumns``), a
    :class:`PolarError` prefixed with ``columns.where``."""
    c = columns
    try:
        return Polar(
            c.alpha_deg, c.cl, c.cd, c.cm, mach=c.mach, re=c.re, name=c.name, source=c.source, angle_unit=c.angle_unit
        )
    except PolarError as exc:
        if c.where is None:
            raise
        raise PolarError(f"{c.where}: {exc}") from None


def _read_airfoil_file(path: str | Path):
    """An OpenFAST AirfoilInfo file with the :class:`Polar` of each table
    (:func:`dynstall.io.openfast.read_airfoil_file`)."""
    from .io._openfast_format import parse_airfoil_file

    return parse_airfoil_file(path, _polar_from_columns)


def _c81_polar(tables, mach: float, alpha_deg=None) -> Polar:
    """The polar of C81 tables at ``mach`` (:meth:`dynstall.io.c81.C81Airfoil.polar`)."""
    from .io._c81_format import block_angles
    from .io._records import PolarColumns

    if alpha_deg is None:
        alpha_deg = block_angles(tables)
    m = float(mach)
    columns = PolarColumns(
        alpha_deg,
        tables.cl.at(alpha_deg, m),
        tables.cd.at(alpha_deg, m),
        tables.cm.at(alpha_deg, m),
        mach=m,
        name=f"{tables.name} M{m:.3g}",
        source=tables.source,
        where=f"C81 table '{tables.name}' ({tables.source}) at Mach {m:g}",
    )
    return _polar_from_columns(columns)


def _c81_family(tables, machs=None, max_mach: float = 0.99, on_invalid: str = "warn") -> PolarFamily:
    """The polar family of C81 tables, one polar per Mach number (:meth:`dynstall.io.c81.C81Airfoil.to_family`)."""
    if on_invalid not in ("warn", "raise"):
        raise ValueError(f"on_invalid must be 'warn' or 'raise', got {on_invalid!r}")
    explicit = machs is not None
    if machs is None:
        machs = [float(m) for m in tables.cl.mach if m <= max_mach]
        if not machs:
            raise PolarError(
                f"C81 table '{tables.name}': no lift-block Mach number <= {max_mach:g} "
                f"(Mach numbers {tables.cl.mach.tolist()})"
            )
    polars, kept = [], []
    for m in machs:
        try:
            polars.append(_c81_polar(tables, m))
            kept.append(float(m))
        except PolarError as exc:
            if explicit or on_invalid == "raise":
                raise
            # stacklevel 3: the caller of C81Airfoil.to_family (or of Polar.from_file)
            warnings.warn(f"left out of the polar family: {exc}", DynstallWarning, stacklevel=3)
    if not polars:
        raise PolarError(f"C81 table '{tables.name}': no Mach number gives a usable polar")
    return PolarFamily(polars, machs=kept, name=tables.name)
