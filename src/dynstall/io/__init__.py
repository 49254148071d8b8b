"""Readers and writers for polar, experiment and result files.

``read_polar(path)`` picks the reader from the file's suffix and content:
OpenFAST AirfoilInfo (``.dat`` with ``NumAlf``/``InclUAdata`` keywords), XFOIL polar save files
(a line containing ``XFOIL`` and the ``alpha CL CD`` header), C81 tables (``.c81`` or a C81 header; read as a
:class:`~dynstall.polar.PolarFamily` over Mach, see :mod:`dynstall.io.c81`) and CSV (``alpha_deg, cl, cd, cm``).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["read_polar"]


def read_polar(path: str | Path, angle_unit: str | None = None, **c81_options):
    """Read a static polar from CSV, OpenFAST AirfoilInfo or XFOIL files, or a polar family from a C81 file.

    ``angle_unit`` (``"deg"`` or ``"rad"``) is the unit of a CSV table's ``alpha`` column (the other formats
    are in degrees: ``"rad"`` for them is an error).  ``c81_options`` (``max_mach``, ``on_invalid``) go to
    :meth:`dynstall.io.c81.C81Airfoil.to_family`.
    """
    from ..polar import Polar

    return Polar.from_file(path, angle_unit=angle_unit, **c81_options)
