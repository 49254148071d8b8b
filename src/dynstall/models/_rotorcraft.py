"""Pieces shared by the rotorcraft models (ONERA family, Johnson, Bielawa, Gangwani, Goman–Khrabrov, Sheng, Snel).

* Static-table look-up over a polar family (``[n_mach, n_alpha]`` tables on ``family.alpha_grid``), wrapped
  to [-pi, pi) when the tables span the full circle.
* Per-Mach arrays of scheduled parameters, and the kernel fields of the static tables (:data:`STATIC_TABLE_FIELDS`,
  :func:`static_table_values`) that the models reading them at shifted angles share.
* The Beddoes attached-flow front end (compressible indicial circulatory lag of ``alpha_3/4``, impulsive
  normal force and the attached pitching moment), Leishman & Beddoes (1989) / Leishman (1988) as collected in
  ``docs/theory/beddoes_leishman.md``.  The Johnson, Gangwani-type and Sheng models use it.  It is the stage
  the Leishman–Beddoes step calls too (:func:`dynstall.attached.indicial_attached`), with the same choices
  (0.75 factor on K_alpha and K_q, plus sign of the impulsive pitch-rate normal force, ``K_qM`` not squared).
* The step prologue of those models (:func:`step_inputs`: speed floor, ``ds = 2 V dt / c``, Mach weight).
* The RK4 step with inputs linear over the step (:func:`rk4_input_step`, on the one compiled RK4,
  :data:`dynstall.numerics.rk4_row_stages`) of the models whose states follow one right-hand side.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..attached import indicial_attached as _lb_indicial_attached
from ..errors import PolarError
from ..numerics import inlined, interp2, jit, jit_callee, jit_inline, mach_weight, rk4_row_stages, wrap_pi
from .base import SPEED_FLOOR, U_ALPHA, U_DT, U_SPEED, Parameters, param

DEG = math.pi / 180.0


# ----------------------------------------------------------------------------- static tables
def static_tables(family) -> dict:
    """2-D static tables of a polar family on its common angle grid (``alpha_grid`` [rad]).

    Keys: ``alpha_grid``, ``cl``, ``cd``, ``cm``, ``cn`` (``C_L cos a + (C_D - C_D0) sin a``, the polar's rule)
    and ``f_st`` (Kirchhoff separation point of ``C_N``, :meth:`dynstall.polar.Polar.f_kirchhoff`).
    """
    out = {"alpha_grid": np.ascontiguousarray(family.alpha_grid, dtype=float)}
    for col in ("cl", "cd", "cm", "cn"):
        out[col] = np.ascontiguousarray(family.table(col), dtype=float)
    out["f_st"] = np.ascontiguousarray(family.table(lambda p: p.f_st), dtype=float)
    return out


#: The first kernel fields of a model that reads the static tables of its polar family (``before=`` of
#: :func:`~dynstall.models.base.kernel_tuple`): the Mach grid, the chord, the common angle grid [rad] and the
#: ``C_L, C_D, C_M`` tables (``[n_mach, n_alpha]``).
TABLE_FIELDS = (
    ("mach_grid", np.ndarray),
    ("chord", float),
    ("alpha_grid", np.ndarray),
    ("cl_tab", np.ndarray),
    ("cd_tab", np.ndarray),
    ("cm_tab", np.ndarray),
)

#: :data:`TABLE_FIELDS`, then the Kirchhoff separation point of ``C_N`` (``[n_mach, n_alpha]``) and ``C_D0`` per
#: Mach: the tables of the synthesized-data and Beddoes-front-end models; :func:`static_table_values` gives their
#: values.
STATIC_TABLE_FIELDS = (*TABLE_FIELDS, ("f_tab", np.ndarray), ("cd0", np.ndarray))


def static_table_values(model, why: str = "") -> dict:
    """The :data:`STATIC_TABLE_FIELDS` of ``model`` (a :class:`~dynstall.models.base.Model`), chord 1 (each run
    sets its own).

    Raises
    ------
    PolarError
        Without a polar; ``why`` (what the model reads the tables for) is added to the message.
    """
    if model.family is None:
        raise PolarError(f"{model.name} needs a static polar" + (f" ({why})" if why else ""))
    tabs = static_tables(model.family)
    return dict(
        mach_grid=model.mach_grid,
        chord=1.0,
        alpha_grid=tabs["alpha_grid"],
        cl_tab=tabs["cl"],
        cd_tab=tabs["cd"],
        cm_tab=tabs["cm"],
        f_tab=tabs["f_st"],
        cd0=np.array([p.cd0 for p in model.family.polars], dtype=float),
    )


def per_mach(schedule, name: str, scale: float = 1.0) -> np.ndarray:
    """The values of parameter ``name`` over a Mach schedule (list of parameter objects), times ``scale``."""
    return np.array([getattr(p, name) * scale for p in schedule], dtype=float)


def cm_slope(polar) -> float:
    """Pitching-moment slope ``dC_M/d alpha`` [1/rad] by least squares over the inner 60 % of the attached range.

    The same rule as the polar's lift and normal-force slopes (:attr:`dynstall.polar.Polar.cl_alpha`).
    """
    return polar._linear_fit(polar.cm)[0]


@jit
def table_at(a, grid, tab, im, wm):
    """Static table value at angle ``a`` [rad] and Mach weight ``(im, wm)``.

    Wrapped to [-pi, pi) when the grid spans the full circle; end values held otherwise.
    """
    n = grid.shape[0]
    if grid[0] <= -math.pi + 0.02 and grid[n - 1] >= math.pi - 0.02:
        a = (a + math.pi) % (2.0 * math.pi) - math.pi
    return interp2(a, grid, tab, im, wm)


@jit
def table_slope_at(a, grid, tab, im, wm):
    """Centred-difference slope of a static table at ``a`` over +-0.25 deg [1/rad]."""
    h = 0.25 * DEG
    return (table_at(a + h, grid, tab, im, wm) - table_at(a - h, grid, tab, im, wm)) / (2.0 * h)


@jit
def project(cl, cd, cd0, alpha, y, i_cn, i_cc, i_cl, i_cd):
    """Write ``C_L, C_D`` and their normal/chord projections (the polar's rule, ``C_D0`` removed) into ``y``."""
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    y[i_cl] = cl
    y[i_cd] = cd
    y[i_cn] = cl * ca + (cd - cd0) * sa
    y[i_cc] = cl * sa - (cd - cd0) * ca


# ----------------------------------------------------------------------------- Beddoes attached flow
@dataclass(frozen=True, kw_only=True)
class IndicialParameters(Parameters):
    """Beddoes indicial constants for the Beddoes front end (NACA 0012 defaults, Leishman & Beddoes 1989).

    Each is a scalar field of the kernel tuple of a model whose parameters derive from this class
    (``param(kernel="scalar")``, :func:`~dynstall.models.base.kernel_values`), as :func:`beddoes_attached` reads it.
    """

    a1: float = param(0.3, "-", "circulatory indicial amplitude A1", lo=0.0, hi=1.0, kernel="scalar")
    a2: float = param(0.7, "-", "circulatory indicial amplitude A2", lo=0.0, hi=1.0, kernel="scalar")
    b1: float = param(0.14, "-", "circulatory indicial exponent b1", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    b2: float = param(0.53, "-", "circulatory indicial exponent b2", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    a3: float = param(1.5, "-", "impulsive moment amplitude A3", lo=-10.0, hi=10.0, kernel="scalar")
    a4: float = param(-0.5, "-", "impulsive moment amplitude A4", lo=-10.0, hi=10.0, kernel="scalar")
    b3: float = param(0.25, "-", "impulsive moment exponent b3", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    b4: float = param(0.1, "-", "impulsive moment exponent b4", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    a5: float = param(1.0, "-", "pitch-rate moment amplitude A5", lo=0.0, hi=10.0, kernel="scalar")
    b5: float = param(0.5, "-", "pitch-rate moment exponent b5 (0.5 LB/LN90)", lo=0.0, lo_open=True, hi=10.0,
                      kernel="scalar")  # fmt: skip
    k_factor: float = param(0.75, "-", "factor on K_alpha and K_q (0.75 LB89/LN90)", lo=0.0, lo_open=True, hi=2.0,
                            kernel="scalar")  # fmt: skip


@jit_inline
def step_inputs(u, chord, mach_grid, mach):
    """The prologue of a step on input row ``u`` at Mach number ``mach`` (the model's own cap applied):
    ``(v, dt, c_over_v, ds, im, wm)``.

    ``v = max(U, SPEED_FLOOR)`` [m/s], ``dt`` [s] (``dt <= 0``: the steady start, which the step tests itself, see
    :data:`dynstall.models.base.STARTS`), ``c_over_v = c / v`` [s], the semichords travelled ``ds = 2 v dt / c``
    and the Mach weight ``(im, wm)`` on ``mach_grid``
    (:func:`dynstall.numerics.mach_weight`).  Inlined (numba); it takes the chord and the grid rather than the
    kernel tuple, so it is compiled once for every model.
    """
    v = max(u[U_SPEED], SPEED_FLOOR)
    dt = u[U_DT]
    c_over_v = chord / v
    ds = 2.0 * dt / c_over_v
    im, wm = mach_weight(mach_grid, mach)
    return v, dt, c_over_v, ds, im, wm


#: The Leishman–Beddoes attached-flow stage, inlined here by numba (a copy, the same code): compiled on its own for
#: each model's kernel tuple it is a library of its own, linked into :func:`beddoes_attached` (1.07 billion
#: instructions more at Johnson's first coupled run, Zen 4 VM); the discrete model has LLVM inline it into its step.
indicial_attached = inlined(_lb_indicial_attached)

#: Offsets of the attached-flow entries within a model's state vector (starting at the ``o`` passed in).
(A_X1, A_X2, A_DA, A_DQ, A_DM3, A_DM4, A_DMQ, A_KQ3, A_A34, A_ADOT, A_QDOT, A_Q) = range(12)
N_ATTACHED = 12


#: Called from the compiled steps only (the python engine's plain step runs its interpreted copy): compiled without
#: the wrapper that unboxes its kernel tuple for Python (:func:`dynstall.numerics.jit_callee`; 1.0 billion
#: instructions less at Sheng's first run, Zen 3 VM).
@jit_callee
def beddoes_attached(kp, x, o, alpha, adot, q, qdot, mach, ds, c_over_v, first, cn_alpha):
    """Advance the Beddoes attached-flow states stored at ``x[o:o + N_ATTACHED]`` by one step.

    The stage is :func:`dynstall.attached.indicial_attached` (the one the Leishman–Beddoes step calls), with
    ``K_qM`` not squared (Leishman & Nguyen 1990); ``kp`` must carry the indicial constants ``a1, a2, b1, b2``,
    ``a3, a4, b3, b4``, ``a5, b5`` and ``k_factor``.  ``ds = 2 V dt / c``, ``c_over_v = c / V``; ``first``
    evaluates the steady state (all deficiencies zero).  The previous step's ``alpha_3/4``, rates and ``q`` are
    kept at ``A_A34 ... A_Q``.

    Returns ``(alpha_e, cn_i, cm_att)``: the effective angle of the circulatory lift wrapped to [-pi, pi) (these
    models read their static tables at it; the Leishman–Beddoes step instead keeps ``alpha_e`` within pi of
    ``alpha_0``), the impulsive normal force and the unsteady attached pitching moment about c/4 (circulatory
    pitch-rate term and impulsive terms, Doosttalab et al., App. 6, Eqs. 13-22).
    """
    slots = (o + A_X1, o + A_X2, o + A_DA, o + A_DQ, o + A_DM3, o + A_DM4, o + A_DMQ, o + A_KQ3)
    a34, alpha_e, cni, cmc_q, cmi_a, cmi_q = indicial_attached(
        kp, x, slots, x[o + A_A34], x[o + A_ADOT], x[o + A_Q], x[o + A_QDOT], alpha, adot, q, qdot, mach, ds,
        c_over_v, first, cn_alpha, False,
    )  # fmt: skip
    x[o + A_A34] = a34
    x[o + A_ADOT] = adot
    x[o + A_QDOT] = qdot
    x[o + A_Q] = q
    return wrap_pi(alpha_e), cni, cmc_q + cmi_a + cmi_q


# ----------------------------------------------------------------------------- RK4 with inputs linear over the step
@jit
def lerp_row(u0, u1, w, out):
    """``out = (1 - w) u0 + w u1`` (input row interpolated within a step)."""
    for i in range(out.shape[0]):
        out[i] = (1.0 - w) * u0[i] + w * u1[i]


@jit_inline
def rk4_input_step(rhs, kp, x, u, s_u0, n_dyn):
    """One classical RK4 step of ``rhs(kp, x, u, dx)`` over ``u``'s ``dt``, from the input row stored at
    ``x[s_u0:s_u0 + 7]`` to ``u`` (inputs linear over the step; the angle interpolated across +-180 deg the short way);
    the first ``n_dyn`` states advance (:data:`dynstall.numerics.rk4_row_stages`).  The step of the models whose
    states all follow one right-hand side.  Inlined, as the RK4 is, so that ``rhs`` is the
    model's global function and its step stays in numba's disk cache."""
    u0 = x[s_u0 : s_u0 + 7].copy()
    u0[U_ALPHA] = u[U_ALPHA] - wrap_pi(u[U_ALPHA] - u0[U_ALPHA])
    um = np.empty(7)
    lerp_row(u0, u, 0.5, um)
    n = x.shape[0]
    w = np.empty(5 * n)  # the stage state, then k1 .. k4
    rk4_row_stages(rhs, None, kp, (u0, um, u), x, 0, w, 0, n, n, n_dyn, u[U_DT])
