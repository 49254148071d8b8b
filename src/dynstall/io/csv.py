"""CSV polars: columns ``alpha_deg, cl, cd[, cm]`` with optional ``#`` comment and metadata lines.

Header names are case-insensitive; ``alpha`` and ``aoa`` are accepted for ``alpha_deg`` (in
degrees unless the reader is told ``angle_unit="rad"``), and ``alpha_rad`` for angles in radians.
Metadata may be given in comment lines as ``# mach = 0.3`` / ``# Re: 3e6`` or as
constant ``mach`` / ``re`` columns.

Columns may be separated by commas, semicolons (then a decimal comma is read as a decimal point), tabs or
spaces: the header line decides (commas if it has one, else semicolons, else whitespace).
"""

from __future__ import annotations

from pathlib import Path

from ._csv_format import read_table

__all__ = ["read_polar_csv", "read_table"]


def read_polar_csv(
    path: str | Path,
    name: str | None = None,
    mach: float | None = None,
    re: float | None = None,
    angle_unit: str | None = None,
):
    """Read a CSV polar into a :class:`dynstall.Polar`.

    Parameters
    ----------
    path : path
        The table (see the module docstring for the layout).
    name : str, optional
        Label (default: ``# name = ...`` in the file, else the file stem).
    mach, re : float, optional
        Mach and Reynolds numbers (default: from the file's metadata).
    angle_unit : {"deg", "rad"}, optional
        Unit of an ``alpha`` / ``aoa`` column (default degrees); an ``alpha_rad`` column is radians and an
        ``alpha_deg`` column degrees whatever this says (a contradiction is an error).

    Errors in the table (NaN, non-increasing angles) are reported with the file line number.
    """
    from ..polar import Polar

    return Polar.from_csv(path, name=name, mach=mach, re=re, angle_unit=angle_unit)
