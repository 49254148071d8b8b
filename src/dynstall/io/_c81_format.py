"""Parsing of C81 airfoil tables (the layout, and what real files stretch of it, in :mod:`dynstall.io.c81`).

The coefficient tables as read (:class:`C81Block`); nothing here builds a :class:`~dynstall.polar.Polar`
(:mod:`dynstall.polar` builds polars and families from the tables).  The public names are in
:mod:`dynstall.io.c81`.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from ..errors import FileFormatError
from ._records import shown_as

FIELD = 7  # the width of a C81 field (F7.0), documented in dynstall.io.c81


@shown_as("dynstall.io.c81")
@dataclass(frozen=True)
class C81Block:
    """One coefficient table of a C81 file.

    Attributes
    ----------
    mach : ndarray
        Mach numbers, strictly increasing [-].
    alpha_deg : ndarray
        Angles of attack, strictly increasing [deg].
    values : ndarray
        Coefficients, shape ``[n_alpha, n_mach]`` [-].
    """

    mach: np.ndarray
    alpha_deg: np.ndarray
    values: np.ndarray

    def __post_init__(self):
        mach = np.asarray(self.mach, dtype=float)
        alpha = np.asarray(self.alpha_deg, dtype=float)
        values = np.asarray(self.values, dtype=float).reshape(alpha.size, mach.size)
        object.__setattr__(self, "mach", mach)
        object.__setattr__(self, "alpha_deg", alpha)
        object.__setattr__(self, "values", values)

    def at(self, alpha_deg, mach: float) -> np.ndarray:
        """Bilinear interpolation at ``alpha_deg`` and ``mach`` (end values held on both axes)."""
        a = np.asarray(alpha_deg, dtype=float)
        cols = np.array([np.interp(a, self.alpha_deg, self.values[:, j]) for j in range(self.mach.size)])
        if self.mach.size == 1:
            return cols[0]
        m = float(np.clip(mach, self.mach[0], self.mach[-1]))
        j = int(np.clip(np.searchsorted(self.mach, m) - 1, 0, self.mach.size - 2))
        w = (m - self.mach[j]) / (self.mach[j + 1] - self.mach[j])
        return (1.0 - w) * cols[j] + w * cols[j + 1]


def block_angles(tables) -> np.ndarray:
    """The union of the angles [deg] of the lift, drag and moment blocks of C81 tables (the angles of the polar at
    a Mach number, and of the long-form and OpenFAST files written from the tables)."""
    return np.unique(np.concatenate([tables.cl.alpha_deg, tables.cd.alpha_deg, tables.cm.alpha_deg]))


@shown_as("dynstall.io.c81")
def looks_like_c81(text: str) -> bool:
    """True when ``text`` (the start of a file) has a C81 header: a name, six counts, then numeric lines."""
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if len(lines) < 3:
        return False
    if not _header_candidates(lines[0]):
        return False
    try:
        vals = _values(lines[1][FIELD:]) if len(lines[1]) > FIELD else []
        _values(lines[2])
    except ValueError:
        return False
    return len(vals) >= 1


def _header_candidates(line: str) -> list[tuple[int, ...]]:
    """Possible readings of the six counts after column 30 (see the module docstring), most standard first."""
    tail = line[30:].rstrip("\r\n")
    out: list[tuple[int, ...]] = []

    def add(vals):
        if len(vals) == 6 and all(v > 0 for v in vals) and tuple(vals) not in out:
            out.append(tuple(vals))

    for width in (2, 3):
        fields = [tail[i * width : (i + 1) * width] for i in range(6)]
        if all(f.strip().isdigit() for f in fields) and not tail[6 * width :].strip():
            add([int(f) for f in fields])
    toks = tail.split()
    if len(toks) == 6 and all(t.isdigit() for t in toks):
        add([int(t) for t in toks])
    digits = tail.strip()
    if digits.isdigit() and 12 <= len(digits) <= 18:
        for widths in itertools.product((2, 3), repeat=6):
            if sum(widths) != len(digits):
                continue
            pos, vals = 0, []
            for w in widths:
                vals.append(int(digits[pos : pos + w]))
                pos += w
            add(vals)
    return out


def _values(text: str) -> list[float]:
    """Numbers of a C81 line: 7-column fields, or whitespace-separated numbers when the fields drift.

    Raises ValueError when neither reading works.
    """
    fields = [text[i : i + FIELD].strip() for i in range(0, len(text.rstrip()), FIELD)]
    try:
        return [float(f) for f in fields if f]
    except ValueError:
        pass
    return [float(t) for t in text.split()]


class _Reader:
    def __init__(self, path: Path, lines: list[str], offset: int = 0):
        self.path = path
        self.lines = lines
        self.offset = offset  # file line number of lines[0], minus one
        self.pos = 1  # after the header

    def error(self, message: str, lineno: int) -> FileFormatError:
        return FileFormatError(message, path=self.path, line=lineno + self.offset)

    def next(self, what: str) -> tuple[int, str]:
        while self.pos < len(self.lines) and not self.lines[self.pos].strip():
            self.pos += 1
        if self.pos >= len(self.lines):
            raise self.error(f"file ends early: expected {what}", len(self.lines))
        self.pos += 1
        return self.pos, self.lines[self.pos - 1].rstrip("\r\n")

    def numbers(self, text: str, lineno: int, what: str) -> list[float]:
        try:
            return _values(text)
        except ValueError:
            raise self.error(
                f"non-numeric field in {what}: '{text.strip()[:70]}'; expected 7-column numeric fields (F7.0)",
                lineno,
            ) from None

    def block(self, label: str, n_mach: int, n_alpha: int) -> C81Block:
        lineno0, text = self.next(f"the {label} Mach numbers ({n_mach} values)")
        machs = self.numbers(text[FIELD:], lineno0, f"the {label} Mach-number line")
        while len(machs) < n_mach:
            lineno, text = self.next(f"{n_mach - len(machs)} more {label} Mach numbers")
            machs += self.numbers(text[FIELD:], lineno, f"a {label} Mach-number continuation line")
        if len(machs) != n_mach:
            raise self.error(f"{label} block: {len(machs)} Mach numbers where the header gives {n_mach}", lineno0)
        m = np.array(machs)
        if np.any(np.diff(m) <= 0) or np.any(m < 0):
            raise self.error(
                f"{label} block: Mach numbers must be non-negative and strictly increasing, got {machs}",
                lineno0,
            )
        alphas, rows = [], []
        for k in range(n_alpha):
            lineno, text = self.next(f"{label} row {k + 1} of {n_alpha}")
            vals = self.numbers(text, lineno, f"{label} row {k + 1}")
            if not vals:
                raise self.error(f"{label} row {k + 1} is empty", lineno)
            row = vals[1:]
            while len(row) < n_mach:
                ln2, t2 = self.next(f"the continuation of {label} row {k + 1} ({n_mach - len(row)} more values)")
                row += self.numbers(t2[FIELD:], ln2, f"a continuation line of {label} row {k + 1}")
            if len(row) != n_mach:
                raise self.error(
                    f"{label} row {k + 1} (alpha {vals[0]:g}) has {len(row)} values for {n_mach} Mach numbers",
                    lineno,
                )
            if alphas and vals[0] <= alphas[-1]:
                raise self.error(
                    f"{label} block: angles must be strictly increasing, got {alphas[-1]:g} then {vals[0]:g}",
                    lineno,
                )
            if not all(math.isfinite(v) for v in vals):
                raise self.error(f"{label} row {k + 1} has a non-finite value", lineno)
            alphas.append(vals[0])
            rows.append(row)
        return C81Block(m, np.array(alphas), np.array(rows))


def parse_c81(path: str | Path, record=SimpleNamespace):
    """Read a C81 airfoil table file into ``record(name=..., cl=..., cd=..., cm=..., source=...)``.

    :func:`dynstall.io.c81.read_c81` passes :class:`~dynstall.io.c81.C81Airfoil` (and documents the errors);
    :mod:`dynstall.polar` reads the tables of the default namespace.
    """
    p = Path(path)
    if not p.is_file():
        raise FileFormatError(f"C81 file not found (looked for '{p}')")
    lines = p.read_text(encoding="utf-8-sig", errors="replace").splitlines()
    first = next((i for i, ln in enumerate(lines) if ln.strip()), None)
    if first is None:
        raise FileFormatError("empty C81 file", path=p)
    lines = lines[first:]
    cands = _header_candidates(lines[0])
    if not cands:
        raise FileFormatError(
            f"header '{lines[0].rstrip()[:60]}' does not give six positive counts after column 30; expected the "
            "airfoil name in columns 1-30 then ML NL MD ND MM NM (A30, 6I2)",
            path=p,
            line=first + 1,
        )
    errors = []
    for counts in cands:
        rd = _Reader(p, lines, offset=first)
        try:
            blocks = {
                c: rd.block(c.upper(), counts[2 * i], counts[2 * i + 1]) for i, c in enumerate(("cl", "cd", "cm"))
            }
        except FileFormatError as exc:
            errors.append(exc)
            continue
        rest = [i for i in range(rd.pos, len(lines)) if lines[i].strip()]
        if rest:
            errors.append(
                FileFormatError(
                    f"unexpected data after the CM block: '{lines[rest[0]].strip()[:60]}' (header counts {counts})",
                    path=p,
                    line=rest[0] + 1 + first,
                )
            )
            continue
        return record(name=lines[0][:30].strip(), source=str(p), **blocks)
    raise errors[0]
