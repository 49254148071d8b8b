"""XFOIL polar save files (``PACC`` output).

Layout: a banner containing ``XFOIL``, a ``Mach = ... Re = ... e 6`` line, a header
``alpha CL CD CDp CM ...``, a dashed rule, then one row per converged point.  XFOIL appends points
in the order they were computed; rows are sorted by angle and exact repeats of an angle keep the
last value (a re-converged point), which is reported as a warning.
"""

from __future__ import annotations

from pathlib import Path

from ._xfoil_format import looks_like_xfoil

__all__ = ["looks_like_xfoil", "read_xfoil_polar"]


def read_xfoil_polar(path: str | Path):
    """Read an XFOIL polar save file into a :class:`dynstall.Polar`."""
    from ..polar import Polar

    return Polar.from_xfoil(path)
