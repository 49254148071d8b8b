"""Parsing of OpenFAST AirfoilInfo (``.dat``) files (the format described in :mod:`dynstall.io.openfast`).

The records of a file (:class:`AirfoilFile`, :class:`AirfoilTable`, the UA coefficient names) and the reader,
which leaves the building of each table's :class:`~dynstall.polar.Polar` to :mod:`dynstall.polar`.  The public
names are in :mod:`dynstall.io.openfast`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import FileFormatError
from ._records import PolarColumns, is_number, shown_as

# UA coefficient names of the AirfoilInfo format, in file order (documented in dynstall.io.openfast)
UA_KEYS = (
    "alpha0",
    "alpha1",
    "alpha2",
    "eta_e",
    "C_nalpha",
    "C_lalpha",
    "T_f0",
    "T_V0",
    "T_p",
    "T_VL",
    "b1",
    "b2",
    "b5",
    "A1",
    "A2",
    "A5",
    "S1",
    "S2",
    "S3",
    "S4",
    "Cn1",
    "Cn2",
    "St_sh",
    "Cd0",
    "Cm0",
    "k0",
    "k1",
    "k2",
    "k3",
    "k1_hat",
    "x_cp_bar",
    "UACutout",
    "UACutout_delta",
    "filtCutOff",
    "alphaUpper",
    "alphaLower",
)
_UA_LOWER = {k.lower(): k for k in UA_KEYS}


@shown_as("dynstall.io.openfast")
@dataclass
class AirfoilTable:
    """One table of an AirfoilInfo file.

    Attributes
    ----------
    re : float
        Reynolds number [-] (the file gives millions).
    user_prop : float
        ``UserProp`` (``Ctrl``) value.
    include_ua : bool
        The table's ``InclUAdata`` flag.
    ua : dict
        UA coefficients by their AirfoilInfo name; ``None`` means ``DEFAULT`` (compute it).
        Values are as in the file (angles in degrees).
    polar : Polar
        The static coefficients.
    """

    re: float
    user_prop: float
    include_ua: bool
    ua: dict[str, float | None]
    polar: object


@shown_as("dynstall.io.openfast")
@dataclass
class AirfoilFile:
    """Contents of an AirfoilInfo file."""

    path: Path
    interp_order: int = 1
    rel_thickness: float | None = None
    non_dim_area: float | None = None
    tables: list[AirfoilTable] = field(default_factory=list)

    @property
    def polars(self) -> list:
        """The static polars of the tables, in file order."""
        return [t.polar for t in self.tables]


@shown_as("dynstall.io.openfast")
def looks_like_openfast(text: str) -> bool:
    """True when ``text`` (the start of a file) has AirfoilInfo keywords."""
    low = text.lower()
    return "numalf" in low and ("numtabs" in low or "inclua" in low)


class _Lines:
    """Iterator over the meaningful lines of the file, with their numbers."""

    def __init__(self, path: Path):
        self.path = path
        self.items: list[tuple[int, str]] = []
        for i, raw in enumerate(path.read_text(encoding="utf-8-sig", errors="replace").splitlines(), start=1):
            s = raw.strip()
            if not s or s.startswith("!") or s.startswith("#"):
                continue
            self.items.append((i, s))
        self.pos = 0

    def peek(self) -> tuple[int, str] | None:
        return self.items[self.pos] if self.pos < len(self.items) else None

    def next(self, what: str) -> tuple[int, str]:
        if self.pos >= len(self.items):
            last = self.items[-1][0] if self.items else 0
            raise FileFormatError(f"file ends early: expected {what}", path=self.path, line=last)
        item = self.items[self.pos]
        self.pos += 1
        return item


def _value_label(line: str) -> tuple[str, str]:
    parts = line.split("!")[0].split()
    if len(parts) < 2:
        return (parts[0] if parts else ""), ""
    return parts[0], parts[1]


def _number(text: str, what: str, path: Path, lineno: int) -> float:
    try:
        return float(text.strip('"').strip("'"))
    except ValueError:
        raise FileFormatError(f"{what}: expected a number, got '{text}'", path=path, line=lineno) from None


def _count(text: str, what: str, path: Path, lineno: int, minimum: int) -> int:
    """A count of the file (``NumAlf``, ``NumTabs``, ...): a whole number >= ``minimum``, else an error naming it."""
    v = _number(text, what, path, lineno)
    if not math.isfinite(v) or v != int(v) or v < minimum:
        raise FileFormatError(f"{what} must be a whole number >= {minimum}, got '{text}'", path=path, line=lineno)
    return int(v)


def _keyword(lines: _Lines, key: str, required: bool = True) -> tuple[str, int] | None:
    """Read the next line if its label is ``key`` (case-insensitive)."""
    item = lines.peek()
    if item is None:
        if required:
            lines.next(f"the '{key}' line")
        return None
    lineno, text = item
    value, label = _value_label(text)
    if label.lower() == key.lower():
        lines.pos += 1
        return value, lineno
    if required:
        raise FileFormatError(f"expected the '{key}' line, got '{text[:60]}'", path=lines.path, line=lineno)
    return None


def parse_airfoil_file(path: str | Path, build: Callable[[PolarColumns], object]) -> AirfoilFile:
    """Read an OpenFAST AirfoilInfo file, each table's ``polar`` made by ``build`` from its parsed columns.

    ``build`` is called as each table is read (an error in its polar is reported before anything after it is
    read); :mod:`dynstall.polar` passes the function that builds a :class:`~dynstall.polar.Polar`.
    """
    p = Path(path)
    if not p.is_file():
        raise FileFormatError(f"OpenFAST airfoil file not found (looked for '{p}')")
    lines = _Lines(p)
    out = AirfoilFile(path=p)
    v = _keyword(lines, "InterpOrd")
    out.interp_order = 1 if v[0].strip('"').lower() == "default" else _count(v[0], "InterpOrd", p, v[1], 1)
    v = _keyword(lines, "RelThickness", required=False)
    if v is not None:
        out.rel_thickness = 0.2 if v[0].strip('"').lower() == "default" else _number(v[0], "RelThickness", p, v[1])
    v = _keyword(lines, "NonDimArea")
    out.non_dim_area = _number(v[0], "NonDimArea", p, v[1])
    v = _keyword(lines, "NumCoords")
    ncoords = _count(v[0], "NumCoords", p, v[1], 0)
    if ncoords > 0 and lines.peek() is not None:
        # Coordinates are either listed here or given by file name; skip numeric coordinate rows.
        first = lines.peek()[1].split()
        if len(first) >= 2 and all(is_number(x) for x in first[:2]):
            for _ in range(ncoords):
                lines.next("an airfoil coordinate row")
    _keyword(lines, "BL_file", required=False)
    v = _keyword(lines, "NumTabs")
    ntabs = _count(v[0], "NumTabs", p, v[1], 1)
    for itab in range(ntabs):
        v = _keyword(lines, "Re")
        re = _number(v[0], "Re", p, v[1]) * 1e6
        v = _keyword(lines, "UserProp", required=False) or _keyword(lines, "Ctrl", required=False)
        user_prop = 0.0 if v is None else _number(v[0], "UserProp", p, v[1])
        v = _keyword(lines, "InclUAdata", required=False)
        include_ua = v is not None and v[0].strip('"').lower() in ("true", "t", "1")
        ua: dict[str, float | None] = {}
        while True:
            item = lines.peek()
            if item is None:
                break
            value, label = _value_label(item[1])
            if label.lower() == "numalf":
                break
            key = _UA_LOWER.get(label.lower())
            if key is None:
                raise FileFormatError(
                    f"unknown line '{item[1][:60]}' in the UA block of table {itab + 1}; "
                    f"expected a UA coefficient or 'NumAlf'",
                    path=p,
                    line=item[0],
                )
            lines.pos += 1
            if value.strip('"').lower() == "default":
                ua[key] = None
            else:
                ua[key] = _number(value, key, p, item[0])
        v = _keyword(lines, "NumAlf")
        nalf = _count(v[0], "NumAlf", p, v[1], 2)
        rows = []
        ncol = None
        for _ in range(nalf):
            lineno, text = lines.next(f"{nalf} table rows after NumAlf (line {v[1]})")
            fields = text.split("!")[0].split()
            try:
                vals = [float(x) for x in fields]
            except ValueError:
                raise FileFormatError(f"non-numeric table row '{text[:60]}'", path=p, line=lineno) from None
            if len(vals) < 3:
                raise FileFormatError(
                    f"table row has {len(vals)} columns; expected alpha, Cl, Cd[, Cm]", path=p, line=lineno
                )
            if ncol is None:
                ncol = len(vals)
            elif len(vals) != ncol:
                raise FileFormatError(
                    f"table row has {len(vals)} columns, earlier rows have {ncol}", path=p, line=lineno
                )
            rows.append((lineno, vals))
        data = np.array([r[1] for r in rows])
        alpha = data[:, 0]
        d = np.diff(alpha)
        if np.any(d <= 0):
            i = int(np.flatnonzero(d <= 0)[0])
            raise FileFormatError(
                f"angles of attack must be strictly increasing: {alpha[i]:g} then {alpha[i + 1]:g}",
                path=p,
                line=rows[i + 1][0],
            )
        cm = data[:, 3] if data.shape[1] >= 4 else None
        columns = PolarColumns(
            alpha,
            data[:, 1],
            data[:, 2],
            cm,
            re=re,
            name=f"{p.stem}" + (f"[{itab}]" if ntabs > 1 else ""),
            source=str(p),
            where=f"{p} (table {itab + 1})",
        )
        out.tables.append(AirfoilTable(re=re, user_prop=user_prop, include_ua=include_ua, ua=ua, polar=build(columns)))
    return out
