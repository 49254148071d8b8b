"""What the format parsers of :mod:`dynstall.io` share: the parsed columns of one polar table, as they hand them to
:mod:`dynstall.polar` (which builds and checks the :class:`~dynstall.polar.Polar`), and the marker of the names
that a public module of :mod:`dynstall.io` re-exports."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

_T = TypeVar("_T")


@dataclass(frozen=True)
class PolarColumns:
    """The arguments of a :class:`~dynstall.polar.Polar` read from a file, not yet checked.

    Attributes
    ----------
    alpha_deg, cl, cd : ndarray
        Angles of attack (in ``angle_unit``) and the lift and drag coefficients.
    cm : ndarray or None
        Pitching moment, None when the table has none.
    re, mach : float or None
        Reynolds and Mach numbers.
    name, source : str
        Label and provenance of the polar.
    angle_unit : {"deg", "rad"}
        Unit of ``alpha_deg``.
    where : str or None
        Prefixed to the message of a :class:`~dynstall.errors.PolarError` raised building the polar (the file and
        table); None leaves the message as the polar gives it.
    """

    alpha_deg: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray | None = None
    re: float | None = None
    mach: float | None = None
    name: str = ""
    source: str = ""
    angle_unit: str = "deg"
    where: str | None = None


def is_number(text: str) -> bool:
    """Whether ``text`` reads as a float (``float(text)`` succeeds)."""
    try:
        float(text)
        return True
    except ValueError:
        return False


def shown_as(module: str) -> Callable[[_T], _T]:
    """Decorator: the class or function is documented, pickled and shown as ``module.<name>``, the public module that
    re-exports it, not as a name of the private module that defines it."""

    def mark(obj: _T) -> _T:
        obj.__module__ = module
        return obj

    return mark
