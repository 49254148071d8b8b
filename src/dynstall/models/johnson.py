"""Pitch-rate stall-delay model after Johnson (CAMRAD / CAMRAD II) — a labelled reconstruction.

Public detail is the description in Nguyen & Johnson's CAMRAD II evaluation (AHS Forum 54, 1998): "a delayed angle of
attack proportional to the pitch rate and three delay parameters, one each for lift, drag, and pitching moment.
The leading edge vortex is modeled with two distinct lift and moment increments, initiated after the delayed
angle of attack reaches a prescribed dynamic stall angle"; and for every CAMRAD II stall model, "components of
the stalled loads from the values within the static airfoil tables based on a stall delayed angle of attack",
which "can include unsteady attached flow effects".  This module implements the reconstruction of
``docs/theory/johnson.md``:

* ``A = c alpha_dot/(2U)``; delayed angles (5.1) ``alpha_d,X = alpha - tau_X A`` with ``|tau_X A| <=
  Delta alpha_max``, ``X in {L, D, M}``;
* loads (5.2) ``C_X = C_X,att + [C_X,st(alpha_d,X) - C_X,lin(alpha_d,X)]``: the attached unsteady loads (here the
  Beddoes/LB indicial attached flow, the attached-flow option CAMRAD II uses in its rotor runs) plus the stall
  component of the static table at the delayed angle.  With ``C_L,lin = C_Lalpha (alpha - alpha0)``,
  ``C_L = C_L,st(alpha_d,L) + C_Lalpha (alpha_E - alpha_d,L) + C_N^I``; ``C_D,lin = C_D0`` gives
  ``C_D = C_D,st(alpha_d,D)``; ``C_M = C_M,st(alpha_d,M) + C_Malpha (alpha - alpha_d,M) + C_M,att``;
* vortex pulses (5.3): at the first step with ``alpha_d,L`` beyond the dynamic stall angle ``alpha_ds`` while
  pitching away from zero lift, a clock ``s`` (semichords) starts; ``Delta C_L,v = Delta C_Lmax g(s/S_L)``,
  ``Delta C_M,v = Delta C_Mmin g((s - s_M)/S_M)`` with ``g(x) = sin(pi x)`` on [0, 1]; the model re-arms when
  ``alpha_d,L`` is back below ``alpha_ds - Delta alpha_re``.  Both signs of the angle are treated alike (the
  pulses take the sign of the stall side).  ``alpha_ds = alpha_ss + Delta alpha_ds``, ``alpha_ss`` the static
  stall angle (angle of the maximum static C_L) at the current Mach number.

At constant angle ``A = 0``, ``alpha_E = alpha`` and the pulses are off, so the static tables are returned exactly.
The defaults of the delays and pulse parameters are a least-squares fit to NACA 0012 data (McAlister et al. 1982
frames 10022, 9302 and 14208; ``tools/fit_rotorcraft.py``, parameter set ``johnson_naca0012_fit``); they are
not CAMRAD's values, which are not public.

References
----------
W. Johnson, "The effect of dynamic stall on the response and airloading of helicopter rotor blades", Journal of
the American Helicopter Society 14(2), 1969.
W. Johnson, "Rotorcraft aerodynamics models for a comprehensive analysis", AHS 54th Annual Forum, 1998.
K. Nguyen and W. Johnson, AHS Forum 54, 1998.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..numerics import clip, jit, lerp, wrap_pi
from ._rotorcraft import (
    N_ATTACHED,
    STATIC_TABLE_FIELDS,
    IndicialParameters,
    beddoes_attached,
    cm_slope,
    project,
    static_table_values,
    step_inputs,
    table_at,
)
from .base import (
    STARTS,
    U_ALPHA,
    U_ALPHA_DOT,
    U_MACH,
    U_Q,
    U_Q_DOT,
    Y_CC,
    Y_CD,
    Y_CL,
    Y_CM,
    Y_CN,
    Y_F,
    Model,
    kernel_tuple,
    kernel_values,
    param,
)

DEG = math.pi / 180.0

#: Fitted defaults (tools/fit_rotorcraft.py; data/parameters/johnson_naca0012_fit.toml holds the provenance).
FIT = dict(
    tau_l=3.743871141890574,
    tau_d=1.482279404778846,
    tau_m=1.2274510378547872,
    dalpha_ds_deg=0.0016904900841677925,
    dcl_max=0.8634944603087455,
    s_l=8.271568226181246,
    dcm_min=-0.18559744535391992,
    s_m=2.44750413934446,
    s_m_width=4.98185399937887,
)


@dataclass(frozen=True, kw_only=True)
class JohnsonParameters(IndicialParameters):
    """Parameters of the Johnson-type reconstruction (defaults: least-squares fit to NACA 0012).

    The unfitted starting values: ``tau_L = tau_D = 3``, ``tau_M = 1``, ``Delta alpha_max = 8 deg``,
    ``alpha_ds = alpha_ss``, ``Delta C_Lmax = 0.8``, ``S_L = 8``, ``Delta C_Mmin = -0.25``, ``s_M = 2``, ``S_M = 5``,
    ``Delta alpha_re = 2 deg``.
    """

    cl_alpha: float = param(2.0 * math.pi, "1/rad", "lift slope of the linear extension C_Llin", lo=0.0,
                            kernel="per_mach")  # fmt: skip
    cm_alpha: float = param(0.0, "1/rad", "moment slope of the linear extension C_Mlin", lo=-5.0, hi=5.0,
                            kernel="per_mach")  # fmt: skip
    alpha_ss_deg: float = param(13.0, "deg", "static stall angle, positive side (angle of max C_L)", lo=0.5, hi=40.0,
                                kernel="per_mach", kernel_name="alpha_ss")  # fmt: skip
    alpha_ss_neg_deg: float = param(-13.0, "deg", "static stall angle, negative side (angle of min C_L)", lo=-40.0,
                                    hi=-0.5, kernel="per_mach", kernel_name="alpha_ss_neg")  # fmt: skip
    tau_l: float = param(FIT["tau_l"], "-", "lift stall delay tau_L: alpha_d,L = alpha - tau_L A", lo=0.0, hi=50.0)
    tau_d: float = param(FIT["tau_d"], "-", "drag stall delay tau_D", lo=0.0, hi=50.0)
    tau_m: float = param(FIT["tau_m"], "-", "moment stall delay tau_M", lo=0.0, hi=50.0)
    dalpha_max_deg: float = param(8.0, "deg", "limit on |tau_X A|", lo=0.0, hi=30.0, kernel="scalar",
                                  kernel_name="dalpha_max")  # fmt: skip
    dalpha_ds_deg: float = param(FIT["dalpha_ds_deg"], "deg", "dynamic stall angle alpha_ds = alpha_ss + this",
                                 lo=-10.0, hi=20.0, kernel="scalar", kernel_name="dalpha_ds")  # fmt: skip
    dalpha_re_deg: float = param(2.0, "deg", "re-arm below alpha_ds - dalpha_re", lo=0.0, hi=20.0, kernel="scalar",
                                 kernel_name="dalpha_re")  # fmt: skip
    dcl_max: float = param(FIT["dcl_max"], "-", "vortex lift pulse amplitude Delta C_Lmax", lo=-5.0, hi=5.0,
                           kernel="scalar")  # fmt: skip
    s_l: float = param(FIT["s_l"], "semichords", "vortex lift pulse duration S_L", lo=0.1, hi=100.0, kernel="scalar")
    dcm_min: float = param(FIT["dcm_min"], "-", "vortex moment pulse amplitude Delta C_Mmin", lo=-5.0, hi=5.0,
                           kernel="scalar")  # fmt: skip
    s_m: float = param(FIT["s_m"], "semichords", "delay of the moment pulse s_M", lo=0.0, hi=100.0, kernel="scalar")
    s_m_width: float = param(FIT["s_m_width"], "semichords", "moment pulse duration S_M", lo=0.1, hi=100.0,
                             kernel="scalar")  # fmt: skip


#: The packed parameters: the static tables (:data:`~dynstall.models._rotorcraft.STATIC_TABLE_FIELDS`), the fields
#: declared with the parameters (``param(kernel=...)``: the indicial constants, the per-Mach slopes and stall angles
#: in radians, the pulse constants) and the delays ``tau = (tau_L, tau_D, tau_M)`` of Eq. (5.1).
JohnsonKernel = kernel_tuple(
    "JohnsonKernel", JohnsonParameters, __name__, before=STATIC_TABLE_FIELDS, after=(("tau", np.ndarray),)
)


S_CLOCK = N_ATTACHED  # vortex clock s [semichords], < 0 when idle
S_SIDE = N_ATTACHED + 1  # +1 / -1 stall side of the running pulse
S_ARMED = N_ATTACHED + 2
N_STATES = N_ATTACHED + 3
(Y_ALPHA_E, Y_ALPHA_DL, Y_ALPHA_DM, Y_CLV, Y_CMV, Y_CLOCK) = range(6, 12)
DIAGNOSTICS = ("alpha_e", "alpha_d_lift", "alpha_d_moment", "cl_v", "cm_v", "vortex_clock")


@jit
def pulse(xx):
    """``g(x) = sin(pi x)`` on [0, 1], 0 elsewhere (Eq. 5.3 of ``docs/theory/johnson.md``)."""
    if 0.0 <= xx <= 1.0:
        return math.sin(math.pi * xx)
    return 0.0


@jit
def johnson_step(kp, x, u, y):
    """One step of the Johnson-type model (delayed angles, static tables, attached front end, vortex pulses)."""
    alpha = u[U_ALPHA]
    adot = u[U_ALPHA_DOT]
    mach = u[U_MACH]
    v, dt, c_over_v, ds, im, wm = step_inputs(u, kp.chord, kp.mach_grid, mach)
    first = dt <= 0.0  # the steady start, tested as `STARTS and first` (dynstall.models.base.STARTS)
    cl_alpha = lerp(kp.cl_alpha, im, wm)
    alpha_e, cni, cm_att = beddoes_attached(
        kp, x, 0, alpha, adot, u[U_Q], u[U_Q_DOT], mach, ds, c_over_v, first, cl_alpha
    )
    a_rate = kp.chord * adot / (2.0 * v)
    ad_l = alpha - clip(kp.tau[0] * a_rate, -kp.dalpha_max, kp.dalpha_max)  # Eq. (5.1)
    ad_d = alpha - clip(kp.tau[1] * a_rate, -kp.dalpha_max, kp.dalpha_max)
    ad_m = alpha - clip(kp.tau[2] * a_rate, -kp.dalpha_max, kp.dalpha_max)
    # vortex pulses, Eq. (5.3)
    a_pos = lerp(kp.alpha_ss, im, wm) + kp.dalpha_ds
    a_neg = lerp(kp.alpha_ss_neg, im, wm) - kp.dalpha_ds
    if STARTS and first:
        x[S_CLOCK] = -1.0
        x[S_SIDE] = 0.0
        x[S_ARMED] = 1.0
    else:
        if x[S_CLOCK] >= 0.0:
            x[S_CLOCK] += ds
            if x[S_CLOCK] > max(kp.s_l, kp.s_m + kp.s_m_width):
                x[S_CLOCK] = -1.0
        if x[S_ARMED] > 0.5:
            if ad_l >= a_pos and a_rate > 0.0:
                x[S_CLOCK] = 0.0
                x[S_SIDE] = 1.0
                x[S_ARMED] = 0.0
            elif ad_l <= a_neg and a_rate < 0.0:
                x[S_CLOCK] = 0.0
                x[S_SIDE] = -1.0
                x[S_ARMED] = 0.0
        elif a_neg + kp.dalpha_re < ad_l < a_pos - kp.dalpha_re:
            x[S_ARMED] = 1.0
    clv = 0.0
    cmv = 0.0
    if x[S_CLOCK] >= 0.0:
        s = x[S_CLOCK]
        clv = x[S_SIDE] * kp.dcl_max * pulse(s / kp.s_l)
        cmv = x[S_SIDE] * kp.dcm_min * pulse((s - kp.s_m) / kp.s_m_width)
    g = kp.alpha_grid
    cl = table_at(ad_l, g, kp.cl_tab, im, wm) + cl_alpha * wrap_pi(alpha_e - ad_l) + cni + clv  # Eq. (5.2)
    cd = table_at(ad_d, g, kp.cd_tab, im, wm)
    cm = table_at(ad_m, g, kp.cm_tab, im, wm) + lerp(kp.cm_alpha, im, wm) * (alpha - ad_m) + cm_att + cmv
    project(cl, cd, lerp(kp.cd0, im, wm), alpha, y, Y_CN, Y_CC, Y_CL, Y_CD)
    y[Y_CM] = cm
    y[Y_F] = table_at(ad_l, g, kp.f_tab, im, wm)
    y[Y_ALPHA_E] = alpha_e
    y[Y_ALPHA_DL] = ad_l
    y[Y_ALPHA_DM] = ad_m
    y[Y_CLV] = clv
    y[Y_CMV] = cmv
    y[Y_CLOCK] = x[S_CLOCK]


class Johnson(Model):
    """Pitch-rate stall-delay model after Johnson (CAMRAD), labelled reconstruction (registry name ``johnson``).

    States: the Beddoes attached-flow deficiencies, the vortex-pulse clock, its side and the arming flag.
    Steady state: the static tables exactly.
    """

    name = "johnson"
    title = "Johnson-type (after CAMRAD/CAMRAD II): pitch-rate stall delays, vortex pulses (reconstruction, fitted)"
    family = "stall delay"
    provenance = "reconstruction"
    fitted_on = ("NACA 0012",)  # defaults fitted on McAlister et al. (1982) frames
    references = (
        "reconstruction after W. Johnson, The effect of dynamic stall on the response and airloading of helicopter "
        "rotor blades, J. American Helicopter Society 14(2), 1969, and Rotorcraft aerodynamics models for a "
        "comprehensive analysis, AHS Forum 54, 1998, from the description in K. Nguyen and W. Johnson, AHS Forum "
        "54, 1998 (``docs/theory/johnson.md``); defaults fitted to NACA 0012 (McAlister et al. 1982)",
    )
    kind = "discrete"
    Parameters = JohnsonParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("cl_alpha", "cm_alpha", "alpha_ss_deg", "alpha_ss_neg_deg")
    step = staticmethod(johnson_step)

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None):
        if polar is None:
            return cls.Parameters()
        sel = np.flatnonzero(np.abs(polar.alpha) <= 30 * DEG)
        a_min = float(polar.alpha[sel][np.argmin(polar.cl[sel])])
        return cls.Parameters().replace(
            cl_alpha=polar.cl_alpha,
            cm_alpha=cm_slope(polar),
            alpha_ss_deg=polar.alpha_cl_max / DEG,
            alpha_ss_neg_deg=a_min / DEG,
        )

    def pack(self) -> JohnsonKernel:
        p = self.parameters
        return JohnsonKernel(
            **static_table_values(self, "its stalled loads come from the static tables"),
            **kernel_values(p, self.schedule()),  # every parameter declared with param(kernel=...)
            tau=np.array([p.tau_l, p.tau_d, p.tau_m]),
        )

    def max_step(self) -> float:
        p = self.parameters
        return min(2.0, 0.5 * p.s_l, 0.5 * p.s_m_width)

    def step_limit_reason(self) -> str:
        return "resolution of the vortex pulses and of the indicial deficiency recursions"
