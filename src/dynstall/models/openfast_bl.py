"""OpenFAST's two Beddoes–Leishman variants: González (UAMod 2) and Minnema/Pierce (UAMod 3).

These reproduce OpenFAST v5.0.0 UnsteadyAero exactly, quirks included, so that OpenFAST users get
OpenFAST's numbers from dynstall (tests/test_openfast_parity.py: within 1e-3 of OpenFAST's output files).
They sit next to the core's Leishman & Beddoes (1989) model (:mod:`dynstall.models.beddoes_leishman`), which
makes the choices of the papers instead.  Equation numbers ``Eqn 1.x`` are those of Damiani & Hayman (2019),
the UnsteadyAero manual, as OpenFAST's source cites them (``ComputeKelvinChain``, ``UA_UpdateDiscOtherState``,
``UA_CalcOutput``); the algorithm is summarised in ``docs/theory/openfast_bl.md``.

OpenFAST conventions reproduced (``docs/theory/openfast_bl.md``):

* low-pass filters on alpha, q and K_q (cut-off ``max(1, U) filtCutOff / (pi c)`` Hz), ``q`` from the filtered
  alpha (Eqns 1.7-1.8); ``K_q`` from the unfiltered ``q``;
* ``C_nalpha,circ = C_nalpha / beta`` even though the polar slope already holds compressibility;
* impulsive pitch-rate normal force with a **minus** sign (Eqn 1.19a);
* the circulatory pitch-rate moment with the extra ``c/U`` factor (Eqn 1.25) and ``K_qM^2 T_I``
  as the time constant of ``K''_q`` (Eqn 1.29);
* the separation point ``f'`` by inverting the static ``C_n`` on the fly with ``C_nalpha,circ`` (FLookup = TRUE;
  González's factor ``((1 + 2 sqrt f)/3)^2``), ``eta_e = 1``, the chord-force offset 0.2 (``Gonzalez_factor``);
* ``C_n^v >= 0``, its pure decay once ``tau_V > T_VL`` while moving away from ``alpha0``;
* the first step returns the static polar (``FirstPass``), the states start from it;
* the UA cut-out blending above 40-45 deg and below 1 m/s (``UA_BlendSteady``).

The inputs are the angle of attack at the aerodynamic centre (the row's ``alpha``), the speed ``U`` (the
speed UA is given; the UA driver gives the 3/4-chord speed) and the Mach number; the pitch rate is not an
input of these models (OpenFAST forms ``q`` from the filtered alpha).  The discrete recursions use the
row's ``dt`` (OpenFAST's constant ``p%dt``).

References
----------
R. Damiani and G. Hayman, "The Unsteady Aerodynamics Module for FAST 8", NREL/TP-5000-66347, 2019.
J. G. Leishman and T. S. Beddoes, "A semi-empirical model for dynamic stall", J. American Helicopter
Society 34(3):3-17, 1989.
OpenFAST v5.0.0 (NREL, Apache-2.0), modules/aerodyn/src/UnsteadyAero.f90 (read for facts).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..attached import k_alpha as attached_k_alpha
from ..attached import k_q as attached_k_q
from ..attached import k_q_m as attached_k_q_m
from ..errors import PolarError
from ..numerics import jit, lerp, mach_weight
from ._openfast import add_or_sub_2pi, at, bracket, equal_double, equal_single, exp_eqn, mach_of, mpi2pi, ua_weight
from .base import (
    U_ALPHA,
    U_DT,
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
GONZALEZ_FACTOR = 0.2  # OpenFAST Gonzalez_factor (Eqn 1.40)
FC_LIMIT = (1.0 + GONZALEZ_FACTOR) ** 2
UAMOD_GONZALEZ, UAMOD_MINNEMA = 2, 3


@dataclass(frozen=True, kw_only=True)
class OpenFASTBLParameters(Parameters):
    """Parameters of the OpenFAST Beddoes–Leishman variants (OpenFAST names in brackets).

    Defaults are OpenFAST's AirfoilInfo defaults; the airfoil quantities (slope, zero-lift angle, ``C_d0``,
    ``C_m0``, ``C_n1``, ``C_n2``) are computed from the polar with OpenFAST's rules
    (:func:`dynstall.openfast_tables.ua_coefficients`) by :meth:`default_parameters`.  Time constants are in
    semichords of travel (``T_p``, ``T_f0``, ``T_V0``, ``T_VL``).
    """

    cn_alpha: float = param(
        2 * math.pi, "1/rad", "normal-force slope of the polar [C_nalpha]", lo=0.0, lo_open=True, kernel="per_mach"
    )
    alpha0_deg: float = param(
        0.0, "deg", "zero-lift angle [alpha0]", lo=-180.0, hi=180.0, kernel="per_mach", kernel_name="alpha0"
    )
    cd0: float = param(0.0, "-", "drag at zero lift [Cd0]", lo=-0.5, hi=2.0, kernel="per_mach")
    cm0: float = param(0.0, "-", "moment at zero lift [Cm0]", lo=-2.0, hi=2.0, kernel="per_mach")
    cn1: float = param(1.4, "-", "critical C'_n, positive side [Cn1]", kernel="per_mach")
    cn2: float = param(-1.0, "-", "critical C'_n, negative side [Cn2]", kernel="per_mach")
    t_f0: float = param(3.0, "semichords", "separation-point lag [T_f0]", lo=0.0, lo_open=True, kernel="scalar")
    t_v0: float = param(6.0, "semichords", "vortex-lift decay [T_V0]", lo=0.0, lo_open=True, kernel="scalar")
    t_p: float = param(1.7, "semichords", "leading-edge pressure lag [T_p]", lo=0.0, lo_open=True, kernel="scalar")
    t_vl: float = param(
        11.0, "semichords", "vortex travel time over the chord [T_VL]", lo=0.0, lo_open=True, kernel="scalar"
    )
    a1: float = param(0.3, "-", "indicial amplitude [A1]", lo=0.0, hi=1.0, kernel="scalar")
    a2: float = param(0.7, "-", "indicial amplitude [A2]", lo=0.0, hi=1.0, kernel="scalar")
    b1: float = param(0.14, "-", "indicial exponent [b1]", lo=0.0, lo_open=True, kernel="scalar")
    b2: float = param(0.53, "-", "indicial exponent [b2]", lo=0.0, lo_open=True, kernel="scalar")
    a5: float = param(1.0, "-", "pitch-rate moment amplitude [A5]", lo=0.0, kernel="scalar")
    b5: float = param(5.0, "-", "pitch-rate moment exponent [b5]", lo=0.0, lo_open=True, kernel="scalar")
    st_sh: float = param(0.19, "-", "Strouhal number of vortex shedding [St_sh]", lo=0.0, lo_open=True, kernel="scalar")
    x_cp_bar: float = param(0.2, "-", "vortex centre-of-pressure constant [x_cp_bar]", lo=0.0, hi=1.0, kernel="scalar")
    filt_cutoff: float = param(
        0.5,
        "-",
        "reduced-frequency cut-off of the alpha/q/K_q low-pass filter [filtCutOff]",
        lo=0.0,
        lo_open=True,
        kernel="scalar",
    )
    ua_cutout_deg: float = param(
        45.0, "deg", "|alpha| above which UA is off [UACutout]", lo=0.0, hi=720.0, kernel="scalar", kernel_name="cutout"
    )
    ua_cutout_delta_deg: float = param(5.0, "deg", "blend width below UACutout [UACutout_delta]", lo=0.0, hi=720.0)
    shed_effect: bool = param(
        True,
        doc="shed-wake lag states X1..X4 on (False: the wake model supplies them) [ShedEffect]",
        choices=(True, False),
        kernel="enum",
        kernel_name="shed",
    )
    speed_of_sound: float = param(
        340.3,
        "m/s",
        "speed of sound, used only when an input row gives no Mach number",
        lo=1.0,
        lo_open=True,
        kernel="scalar",
    )

    def check(self) -> None:
        from ..errors import ParameterError

        if not self.cn2 < self.cn1:
            raise ParameterError(f"Cn2 must be less than Cn1 (OpenFAST rule), got cn2 = {self.cn2}, cn1 = {self.cn1}")


#: Packed parameters: the Mach grid, the chord and the UAMod code; the fields declared with the parameters
#: (``param(kernel=...)``: polar quantities per Mach, time constants, the cut-out angle in radians, the shed-wake
#: switch as 0/1); the blend start below the cut-out (from two parameters) and the static tables
#: ``[n_mach, n_alpha]``.
OpenFASTBLKernel = kernel_tuple(
    "OpenFASTBLKernel",
    OpenFASTBLParameters,
    __name__,
    before=(("mach_grid", np.ndarray), ("chord", float), ("uamod", int)),
    after=(
        ("cutout_blend", float),
        ("alpha_grid", np.ndarray),
        ("cl_table", np.ndarray),
        ("cd_table", np.ndarray),
        ("cm_table", np.ndarray),
    ),
)


# ------------------------------------------------------------------------ state layout (OpenFAST xd names)
(
    S_ALPHA_FILT,
    S_Q,
    S_QF,
    S_KALPHA_F,
    S_KQ_F,
    S_X1,
    S_X2,
    S_X3,
    S_X4,
    S_KP_ALPHA,
    S_KP_Q,
    S_KPP_Q,
    S_K3P_Q,
    S_DP,
    S_CN_POT,
    S_CN_PRIME,
    S_FPP,
    S_FPP_C,
    S_FPP_M,
    S_DF,
    S_DF_C,
    S_DF_M,
    S_DALPHAF,
    S_ALPHAF,
    S_FP,
    S_FP_C,
    S_FP_M,
    S_TAU,
    S_CNV,
    S_CV,
    S_SIG1,
    S_SIG1C,
    S_SIG1M,
    S_SIG3,
    S_FIRST,
    S_U0,
) = range(36)
N_STATES = 40  # S_U0 .. S_U0 + 3: the last fixed input (alpha, U, M, a_s)
# Kelvin-chain work values (stored after the states so that no allocation is needed per step)
(
    K_ALPHA_FILT,
    K_Q,
    K_QF,
    K_KALPHA_F,
    K_KQ_F,
    K_X1,
    K_X2,
    K_X3,
    K_X4,
    K_KP_ALPHA,
    K_KP_Q,
    K_KPP_Q,
    K_K3P_Q,
    K_DP,
    K_CN_POT,
    K_CN_PRIME,
    K_FPP,
    K_FPP_C,
    K_FPP_M,
    K_DF,
    K_DF_C,
    K_DF_M,
    K_DALPHAF,
    K_ALPHAF,
    K_FP,
    K_FP_C,
    K_FP_M,
    K_CNV,
    K_CV,
    K_ALPHA_E,
    K_CN_FS,
    K_CC_POT,
    K_CN_ALPHA_NC,
    K_CM_Q_CIRC,
    K_CM_Q_NC,
    K_DALPHA0,
    K_DS,
) = range(N_STATES, N_STATES + 37)
N_TOTAL = N_STATES + 37
DIAGNOSTICS = ("alpha_e", "cn_prime", "f_prime", "cn_v", "tau_v", "sigma1", "sigma3", "alpha_filt", "weight")
(Y_ALPHA_E, Y_CN_PRIME, Y_F_PRIME, Y_CNV, Y_TAU, Y_SIG1, Y_SIG3, Y_ALPHA_FILT, Y_WEIGHT) = range(6, 15)


@jit
def _static(kp, a, im, wm):
    """Static ``(Cl, Cd, Cm)`` at ``a`` [rad] wrapped to (-pi, pi] (``AFI_ComputeAirfoilCoefs``, linear)."""
    lo, t = bracket(mpi2pi(a), kp.alpha_grid)
    return at(kp.cl_table, im, wm, lo, t), at(kp.cd_table, im, wm, lo, t), at(kp.cm_table, im, wm, lo, t)


@jit
def f_from_lookup(kp, alpha_in, alpha0, cna_circ, cd0, im, wm):
    """``Get_f_from_Lookup``: ``f`` from the static ``C_n`` and the fully separated ``C_n`` (Eqn 1.32).

    Returns ``(f, cn_fs)``: ``f = (2 sqrt(r) - 1)^2`` (González: ``((3 sqrt(r) - 1)/2)^2``) with
    ``r = max(0, C_n/(C_nalpha,circ (alpha - alpha0)))``, capped at 1; ``cn_fs = (C_n - C_nalpha,circ (alpha -
    alpha0) f)/(1 - f)``, 0 where ``f = 1`` (Envision modification).
    """
    alpha = add_or_sub_2pi(alpha0, alpha_in)
    da = alpha - alpha0
    cl, cd, _ = _static(kp, alpha, im, wm)
    cn = cl * math.cos(alpha) + (cd - cd0) * math.sin(alpha)
    if equal_single(cna_circ, 0.0) or equal_single(alpha, alpha0) or equal_single(cn, 0.0):
        root = 0.0
    else:
        root = cn / (cna_circ * da)
        if root < 0.0:
            root = 0.0
    if kp.uamod == UAMOD_GONZALEZ:
        f = ((3.0 * math.sqrt(root) - 1.0) / 2.0) ** 2
    else:
        f = (2.0 * math.sqrt(root) - 1.0) ** 2
    if f > 1.0:
        f = 1.0
    if equal_double(f, 1.0):
        cn_fs = 0.0
    else:
        cn_fs = (cn - cna_circ * da * f) / (1.0 - f)
    return f, cn_fs


@jit
def fc_from_lookup(kp, alpha_in, alpha0_in, cna_circ, cd0, im, wm):
    """``Get_f_c_from_Lookup``: chord-force separation point ``min(1.44, (C_c/denominator + 0.2)^2)``."""
    alpha = mpi2pi(alpha_in)
    alpha0 = mpi2pi(alpha0_in)
    if equal_single(alpha, 0.0) or equal_single(alpha, alpha0) or equal_single(cna_circ, 0.0):
        return FC_LIMIT
    cl, cd, _ = _static(kp, alpha, im, wm)
    cc = cl * math.sin(alpha) - (cd - cd0) * math.cos(alpha)
    alpha = add_or_sub_2pi(alpha0, alpha)
    if kp.uamod == UAMOD_GONZALEZ:
        denom = cna_circ * (alpha - alpha0) * alpha  # eta_e = 1 with FLookup
    else:
        denom = cna_circ * (alpha - alpha0) * math.tan(alpha)
    return min(FC_LIMIT, (cc / denom + GONZALEZ_FACTOR) ** 2)


@jit
def kelvin_chain(kp, x, alpha, speed, mach, a_s, dt, first, im, wm):
    """OpenFAST ``ComputeKelvinChain`` at the input ``(alpha, U, M)``; results into the work slots of ``x``."""
    gonz = kp.uamod == UAMOD_GONZALEZ
    c = kp.chord
    cn_alpha = lerp(kp.cn_alpha, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    cd0 = lerp(kp.cd0, im, wm)
    cm0 = lerp(kp.cm0, im, wm)
    beta2 = 1.0 - mach * mach
    beta = math.sqrt(beta2)
    cna_circ = cn_alpha / beta  # C_nalpha,circ = C_nalpha / beta_M
    ds = 2.0 * speed * dt / c  # Eqn 1.5b
    af_m1 = alpha if first else x[S_ALPHA_FILT]
    cutoff_hz = max(1.0, speed) * kp.filt_cutoff / math.pi / c
    lp = math.exp(-2.0 * math.pi * dt * cutoff_hz)  # Eqn 1.8 [7]
    alpha_filt = lp * af_m1 + (1.0 - lp) * alpha  # Eqn 1.8 [1]
    dalpha0 = alpha_filt - alpha0
    kalpha = (alpha_filt - af_m1) / dt  # Eqn 1.7, filtered alpha
    kalpha_f_m1 = 0.0 if first else x[S_KALPHA_F]
    q = kalpha * c / speed  # Eqn 1.8 [2]
    q_m1 = q if first else x[S_Q]
    qf_m1 = q if first else x[S_QF]
    q_f = lp * qf_m1 + (1.0 - lp) * q  # Eqn 1.8 [3]
    kalpha_f = q_f * speed / c  # Eqn 1.8 [4]
    kq = (q - q_m1) / dt  # Eqn 1.8 [5], unfiltered q
    kq_f_m1 = 0.0 if first else x[S_KQ_F]
    kq_f = lp * kq_f_m1 + (1.0 - lp) * kq  # Eqn 1.8 [6]
    # Eqns 1.11a-b: the LB89 constants of dynstall.attached with OpenFAST's C_nalpha in place of 2 pi
    # (k_alpha = 1/[(1 - M) + (C_nalpha/2) M^2 beta (A1 b1 + A2 b2)], k_q with C_nalpha)
    r = cn_alpha / (2.0 * math.pi)
    k_alpha = attached_k_alpha(mach, kp.a1 * r, kp.b1, kp.a2 * r, kp.b2, 1.0)  # Eqn 1.11a
    k_q = attached_k_q(mach, kp.a1 * r, kp.b1, kp.a2 * r, kp.b2, 1.0)  # Eqn 1.11b
    t_i = c / a_s  # Eqn 1.11c
    t_alpha = t_i * k_alpha * 0.75  # Eqn 1.10a
    t_q = t_i * k_q * 0.75  # Eqn 1.10b
    t_f = kp.t_f0 / x[S_SIG1]  # Eqn 1.37
    t_fc = kp.t_f0 / x[S_SIG1C]
    t_fm = kp.t_f0 / x[S_SIG1M]
    kp_alpha = exp_eqn(dt, t_alpha, x[S_KP_ALPHA], kalpha_f, kalpha_f_m1)  # Eqn 1.18b
    cn_alpha_nc = 4.0 * t_alpha * (kalpha_f - kp_alpha) / mach  # Eqn 1.18a
    kp_q = exp_eqn(dt, t_q, x[S_KP_Q], kq_f, kq_f_m1)  # Eqn 1.19b
    cn_q_nc = -1.0 * t_q * (kq_f - kp_q) / mach  # Eqn 1.19a (minus sign)
    cn_aq_nc = cn_alpha_nc + cn_q_nc  # Eqn 1.17
    if kp.shed == 1:
        x1 = exp_eqn(ds * beta2 * kp.b1, 1.0, x[S_X1], kp.a1 * (alpha_filt - af_m1), 0.0)  # Eqn 1.15a
        x2 = exp_eqn(ds * beta2 * kp.b2, 1.0, x[S_X2], kp.a2 * (alpha_filt - af_m1), 0.0)  # Eqn 1.15b
    else:
        x1 = 0.0
        x2 = 0.0
    alpha_e = (alpha_filt - alpha0) - x1 - x2  # Eqn 1.14
    cn_aq_circ = cna_circ * alpha_e  # Eqn 1.13
    x3 = 0.0
    x4 = 0.0
    cn_q_circ = 0.0
    if gonz:
        if kp.shed == 1:
            x3 = exp_eqn(ds * beta2 * kp.b1, 1.0, x[S_X3], kp.a1 * (q_f - qf_m1), 0.0)  # Eqn 1.16a [1]
            x4 = exp_eqn(ds * beta2 * kp.b2, 1.0, x[S_X4], kp.a2 * (q_f - qf_m1), 0.0)  # Eqn 1.16a [2]
        cn_q_circ = cna_circ * q_f / 2.0 - x3 - x4  # Eqn 1.16
    k3p_q = exp_eqn(kp.b5 * beta2 * ds, 1.0, x[S_K3P_Q], kp.a5 * (q_f - qf_m1), 0.0)  # Eqn 1.26
    cm_q_circ = -cn_alpha * (q_f - k3p_q) * c / (16.0 * beta * speed)  # Eqn 1.25 (with OpenFAST's c/U)
    cn_pot = cn_aq_circ + cn_aq_nc  # Eqn 1.20 [2a]
    k_mq = attached_k_q_m(mach, kp.a5 * r, kp.b5)  # Eqn 1.29 [2]: 7/[15(1 - M) + 1.5 C_nalpha A5 b5 beta M^2]
    kpp_q = exp_eqn(dt, k_mq * k_mq * t_i, x[S_KPP_Q], kq_f, kq_f_m1)  # Eqn 1.29 [3], K_qM^2 T_I
    if gonz:
        cm_q_nc = -7.0 * k_mq * k_mq * t_i * (kq_f - kpp_q) / (12.0 * mach)  # Eqn 1.29 [1]
        cc_pot = cna_circ * alpha_e * alpha  # Eqn 1.21 (González: alpha instead of tan)
    else:
        cm_q_nc = -1.0 * cn_q_nc / 4.0 - k_alpha * k_alpha * t_i * (kq_f - kpp_q) / (3.0 * mach)  # Eqn 1.31
        cc_pot = cn_aq_circ * math.tan(alpha_e + alpha0)  # Eqn 1.21
    cn_pot_m1 = cn_pot if first else x[S_CN_POT]
    dp = exp_eqn(ds, kp.t_p, x[S_DP], cn_pot, cn_pot_m1)  # Eqn 1.35b
    cn_prime = cn_pot - dp  # Eqn 1.35a
    alpha_f = cn_prime / cna_circ + alpha0  # Eqn 1.34
    fp, _ = f_from_lookup(kp, alpha_f, alpha0, cna_circ, cd0, im, wm)  # Eqn 1.32a solved for f'
    df = 0.0 if first else exp_eqn(ds, t_f, x[S_DF], fp, x[S_FP])  # Eqn 1.36b
    fpp = fp - df  # Eqn 1.36a
    fp_c = fc_from_lookup(kp, alpha_f, alpha0, cna_circ, cd0, im, wm)  # Eqn 1.32b solved for f'_c
    fp_m = 0.0
    if gonz:
        cl_f, cd_f, cm_f = _static(kp, alpha_f, im, wm)
        cn_temp = cl_f * math.cos(alpha_f) + (cd_f - cd0) * math.sin(alpha_f)
        fp_m = 0.0 if abs(cn_temp) < 0.01 else (cm_f - cm0) / cn_temp
    if first:
        df_c = 0.0
        df_m = 0.0
    else:
        df_c = exp_eqn(ds, t_fc, x[S_DF_C], fp_c, x[S_FP_C])
        df_m = exp_eqn(ds, t_fm, x[S_DF_M], fp_m, x[S_FP_M])
    fpp_c = fp_c - df_c
    fpp_m = fp_m - df_m if gonz else 0.0
    sq = math.sqrt(max(fpp, 0.0))
    if gonz:
        cn_fs = cn_aq_nc + cn_q_circ + cn_aq_circ * ((1.0 + 2.0 * sq) / 3.0) ** 2  # Eqn 1.39
    else:
        _, cn_fs_tab = f_from_lookup(kp, alpha_e + alpha0, alpha0, cna_circ, cd0, im, wm)
        cn_fs = cn_aq_nc + cna_circ * alpha_e * fpp + cn_fs_tab * (1.0 - fpp)  # Eqn 1.38, Envision form
    if kp.uamod == UAMOD_MINNEMA and not first:
        dalphaf = exp_eqn(ds, 0.1 * t_f, x[S_DALPHAF], alpha_f, x[S_ALPHAF])  # Eqn 1.43
    else:
        dalphaf = 0.0
    if gonz:
        cv = cn_aq_circ * (1.0 - ((1.0 + 2.0 * sq) / 3.0) ** 2)  # Eqn 1.50
    else:
        cv = cn_aq_circ * (1.0 - (0.5 + 0.5 * sq) ** 2)  # Eqn 1.49
    t_v = kp.t_v0 / x[S_SIG3]  # Eqn 1.48
    if first:
        cnv = 0.0
    else:
        if x[S_TAU] > kp.t_vl and kalpha_f * dalpha0 > 0.0:
            if gonz:
                cnv = x[S_CNV] * math.exp(-2.0 * ds / t_v)
            else:
                cnv = x[S_CNV] * math.exp(-ds / t_v)  # Eqn 1.52
        else:
            cnv = exp_eqn(ds, t_v, x[S_CNV], cv, x[S_CV])  # Eqn 1.47
        if cnv < 0.0:
            cnv = 0.0  # OpenFAST clips the vortex lift at zero
    x[K_ALPHA_FILT] = alpha_filt
    x[K_Q] = q
    x[K_QF] = q_f
    x[K_KALPHA_F] = kalpha_f
    x[K_KQ_F] = kq_f
    x[K_X1] = x1
    x[K_X2] = x2
    x[K_X3] = x3
    x[K_X4] = x4
    x[K_KP_ALPHA] = kp_alpha
    x[K_KP_Q] = kp_q
    x[K_KPP_Q] = kpp_q
    x[K_K3P_Q] = k3p_q
    x[K_DP] = dp
    x[K_CN_POT] = cn_pot
    x[K_CN_PRIME] = cn_prime
    x[K_FPP] = fpp
    x[K_FPP_C] = fpp_c
    x[K_FPP_M] = fpp_m
    x[K_DF] = df
    x[K_DF_C] = df_c
    x[K_DF_M] = df_m
    x[K_DALPHAF] = dalphaf
    x[K_ALPHAF] = alpha_f
    x[K_FP] = fp
    x[K_FP_C] = fp_c
    x[K_FP_M] = fp_m
    x[K_CNV] = cnv
    x[K_CV] = cv
    x[K_ALPHA_E] = alpha_e
    x[K_CN_FS] = cn_fs
    x[K_CC_POT] = cc_pot
    x[K_CN_ALPHA_NC] = cn_alpha_nc
    x[K_CM_Q_CIRC] = cm_q_circ
    x[K_CM_Q_NC] = cm_q_nc
    x[K_DALPHA0] = dalpha0
    x[K_DS] = ds


@jit
def update_states(kp, x, im, wm):
    """OpenFAST ``UA_UpdateDiscOtherState``: logic flags, sigma factors, tau_V; store the chain as the new states."""
    gonz = kp.uamod == UAMOD_GONZALEZ
    cn1 = lerp(kp.cn1, im, wm)
    cn2 = lerp(kp.cn2, im, wm)
    fpp = x[K_FPP]
    t_sh = 2.0 * (1.0 - fpp) / kp.st_sh  # Eqn 1.54
    cn_prime = x[K_CN_PRIME]
    lesf = cn_prime > cn1 or cn_prime < cn2
    if gonz:
        tesf = abs(cn_prime) > abs(x[S_CN_PRIME])
    else:
        tesf = fpp < x[S_FPP]
    tau = x[S_TAU]
    vrtx = (tau <= kp.t_vl) and (tau > 0.0)
    s1 = 1.0
    s1c = 1.0
    s1m = 1.0
    kafactor = x[K_KALPHA_F] * x[K_DALPHA0]  # < 0: moving towards alpha0
    if gonz:
        if tesf and (not lesf) and (not vrtx):
            s1 = 1.0
        elif tau < kp.t_vl and tau > 0.001 and tesf:
            s1 = 2.0
        elif lesf:
            s1 = 2.0 if tesf else 1.0
        elif not tesf:
            s1 = 0.5
    else:
        if tesf:
            if kafactor < 0.0:
                s1 = 2.0
            elif not lesf:
                s1 = 1.0
            elif x[S_FPP] <= 0.7:
                s1 = 2.0
            else:
                s1 = 1.75
        else:
            if not lesf:
                s1 = 0.5
            if vrtx:
                s1 = 0.25
            if kafactor > 0.0:
                s1 = 0.75
    s3 = 1.0
    if not gonz:
        if tau <= 2.0 * kp.t_vl and tau >= kp.t_vl:
            s3 = 3.0
            if not tesf:
                s3 = 4.0
        elif vrtx:
            s3 = 2.0 if kafactor < 0.0 else 1.0
        elif kafactor < 0.0:
            s3 = 4.0
        if (not tesf) and (x[K_KQ_F] * x[K_DALPHA0] < 0.0):
            s3 = 1.0
    x[S_SIG1] = s1
    x[S_SIG1C] = s1c
    x[S_SIG1M] = s1m
    x[S_SIG3] = s3
    x[S_ALPHA_FILT] = x[K_ALPHA_FILT]
    x[S_KALPHA_F] = x[K_KALPHA_F]
    x[S_KQ_F] = x[K_KQ_F]
    x[S_QF] = x[K_QF]
    x[S_Q] = x[K_Q]
    x[S_X1] = x[K_X1]
    x[S_X2] = x[K_X2]
    x[S_X3] = x[K_X3]
    x[S_X4] = x[K_X4]
    x[S_KP_ALPHA] = x[K_KP_ALPHA]
    x[S_KP_Q] = x[K_KP_Q]
    x[S_K3P_Q] = x[K_K3P_Q]
    x[S_KPP_Q] = x[K_KPP_Q]
    x[S_DP] = x[K_DP]
    x[S_CN_POT] = x[K_CN_POT]
    x[S_CN_PRIME] = cn_prime
    x[S_FPP] = fpp
    x[S_DF] = x[K_DF]
    x[S_DF_C] = x[K_DF_C]
    x[S_DF_M] = x[K_DF_M]
    x[S_FPP_C] = x[K_FPP_C]
    x[S_FPP_M] = x[K_FPP_M]
    x[S_FP_C] = x[K_FP_C]
    x[S_FP_M] = x[K_FP_M]
    x[S_DALPHAF] = x[K_DALPHAF]
    x[S_FP] = x[K_FP]
    x[S_ALPHAF] = x[K_ALPHAF]
    x[S_CNV] = x[K_CNV]
    x[S_CV] = x[K_CV]
    ds = x[K_DS]
    if gonz:
        if ((not lesf) and (not vrtx)) or ((not tesf) and tau < 0.0001) or ((not tesf) and tau + ds > 2.0 * kp.t_vl):
            tau = 0.0
        else:
            tau = tau + ds
            if tau >= kp.t_vl + t_sh and tesf:
                tau = tau - (kp.t_vl + t_sh)
    else:
        if tau > 0.0 or lesf:
            tau = tau + ds  # Eqn 1.51
        if tau >= kp.t_vl + t_sh and tesf:
            tau = 0.0  # secondary vortex: shed the current one
    x[S_TAU] = tau


@jit
def _steady_outputs(kp, alpha, im, wm, y):
    cl, cd, cm = _static(kp, alpha, im, wm)
    cd0 = lerp(kp.cd0, im, wm)
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    y[Y_CN] = cl * ca + (cd - cd0) * sa
    y[Y_CC] = cl * sa - (cd - cd0) * ca
    y[Y_CL] = cl
    y[Y_CD] = cd
    y[Y_CM] = cm
    return cl, cd, cm


@jit
def _fixed_input(kp, u, x_row):
    """``UA_fixInputs`` of row ``u`` into ``x_row = (alpha, U, M, a_s)``."""
    alpha = mpi2pi(u[U_ALPHA])
    speed = max(u[U_SPEED], 0.01)
    mach, a_s = mach_of(u, speed, kp.speed_of_sound)
    x_row[0] = alpha
    x_row[1] = speed
    x_row[2] = mach
    x_row[3] = a_s


@jit
def obl_step(kp, x, u, y):
    """One step: the Kelvin chain at the row's input, the outputs (``UA_CalcOutput``), then the state update.

    OpenFAST's first ``UA_UpdateStates`` (at the initial input, ``FirstPass``) is made here, at the start of the
    second step, because it needs the time step ``p%dt``.
    """
    dt = u[U_DT]
    if x[S_FIRST] > 0.5:
        im0, wm0 = mach_weight(kp.mach_grid, x[S_U0 + 2])
        kelvin_chain(kp, x, x[S_U0], x[S_U0 + 1], x[S_U0 + 2], x[S_U0 + 3], dt, True, im0, wm0)
        update_states(kp, x, im0, wm0)
        x[S_FIRST] = 0.0
    _fixed_input(kp, u, x[S_U0 : S_U0 + 4])
    alpha = x[S_U0]
    speed = x[S_U0 + 1]
    mach = x[S_U0 + 2]
    im, wm = mach_weight(kp.mach_grid, mach)
    kelvin_chain(kp, x, alpha, speed, mach, x[S_U0 + 3], dt, False, im, wm)
    for k in range(6, 15):
        y[k] = 0.0
    gonz = kp.uamod == UAMOD_GONZALEZ
    tau = x[S_TAU]
    cnv = x[K_CNV]
    cd0 = lerp(kp.cd0, im, wm)
    cn = x[K_CN_FS] + cnv if tau > 0.0 else x[K_CN_FS]  # Eqn 1.53
    cc_fs = x[K_CC_POT] * (math.sqrt(max(x[K_FPP_C], 0.0)) - GONZALEZ_FACTOR)  # Eqn 1.40 (eta_e = 1)
    if gonz:
        cc = cc_fs  # Eqn 1.55b
    else:
        cc = cc_fs + cnv * x[K_ALPHA_E] * (1.0 - tau / kp.t_vl)  # Eqn 1.55
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    cl = cn * ca + cc * sa  # Eqn 1.2a
    cd = cn * sa - cc * ca + cd0  # Eqn 1.2b
    cn = cl * ca + cd * sa  # Cn, Cc made consistent with the Cd0 in Cd
    cc = cl * sa - cd * ca
    cm_alpha_nc = -x[K_CN_ALPHA_NC] / 4.0  # Eqn 1.27
    cm_common = x[K_CM_Q_CIRC] + cm_alpha_nc + x[K_CM_Q_NC]
    if gonz:
        cm_fs = lerp(kp.cm0, im, wm) + x[K_CN_FS] * x[K_FPP_M] + cm_common  # Eqn 1.45
    else:
        _, _, cm_tab = _static(kp, x[K_ALPHAF] - x[K_DALPHAF], im, wm)
        cm_fs = cm_tab + cm_common  # Eqns 1.43a, 1.44
    cm_v = -kp.x_cp_bar * (1.0 - math.cos(math.pi * tau / kp.t_vl)) * cnv  # Eqn 1.57
    if gonz and tau <= 0.0:
        cm = cm_fs
    else:
        cm = cm_fs + cm_v  # Eqns 1.58-1.60
    # UA_BlendSteady: towards the static polar beyond the cut-out angle and at low speed
    w = ua_weight(alpha, speed, kp.cutout_blend, kp.cutout)
    if w < 1.0:
        cl_s, cd_s, cm_s = _static(kp, alpha, im, wm)
        cn = cn * w + (1.0 - w) * (cl_s * ca + (cd_s - cd0) * sa)
        cc = cc * w + (1.0 - w) * (cl_s * sa - (cd_s - cd0) * ca)
        cm = cm * w + (1.0 - w) * cm_s
        cl = cl * w + (1.0 - w) * cl_s
        cd = cd * w + (1.0 - w) * cd_s
    y[Y_CN] = cn
    y[Y_CC] = cc
    y[Y_CL] = cl
    y[Y_CD] = cd
    y[Y_CM] = cm
    y[Y_F] = x[K_FPP]
    y[Y_WEIGHT] = w
    _diagnostics(x, y)
    update_states(kp, x, im, wm)


@jit
def _diagnostics(x, y):
    y[Y_ALPHA_E] = x[K_ALPHA_E]
    y[Y_CN_PRIME] = x[K_CN_PRIME]
    y[Y_F_PRIME] = x[K_FP]
    y[Y_CNV] = x[K_CNV]
    y[Y_TAU] = x[S_TAU]
    y[Y_SIG1] = x[S_SIG1]
    y[Y_SIG3] = x[S_SIG3]
    y[Y_ALPHA_FILT] = x[K_ALPHA_FILT]


@jit
def obl_init(kp, x, u, y):
    """Initial state (``UA_ReInit``: zeros, sigma = 1, ``FirstPass``) and the first output: the static polar."""
    for i in range(x.shape[0]):
        x[i] = 0.0
    x[S_SIG1] = 1.0
    x[S_SIG1C] = 1.0
    x[S_SIG1M] = 1.0
    x[S_SIG3] = 1.0
    x[S_FIRST] = 1.0
    _fixed_input(kp, u, x[S_U0 : S_U0 + 4])
    im, wm = mach_weight(kp.mach_grid, x[S_U0 + 2])
    for k in range(6, 15):
        y[k] = 0.0
    _steady_outputs(kp, x[S_U0], im, wm, y)
    y[Y_F] = 1.0
    y[Y_ALPHA_FILT] = x[S_U0]


class _OpenFASTBL(Model):
    """Common part of the two OpenFAST Beddoes–Leishman variants."""

    uamod: int = 0
    family = "Beddoes-Leishman"
    kind = "discrete"
    Parameters = OpenFASTBLParameters
    n_states = N_TOTAL
    diagnostic_names = DIAGNOSTICS
    init = staticmethod(obl_init)
    step = staticmethod(obl_step)
    schedule_fields = ("cn_alpha", "alpha0_deg", "cd0", "cm0", "cn1", "cn2")

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> OpenFASTBLParameters:
        """OpenFAST's defaults, the airfoil quantities computed from ``polar`` as OpenFAST does."""
        if polar is None:
            return cls.Parameters()
        from ..openfast_tables import polar_coefficients

        try:
            co = polar_coefficients(polar, cls.uamod)
        except (PolarError, ValueError, IndexError) as exc:
            raise PolarError(
                f"{cls.name}: OpenFAST's UA coefficients cannot be computed from this polar: {exc}"
            ) from None
        return cls.Parameters().replace(**overrides_from_coefficients(co))

    def max_step(self) -> float:
        p = self.parameters
        return min(p.t_p, p.t_f0, p.t_v0)

    def step_limit_reason(self) -> str:
        return "the smallest of T_p, T_f0 and T_V0: beyond it the exponential recursions (Get_ExpEqn) lose accuracy"

    def pack(self) -> OpenFASTBLKernel:
        p = self.parameters
        fam = self.family
        if fam is None:
            raise PolarError(f"{self.name} needs a static polar (its tables are looked up every step)")
        declared = kernel_values(p, self.schedule())  # the cut-out angle among them, in radians
        return OpenFASTBLKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            uamod=self.uamod,
            **declared,
            # where the blend into the static polar starts: UACutout - UACutout_delta (OpenFAST's UA_BlendSteady)
            cutout_blend=max(0.0, abs(declared["cutout"]) - abs(p.ua_cutout_delta_deg * DEG)),
            alpha_grid=np.ascontiguousarray(fam.alpha_grid, dtype=float),
            cl_table=fam.table("cl"),
            cd_table=fam.table("cd"),
            cm_table=fam.table("cm"),
        )


