"""Parsing of CSV tables and CSV polars: the layout described in :mod:`dynstall.io.csv`, read into numbers.

Nothing here builds a :class:`~dynstall.polar.Polar`: :meth:`dynstall.polar.Polar.from_csv` builds it from
:func:`parse_polar_csv`.  The public names are in :mod:`dynstall.io.csv`.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import FileFormatError
from ._records import PolarColumns, is_number, shown_as

_ALPHA_NAMES = ("alpha_deg", "alpha", "aoa", "aoa_deg", "alpha(deg)")
_ALPHA_RAD_NAMES = ("alpha_rad", "aoa_rad", "alpha(rad)")
_DEG_NAMES = ("alpha_deg", "aoa_deg", "alpha(deg)")


def _delimiter(line: str) -> str | None:
    """The column separator of a table whose header line is ``line``: ``","``, ``";"`` or None (whitespace)."""
    if "," in line:
        return ","
    if ";" in line:
        return ";"
    return None


def _split(line: str, delimiter: str | None) -> list[str]:
    if delimiter is None:
        return line.split()
    fields = [x.strip() for x in line.split(delimiter)]
    if delimiter == ";":  # decimal commas (1,25) in semicolon-separated files
        fields = [x.replace(",", ".") if "." not in x else x for x in fields]
    return fields


_META = re.compile(r"^\s*#\s*(mach|re|reynolds|name)\s*[=:]\s*([^\s,#]+)", re.IGNORECASE)


@shown_as("dynstall.io.csv")
def read_table(path: str | Path, required: tuple[str, ...] = ()) -> tuple[dict[str, np.ndarray], dict, list[int]]:
    """Read a numeric table with a header line and ``#`` comments (comma, semicolon or whitespace separated).

    Returns ``(columns, metadata, line_numbers)``: columns by lower-case header name, the
    ``key = value`` metadata of the comment lines, and the file line number of each data row.
    Every malformed row raises :class:`FileFormatError` with its line number.
    """
    p = Path(path)
    if not p.is_file():
        raise FileFormatError(f"file not found (looked for '{p}')")
    header: list[str] | None = None
    rows: list[list[float]] = []
    lines: list[int] = []
    meta: dict[str, str] = {}
    delimiter: str | None = ","
    with p.open(encoding="utf-8-sig", errors="replace") as fh:  # utf-8-sig: a BOM is dropped
        for lineno, raw in enumerate(fh, start=1):
            line = raw.strip()
            if not line:
                continue
            if line.startswith("#"):
                m = _META.match(line)
                if m:
                    meta[m.group(1).lower()] = m.group(2)
                continue
            if header is None:
                delimiter = _delimiter(line)
            fields = _split(line, delimiter)
            if header is None:
                header = [h.lower() for h in fields]
                try:
                    [float(h) for h in fields]
                except ValueError:
                    continue
                raise FileFormatError(
                    f"expected a header line naming the columns (e.g. 'alpha_deg,cl,cd,cm'), got '{line}'",
                    path=p,
                    line=lineno,
                )
            if len(fields) != len(header):
                sep = {",": "commas", ";": "semicolons", None: "whitespace"}[delimiter]
                raise FileFormatError(
                    f"row has {len(fields)} fields but the header has {len(header)} ({','.join(header)}; columns "
                    f"separated by {sep}, as in the header)",
                    path=p,
                    line=lineno,
                )
            try:
                rows.append([float(x) for x in fields])
            except ValueError:
                bad = next(x for x in fields if not is_number(x))
                raise FileFormatError(f"non-numeric value '{bad}'", path=p, line=lineno) from None
            lines.append(lineno)
    if header is None:
        raise FileFormatError("no header line and no data", path=p)
    for name in required:
        if name not in header:
            raise FileFormatError(f"missing column '{name}'; found columns {header}", path=p)
    data = np.array(rows, dtype=float).reshape(-1, len(header))
    cols = {h: data[:, j] for j, h in enumerate(header)}
    return cols, meta, lines


def parse_polar_csv(
    path: str | Path,
    name: str | None = None,
    mach: float | None = None,
    re: float | None = None,
    angle_unit: str | None = None,
) -> PolarColumns:
    """The columns of a CSV polar (the arguments of :func:`dynstall.io.csv.read_polar_csv`), checked as a table.

    Raises :class:`FileFormatError`, with the file line number, for errors in the table (NaN, non-increasing
    angles, a missing column, an angle unit that contradicts the column).
    """
    p = Path(path)
    if angle_unit not in (None, "deg", "rad"):
        raise FileFormatError(f"angle_unit must be 'deg' or 'rad', got {angle_unit!r}", path=p)
    cols, meta, lines = read_table(p)
    alpha_key = next((k for k in _ALPHA_NAMES + _ALPHA_RAD_NAMES if k in cols), None)
    if alpha_key is None:
        raise FileFormatError(
            f"no angle-of-attack column; expected one of {list(_ALPHA_NAMES + _ALPHA_RAD_NAMES)}, found {list(cols)}",
            path=p,
        )
    unit = "rad" if alpha_key in _ALPHA_RAD_NAMES else "deg" if alpha_key in _DEG_NAMES else (angle_unit or "deg")
    if angle_unit is not None and unit != angle_unit:
        raise FileFormatError(
            f"angle_unit = '{angle_unit}' contradicts the column '{alpha_key}' (in {unit}); rename the column "
            "to 'alpha' or drop angle_unit",
            path=p,
        )
    for need in ("cl", "cd"):
        if need not in cols:
            raise FileFormatError(f"missing column '{need}'; found columns {list(cols)}", path=p)
    alpha = cols[alpha_key]
    if alpha.size >= 2:
        d = np.diff(alpha)
        if np.any(d <= 0):
            i = int(np.flatnonzero(d <= 0)[0])
            kind = "duplicated" if d[i] == 0 else "not increasing"
            raise FileFormatError(
                f"angles of attack must be strictly increasing; {kind}: {alpha[i]:g} then {alpha[i + 1]:g}",
                path=p,
                line=lines[i + 1],
            )
    for key in [alpha_key, "cl", "cd", "cm"]:
        if key in cols and not np.all(np.isfinite(cols[key])):
            i = int(np.flatnonzero(~np.isfinite(cols[key]))[0])
            raise FileFormatError(f"column {key} is not finite ({cols[key][i]})", path=p, line=lines[i])

    def meta_float(key_list, explicit):
        if explicit is not None:
            return float(explicit)
        for key in key_list:
            if key in cols:
                return float(cols[key][0])
            if key in meta:
                try:
                    return float(meta[key])
                except ValueError:
                    raise FileFormatError(f"metadata {key} = '{meta[key]}' is not a number", path=p) from None
        return None

    return PolarColumns(
        alpha,
        cols["cl"],
        cols["cd"],
        cols.get("cm"),
        mach=meta_float(["mach"], mach),
        re=meta_float(["re", "reynolds"], re),
        name=name or meta.get("name", p.stem),
        source=str(p),
        angle_unit=unit,
        where=str(p),
    )
