"""OpenFAST AirfoilInfo (``.dat``) polar files, with their unsteady-aerodynamics (UA) coefficients.

Format (AirfoilInfo v1.01, OpenFAST v5.0.0 ``AirfoilInfo.f90``): ``!`` comment lines; ``value  Keyword  ! text``
lines: ``InterpOrd``, ``RelThickness`` (optional), ``NonDimArea``, ``NumCoords`` (+ coordinates),
``BL_file``, ``NumTabs``; then per table ``Re`` (millions), ``UserProp`` (or ``Ctrl``), ``InclUAdata``,
the UA block (any line may be missing or ``DEFAULT``), ``NumAlf`` and the rows
``alpha[deg] Cl Cd [Cm] [Cpmin]``.
"""

from __future__ import annotations

import math
from pathlib import Path

from . import _openfast_format
from ._openfast_format import AirfoilFile, AirfoilTable, looks_like_openfast

__all__ = [
    "UA_KEYS",
    "AirfoilFile",
    "AirfoilTable",
    "looks_like_openfast",
    "read_airfoil_file",
    "ua_value_rad",
    "write_airfoil_file",
]

#: UA coefficient names of the AirfoilInfo format, in file order (angles in degrees in the file).
UA_KEYS = _openfast_format.UA_KEYS


def read_airfoil_file(path: str | Path) -> AirfoilFile:
    """Read an OpenFAST AirfoilInfo file.

    Raises
    ------
    FileFormatError
        With the file and line number when a keyword is missing, a value is not numeric or the table
        is short or malformed.
    """
    from ..polar import _read_airfoil_file

    return _read_airfoil_file(path)


def write_airfoil_file(
    path: str | Path, polar, ua: dict[str, float | None] | None = None, rel_thickness: float | None = None
) -> Path:
    """Write one polar as an AirfoilInfo v1.01 file (``DEFAULT`` for UA coefficients not given)."""
    p = Path(path)
    ua = ua or {}
    out = [
        "! ------------ AirfoilInfo v1.01.x Input File (written by dynstall) ------------",
        f"! {polar.name}  source: {polar.source}",
        '"DEFAULT"     InterpOrd         ! Interpolation order',
    ]
    if rel_thickness is not None:
        out.append(f"{rel_thickness:<13g} RelThickness      ! thickness to chord ratio")
    out += [
        "1             NonDimArea        ! non-dimensional area",
        "0             NumCoords         ! number of coordinates",
        '"unused"      BL_file           ! boundary-layer file',
        "1             NumTabs           ! number of tables",
        f"{(polar.re or 0.0) / 1e6:<13g} Re                ! Reynolds number in millions",
        "0             UserProp          ! user property",
        "True          InclUAdata        ! UA coefficients follow",
    ]
    for key in UA_KEYS:
        if key in ("C_lalpha", "UACutout_delta", "alphaUpper", "alphaLower") and key not in ua:
            continue
        value = ua.get(key)
        txt = '"DEFAULT"' if value is None else f"{value:.10g}"
        out.append(f"{txt:<13} {key}")
    out.append(f"{polar.alpha.size:<13d} NumAlf            ! number of rows")
    out.append("!    Alpha      Cl      Cd        Cm")
    for a, cl, cd, cm in zip(polar.alpha_deg, polar.cl, polar.cd, polar.cm, strict=True):
        out.append(f"{a:12.6f} {cl:12.6f} {cd:12.6f} {cm:12.6f}")
    p.write_text("\n".join(out) + "\n")
    return p


def ua_value_rad(ua: dict[str, float | None], key: str) -> float | None:
    """A UA coefficient converted to SI/radians (angles are degrees in the file)."""
    value = ua.get(key)
    if value is None:
        return None
    if key in ("alpha0", "alpha1", "alpha2", "UACutout", "UACutout_delta", "alphaUpper", "alphaLower"):
        return value * math.pi / 180.0
    return value