def overrides_from_coefficients(co) -> dict:
    """Parameter values of the OpenFAST BL variants from :class:`dynstall.openfast_tables.UACoefficients`."""
    v = co.values
    return {
        "cn_alpha": v["C_nalpha"],
        "alpha0_deg": v["alpha0"] / DEG,
        "cd0": v["Cd0"],
        "cm0": v["Cm0"],
        "cn1": v["Cn1"],
        "cn2": v["Cn2"],
        "t_f0": v["T_f0"],
        "t_v0": v["T_V0"],
        "t_p": v["T_p"],
        "t_vl": v["T_VL"],
        "a1": v["A1"],
        "a2": v["A2"],
        "b1": v["b1"],
        "b2": v["b2"],
        "a5": v["A5"],
        "b5": v["b5"],
        "st_sh": v["St_sh"],
        "x_cp_bar": v["x_cp_bar"],
        "filt_cutoff": v["filtCutOff"],
        "ua_cutout_deg": v["UACutout"] / DEG,
        "ua_cutout_delta_deg": v["UACutout_delta"] / DEG,
    }


class BLGonzalez(_OpenFASTBL):
    """OpenFAST UAMod 2: Beddoes–Leishman with González's modifications (registry name ``bl-gonzalez``).

    Separate lags of the separation point for the normal force, the chord force and the moment
    (``f''``, ``f''_c``, ``f''_m``), the circulatory pitch-rate normal force (``X3``, ``X4``), the
    ``((1 + 2 sqrt f)/3)^2`` Kirchhoff factor, the moment ``C_m0 + C_n^FS f''_m`` and González's sigma
    table (mostly 1, 2 or 0.5; ``T_V`` fixed).  Steady state: ``C_l``, ``C_d`` and ``C_m`` equal the static
    polar wherever the inversion for ``f'`` is not capped at 1 (the inverted and the modelled normal force use the
    same ``C_nalpha/beta``, which lies above the polar's slope at ``M > 0``); the output ``C_n``, ``C_c`` include
    ``C_d0`` (``C_n = C_l cos a + C_d sin a``), unlike :attr:`dynstall.polar.Polar.cn`.
    """

    uamod = UAMOD_GONZALEZ
    name = "bl-gonzalez"
    title = "Beddoes-Leishman, Gonzalez variant (OpenFAST UAMod 2)"
    references = (
        "R. Damiani and G. Hayman, The Unsteady Aerodynamics Module for FAST 8, NREL/TP-5000-66347, 2019",
        "J. G. Leishman and T. S. Beddoes, A semi-empirical model for dynamic stall, J. American Helicopter "
        "Society 34(3):3-17, 1989",
        "OpenFAST v5.0.0 UnsteadyAero (UAMod 2), NREL",
    )


class BLMinnemaPierce(_OpenFASTBL):
    """OpenFAST UAMod 3: Beddoes–Leishman with Minnema/Pierce's chord force and moment (``bl-minnema-pierce``).

    The AeroDyn v13/14 lineage: ``C_c = C_c^FS + C_n^v alpha_e (1 - tau_V/T_VL)``, the moment from the static
    table at the lagged ``alpha'_f`` (deficiency with ``0.1 T_f``), the sigma rules of ``docs/theory/openfast_bl.md``,
    and the fully separated normal force of the Envision modification (Eqn 1.38 as coded).  Steady state as
    for :class:`BLGonzalez`.
    """

    uamod = UAMOD_MINNEMA
    name = "bl-minnema-pierce"
    title = "Beddoes-Leishman, Minnema/Pierce variant (OpenFAST UAMod 3)"
    references = (
        "R. Damiani and G. Hayman, The Unsteady Aerodynamics Module for FAST 8, NREL/TP-5000-66347, 2019",
        "K. G. Pierce, Wind turbine load prediction using the Beddoes-Leishman model for unsteady aerodynamics "
        "and dynamic stall, MS thesis, University of Utah, 1996",
        "OpenFAST v5.0.0 UnsteadyAero (UAMod 3), NREL",
    )
