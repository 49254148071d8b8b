"""OpenFAST's ``UAMod = 0``: no unsteady aerodynamics, the static tables at the 3/4-chord angle.

With ``UAMod = 0`` OpenFAST's UnsteadyAero returns the quasi-steady coefficients of the airfoil tables at the
three-quarter-chord angle ``alpha_34 = atan2(v_ac,x + omega d_34 c, v_ac,y)`` (its ``Cl_qs_T``, ``Cd_qs_T``,
``Cm_qs_T`` channels; ``UA_CalcOutput``), and projects them with the angle at the aerodynamic centre:
``C_N = C_L cos(alpha) + C_D sin(alpha)``, ``C_C = C_L sin(alpha) - C_D cos(alpha)`` (the whole drag, no ``C_D0``
removed).  This is what :func:`dynstall.openfast_ua.run_driver` runs for such driver files; it is not a
dynamic stall model and not in the registry (it has no states).

References
----------
OpenFAST v5.0.0 UnsteadyAero (``UnsteadyAero.f90``, ``UA_CalcOutput`` with ``UAMod = 0``), NREL.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import PolarError
from ..numerics import jit
from ._openfast import KINEMATICS, alpha34, at, bracket, fix_inputs, mpi2pi, raw_inputs
from .base import Y_CC, Y_CD, Y_CL, Y_CM, Y_CN, Y_F, Model, Parameters, kernel_tuple, kernel_values, param


@dataclass(frozen=True, kw_only=True)
class SteadyParameters(Parameters):
    """Parameters of the quasi-steady ``UAMod = 0`` evaluation."""

    kinematics: str = param(
        "openfast",
        doc="3/4-chord angle: 'linear', 'openfast' or 'openfast-driver'",
        choices=tuple(KINEMATICS),
        kernel="enum",
        kernel_name="kin",
        kernel_values=KINEMATICS,
    )
    d34: float = param(
        0.5, "chords", "distance from the aerodynamic centre to the 3/4-chord point", lo=0.0, hi=1.0, kernel="scalar"
    )
    use_cm: bool = param(
        True, doc="static moment (False: C_m = 0, OpenFAST UseCm)", choices=(True, False), kernel="enum"
    )


#: The packed parameters: the chord, the fields declared with the parameters (``param(kernel=...)``) and the
#: static tables of the polar (one row).
SteadyKernel = kernel_tuple(
    "SteadyKernel",
    SteadyParameters,
    __name__,
    before=(("chord", float),),
    after=(("alpha_grid", np.ndarray), ("cl", np.ndarray), ("cd", np.ndarray), ("cm", np.ndarray)),
)


@jit
def steady_init(kp, x, u, y):
    """The static coefficients at the 3/4-chord angle of row ``u`` (``x`` holds ``alpha_34`` for the outputs)."""
    raw = np.empty(6)
    fixed = np.empty(6)
    raw_inputs(kp.kin, kp.chord, u, raw)
    fix_inputs(raw, fixed)
    alpha = fixed[0]
    a34 = alpha34(kp.kin, kp.d34, kp.chord, fixed)
    lo, t = bracket(mpi2pi(a34), kp.alpha_grid)
    cl = at(kp.cl, 0, 0.0, lo, t)
    cd = at(kp.cd, 0, 0.0, lo, t)
    cm = at(kp.cm, 0, 0.0, lo, t) if kp.use_cm == 1 else 0.0
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    y[Y_CN] = cl * ca + cd * sa
    y[Y_CC] = cl * sa - cd * ca
    y[Y_CL] = cl
    y[Y_CD] = cd
    y[Y_CM] = cm
    y[Y_F] = 1.0
    y[6] = a34
    x[0] = a34


class OpenFASTSteady(Model):
    """OpenFAST ``UAMod = 0`` (quasi-steady, not registered): see the module docstring."""

    name = "openfast-steady"
    title = "OpenFAST UAMod 0: static tables at the 3/4-chord angle (no unsteady aerodynamics)"
    family = "quasi-steady"
    references = ("OpenFAST v5.0.0 UnsteadyAero (UAMod 0), NREL",)
    Parameters = SteadyParameters
    n_states = 1
    diagnostic_names = ("alpha_34",)
    init = staticmethod(steady_init)
    step = staticmethod(steady_init)

    def pack(self) -> SteadyKernel:
        pol = self.polar
        if pol is None:
            raise PolarError(f"{self.name} needs a static polar")
        return SteadyKernel(
            chord=1.0,
            **kernel_values(self.parameters),  # every parameter declared with param(kernel=...)
            alpha_grid=np.ascontiguousarray(pol.alpha, dtype=float),
            cl=np.ascontiguousarray(pol.cl[None, :], dtype=float),
            cd=np.ascontiguousarray(pol.cd[None, :], dtype=float),
            cm=np.ascontiguousarray(pol.cm[None, :], dtype=float),
        )
