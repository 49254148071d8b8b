"""C81 airfoil tables: lift, drag and moment coefficients against angle of attack at several Mach numbers.

The C81 layout (the rotorcraft industry's table format, read by CAMRAD, RCAS, MBDyn, DUST, ...):

* line 1: the airfoil name in columns 1-30, then six counts ``ML NL MD ND MM NM`` (Fortran ``A30, 6I2``):
  number of Mach numbers and of angles of attack of the lift, drag and moment blocks;
* each block: the Mach numbers (``7X, 9F7.0``: seven blank columns, then up to nine 7-column fields; more
  Mach numbers continue on further lines of the same ``7X, 9F7.0`` form), then one row per angle of attack
  (``10F7.0``: the angle [deg] and up to nine coefficients; further coefficients on ``7X, 9F7.0``
  continuation lines).

Real files stretch that layout, and this reader accepts what they do:

* more than 99 points per axis: the counts no longer fit ``I2``.  The header is read as six ``I2`` fields,
  as six whitespace-separated integers, as six ``I3`` fields or as six concatenated 2- or 3-digit
  numbers (what a Fortran ``I0.2`` writer produces); the first reading under which the whole file parses
  consistently (every block complete, angles and Mach numbers increasing, nothing left over) is used.
  There is no cap on the number of points.
* values that run together (``-1.161-1.161``) are split on the 7-column grid; rows whose columns drift off
  that grid (hand-edited files) are read as whitespace-separated numbers;
* rows with all their Mach columns on one long line instead of continuation lines.

The writer produces the strict layout (``A30, 6I2``; ``6I3`` counts when a block has more than 99 points,
which this reader and whitespace-splitting readers accept), 7-column fields with as many digits as fit.

Conversions: :meth:`C81Airfoil.to_family` gives a :class:`dynstall.polar.PolarFamily` (one
:class:`~dynstall.polar.Polar` per Mach number, which every model takes), :meth:`C81Airfoil.from_family`
the reverse; long-form CSV (``mach, alpha_deg, cl, cd, cm``) and OpenFAST AirfoilInfo files (one file per
Mach number) in both directions.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import FileFormatError
from . import _c81_format
from ._c81_format import C81Block, block_angles, looks_like_c81, parse_c81

__all__ = [
    "BLOCKS",
    "FIELD",
    "PER_LINE",
    "C81Airfoil",
    "C81Block",
    "looks_like_c81",
    "read_c81",
    "read_c81_family",
    "write_c81",
]

#: Width of a C81 field (``F7.0``).
FIELD = _c81_format.FIELD
#: Values per C81 line after the first field.
PER_LINE = 9
BLOCKS = ("cl", "cd", "cm")


@dataclass(frozen=True)
class C81Airfoil:
    """The three tables of a C81 file (lift, drag, quarter-chord moment nose-up positive).

    Attributes
    ----------
    name : str
        Airfoil name (at most 30 characters are written).
    cl, cd, cm : C81Block
    source : str
        Where the table came from (file path, citation).
    """

    name: str
    cl: C81Block
    cd: C81Block
    cm: C81Block
    source: str = ""

    # ------------------------------------------------------------------ conversions
    @property
    def machs(self) -> np.ndarray:
        """Union of the Mach numbers of the three blocks."""
        return np.unique(np.concatenate([self.cl.mach, self.cd.mach, self.cm.mach]))

    def polar(self, mach: float, alpha_deg=None):
        """The static :class:`~dynstall.polar.Polar` at ``mach``, on ``alpha_deg`` (default: union of the blocks'
        angles), each coefficient interpolated linearly in angle and Mach (held beyond the table)."""
        from ..polar import _c81_polar

        return _c81_polar(self, mach, alpha_deg)

    def to_family(self, machs=None, max_mach: float = 0.99, on_invalid: str = "warn"):
        """A :class:`~dynstall.polar.PolarFamily`: one polar per Mach number.

        Parameters
        ----------
        machs : sequence of float, optional
            Mach numbers of the members (default: those of the lift block up to ``max_mach``).
        max_mach : float
            Lift-block Mach numbers above this are left out by default (a polar needs M < 1; the models hold
            the highest member beyond it).
        on_invalid : {"warn", "raise"}
            What to do with a Mach number whose polar fails the :class:`~dynstall.polar.Polar` checks (typically
            a transonic column without a linear range): leave it out with a :class:`~dynstall.errors.DynstallWarning`
            naming it and the reason, or raise the :class:`~dynstall.errors.PolarError`.  Explicit ``machs``
            always raise.
        """
        from ..polar import _c81_family

        return _c81_family(self, machs, max_mach, on_invalid)

    @classmethod
    def from_family(cls, family, name: str | None = None) -> C81Airfoil:
        """The C81 tables of a polar family (or of a single polar with a Mach number, else Mach 0)."""
        from ..polar import PolarFamily

        fam = PolarFamily.of(family)
        alpha = np.asarray(fam.alpha_grid) * 180.0 / math.pi
        machs = np.asarray(fam.machs, dtype=float)
        blocks = {c: C81Block(machs, alpha, fam.table(c).T) for c in BLOCKS}
        src = "; ".join(sorted({p.source for p in fam.polars if p.source}))
        return cls(name=name or fam.name, source=src, **blocks)

    def to_long_csv(self, path: str | Path) -> Path:
        """Write the long form ``mach, alpha_deg, cl, cd, cm`` (lift-block Machs, union of the angles)."""
        p = Path(path)
        alpha = block_angles(self)
        lines = [f"# name = {self.name.replace(',', ' ')}", f"# source: {self.source}", "mach,alpha_deg,cl,cd,cm"]
        for m in self.cl.mach:
            cl, cd, cm = (getattr(self, c).at(alpha, m) for c in BLOCKS)
            for j, a in enumerate(alpha):
                lines.append(f"{m:.6g},{a:.6g},{cl[j]:.8g},{cd[j]:.8g},{cm[j]:.8g}")
        p.write_text("\n".join(lines) + "\n")
        return p

    @classmethod
    def from_long_csv(cls, path: str | Path, name: str | None = None) -> C81Airfoil:
        """Read a long-form CSV (``mach, alpha_deg, cl, cd[, cm]``; ``#`` comments); a missing cm is zero.

        Every Mach number must have the same angles (the rectangular grid of a C81 table).
        """
        from .csv import read_table

        p = Path(path)
        cols, meta, lines = read_table(p, required=("mach", "cl", "cd"))
        akey = next((k for k in ("alpha_deg", "alpha", "aoa") if k in cols), None)
        if akey is None:
            raise FileFormatError(f"no angle column (alpha_deg); found {list(cols)}", path=p)
        machs = np.unique(cols["mach"])
        grid = None
        tables = {c: [] for c in BLOCKS}
        for m in machs:
            sel = cols["mach"] == m
            a = cols[akey][sel]
            if grid is None:
                grid = a
            elif a.shape != grid.shape or np.any(a != grid):
                first = lines[int(np.flatnonzero(sel)[0])]
                raise FileFormatError(
                    f"Mach {m:g} has angles {a.tolist()[:6]}... but Mach {machs[0]:g} has {grid.tolist()[:6]}...; "
                    "a C81 table needs the same angles at every Mach number",
                    path=p,
                    line=first,
                )
            if np.any(np.diff(a) <= 0):
                i = int(np.flatnonzero(np.diff(a) <= 0)[0])
                raise FileFormatError(
                    f"angles at Mach {m:g} must be strictly increasing: {a[i]:g} then {a[i + 1]:g}",
                    path=p,
                    line=lines[int(np.flatnonzero(sel)[i + 1])],
                )
            for c in BLOCKS:
                tables[c].append(cols[c][sel] if c in cols else np.zeros(a.size))
        blocks = {c: C81Block(machs, grid, np.array(tables[c]).T) for c in BLOCKS}
        return cls(name=name or meta.get("name", p.stem), source=str(p), **blocks)

    def to_openfast(self, directory: str | Path, stem: str | None = None) -> list[Path]:
        """Write one OpenFAST AirfoilInfo file per lift-block Mach number (``STEM_M0.300.dat``).

        AirfoilInfo tables carry no Mach number; it is written in the file name and the header comment.
        Members with M >= 1 are written too (OpenFAST does not check), but :meth:`to_family` leaves them out.
        """
        from .openfast import write_airfoil_file

        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        stem = stem or "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in self.name.strip()) or "airfoil"
        out = []
        for m in self.cl.mach:
            pol = _LoosePolar(self, float(m))
            out.append(write_airfoil_file(d / f"{stem}_M{m:.3f}.dat", pol))
        return out

    @classmethod
    def from_openfast(cls, files, machs, name: str | None = None) -> C81Airfoil:
        """Tables from OpenFAST AirfoilInfo files, one per Mach number (first table of each file)."""
        from ..polar import PolarFamily
        from .openfast import read_airfoil_file

        files = list(files)
        machs = [float(m) for m in machs]
        if len(files) != len(machs):
            raise FileFormatError(f"{len(files)} OpenFAST files but {len(machs)} Mach numbers; give one Mach per file")
        polars = [read_airfoil_file(f).polars[0] for f in files]
        return cls.from_family(PolarFamily(polars, machs=machs), name=name or Path(files[0]).stem)


class _LoosePolar:
    """Duck-typed polar for the OpenFAST writer (no attached-range checks, any Mach)."""

    def __init__(self, table: C81Airfoil, mach: float):
        a = block_angles(table)
        self.alpha_deg = a
        self.alpha = a * math.pi / 180.0
        self.cl, self.cd, self.cm = (getattr(table, c).at(a, mach) for c in BLOCKS)
        self.name = f"{table.name} M{mach:.3f}"
        self.source = f"{table.source} (C81, Mach {mach:g})"
        self.re = None


# ---------------------------------------------------------------------------------------------- reading
def read_c81(path: str | Path) -> C81Airfoil:
    """Read a C81 airfoil table file.

    Raises
    ------
    FileFormatError
        Naming the file and line when the header, a block or a row cannot be read (the message of the standard
        ``A30, 6I2`` reading when no reading of the header fits the file).
    """
    return parse_c81(path, record=C81Airfoil)


def read_c81_family(path: str | Path, **kwargs):
    """Read a C81 file into a :class:`~dynstall.polar.PolarFamily` (see :meth:`C81Airfoil.to_family`)."""
    return read_c81(path).to_family(**kwargs)


# ---------------------------------------------------------------------------------------------- writing
def _fmt(v: float) -> str:
    """``v`` in a 7-column field with as many decimals as fit.

    A leading blank is kept when it costs no digit (so that whitespace-splitting readers work); otherwise the
    value fills the field, as in real files (``-1.5745-1.0001`` is read on the 7-column grid).
    """
    cands = []
    for prec in range(5, -1, -1):
        s = f"{v:.{prec}f}"
        if s.startswith("0."):
            s = s[1:]
        elif s.startswith("-0."):
            s = "-" + s[2:]
        if len(s) <= FIELD:
            cands.append(s)
    if not cands:
        s = f"{v:.1e}"
        if len(s) > FIELD:
            raise FileFormatError(f"value {v!r} does not fit a 7-column C81 field")
        return s.rjust(FIELD)
    best = cands[0]
    short = next((c for c in cands if len(c) < FIELD), None)
    if short is not None and float(short) == float(best):
        return short.rjust(FIELD)
    return best.rjust(FIELD)


def _block_lines(block: C81Block) -> list[str]:
    out = []
    m = list(block.mach)
    for k in range(0, max(len(m), 1), PER_LINE):
        out.append(" " * FIELD + "".join(_fmt(v) for v in m[k : k + PER_LINE]))
    for a, row in zip(block.alpha_deg, block.values, strict=True):
        row = list(row)
        out.append(_fmt(a) + "".join(_fmt(v) for v in row[:PER_LINE]))
        for k in range(PER_LINE, len(row), PER_LINE):
            out.append(" " * FIELD + "".join(_fmt(v) for v in row[k : k + PER_LINE]))
    return out


def write_c81(airfoil: C81Airfoil, path: str | Path) -> Path:
    """Write ``airfoil`` in the C81 layout (``A30, 6I2`` header; ``6I3`` when a block exceeds 99 points)."""
    p = Path(path)
    counts = []
    for c in BLOCKS:
        b = getattr(airfoil, c)
        counts += [b.mach.size, b.alpha_deg.size]
    width = 2 if max(counts) <= 99 else 3
    if max(counts) > 999:
        raise FileFormatError(f"a C81 block has {max(counts)} points; at most 999 can be written", path=p)
    header = airfoil.name[:30].ljust(30) + "".join(str(n).rjust(width) for n in counts)
    lines = [header]
    for c in BLOCKS:
        lines += _block_lines(getattr(airfoil, c))
    p.write_text("\n".join(lines) + "\n")
    return p
