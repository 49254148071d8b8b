"""Sheng, Galbraith & Coton (2008) modified Leishman–Beddoes model for low Mach numbers ("SGC").

The Leishman–Beddoes structure with a different stall-onset criterion, separation point and vortex lift
(``docs/theory/sheng.md``, which reconciles three implementations: turbinesFoam ``LeishmanBeddoesSGC``, Pancini's
"interpretation of Sheng et al." and dstoolbox; the 2008 paper itself was not readable).  Equations (numbers of
``docs/theory/sheng.md`` items):

1. attached flow: the Beddoes/LB indicial front end (``alpha_E``, ``C_N^C = C_Nalpha (alpha_E - alpha0)``,
   ``C_N^I`` and the attached unsteady moment), :func:`dynstall.models._rotorcraft.beddoes_attached`, as in
   dstoolbox (turbinesFoam's three-pole variant carries a known bug);
2. stall onset on a lagged angle: ``D_alpha,n = D_alpha,n-1 e^{-ds/T_alpha} + (alpha_n - alpha_n-1)
   e^{-ds/(2 T_alpha)}``, ``alpha' = alpha - D_alpha``; ``r = alpha_dot c/(2V)``;
   ``alpha_cr = alpha_ds0`` if ``|r| >= r0`` else ``alpha_ss + (alpha_ds0 - alpha_ss) |r|/r0``; the vortex clock
   runs while ``alpha'`` is beyond ``alpha_cr`` (V23);
3. separation point from ``alpha'`` with a pitch-rate-shifted break angle: ``f' = f_st(alpha' - s Delta alpha1)``,
   ``Delta alpha1 = (alpha_ds0 - alpha_ss) min(|r|/r0, 1)``, ``s = +1`` while pitching away from zero lift and
   ``-1`` toward it (Pancini's ``sign(alpha q)``; ``break_shift = "upstroke"`` applies the shift on the upstroke
   only); ``f_st`` is the Kirchhoff separation of the static ``C_N`` (shifting its argument is the same as shifting
   Sheng's ``alpha1``); ``f''`` is the ``T_f`` lag of ``f'``;
4. vortex lift as a modulated excess of separation: ``C_N^v = B1 (f'' - f_st(alpha)) V_x``,
   ``V_x = sin^{3/2}(pi tau_v/(2 T_vl))`` for ``tau_v <= T_vl``, ``cos^2(pi (tau_v - T_vl)/T_v)`` up to
   ``T_vl + T_v/2``, 0 after (a new vortex starts if the section is still stalled);
   ``C_N = C_Nalpha (alpha_E - alpha0) ((1 + sqrt f'')/2)^2 + C_N^I + C_N^v``;
5. chord force ``C_C = eta C_Nalpha (alpha_E - alpha0) tan(alpha_E) (sqrt(f'') f''^Phi - E0)`` with
   ``Phi = D_f C_Nalpha (|alpha'| - alpha_cr)`` while stalled, 0 otherwise (Pancini's stalled form; ``D_f = 4``);
6. moment ``C_M = [K0 + K1 (1 - f'') + K2 sin(pi f''^m)] C_N,ref + C_M0 + C_M^v + C_M,att`` with the Kirchhoff-reduced
   ``C_N,ref`` (reproduces the static moment) and ``C_M^v = -B2 (1 - cos(pi min(tau_v/T_vl, 1))) C_N^v``;
7. far from attached flow the circulatory loads (all but ``C_N^I`` and ``C_M,att``) blend into the static polar at
   ``alpha``, with the weight ``(1 + cos(pi (d - d_1)/(d_2 - d_1)))/2`` of ``d = |alpha - alpha0|`` between
   ``d_1 = static_from_deg`` (60) and ``d_2 = static_beyond_deg`` (90): the Kirchhoff law of item 4 is linear in
   ``alpha_E - alpha0``, so beyond the stall range it exceeds the static ``C_N`` (``C_Nalpha (alpha_E - alpha0)/4``
   once ``f''`` is 0) and, with ``alpha_E`` wrapped to +-180 deg, it would jump by ``pi C_Nalpha/2`` (5.3 on the
   NACA 0012 polar) where a slow motion crosses +-180 deg (reverse flow).  Like OpenFAST's ``UACutout`` blend
   (its UnsteadyAero documentation); unchanged up to 60 deg.

Choice of the vortex-moment sign (where the sources disagree): **negative** (nose-down), as in Pancini's implementation
and as the physics requires — the vortex centre of pressure moves aft of the quarter chord while it convects, so
its lift produces a nose-down moment (the LB89 vortex term ``-x_cp C_N^v`` has the same sign).  turbinesFoam's
``+B2`` is offered as ``vortex_moment_sign = "turbinesfoam"``.

Defaults: the NACA 0012 row at M = 0.30 of the low-Mach table in Pancini's ``airfoil_parameters_BLS.m`` (very
likely Sheng et al.'s published Glasgow-data table, attribution not checked): ``T_alpha 1.0``,
``T_f 3.5``, ``T_vl 4.0``, ``r0 0.014``, ``B1 0.7``, ``B2 0.25``, ``E0 0.04``, ``alpha_ds0 - alpha_ss = 3.0 deg``;
``T_v = 11`` and ``eta = 0.975`` from turbinesFoam.  The airfoil quantities (``C_Nalpha``, ``alpha0``, ``alpha_ss``
= angle of the static C_L maximum, the centre-of-pressure fit) come from the polar.  By design (``E0``) the chord
force, hence C_L and C_D, does not return exactly to the static polar at constant angle; C_N and C_M do.

References
----------
W. Sheng, R. A. McD. Galbraith and F. N. Coton, "A modified dynamic stall model for low Mach numbers", Journal
of Solar Energy Engineering 130(3), 031013, 2008.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, PolarError
from ..numerics import blend_weight, clip, deficiency, jit, lerp, wrap_pi
from ._rotorcraft import N_ATTACHED, IndicialParameters, beddoes_attached, step_inputs, table_at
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


@dataclass(frozen=True, kw_only=True)
class ShengParameters(IndicialParameters):
    """Parameters of the Sheng–Galbraith–Coton model (defaults: NACA 0012, M = 0.3 row, see module docs)."""

    cn_alpha: float = param(
        0.128 / DEG, "1/rad", "normal-force slope C_Nalpha", lo=0.0, lo_open=True, kernel="per_mach"
    )
    alpha0_deg: float = param(0.0, "deg", "zero-lift angle", lo=-30.0, hi=30.0, kernel="per_mach", kernel_name="alpha0")
    cd0: float = param(0.005, "-", "drag at zero lift C_D0", lo=-0.1, hi=1.0, kernel="per_mach")
    cm0: float = param(0.0, "-", "moment at zero lift C_M0", lo=-1.0, hi=1.0, kernel="per_mach")
    alpha_ss_deg: float = param(
        13.5, "deg", "static stall angle, positive side", lo=0.5, hi=40.0, kernel="per_mach", kernel_name="alpha_ss"
    )
    alpha_ss_neg_deg: float = param(
        -13.5,
        "deg",
        "static stall angle, negative side",
        lo=-40.0,
        hi=-0.5,
        kernel="per_mach",
        kernel_name="alpha_ss_neg",
    )
    k0: float = param(0.01, "-", "centre-of-pressure fit K0", lo=-0.5, hi=0.5, kernel="per_mach")
    k1: float = param(-0.14, "-", "centre-of-pressure fit K1", lo=-2.0, hi=2.0, kernel="per_mach")
    k2: float = param(0.04, "-", "centre-of-pressure fit K2", lo=-2.0, hi=2.0, kernel="per_mach")
    m: float = param(2.0, "-", "centre-of-pressure fit exponent m", lo=0.1, hi=10.0, kernel="scalar")
    dalpha_ds_deg: float = param(
        3.0,
        "deg",
        "alpha_ds0 - alpha_ss: dynamic stall angle excess at r >= r0",
        lo=0.0,
        hi=20.0,
        kernel="scalar",
        kernel_name="dalpha_ds",
    )
    r0: float = param(
        0.014, "-", "reduced pitch rate r0 at which alpha_cr reaches alpha_ds0", lo=1e-5, hi=1.0, kernel="scalar"
    )
    t_alpha: float = param(
        1.0, "semichords", "lag T_alpha of the onset angle alpha'", lo=0.01, hi=100.0, kernel="scalar"
    )
    tf: float = param(3.5, "semichords", "separation-point lag T_f", lo=0.01, hi=100.0, kernel="scalar")
    tvl: float = param(4.0, "semichords", "vortex convection time T_vl", lo=0.1, hi=100.0, kernel="scalar")
    tv: float = param(11.0, "semichords", "vortex decay time T_v", lo=0.1, hi=100.0, kernel="scalar")
    vb1: float = param(
        0.7, "-", "vortex lift gain B1 (named vb1: b1 is the indicial exponent)", lo=0.0, hi=20.0, kernel="scalar"
    )
    vb2: float = param(
        0.25, "-", "vortex moment gain B2 (named vb2: b2 is the indicial exponent)", lo=0.0, hi=5.0, kernel="scalar"
    )
    e0: float = param(0.04, "-", "chord-force offset E0", lo=0.0, hi=1.0, kernel="scalar")
    eta: float = param(0.975, "-", "chord-force recovery factor eta", lo=0.0, hi=1.0, kernel="scalar")
    df: float = param(
        4.0,
        "-",
        "post-stall chord-force drop D_f: f''^(D_f C_Nalpha (|alpha'| - alpha_cr))",
        lo=0.0,
        hi=100.0,
        kernel="scalar",
    )
    break_shift: str = param(
        "signed",
        doc="break-angle shift: 'signed' (+ away from zero lift, - toward it; Pancini) or 'upstroke' (dstoolbox)",
        choices=("signed", "upstroke"),
        kernel="enum",
        kernel_name="shift_signed",
        kernel_values={"signed": 1, "upstroke": 0},
    )
    vortex_moment_sign: str = param(
        "nose-down",
        doc="vortex moment: 'nose-down' (-B2, Pancini, default) or 'turbinesfoam' (+B2)",
        choices=("nose-down", "turbinesfoam"),
        kernel="enum",
        kernel_name="moment_sign",
        kernel_values={"nose-down": -1.0, "turbinesfoam": 1.0},
    )
    static_from_deg: float = param(
        60.0,
        "deg",
        "|alpha - alpha0| where the circulatory loads start to blend into the static polar",
        lo=0.0,
        hi=180.0,
        kernel="scalar",
        kernel_name="static_from",
    )
    static_beyond_deg: float = param(
        90.0,
        "deg",
        "|alpha - alpha0| beyond which the circulatory loads are the static polar's (reverse flow)",
        lo=0.0,
        hi=180.0,
        kernel="scalar",
        kernel_name="static_beyond",
    )

    def check(self) -> None:
        if not self.static_from_deg < self.static_beyond_deg:
            raise ParameterError(
                f"static_from_deg must be below static_beyond_deg, got {self.static_from_deg} and "
                f"{self.static_beyond_deg}"
            )


#: The packed parameters: the Mach grid, chord and separation-point table, the fields declared with the parameters
#: (``param(kernel=...)``: the indicial constants, the per-Mach airfoil quantities, the lags and gains, the options),
#: then the static tables the loads blend into far from attached flow (item 7).
ShengKernel = kernel_tuple(
    "ShengKernel",
    ShengParameters,
    __name__,
    before=(("mach_grid", np.ndarray), ("chord", float), ("alpha_grid", np.ndarray), ("f_tab", np.ndarray)),
    after=(("cn_tab", np.ndarray), ("cc_tab", np.ndarray), ("cm_tab", np.ndarray)),
)


S_DALPHA = N_ATTACHED
S_ALPHA = N_ATTACHED + 1
S_DF = N_ATTACHED + 2
S_FP = N_ATTACHED + 3
S_TAU = N_ATTACHED + 4
N_STATES = N_ATTACHED + 5
(Y_ALPHA_E, Y_ALPHA_LAG, Y_ALPHA_CR, Y_F_PRIME, Y_CNV, Y_CMV, Y_TAU) = range(6, 13)
DIAGNOSTICS = ("alpha_e", "alpha_lagged", "alpha_cr", "f_prime", "cn_v", "cm_v", "tau_v")


@jit
def critical_angle(a_ss, dalpha_ds, r, r0):
    """``alpha_cr(r)`` of ``docs/theory/sheng.md`` (one side; ``a_ss`` and the result measured from alpha0)."""
    ra = abs(r)
    if ra >= r0:
        return a_ss + dalpha_ds
    return a_ss + dalpha_ds * ra / r0


@jit
def vortex_shape(tau, tvl, tv):
    """``V_x(tau_v)``: ``sin^{3/2}`` rise over ``T_vl``, ``cos^2`` decay over ``T_v/2``."""
    if tau <= 0.0:
        return 0.0
    if tau <= tvl:
        return math.sin(0.5 * math.pi * tau / tvl) ** 1.5
    if tau <= tvl + 0.5 * tv:
        c = math.cos(math.pi * (tau - tvl) / tv)
        return c * c
    return 0.0


@jit
def sheng_step(kp, x, u, y):
    """One step of the Sheng–Galbraith–Coton model (items 1-6 of the module docstring)."""
    alpha = u[U_ALPHA]
    adot = u[U_ALPHA_DOT]
    mach = u[U_MACH]
    _v, dt, c_over_v, ds, im, wm = step_inputs(u, kp.chord, kp.mach_grid, mach)
    first = dt <= 0.0  # the steady start, tested as `STARTS and first` (dynstall.models.base.STARTS)
    cn_alpha = lerp(kp.cn_alpha, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    # 1. attached flow
    alpha_e, cni, cm_att = beddoes_attached(
        kp, x, 0, alpha, adot, u[U_Q], u[U_Q_DOT], mach, ds, c_over_v, first, cn_alpha
    )
    # 2. lagged onset angle and critical angle
    dalpha = 0.0 if STARTS and first else wrap_pi(alpha - x[S_ALPHA])
    x[S_DALPHA] = 0.0 if STARTS and first else deficiency(x[S_DALPHA], dalpha, ds / kp.t_alpha)
    x[S_ALPHA] = alpha
    a_lag = wrap_pi(alpha - x[S_DALPHA] - alpha0)  # alpha' measured from alpha0
    r = 0.5 * c_over_v * adot
    if a_lag >= 0.0:
        a_cr = critical_angle(lerp(kp.alpha_ss, im, wm) - alpha0, kp.dalpha_ds, r, kp.r0)
    else:
        a_cr = critical_angle(alpha0 - lerp(kp.alpha_ss_neg, im, wm), kp.dalpha_ds, r, kp.r0)
    stalled = abs(a_lag) > a_cr
    # 3. separation point at the lagged angle with the shifted break angle, then the T_f lag
    side = 1.0 if a_lag >= 0.0 else -1.0
    shift = kp.dalpha_ds * min(abs(r) / kp.r0, 1.0)
    away = r * side > 0.0
    if not away:
        shift = -shift if kp.shift_signed == 1 else 0.0
    fp = table_at(alpha0 + a_lag - side * shift, kp.alpha_grid, kp.f_tab, im, wm)
    dfp = 0.0 if STARTS and first else fp - x[S_FP]
    x[S_FP] = fp
    x[S_DF] = 0.0 if STARTS and first else deficiency(x[S_DF], dfp, ds / kp.tf)
    fpp = clip(fp - x[S_DF], 0.0, 1.0)
    # 4. vortex clock and vortex lift
    tau = 0.0 if STARTS and first else x[S_TAU]
    if stalled or tau > 0.0:
        tau += ds
        if tau > kp.tvl + 0.5 * kp.tv:
            tau = ds if stalled else 0.0
    x[S_TAU] = tau
    sqf = math.sqrt(fpp)
    kn = 0.25 * (1.0 + sqf) * (1.0 + sqf)
    f_here = table_at(alpha, kp.alpha_grid, kp.f_tab, im, wm)
    sgn = 1.0 if wrap_pi(alpha_e - alpha0) >= 0.0 else -1.0
    cnv = sgn * kp.vb1 * (fpp - f_here) * vortex_shape(tau, kp.tvl, kp.tv)
    cn_ref = cn_alpha * kn * (alpha_e - alpha0)
    cn = cn_ref + cni + cnv
    # 5. chord force
    ae_t = clip(alpha_e, -1.047, 1.047)
    drop = 1.0
    if stalled and fpp > 0.0:
        drop = fpp ** (kp.df * cn_alpha * (abs(a_lag) - a_cr))  # Pancini's stalled chord force
    cc = kp.eta * cn_alpha * (alpha_e - alpha0) * math.tan(ae_t) * (sqf * drop - kp.e0)
    # 6. moment
    xcp = lerp(kp.k0, im, wm) + lerp(kp.k1, im, wm) * (1.0 - fpp) + lerp(kp.k2, im, wm) * math.sin(math.pi * fpp**kp.m)
    cmv = kp.moment_sign * kp.vb2 * (1.0 - math.cos(math.pi * min(tau / kp.tvl, 1.0))) * cnv
    cm = xcp * cn_ref + lerp(kp.cm0, im, wm) + cmv + cm_att
    # 7. far from attached flow (deep stall, reverse flow), the static polar: the Kirchhoff law above is linear in
    # alpha_E - alpha0, which is wrapped to +-pi, so through +-180 deg it would jump by 2 pi C_Nalpha/4
    w = blend_weight(abs(wrap_pi(alpha - alpha0)), kp.static_from, kp.static_beyond)
    if w < 1.0:
        cn = w * (cn - cni) + (1.0 - w) * table_at(alpha, kp.alpha_grid, kp.cn_tab, im, wm) + cni
        cc = w * cc + (1.0 - w) * table_at(alpha, kp.alpha_grid, kp.cc_tab, im, wm)
        cm = w * (cm - cm_att) + (1.0 - w) * table_at(alpha, kp.alpha_grid, kp.cm_tab, im, wm) + cm_att
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    y[Y_CN] = cn
    y[Y_CC] = cc
    y[Y_CL] = cn * ca + cc * sa
    y[Y_CD] = cn * sa - cc * ca + lerp(kp.cd0, im, wm)
    y[Y_CM] = cm
    y[Y_F] = fpp
    y[Y_ALPHA_E] = alpha_e
    y[Y_ALPHA_LAG] = alpha0 + a_lag
    y[Y_ALPHA_CR] = alpha0 + side * a_cr
    y[Y_F_PRIME] = fp
    y[Y_CNV] = cnv
    y[Y_CMV] = cmv
    y[Y_TAU] = tau


class Sheng(Model):
    """Sheng–Galbraith–Coton (2008) low-Mach Leishman–Beddoes model (registry name ``sheng``).

    States: the Beddoes attached-flow deficiencies, the onset-angle deficiency ``D_alpha``, the separation-point
    deficiency, ``f'`` and the vortex clock.  Steady state: the static C_N (Kirchhoff) and the centre-of-pressure
    fit of the static C_M; C_L and C_D differ by the model's chord force (``E0``), see the module docstring.
    """

    name = "sheng"
    title = "Sheng-Galbraith-Coton (2008) low-Mach Leishman-Beddoes: lagged-angle stall onset, alpha_cr(r)"
    family = "Beddoes-Leishman"
    references = (
        "W. Sheng, R. A. McD. Galbraith and F. N. Coton, A modified dynamic stall model for low Mach numbers, "
        "J. Solar Energy Engineering 130(3):031013, 2008",
        "J. G. Leishman and T. S. Beddoes, A semi-empirical model for dynamic stall, J. American Helicopter "
        "Society 34(3):3-17, 1989",
    )
    kind = "discrete"
    Parameters = ShengParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("cn_alpha", "alpha0_deg", "cd0", "cm0", "alpha_ss_deg", "alpha_ss_neg_deg", "k0", "k1", "k2")
    steady_tolerance = {"cn": 0.01, "cm": 0.015}
    #: Kirchhoff/indicial formulation linear in alpha_E - alpha0: meant for abs(alpha) <= 45 deg (see beddoes-leishman)
    alpha_limit_deg = 45.0
    step = staticmethod(sheng_step)

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None):
        if polar is None:
            return cls.Parameters()
        sel = np.flatnonzero(np.abs(polar.alpha) <= 30 * DEG)
        a_min = float(polar.alpha[sel][np.argmin(polar.cl[sel])])
        cp = polar.fit_center_of_pressure()
        return cls.Parameters().replace(
            cn_alpha=polar.cn_alpha,
            alpha0_deg=polar.alpha0 / DEG,
            cd0=polar.cd0,
            cm0=polar.cm0,
            alpha_ss_deg=polar.alpha_cl_max / DEG,
            alpha_ss_neg_deg=a_min / DEG,
            k0=cp.k0,
            k1=cp.k1,
            k2=cp.k2,
            m=cp.m,
        )

    def pack(self) -> ShengKernel:
        if self.family is None:
            raise PolarError(f"{self.name} needs a static polar (separation point from the static C_N)")
        fam = self.family
        return ShengKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            alpha_grid=np.ascontiguousarray(fam.alpha_grid, dtype=float),
            f_tab=np.ascontiguousarray(fam.table(lambda pol: pol.f_st), dtype=float),
            **kernel_values(self.parameters, self.schedule()),  # every parameter declared with param(kernel=...)
            cn_tab=np.ascontiguousarray(fam.table("cn"), dtype=float),
            cc_tab=np.ascontiguousarray(fam.table("cc"), dtype=float),
            cm_tab=np.ascontiguousarray(fam.table("cm"), dtype=float),
        )

    def max_step(self) -> float:
        p = self.parameters
        return min(p.t_alpha, p.tf, p.tvl, 2.0)

    def step_limit_reason(self) -> str:
        return "the smallest of T_alpha, T_f and T_vl (accuracy of the deficiency recursions)"
