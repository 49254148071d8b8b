"""Goman–Khrabrov (1994) state-space model of the flow-separation point.

One internal state, the separation point ``X`` (1 attached, 0 fully separated), relaxes toward its static value
at a delayed angle (``docs/theory/goman_khrabrov.md``):

* (7.3) ``tau_1 dX/dt + X = X0(alpha - tau_2 alpha_dot)``, ``tau_1, tau_2`` in units of ``c/U``;
  ``tau_2`` models the stall delay (convective lag of the separation), ``tau_1`` the relaxation of the
  separated flow.  ``tau2_mode = "downstroke"`` applies ``tau_2`` only while ``alpha_dot < 0`` (the form of
  Jategaonkar's flight-test regression, JAT ``obs_TC27``).
* ``X0(alpha)``: the static separation point of the polar (``x0 = "polar"``, exact static recovery) or the tanh
  fit (7.1) ``X0 = (1 - tanh(a1 (alpha - alpha*)))/2`` (``x0 = "tanh"``, symmetric in the sign of ``alpha``).
* Closures for the loads: ``closure = "blend"`` (default): ``C_L = X C_L,att + (1 - X) C_L,fs``, evaluated
  as ``C_L,st + (X - X0)(C_L,att - C_L,fs)``, with the blend-consistent separation point of the static ``C_L``
  (:meth:`dynstall.polar.Polar.separation`; the static polar is recovered exactly); ``"kirchhoff"``:
  ``C_N = C_Nalpha (alpha - alpha0) ((1 + sqrt X)/2)^2`` with the Kirchhoff separation of ``C_N`` (Leishman &
  Crouse 1989, Eq. 20) and the static chord force, ``C_L`` and ``C_D`` projected from them (the drag closure below is
  then not used).  Drag and moment (7.2), the
  Fischenberg/Jategaonkar closures ``C_D = C_D,base + C_D,X (1 - X)``, ``C_M = C_M,base + C_M,X (1 - X)``, are
  written about the static polar: ``C_D = C_D,st(alpha) + C_D,X (X0(alpha) - X)`` and likewise for ``C_M``
  (``C_M,X`` odd in ``alpha``), which is the same closure with the base loads eliminated through the static
  relation; ``C_D,X`` and ``C_M,X`` are the least-squares slopes of the static drag and moment against
  ``1 - X0`` over ``|alpha| <= 30`` deg.

Parameter sets: ``goman_khrabrov_jategaonkar_hysttau2`` and ``goman_khrabrov_jategaonkar_attas`` (Jategaonkar's
tanh-fit values, for an aircraft) and ``goman_khrabrov_naca0012_fit`` (tau_1, tau_2 fitted on the C_L of NACA 0012
frames 10022, 9302, 14208; ``tools/fit_rotorcraft.py``).

Integration: the lag is linear; the step applies the mid-point deficiency recursion (Leishman & Beddoes 1989; stable at
any step, second-order accurate; not the exact solution for an input linear over the step); ``rhs`` gives
``dX/dt`` for :mod:`dynstall.integrate`.  With the Kirchhoff closure the dynamics use the separation point of
C_N while the default drag and moment slopes are fitted against the C_L separation curve (a small inconsistency,
up to 5e-4 in the steady C_L).

References
----------
M. Goman and A. Khrabrov, "State-space representation of aerodynamic characteristics of an aircraft at high
angles of attack", Journal of Aircraft 31(5), 1056-1062, 1994.
R. V. Jategaonkar, *Flight Vehicle System Identification*, 2nd ed., AIAA, 2015 (tanh separation fit, drag and
moment closures; code ``chapter12/HystTau2.m``, ``chapter04/obs_TC27_attas_regStall.m``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import PolarError
from ..numerics import clip, deficiency, jit, lerp, mach_weight
from ._rotorcraft import TABLE_FIELDS, project, table_at
from .base import (
    SPEED_FLOOR,
    U_ALPHA,
    U_ALPHA_DOT,
    U_DT,
    U_MACH,
    U_SPEED,
    Y_CC,
    Y_CD,
    Y_CL,
    Y_CM,
    Y_CN,
    Y_F,
    Model,
    Parameters,
    kernel_tuple,
    kernel_values,
    param,
)

DEG = math.pi / 180.0


@dataclass(frozen=True, kw_only=True)
class GomanKhrabrovParameters(Parameters):
    """Parameters of the Goman–Khrabrov model (defaults tau_1 = 3, tau_2 = 5 c/U, ``docs/theory/goman_khrabrov.md``)."""

    tau1: float = param(3.0, "c/U", "relaxation time constant tau_1", lo=0.0, lo_open=True, hi=100.0, kernel="scalar")
    tau2: float = param(5.0, "c/U", "stall-delay time constant tau_2", lo=0.0, hi=100.0, kernel="scalar")
    tau2_mode: str = param(
        "always",
        doc="'always' (Goman-Khrabrov 1994) or 'downstroke' (tau_2 only while alpha_dot < 0, Jategaonkar)",
        choices=("always", "downstroke"),
        kernel="enum",
        kernel_name="tau2_down",
        kernel_values={"always": 0, "downstroke": 1},
    )
    x0: str = param(
        "polar",
        doc="static separation: 'polar' (from the static polar) or 'tanh' (Eq. 7.1)",
        choices=("polar", "tanh"),
        kernel="enum",
        kernel_name="x0_tanh",
        kernel_values={"polar": 0, "tanh": 1},
    )
    a1: float = param(20.0, "1/rad", "tanh fit steepness a1 (x0 = 'tanh')", lo=0.1, hi=500.0, kernel="scalar")
    alpha_star_deg: float = param(
        20.0,
        "deg",
        "tanh fit break angle alpha* (x0 = 'tanh')",
        lo=0.0,
        hi=60.0,
        kernel="scalar",
        kernel_name="alpha_star",
    )
    closure: str = param(
        "blend",
        doc="lift closure: 'blend' (X C_L,att + (1 - X) C_L,fs, exact static recovery) or 'kirchhoff' (C_N)",
        choices=("blend", "kirchhoff"),
        kernel="enum",
        kernel_name="closure",
        kernel_values={"blend": 0, "kirchhoff": 1},
    )
    cd_x: float = param(
        0.05, "-", "drag increment C_D,X per unit of separation (Eq. 7.2)", lo=-5.0, hi=5.0, kernel="per_mach"
    )
    cm_x: float = param(
        -0.1, "-", "moment increment C_M,X per unit of separation (Eq. 7.2)", lo=-5.0, hi=5.0, kernel="per_mach"
    )


#: The packed parameters: the Mach grid, chord, static tables, the tables of the static separation ``x_0`` and of
#: the attached and fully separated loads of the closure (``[n_mach, n_alpha]``), ``C_D0``, ``C_Nalpha`` and the
#: zero-lift angle of each polar, then the fields declared with the parameters (``param(kernel=...)``).
GKKernel = kernel_tuple(
    "GKKernel",
    GomanKhrabrovParameters,
    __name__,
    before=(
        *TABLE_FIELDS,
        ("cc_tab", np.ndarray),
        ("x0_tab", np.ndarray),
        ("att_tab", np.ndarray),
        ("fs_tab", np.ndarray),
        ("cd0", np.ndarray),
        ("cn_alpha", np.ndarray),
        ("alpha0", np.ndarray),
    ),
)


S_X, S_X0 = range(2)  # separation point; X0 at the previous sample (the step's input memory)
N_STATES = 2
(Y_X0, Y_ALPHA_D) = range(6, 8)
DIAGNOSTICS = ("x0_delayed", "alpha_delayed")


def closure_slopes(polar, f: np.ndarray) -> tuple[float, float]:
    """Least-squares ``C_D,X`` and ``C_M,X``: ``C_D - C_D0 ~ C_D,X (1 - f)``, ``C_M - C_M0 ~ C_M,X (1 - f) sign``.

    Over table points with ``|alpha| <= 30`` deg where ``f < 1``; (0.05, -0.1) (Jategaonkar's values) if none.
    """
    sel = (np.abs(polar.alpha) <= 30 * DEG) & (f < 1.0)
    if np.count_nonzero(sel) < 3:
        return 0.05, -0.1
    w = 1.0 - f[sel]
    s = np.sign(polar.alpha[sel] - polar.alpha0)
    cd_x = float(np.sum(w * (polar.cd[sel] - polar.cd0)) / np.sum(w * w))
    cm_x = float(np.sum(w * s * (polar.cm[sel] - polar.cm0)) / np.sum(w * w))
    return cd_x, cm_x


@jit
def delayed_angle(kp, alpha, adot, speed):
    """``alpha - tau_2 (c/U) alpha_dot`` (tau_2 only on the downstroke in the Jategaonkar mode)."""
    if kp.tau2_down == 1 and adot > 0.0:
        return alpha
    return alpha - kp.tau2 * kp.chord / speed * adot


@jit
def x_static(kp, a, im, wm):
    """Static separation point ``X0(a)``: polar table or the tanh fit (Eq. 7.1, symmetric about zero)."""
    if kp.x0_tanh == 1:
        return 0.5 * (1.0 - math.tanh(kp.a1 * (abs(a) - kp.alpha_star)))
    return clip(table_at(a, kp.alpha_grid, kp.x0_tab, im, wm), 0.0, 1.0)


@jit
def gk_rhs(kp, x, u, dx):
    """``dX/dt = (X0(alpha - tau_2 alpha_dot) - X)/(tau_1 c/U)`` (Eq. 7.3); the input memory is constant."""
    v = max(u[U_SPEED], SPEED_FLOOR)
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    target = x_static(kp, delayed_angle(kp, u[U_ALPHA], u[U_ALPHA_DOT], v), im, wm)
    dx[S_X] = (target - x[S_X]) / (kp.tau1 * kp.chord / v)
    dx[S_X0] = 0.0


@jit
def gk_outputs(kp, x, u, y):
    """Loads from the separation point ``X`` (blend or Kirchhoff closure; drag and moment Eq. 7.2)."""
    alpha = u[U_ALPHA]
    v = max(u[U_SPEED], SPEED_FLOOR)
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    g = kp.alpha_grid
    xs = clip(x[S_X], 0.0, 1.0)
    x0_here = x_static(kp, alpha, im, wm)
    cd0 = lerp(kp.cd0, im, wm)
    sgn = 1.0 if alpha >= lerp(kp.alpha0, im, wm) else -1.0
    cd = table_at(alpha, g, kp.cd_tab, im, wm) + lerp(kp.cd_x, im, wm) * (x0_here - xs)  # Eq. (7.2)
    cm = table_at(alpha, g, kp.cm_tab, im, wm) + sgn * lerp(kp.cm_x, im, wm) * (x0_here - xs)
    if kp.closure == 0:
        # X C_att + (1 - X) C_fs, written about the static polar so that X = X0 returns C_L,st exactly even
        # where the blend identity C_st = f C_att + (1 - f) C_fs is not exact (f clipped at 1 in the linear range)
        spread = table_at(alpha, g, kp.att_tab, im, wm) - table_at(alpha, g, kp.fs_tab, im, wm)
        cl = table_at(alpha, g, kp.cl_tab, im, wm) + (xs - x0_here) * spread
        project(cl, cd, cd0, alpha, y, Y_CN, Y_CC, Y_CL, Y_CD)
    else:
        sq = math.sqrt(xs)
        cn = table_at(alpha, g, kp.att_tab, im, wm) * 0.25 * (1.0 + sq) * (1.0 + sq)  # Kirchhoff (LC 1989 Eq. 20)
        cc = table_at(alpha, g, kp.cc_tab, im, wm)
        ca = math.cos(alpha)
        sa = math.sin(alpha)
        y[Y_CN] = cn
        y[Y_CC] = cc
        y[Y_CL] = cn * ca + cc * sa
        y[Y_CD] = cn * sa - cc * ca + cd0  # the normal force carries the drag change (no C_D,X term)
    y[Y_CM] = cm
    y[Y_F] = xs
    a_d = delayed_angle(kp, alpha, u[U_ALPHA_DOT], v)
    y[Y_X0] = x_static(kp, a_d, im, wm)
    y[Y_ALPHA_D] = a_d


@jit
def gk_step(kp, x, u, y):
    """Exact step of the linear lag for an input X0 linear over the step (Leishman & Beddoes 1989 deficiency)."""
    v = max(u[U_SPEED], SPEED_FLOOR)
    dt = u[U_DT]
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    target = x_static(kp, delayed_angle(kp, u[U_ALPHA], u[U_ALPHA_DOT], v), im, wm)
    if dt <= 0.0:
        x[S_X] = target
    else:
        r = dt / (kp.tau1 * kp.chord / v)
        d = deficiency(x[S_X0] - x[S_X], target - x[S_X0], r)
        x[S_X] = target - d
    x[S_X0] = target
    gk_outputs(kp, x, u, y)


@jit
def gk_init(kp, x, u, y):
    """Steady state at the input row ``u`` (``X = X0``)."""
    row = u.copy()
    row[U_DT] = 0.0
    gk_step(kp, x, row, y)


class GomanKhrabrov(Model):
    """Goman–Khrabrov (1994) separation-point model (registry name ``goman-khrabrov``).

    State: the separation point ``X`` (Eq. 7.3) and the previous static target (input memory of the exact
    step).  With ``x0 = "polar"`` and the blend closure the static C_L, C_D and C_M are recovered exactly at
    constant angle.
    """

    name = "goman-khrabrov"
    title = "Goman-Khrabrov (1994) separation-point lag with stall delay tau_2 (blend or Kirchhoff closure)"
    family = "separation lag"
    references = (
        "M. Goman and A. Khrabrov, State-space representation of aerodynamic characteristics of an aircraft at "
        "high angles of attack, J. Aircraft 31(5):1056-1062, 1994",
        "R. V. Jategaonkar, Flight Vehicle System Identification, 2nd ed., AIAA, 2015 (tanh fit, closures)",
    )
    kind = "continuous"
    Parameters = GomanKhrabrovParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("cd_x", "cm_x")
    init = staticmethod(gk_init)
    step = staticmethod(gk_step)
    rhs = staticmethod(gk_rhs)
    outputs = staticmethod(gk_outputs)
    n_continuous = 1  # X; the previous target is the exact step's input memory

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None):
        if polar is None:
            return cls.Parameters()
        cd_x, cm_x = closure_slopes(polar, polar.separation("cl").f)
        return cls.Parameters().replace(cd_x=cd_x, cm_x=cm_x)

    def pack(self) -> GKKernel:
        p = self.parameters
        fam = self.family
        if fam is None:
            raise PolarError(f"{self.name} needs a static polar")
        sched = self.schedule()
        grid = np.ascontiguousarray(fam.alpha_grid, dtype=float)
        if p.closure == "blend":
            seps = [pol.separation("cl") for pol in fam.polars]
            x0 = [s.f for s in seps]
            att = [s.c_att for s in seps]
            fs = [s.c_fs for s in seps]
        else:
            x0 = [pol.f_st for pol in fam.polars]
            att = [pol.cn_alpha * (pol.alpha - pol.alpha0) for pol in fam.polars]
            fs = [np.zeros_like(pol.alpha) for pol in fam.polars]

        def tab(rows):
            return np.ascontiguousarray(
                [np.interp(grid, pol.alpha, r) for pol, r in zip(fam.polars, rows, strict=True)], dtype=float
            )

        return GKKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            alpha_grid=grid,
            cl_tab=np.ascontiguousarray(fam.table("cl")),
            cd_tab=np.ascontiguousarray(fam.table("cd")),
            cm_tab=np.ascontiguousarray(fam.table("cm")),
            cc_tab=np.ascontiguousarray(fam.table("cc")),
            x0_tab=tab(x0),
            att_tab=tab(att),
            fs_tab=tab(fs),
            cd0=np.array([pol.cd0 for pol in fam.polars], dtype=float),
            cn_alpha=np.array([pol.cn_alpha for pol in fam.polars], dtype=float),
            alpha0=np.array([pol.alpha0 for pol in fam.polars], dtype=float),
            **kernel_values(p, sched),  # every parameter declared with param(kernel=...)
        )

    def max_step(self) -> float:
        return 2.0 * self.parameters.tau1

    def step_limit_reason(self) -> str:
        return "accuracy of the lag recursion (one relaxation time tau_1 per step)"
