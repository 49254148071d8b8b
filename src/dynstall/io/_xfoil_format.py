"""Parsing of XFOIL polar save files (the layout described in :mod:`dynstall.io.xfoil`) into numbers.

Nothing here builds a :class:`~dynstall.polar.Polar`: :meth:`dynstall.polar.Polar.from_xfoil` builds it from
:func:`parse_xfoil_polar`.  The public names are in :mod:`dynstall.io.xfoil`.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np

from ..errors import DynstallWarning, FileFormatError
from ._records import PolarColumns, shown_as

_MACH_RE = re.compile(r"Mach\s*=\s*([-+0-9.eE]+)\s+Re\s*=\s*([-+0-9.]+)\s*e\s*([-+]?\d+)", re.IGNORECASE)


@shown_as("dynstall.io.xfoil")
def looks_like_xfoil(text: str) -> bool:
    """True when the start of a file looks like an XFOIL polar save file."""
    return "xfoil" in text.lower() and re.search(r"^\s*alpha\s+CL\s+CD", text, re.IGNORECASE | re.MULTILINE) is not None


def parse_xfoil_polar(path: str | Path) -> PolarColumns:
    """The columns of an XFOIL polar save file, sorted by angle with repeated angles reduced to their last row."""
    p = Path(path)
    if not p.is_file():
        raise FileFormatError(f"XFOIL polar file not found (looked for '{p}')")
    lines = p.read_text(encoding="utf-8-sig", errors="replace").splitlines()
    mach = re_num = None
    name = p.stem
    header_at = None
    cols: list[str] = []
    for i, line in enumerate(lines):
        m = _MACH_RE.search(line)
        if m:
            mach = float(m.group(1))
            re_num = float(m.group(2)) * 10.0 ** int(m.group(3))
        if "polar for:" in line.lower():
            name = line.split(":", 1)[1].strip() or name
        if re.match(r"^\s*alpha\s+CL\s+CD", line, re.IGNORECASE):
            header_at = i
            cols = [c.lower() for c in line.split()]
            break
    if header_at is None:
        raise FileFormatError("no 'alpha CL CD ...' header line found: not an XFOIL polar file", path=p)
    rows = []
    for j in range(header_at + 1, len(lines)):
        s = lines[j].strip()
        if not s or set(s) <= set("- "):
            continue
        fields = s.split()
        try:
            vals = [float(x) for x in fields]
        except ValueError:
            raise FileFormatError(f"non-numeric polar row '{s[:60]}'", path=p, line=j + 1) from None
        if len(vals) < len(cols):
            raise FileFormatError(
                f"row has {len(vals)} values, the header has {len(cols)} ({' '.join(cols)})", path=p, line=j + 1
            )
        rows.append(vals[: len(cols)])
    if not rows:
        raise FileFormatError("the polar has no data rows", path=p)
    data = np.array(rows)
    ia, icl, icd = cols.index("alpha"), cols.index("cl"), cols.index("cd")
    icm = cols.index("cm") if "cm" in cols else None
    alpha = data[:, ia]
    order = np.argsort(alpha, kind="stable")
    data = data[order]
    alpha = data[:, ia]
    keep = np.append(np.diff(alpha) != 0, True)  # keep the last of repeated angles
    if not np.all(keep):
        warnings.warn(
            f"{p}: {np.count_nonzero(~keep)} repeated angle(s) of attack; kept the last value",
            DynstallWarning,
            stacklevel=3,  # the caller of Polar.from_xfoil
        )
    data = data[keep]
    return PolarColumns(
        data[:, ia],
        data[:, icl],
        data[:, icd],
        None if icm is None else data[:, icm],
        mach=mach,
        re=re_num,
        name=name,
        source=str(p),
    )
