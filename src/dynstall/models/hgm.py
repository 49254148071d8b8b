"""Hansen–Gaunaa–Madsen (Risø) 4-state dynamic stall model and OpenFAST's vortex-lift variant.

The Risø model (Hansen, Gaunaa & Madsen 2004, Risø-R-1354) is a Beddoes–Leishman type model in state-space
form for wind-turbine use: two shed-wake (Wagner) lag states, a lag of the potential lift (leading-edge
pressure lag) and a lag of the separation point; no leading-edge vortex.  Equations as collected in
``docs/theory/hgm.md`` (from OpenFAST's ``UA_CalcContStateDeriv`` / ``UA_CalcOutput`` and welib, both read for
facts; Branlard et al. 2022 Eqs. 8-20 give the same system):

* ``x1' = -(b1/T_u) x1 + (b1 A1/T_u) alpha_34``, ``x2`` alike with ``b2, A2``  (Eqs. 8-9 of [B22]; the
  ``c U'/(2U^2)`` term of Risø-R-1354 for a varying speed is left out, as OpenFAST does: the input rows carry no
  speed rate, and it vanishes at constant speed)
* ``alpha_E = alpha_34 (1 - A1 - A2) + x1 + x2``                              (Eq. 12)
* ``C_L^p = C_lalpha (alpha_E - alpha0) + pi T_u omega``,  ``x3' = (C_L^p - x3)/T_p``   (Eqs. 13, 10)
* ``alpha_F = x3/C_lalpha + alpha0``, ``x4' = (f_st(alpha_F) - x4)/T_f``         (Eqs. 15, 11)
* ``C_L = x4 C_lalpha (alpha_E - alpha0) + (1 - x4) C_l,fs(alpha_E) + pi T_u omega``  (Eqs. 16, 19)
* ``C_D = C_d(alpha_E) + (alpha_34 - alpha_E) C_L,circ + (C_d(alpha_E) - C_d0) dC''_D + C_L,circ T_u omega``
  with ``dC''_D = (sqrt(f_st(alpha_E)) - sqrt(x4))/2 - (f_st(alpha_E) - x4)/4``  (Eqs. 17, 20), or the
  Risø-R-1354 form ``C_d(alpha_E) + (alpha - alpha_E) C_L + (C_d(alpha_E) - C_d(alpha0)) dC''_D`` (``drag = "riso"``)
* ``C_M = C_m(alpha_E) - (pi/2) T_u omega``                                          (Eq. 18; the
  ``dC''_M`` term of Risø-R-1354 is left out, as OpenFAST and welib do: it could not be checked)

**Time constants** (stated here explicitly, as the conventions differ): ``T_u = c/(2U)``, ``T_p = tau_p T_u`` and
``T_f = tf_factor tau_f T_u``.  ``tf_factor = 1`` is OpenFAST's current convention and welib's;
``tf_factor = 2`` gives ``T_f = tau_f c/U``, the HAWC2 convention per OpenFAST's source comment.

Two forms (``form``): the continuous state equations, advanced by RK4 with linearly interpolated inputs or by
OpenFAST's ABM4 (Adams–Bashforth–Moulton, RK4 start, as OpenFAST's UA driver integrates it; ``integration``);
and the indicial (discrete) form of Risø-R-1354: exact exponential updates of the four lags with
trapezoidal averaging of their inputs over the step.  The two converge to each other as the step shrinks
(tests/test_hgm.py).  Steady initialisation (``HGM_Steady``): the states start at the steady state of the
first input row, so a constant input gives the static polar from the first step.

``hgm-vortex`` (:class:`HGMVortex`) is OpenFAST's UAMod 5: ``x3`` lags the normal force of the fully attached
360-degree ``C_n`` curve, and a fifth state ``x5`` carries vortex lift.  :mod:`dynstall.models.oye`
uses the same compiled kernel (OpenFAST's UAMod 6).

References
----------
* [H04] M. H. Hansen, M. Gaunaa and H. A. Madsen, "A Beddoes-Leishman type dynamic stall model in state-space
  and indicial formulations", Risø-R-1354(EN), Risø National Laboratory, 2004.
* [B22] E. Branlard, J. Jonkman, C. Brown and J. Zhang, "A digital twin solution for floating offshore wind
  turbines validated using a full-scale prototype" / OpenFAST UA linearization, J. Phys. Conf. Ser. 2265,
  032044, 2022 (the equation numbers quoted by OpenFAST's source).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar, NamedTuple

import numpy as np

from ..errors import ParameterError, PolarError
from ..numerics import jit, jit_inline, lerp, mach_weight, rk4_ua_stages
from ._openfast import (
    KINEMATICS,
    MAX_TU_OMEGA,
    TWO_PI,
    add_or_sub_2pi,
    alpha34,
    at,
    bracket,
    equal_double,
    fix_inputs,
    get_tu,
    interp_inputs,
    mpi2pi,
    raw_inputs,
    ua_weight,
)
from .base import SPEED_FLOOR, U_DT, U_MACH, Y_CC, Y_CD, Y_CL, Y_CM, Y_CN, Y_F, Model, Parameters, param

DEG = math.pi / 180.0
VARIANT_HGM, VARIANT_HGMV, VARIANT_OYE = 0, 1, 2
FORM_CONTINUOUS, FORM_INDICIAL = 0, 1
INTEG_RK4, INTEG_ABM4 = 0, 1
DRAG_OPENFAST, DRAG_RISO = 0, 1


class UAContKernel(NamedTuple):
    """Packed parameters of the continuous UA kernel (HGM, HGM-vortex, Øye).

    Polar-derived quantities are per-Mach arrays over ``mach_grid``; tables ``[n_mach, n_alpha]`` on
    ``alpha_grid``: static ``cl, cd, cm``, the separation function ``fst``, the fully separated ``cfs`` and the
    fully attached ``cfa`` coefficient (Cl-based for HGM and Øye, Cn-based "360" tables for HGM-vortex).
    """

    mach_grid: np.ndarray
    chord: float
    variant: int
    form: int
    integ: int
    kin: int
    d34: float
    of_limits: int
    drag: int
    use_cm: int
    shed: int
    cl_alpha: np.ndarray
    alpha0: np.ndarray
    cd0: np.ndarray
    cd_alpha0: np.ndarray
    cn1: np.ndarray
    cn2: np.ndarray
    alpha_lower: np.ndarray
    alpha_upper: np.ndarray
    c_alpha_lower: np.ndarray
    c_alpha_upper: np.ndarray
    alpha_break_lower: np.ndarray
    alpha_break_upper: np.ndarray
    cn_break_lower: np.ndarray
    cn_break_upper: np.ndarray
    a1: float
    a2: float
    b1: float
    b2: float
    tau_p: float
    tau_f: float
    t_v0: float
    t_vl: float
    cutout: float
    cutout_blend: float
    alpha_grid: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    cm: np.ndarray
    fst: np.ndarray
    cfs: np.ndarray
    cfa: np.ndarray


# ------------------------------------------------------------------------------------------ state layout
NX = 5  # x1..x5 (x5: vortex lift, HGM-vortex only)
S_X = 0
S_RAW = 5  # previous input row, raw OpenFAST inputs: alpha, U, v_ac,x, v_ac,y, omega, Mach
S_XD1, S_XD2, S_XD3, S_XD4 = 11, 16, 21, 26  # ABM4 derivative history (OpenFAST OtherState%xdot)
S_N = 31  # OpenFAST step index of the next update (1, 2, ...)
S_T = 32  # time of the previous row [s]
S_VON, S_BELOW, S_POS, S_TBEGIN, S_SIGN = 33, 34, 35, 36, 37  # vortex logic (HGM-vortex)
S_WEIGHT = 38
S_PREV_A34, S_PREV_CLP, S_PREV_FF, S_PREV_FST34 = 39, 40, 41, 42  # indicial form: inputs of the previous step
N_STATE = 43
# scratch (no allocation per step)
W_XIN, W_K1, W_K2, W_K3, W_K4, W_XT, W_XS = 43, 48, 53, 58, 63, 68, 73
W_RAW, W_FIX, W_RAW1 = 78, 84, 90
N_TOTAL = 96
assert (W_K2, W_K3, W_K4) == (W_K1 + NX, W_K1 + 2 * NX, W_K1 + 3 * NX)  # rk4_ua_stages indexes the stages so
DIAGNOSTICS = ("alpha_e", "alpha_34", "x1", "x2", "x3", "x4", "x5", "f_st_e", "weight")
(Y_ALPHA_E, Y_ALPHA34, Y_X1, Y_X2, Y_X3, Y_X4, Y_X5, Y_FSTE, Y_WEIGHT) = range(6, 15)


@jit_inline
def _look(kp, a, im, wm):
    """Static and UA table values at ``a`` (``AFI_ComputeAirfoilCoefs``: alpha wrapped, linear, f_st in [0,1])."""
    lo, t = bracket(mpi2pi(a), kp.alpha_grid)
    fst = min(max(at(kp.fst, im, wm, lo, t), 0.0), 1.0)
    return (
        at(kp.cl, im, wm, lo, t),
        at(kp.cd, im, wm, lo, t),
        at(kp.cm, im, wm, lo, t),
        fst,
        at(kp.cfs, im, wm, lo, t),
        at(kp.cfa, im, wm, lo, t),
    )


@jit_inline
def _fst(kp, a, im, wm):
    """``f_st(a)`` alone (clipped to [0, 1])."""
    lo, t = bracket(mpi2pi(a), kp.alpha_grid)
    return min(max(at(kp.fst, im, wm, lo, t), 0.0), 1.0)


@jit_inline
def _cfa(kp, a, im, wm):
    """The fully attached coefficient at ``a`` alone."""
    lo, t = bracket(mpi2pi(a), kp.alpha_grid)
    return at(kp.cfa, im, wm, lo, t)


@jit_inline
def _tu(kp, speed):
    """``T_u = c/(2U)``; OpenFAST clips it to [0.001, 50] s (``Get_Tu``)."""
    if kp.of_limits == 1:
        return get_tu(speed, kp.chord)
    return kp.chord / (2.0 * max(speed, SPEED_FLOOR))


@jit_inline
def _tu_omega(kp, tu, omega):
    """``T_u omega``, limited to +-1.5 in OpenFAST (``MaxTuOmega``)."""
    v = tu * omega
    if kp.of_limits == 1:
        v = min(max(v, -MAX_TU_OMEGA), MAX_TU_OMEGA)
    return v


@jit_inline
def _branch(lag, amp, a):
    """The lag state ``lag`` (an angle times ``amp``) shifted by multiples of ``2 pi amp`` onto the branch of ``a``.

    ``lag / amp`` is a lagged angle: ``lag`` and ``lag +- 2 pi amp`` are the same state.  Eq. 12 adds it to
    ``a`` weighted, which is only meaningful with both on one branch (within pi of each other); unchanged when
    they already are (attached and stalled flow: bit-identical), shifted where ``a`` has wrapped through +-180 deg.
    The states themselves stay continuous through +-180 deg (their rates take the angle difference within pi).
    """
    if amp > 0.0:
        d = lag - amp * a
        if abs(d) > amp * math.pi:
            return lag - amp * TWO_PI * math.floor(d / (amp * TWO_PI) + 0.5)
    return lag


@jit_inline
def _angles(kp, fixed, x):
    """``(alpha_34, alpha_E)`` (``Get_HGM_constants``; Eq. 12), the lag states on the branch of ``alpha_34``."""
    a34 = alpha34(kp.kin, kp.d34, kp.chord, fixed)
    if kp.variant == VARIANT_OYE or kp.shed == 0:
        return a34, a34
    a34 = mpi2pi(a34)
    x1 = _branch(x[S_X], kp.a1, a34)
    x2 = _branch(x[S_X + 1], kp.a2, a34)
    return a34, a34 * (1.0 - kp.a1 - kp.a2) + x1 + x2  # Eq. 12


@jit_inline
def _alpha_f(kp, x, a34, alpha_e, im, wm):
    """Angle whose fully attached coefficient equals the lagged ``x3`` (``Get_alphaF``; Eq. 15)."""
    if kp.variant == VARIANT_OYE:
        return a34
    if kp.variant == VARIANT_HGM:
        return x[S_X + 2] / lerp(kp.cl_alpha, im, wm) + lerp(kp.alpha0, im, wm)  # Eq. 15
    # HGM-vortex: invert the piecewise-linear fully attached Cn curve (normal or reverse flow)
    ae = mpi2pi(alpha_e)
    abl = lerp(kp.alpha_break_lower, im, wm)
    abu = lerp(kp.alpha_break_upper, im, wm)
    cbl = lerp(kp.cn_break_lower, im, wm)
    cbu = lerp(kp.cn_break_upper, im, wm)
    x3 = x[S_X + 2]
    if ae < abl:
        return _interp_extrap2(x3, cbu, cbl, abu, abl + TWO_PI) - TWO_PI
    if ae > abu:
        return _interp_extrap2(x3, cbu, cbl, abu, abl + TWO_PI)
    al = lerp(kp.alpha_lower, im, wm)
    au = lerp(kp.alpha_upper, im, wm)
    cal = lerp(kp.c_alpha_lower, im, wm)
    cau = lerp(kp.c_alpha_upper, im, wm)
    # InterpExtrapStp over (CnBreakLower, c_alphaLower, c_alphaUpper, CnBreakUpper) -> angles
    if x3 <= cbl:
        i0c, i1c, i0a, i1a = cbl, cal, abl, al
    elif x3 >= cbu:
        i0c, i1c, i0a, i1a = cau, cbu, au, abu
    elif x3 < cal:
        i0c, i1c, i0a, i1a = cbl, cal, abl, al
    elif x3 < cau:
        i0c, i1c, i0a, i1a = cal, cau, al, au
    else:
        i0c, i1c, i0a, i1a = cau, cbu, au, abu
    return (i1a - i0a) * (x3 - i0c) / (i1c - i0c) + i0a


@jit
def _interp_extrap2(x, x0, x1, y0, y1):
    """Linear inter-/extrapolation through two points (``InterpExtrapStp`` on a 2-point table, x0 <= x1 sorted)."""
    if x1 < x0:
        x0, x1 = x1, x0
        y0, y1 = y1, y0
    return (y1 - y0) * (x - x0) / (x1 - x0) + y0


@jit_inline
def cont_rhs(kp, x, st, dx):
    """State derivative at states ``x[0:5]`` (``UA_CalcContStateDeriv``), with the (fixed) inputs in the slots
    ``W_FIX`` of the state vector ``st`` and the HGM-vortex feed flag in its slot ``S_VON`` (OpenFAST
    ``OtherState%VortexOn``, constant over a step).

    The ``rhs`` of :data:`dynstall.numerics.rk4_ua_stages` (``st``: what :func:`_stage_input` returns), called by its
    stage loop itself: no helper of its own in between, whose taking the kernel tuple would take a reference to
    each of its arrays at every stage (a slower step).
    """
    fixed = st[W_FIX : W_FIX + 6]
    vortex_on = st[S_VON] > 0.5
    for k in range(NX):
        dx[S_X + k] = 0.0
    im, wm = mach_weight(kp.mach_grid, fixed[5])
    tu = _tu(kp, fixed[1])
    a34, alpha_e = _angles(kp, fixed, x)
    t_f = kp.tau_f * tu  # T_f = tf_factor tau_f T_u (tf_factor folded into tau_f by pack)
    t_p = kp.tau_p * tu
    tuo = _tu_omega(kp, tu, fixed[4])
    af = _alpha_f(kp, x, a34, alpha_e, im, wm)
    fst_f = _fst(kp, af, im, wm)
    x4 = min(max(x[S_X + 3], 0.0), 1.0)
    cla = lerp(kp.cl_alpha, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    if kp.shed == 1 and kp.variant != VARIANT_OYE:
        a = a34
        if not equal_double(kp.a1, 0.0):
            a = add_or_sub_2pi(x[S_X] / kp.a1, a)  # angle difference taken within pi
        dx[S_X] = -kp.b1 / tu * x[S_X] + kp.b1 * kp.a1 / tu * a  # Eq. 8
        if not equal_double(kp.a2, 0.0):
            a = add_or_sub_2pi(x[S_X + 1] / kp.a2, a)
        dx[S_X + 1] = -kp.b2 / tu * x[S_X + 1] + kp.b2 * kp.a2 / tu * a  # Eq. 9
    if kp.variant == VARIANT_HGM:
        ae = add_or_sub_2pi(af, alpha_e)  # on the branch of the lagged x3 = C_lalpha (alpha_F - alpha0): through
        clp = cla * (ae - alpha0) + math.pi * tuo  # Eq. 13   +-180 deg the lag follows the angle, not a 2 pi jump
        dx[S_X + 2] = (clp - x[S_X + 2]) / t_p  # Eq. 10
        dx[S_X + 3] = (fst_f - x4) / t_f  # Eq. 11
    elif kp.variant == VARIANT_OYE:
        dx[S_X] = 0.0
        dx[S_X + 1] = 0.0
        dx[S_X + 3] = (fst_f - x4) / t_f  # Øye (1991): lag of the separation point
    else:
        cfa_e = _cfa(kp, alpha_e, im, wm)
        clp = cfa_e + math.pi * tuo  # Eq. 13 with the fully attached Cn
        dx[S_X + 2] = (clp - x[S_X + 2]) / t_p
        dx[S_X + 3] = (fst_f - x4) / t_f
        cv_dot = 0.0
        if vortex_on:
            ae = mpi2pi(alpha_e)
            abl = lerp(kp.alpha_break_lower, im, wm)
            abu = lerp(kp.alpha_break_upper, im, wm)
            cbl = lerp(kp.cn_break_lower, im, wm)
            cbu = lerp(kp.cn_break_upper, im, wm)
            al = lerp(kp.alpha_lower, im, wm)
            au = lerp(kp.alpha_upper, im, wm)
            cal = lerp(kp.c_alpha_lower, im, wm)
            cau = lerp(kp.c_alpha_upper, im, wm)
            if ae < abl or ae > abu:
                c_rate = (cbu - cbl) / (abu - TWO_PI - abl)
            elif ae < al:
                c_rate = (cbl - cal) / (abl - al)
            elif ae < au:
                c_rate = (cal - cau) / (al - au)
            else:
                c_rate = (cau - cbu) / (au - abu)
            opsx4 = 1.0 + math.sqrt(x4)
            cnc_dot = c_rate * fixed[4] * (1.0 - kp.a1 - kp.a2) + dx[S_X] + dx[S_X + 1]
            cv_dot = cnc_dot * (1.0 - 0.25 * opsx4 * opsx4)
            cv_dot = cv_dot - cfa_e * 0.25 * opsx4 / math.sqrt(max(0.0001, x4)) * dx[S_X + 3]
        dx[S_X + 4] = cv_dot - x[S_X + 4] / (kp.t_v0 * tu)


@jit
def steady_states(kp, fixed, xs):
    """``HGM_Steady``: the states in equilibrium with the inputs."""
    for k in range(NX):
        xs[k] = 0.0
    im, wm = mach_weight(kp.mach_grid, fixed[5])
    a34, _ = _angles(kp, fixed, xs)
    if kp.variant != VARIANT_OYE and kp.shed == 1:
        xs[0] = kp.a1 * a34
        xs[1] = kp.a2 * a34
    cl, _, _, fst, _, cfa = _look(kp, a34, im, wm)
    if kp.variant == VARIANT_OYE:
        xs[2] = cl
    elif kp.variant == VARIANT_HGM:
        xs[2] = lerp(kp.cl_alpha, im, wm) * (a34 - lerp(kp.alpha0, im, wm))
    else:
        xs[2] = cfa
    xs[3] = fst
    xs[4] = 0.0


@jit_inline
def cont_outputs(kp, x, fixed, t, y):
    """Loads at state ``x`` and inputs ``fixed`` at time ``t`` (``UA_CalcOutput``)."""
    alpha = fixed[0]
    im, wm = mach_weight(kp.mach_grid, fixed[5])
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    tu = _tu(kp, fixed[1])
    a34, alpha_e = _angles(kp, fixed, x)
    tuo = _tu_omega(kp, tu, fixed[4])
    cl_e, cd_e, cm_e, fs_e, cfs_e, cfa_e = _look(kp, alpha_e, im, wm)
    x4 = min(max(x[S_X + 3], 0.0), 1.0)
    cla = lerp(kp.cl_alpha, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    cd0 = lerp(kp.cd0, im, wm)
    if kp.variant == VARIANT_OYE:
        ae = add_or_sub_2pi(alpha0, alpha_e)
        cl_fa = (ae - alpha0) * cla
        cl = x4 * cl_fa + (1.0 - x4) * cfs_e  # Øye: blend of fully attached and fully separated lift
        cd = cd_e  # static drag and moment (OpenFAST UAMod 6)
        cm = cm_e if kp.use_cm == 1 else 0.0
        cn = cl * ca + cd * sa
        cc = cl * sa - cd * ca
    elif kp.variant == VARIANT_HGM:
        ae = add_or_sub_2pi(alpha0, alpha_e)
        cl_fa = (ae - alpha0) * cla
        dcd = 0.5 * (math.sqrt(fs_e) - math.sqrt(x4)) - 0.25 * (fs_e - x4)  # Eq. 20
        cl_circ = x4 * cl_fa + (1.0 - x4) * cfs_e  # Eq. 19
        cl = cl_circ + math.pi * tuo  # Eq. 16
        if kp.drag == DRAG_OPENFAST:
            ae = add_or_sub_2pi(a34, ae)
            cd = cd_e + (a34 - ae) * cl_circ + (cd_e - cd0) * dcd + cl_circ * tuo  # Eq. 17 (2022, HAWC2 form)
        else:
            ae = add_or_sub_2pi(alpha, ae)
            cd = cd_e + (alpha - ae) * cl + (cd_e - lerp(kp.cd_alpha0, im, wm)) * dcd  # Risø-R-1354 form
        cm = cm_e - 0.5 * math.pi * tuo if kp.use_cm == 1 else 0.0  # Eq. 18, dC''_M = 0
        cn = cl * ca + cd * sa
        cc = cl * sa - cd * ca
    else:
        x5 = x[S_X + 4]
        cn_circ = x4 * cfa_e + (1.0 - x4) * cfs_e + x5
        cn = cn_circ + math.pi * tuo
        cc = cl_e * math.sin(alpha_e) - cd_e * math.cos(alpha_e)  # static value at alpha_E
        cl = cn * ca + cc * sa
        dcd = 0.5 * (math.sqrt(fs_e) - math.sqrt(x4)) - 0.25 * (fs_e - x4)
        ae = add_or_sub_2pi(alpha, alpha_e)
        cd = cd_e + (alpha - ae) * cn + (cd_e - cd0) * dcd  # Eq. 79 of OpenFAST's [41]
        if kp.use_cm == 1:
            tau_vl = (t - x[S_TBEGIN]) / tu
            ratio = min(1.5, tau_vl / kp.t_vl)
            cm = cm_e - 0.25 * (1.0 - math.cos(math.pi * ratio)) * x5
        else:
            cm = 0.0
    w = 1.0
    if kp.of_limits == 1:
        w = ua_weight(alpha, fixed[1], kp.cutout_blend, kp.cutout)  # UA_BlendSteady
        if w < 1.0:
            cl_s, cd_s, cm_s, _, _, _ = _look(kp, alpha, im, wm)
            cn = cn * w + (1.0 - w) * (cl_s * ca + (cd_s - cd0) * sa)
            cc = cc * w + (1.0 - w) * (cl_s * sa - (cd_s - cd0) * ca)
            cm = cm * w + (1.0 - w) * (cm_s if kp.use_cm == 1 else 0.0)
            cl = cl * w + (1.0 - w) * cl_s
            cd = cd * w + (1.0 - w) * cd_s
    y[Y_CN] = cn
    y[Y_CC] = cc
    y[Y_CL] = cl
    y[Y_CD] = cd
    y[Y_CM] = cm
    y[Y_F] = x4
    y[Y_ALPHA_E] = alpha_e
    y[Y_ALPHA34] = a34
    y[Y_X1] = x[S_X]
    y[Y_X2] = x[S_X + 1]
    y[Y_X3] = x[S_X + 2]
    y[Y_X4] = x[S_X + 3]
    y[Y_X5] = x[S_X + 4]
    y[Y_FSTE] = fs_e
    y[Y_WEIGHT] = w


@jit_inline
def _stage_input(x, w):
    """The inputs at fraction ``w`` of the step, from the rows at its start (``S_RAW``) and its end (``W_RAW1``),
    into the work slots ``W_RAW``, ``W_FIX`` of the state ``x``; returns ``x`` (the ``stage_input`` of
    :data:`dynstall.numerics.rk4_ua_stages` in :func:`ua_cont_step` and :func:`_abm4`, read by :func:`cont_rhs`).

    The rows are read at their offsets (:func:`interp_inputs`), not through views of them: the two views taken
    at every stage (each a reference to ``x``) cost 15 % of the batch HGM step (500 against 423 ns a step).
    """
    interp_inputs(x, S_RAW, W_RAW1, w, W_RAW)
    x[W_RAW + 5] = (1.0 - w) * x[S_RAW + 5] + w * x[W_RAW1 + 5]  # the stage's Mach number (a polar family's tables)
    fix_inputs(x[W_RAW : W_RAW + 6], x[W_FIX : W_FIX + 6])
    return x


@jit_inline
def _deriv_at(kp, x, xs_off, w, dx_off):
    """Derivative at the states ``x[xs_off: xs_off + 5]`` and the inputs at fraction ``w`` of the step."""
    cont_rhs(kp, x[xs_off : xs_off + NX], _stage_input(x, w), x[dx_off : dx_off + NX])


@jit
def _abm4(kp, x, dt):
    """``UA_ABM4``: AB4 predictor and AM4 corrector, RK4 for the first two steps (OpenFAST's history kept); inputs
    from the rows ``S_RAW``, ``W_RAW1``."""
    n = x[S_N]
    for k in range(NX):
        x[W_XIN + k] = x[S_X + k]
        x[S_XD4 + k] = x[S_XD3 + k]
        x[S_XD3 + k] = x[S_XD2 + k]
        x[S_XD2 + k] = x[S_XD1 + k]
    for k in range(NX):
        x[W_XT + k] = x[S_X + k]
    _deriv_at(kp, x, W_XT, 0.0, S_XD1)
    if n <= 2:
        rk4_ua_stages(cont_rhs, _stage_input, kp, x, x, S_X, x, W_XT, W_K1, NX, NX, dt)  # UA_RK4
    else:
        for k in range(NX):
            x[S_X + k] = x[S_X + k] + dt / 24.0 * (
                55.0 * x[S_XD1 + k] - 59.0 * x[S_XD2 + k] + 37.0 * x[S_XD3 + k] - 9.0 * x[S_XD4 + k]
            )
        _deriv_at(kp, x, S_X, 1.0, W_K1)
        for k in range(NX):
            x[S_X + k] = x[W_XIN + k] + dt / 24.0 * (
                9.0 * x[W_K1 + k] + 19.0 * x[S_XD1 + k] - 5.0 * x[S_XD2 + k] + 1.0 * x[S_XD3 + k]
            )


@jit
def _clp(kp, fixed, x, im, wm):
    """Potential lift (or fully attached normal force) driving ``x3`` and the angles (indicial form)."""
    tu = _tu(kp, fixed[1])
    a34, ae = _angles(kp, fixed, x)
    tuo = _tu_omega(kp, tu, fixed[4])
    if kp.variant == VARIANT_HGMV:
        return _cfa(kp, ae, im, wm) + math.pi * tuo, a34
    alpha0 = lerp(kp.alpha0, im, wm)
    return lerp(kp.cl_alpha, im, wm) * (add_or_sub_2pi(alpha0, ae) - alpha0) + math.pi * tuo, a34


@jit
def _indicial(kp, x, raw1, dt):
    """Risø-R-1354 indicial form: exact exponential lags, inputs averaged over the step."""
    fixed = x[W_FIX : W_FIX + 6]
    fix_inputs(raw1, fixed)
    im, wm = mach_weight(kp.mach_grid, fixed[5])
    tu = _tu(kp, fixed[1])
    a34 = _angles(kp, fixed, x)[0]
    if kp.variant != VARIANT_OYE and kp.shed == 1:
        # the inputs on the branch of each lag (see _branch), so that the lags stay continuous through +-180 deg
        a_1 = _branch(a34, 1.0, x[S_X] / kp.a1) if kp.a1 > 0.0 else a34
        a_2 = _branch(a34, 1.0, x[S_X + 1] / kp.a2) if kp.a2 > 0.0 else a34
        e1 = math.exp(-dt * kp.b1 / tu)
        e2 = math.exp(-dt * kp.b2 / tu)
        x[S_X] = x[S_X] * e1 + kp.a1 * 0.5 * (add_or_sub_2pi(a_1, x[S_PREV_A34]) + a_1) * (1.0 - e1)
        x[S_X + 1] = x[S_X + 1] * e2 + kp.a2 * 0.5 * (add_or_sub_2pi(a_2, x[S_PREV_A34]) + a_2) * (1.0 - e2)
    e_f = math.exp(-dt / (kp.tau_f * tu))
    if kp.variant == VARIANT_OYE:
        fst = _fst(kp, a34, im, wm)
        x[S_X + 3] = x[S_X + 3] * e_f + 0.5 * (x[S_PREV_FST34] + fst) * (1.0 - e_f)
        x[S_PREV_FST34] = fst
    else:
        clp, _ = _clp(kp, fixed, x, im, wm)
        e_p = math.exp(-dt / (kp.tau_p * tu))
        if kp.variant == VARIANT_HGM:  # the input and the previous one on the branch of x3 (see _branch)
            cla = lerp(kp.cl_alpha, im, wm)
            clp = _branch(clp, cla, x[S_X + 2] / cla)
            x[S_PREV_CLP] = _branch(x[S_PREV_CLP], cla, clp / cla)
        x[S_X + 2] = x[S_X + 2] * e_p + 0.5 * (x[S_PREV_CLP] + clp) * (1.0 - e_p)
        ae = _angles(kp, fixed, x)[1]
        ff = _fst(kp, _alpha_f(kp, x, a34, ae, im, wm), im, wm)
        x[S_X + 3] = x[S_X + 3] * e_f + 0.5 * (x[S_PREV_FF] + ff) * (1.0 - e_f)
        x[S_PREV_CLP] = clp
        x[S_PREV_FF] = ff
    x[S_PREV_A34] = a34


@jit
def _vortex_logic(kp, x, fixed_t, t):
    """HGM-vortex: switch the vortex-lift feed on and off (``UA_UpdateStates``, UAMod 5).

    Evaluated, as OpenFAST does, with the inputs at the start of the step and the states at its end.
    """
    im, wm = mach_weight(kp.mach_grid, fixed_t[5])
    tu = _tu(kp, fixed_t[1])
    omega = fixed_t[4]
    x3 = x[S_X + 2]
    cn1 = lerp(kp.cn1, im, wm)
    cn2 = lerp(kp.cn2, im, wm)
    if x[S_VON] > 0.5:
        if (t - x[S_TBEGIN] > kp.t_vl * tu) or (omega * x[S_SIGN] < 0.0):
            x[S_VON] = 0.0
    elif equal_double(x[S_WEIGHT], 1.0):
        if x[S_BELOW] > 0.5 and (x3 > cn1 or x3 < cn2):
            x[S_BELOW] = 0.0
            x[S_VON] = 1.0
            x[S_TBEGIN] = t
            x[S_POS] = 1.0 if x3 > cn1 else 0.0
            x[S_SIGN] = -1.0 if omega < 0.0 else 1.0
        elif x[S_BELOW] < 0.5:
            if x[S_POS] > 0.5:
                x[S_BELOW] = 1.0 if x3 < cn1 else 0.0
            else:
                x[S_BELOW] = 1.0 if x3 > cn2 else 0.0


@jit_inline
def ua_cont_step(kp, x, u, y):
    """Advance the states from the previous input row to ``u`` (``UA_UpdateStates``), then the outputs."""
    dt = u[U_DT]
    raw1c = x[W_RAW1 : W_RAW1 + 6]
    raw_inputs(kp.kin, kp.chord, u, raw1c)
    raw1c[5] = u[U_MACH]
    raw0 = x[S_RAW : S_RAW + 6]
    t0 = x[S_T]
    if kp.form == FORM_INDICIAL:
        _indicial(kp, x, raw1c, dt)
    elif kp.integ == INTEG_ABM4:
        _abm4(kp, x, dt)
    else:
        # UA_RK4: the package's one RK4 (dynstall.numerics.rk4_ua_stages) in OpenFAST's operation order (RK4_OPENFAST:
        # k = dt F, stages x + 0.5 k, x + k, update x + (k1 + 2 k2 + 2 k3 + k4)/6), for parity with OpenFAST's
        # outputs; inputs interpolated to t, t + dt/2, t + dt from the rows S_RAW, W_RAW1.  Over the slots of the
        # state vector: the states at S_X, the stage state at W_XT, the stages at W_K1 .. W_K4 (consecutive blocks
        # of NX, checked below the layout); the offsets and NX are constants, folded into the inlined stage loop.
        # Called here, not through a helper of its own: every inlined level that takes the kernel tuple takes a
        # reference to each of its arrays (a slower batch step).
        rk4_ua_stages(cont_rhs, _stage_input, kp, x, x, S_X, x, W_XT, W_K1, NX, NX, dt)
    if kp.shed == 0 or kp.variant == VARIANT_OYE:
        x[S_X] = 0.0
        x[S_X + 1] = 0.0
    x[S_X + 3] = min(max(x[S_X + 3], 0.0), 1.0)
    fixed0 = x[W_FIX : W_FIX + 6]
    fix_inputs(raw0, fixed0)
    if kp.of_limits == 1:
        # UA_BlendSteadyStates with the inputs at the start of the step
        w = ua_weight(fixed0[0], fixed0[1], kp.cutout_blend, kp.cutout)
        x[S_WEIGHT] = w
        if w < 1.0:
            steady_states(kp, fixed0, x[W_XS : W_XS + NX])
            for k in range(NX):
                x[S_X + k] = w * x[S_X + k] + (1.0 - w) * x[W_XS + k]
    if kp.variant == VARIANT_HGMV:
        _vortex_logic(kp, x, fixed0, t0)
    x[S_N] += 1.0
    x[S_T] = t0 + dt
    for k in range(6):
        x[S_RAW + k] = raw1c[k]
    fixed1 = x[W_FIX : W_FIX + 6]
    fix_inputs(raw1c, fixed1)
    cont_outputs(kp, x, fixed1, x[S_T], y)


@jit
def ua_cont_init(kp, x, u, y):
    """Steady initialisation (``HGM_Steady``) at row ``u`` and the outputs there."""
    for i in range(x.shape[0]):
        x[i] = 0.0
    raw = x[S_RAW : S_RAW + 6]
    raw_inputs(kp.kin, kp.chord, u, raw)
    raw[5] = u[U_MACH]
    fixed = x[W_FIX : W_FIX + 6]
    fix_inputs(raw, fixed)
    steady_states(kp, fixed, x[S_X : S_X + NX])
    x[S_N] = 1.0
    x[S_T] = 0.0
    x[S_BELOW] = 1.0
    x[S_POS] = 1.0
    x[S_SIGN] = 1.0
    x[S_WEIGHT] = 1.0
    im, wm = mach_weight(kp.mach_grid, fixed[5])
    clp, a34 = _clp(kp, fixed, x, im, wm)
    x[S_PREV_A34] = a34
    x[S_PREV_CLP] = clp
    x[S_PREV_FF] = x[S_X + 3]
    x[S_PREV_FST34] = x[S_X + 3]
    cont_outputs(kp, x, fixed, 0.0, y)


@jit
def ua_cont_rhs(kp, x, u, dx):
    """Contract ``rhs``: ``dx/dt`` at state ``x`` and input row ``u`` (other state slots get 0)."""
    for i in range(dx.shape[0]):
        dx[i] = 0.0
    st = x.copy()  # the inputs go to its slots W_RAW, W_FIX (x itself is left as it is)
    raw = st[W_RAW : W_RAW + 6]
    raw_inputs(kp.kin, kp.chord, u, raw)
    raw[5] = u[U_MACH]
    fix_inputs(raw, st[W_FIX : W_FIX + 6])
    cont_rhs(kp, x, st, dx)


@jit
def ua_cont_outputs(kp, x, u, y):
    """Contract ``outputs``: loads at state ``x`` and input row ``u``."""
    raw = np.empty(6)
    fixed = np.empty(6)
    raw_inputs(kp.kin, kp.chord, u, raw)
    raw[5] = u[U_MACH]
    fix_inputs(raw, fixed)
    cont_outputs(kp, x, fixed, x[S_T], y)


# ------------------------------------------------------------------------------------------ parameters
@dataclass(frozen=True, kw_only=True)
class HGMParameters(Parameters):
    """Parameters of the Hansen–Gaunaa–Madsen model.

    Defaults: the Risø/HAWC2 flat-plate set (R. T. Jones' Wagner approximation A1 = 0.165, A2 = 0.335, b1 = 0.0455, b2 =
    0.3; tau_p = 1.5, tau_f = 6; Hansen, Gaunaa & Madsen 2004; Doosttalab et al., Table 4); the airfoil quantities from
    the polar (:meth:`HGM.default_parameters`).  OpenFAST's UAMod 4 uses A1 = 0.3, A2 = 0.7, b1 = 0.14, b2 = 0.53, tau_p
    = 1.7, tau_f = 3 (:func:`dynstall.openfast_ua.model_configuration`).
    """

    cl_alpha: float = param(
        2 * math.pi,
        "1/rad",
        "lift slope C_lalpha (separation = 'polar' builds its tables with the polar's own slope; 'openfast' "
        "builds them with this value)",
        lo=0.0,
        lo_open=True,
    )
    alpha0_deg: float = param(0.0, "deg", "zero-lift angle", lo=-180.0, hi=180.0)
    cd0: float = param(0.0, "-", "drag at zero lift C_d0 (OpenFAST: minimum drag)", lo=-0.5, hi=2.0)
    cd_alpha0: float = param(0.0, "-", "static drag at alpha0 (Risø-R-1354 drag form)", lo=-0.5, hi=2.0)
    a1: float = param(0.165, "-", "Wagner amplitude A1 (Jones 0.165; Beddoes/OpenFAST 0.3)", lo=0.0, hi=1.0)
    a2: float = param(0.335, "-", "Wagner amplitude A2 (Jones 0.335; Beddoes/OpenFAST 0.7)", lo=0.0, hi=1.0)
    b1: float = param(0.0455, "-", "Wagner exponent b1 (Jones 0.0455; OpenFAST 0.14)", lo=0.0, lo_open=True)
    b2: float = param(0.3, "-", "Wagner exponent b2 (Jones 0.3; OpenFAST 0.53)", lo=0.0, lo_open=True)
    tau_p: float = param(1.5, "semichords", "pressure lag: T_p = tau_p c/(2U)", lo=0.0, lo_open=True)
    tau_f: float = param(6.0, "semichords", "separation lag: T_f = tf_factor tau_f c/(2U)", lo=0.0, lo_open=True)
    tf_factor: float = param(
        1.0, "-", "1: T_f = tau_f c/(2U) (OpenFAST, welib); 2: T_f = tau_f c/U (HAWC2 convention)", lo=0.1, hi=4.0
    )
    form: str = param(
        "continuous",
        doc="'continuous' (state equations integrated per step) or 'indicial' (Risø-R-1354 discrete form)",
        choices=("continuous", "indicial"),
    )
    integration: str = param(
        "rk4",
        doc="integration of the continuous form: 'rk4' (linearly interpolated inputs) or 'abm4' (OpenFAST's "
        "Adams-Bashforth-Moulton with RK4 start, as its UA driver integrates)",
        choices=("rk4", "abm4"),
    )
    separation: str = param(
        "polar",
        doc="separation tables: 'polar' (dynstall's Polar.separation('cl')) or 'openfast' (OpenFAST's Cl-based "
        "tables from alpha_lower_deg/alpha_upper_deg)",
        choices=("polar", "openfast"),
    )
    alpha_lower_deg: float = param(-8.0, "deg", "lower end of the attached range (separation = 'openfast')")
    alpha_upper_deg: float = param(8.0, "deg", "upper end of the attached range (separation = 'openfast')")
    drag: str = param(
        "openfast",
        doc="drag: 'openfast' (Branlard et al. 2022 / HAWC2 form with alpha_34 and C_L,circ T_u omega) or 'riso' "
        "(Risø-R-1354 form with alpha and C_d(alpha0))",
        choices=("openfast", "riso"),
    )
    kinematics: str = param(
        "linear",
        doc="3/4-chord angle: 'linear' (alpha + q d34), 'openfast' (atan2 with the AC velocity, AeroDyn) or "
        "'openfast-driver' (the speed given at the 3/4 chord, OpenFAST's UA driver)",
        choices=tuple(KINEMATICS),
    )
    d34: float = param(0.5, "chords", "distance from the aerodynamic centre to the 3/4-chord point", lo=0.0, hi=1.0)
    openfast_limits: bool = param(
        False,
        doc="OpenFAST's guards: T_u clipped to [0.001, 50] s, |T_u omega| <= 1.5, UA blended off beyond UACutout",
        choices=(True, False),
    )
    ua_cutout_deg: float = param(45.0, "deg", "|alpha| where UA is off (openfast_limits)", lo=0.0, hi=720.0)
    ua_cutout_delta_deg: float = param(5.0, "deg", "blend width below the cut-out", lo=0.0, hi=720.0)
    use_cm: bool = param(True, doc="compute the moment (False: C_m = 0, OpenFAST UseCm)", choices=(True, False))
    shed_effect: bool = param(True, doc="shed-wake lag states x1, x2 on", choices=(True, False))

    def check(self) -> None:
        if self.a1 + self.a2 > 1.0 + 1e-12:
            raise ParameterError(f"a1 + a2 must not exceed 1 (got {self.a1} + {self.a2})")
        if not self.alpha_lower_deg < self.alpha_upper_deg:
            raise ParameterError(
                f"alpha_lower_deg must be below alpha_upper_deg, got {self.alpha_lower_deg} and {self.alpha_upper_deg}"
            )


class _ContinuousUA(Model):
    """Shared construction of the continuous UA kernel."""

    variant: int = VARIANT_HGM
    kind = "continuous"
    n_states = N_TOTAL
    diagnostic_names = DIAGNOSTICS
    init = staticmethod(ua_cont_init)
    step = staticmethod(ua_cont_step)
    rhs = staticmethod(ua_cont_rhs)
    outputs = staticmethod(ua_cont_outputs)

    #: The parameters every model of the family reads into the shared kernel (:meth:`pack`) ...
    KERNEL_PARAMETERS: ClassVar[tuple[str, ...]] = (
        "cl_alpha", "alpha0_deg", "cd0", "cd_alpha0", "cn1", "cn2", "a1", "a2", "b1", "b2", "tau_p", "t_v0", "t_vl",
        "form", "integration", "kinematics", "d34", "openfast_limits", "drag", "use_cm", "shed_effect",
        "ua_cutout_deg", "ua_cutout_delta_deg",
    )  # fmt: skip
    #: ... and the kernel's value of those a model does not have as parameters (exactly those: checked when the
    #: class is made, so a parameter added to the family cannot silently take a default)
    KERNEL_FIXED: ClassVar[dict] = {}

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.__dict__.get("Parameters") is None:
            return
        have = set(cls.Parameters.names())
        missing = {n for n in cls.KERNEL_PARAMETERS if n not in have}
        if missing != set(cls.KERNEL_FIXED):
            raise TypeError(
                f"{cls.__name__}.KERNEL_FIXED must give exactly the kernel parameters it lacks: {sorted(missing)}, "
                f"got {sorted(cls.KERNEL_FIXED)}"
            )

    def _tables(self, polar, q):
        """(f_st, c_fs, c_fa, extra) on ``polar.alpha`` for the scheduled parameters ``q``."""
        raise NotImplementedError

    def pack(self) -> UAContKernel:
        p = self.parameters
        sched = self.schedule()
        fam = self.family
        if fam is None:
            raise PolarError(f"{self.name} needs a static polar (its tables are looked up every step)")
        grid = np.ascontiguousarray(fam.alpha_grid, dtype=float)
        rows = {k: [] for k in ("fst", "cfs", "cfa")}
        extra = {
            k: []
            for k in (
                "alpha_lower",
                "alpha_upper",
                "c_alpha_lower",
                "c_alpha_upper",
                "alpha_break_lower",
                "alpha_break_upper",
                "cn_break_lower",
                "cn_break_upper",
            )
        }
        for polar, q in zip(fam.polars, sched, strict=True):
            f, fs, fa, ex = self._tables(polar, q)
            for k, v in (("fst", f), ("cfs", fs), ("cfa", fa)):
                rows[k].append(np.interp(grid, polar.alpha, v))
            for k in extra:
                extra[k].append(ex.get(k, 0.0))

        def value(q, name):  # the parameter, or the model's fixed value for one it does not have (KERNEL_FIXED)
            return getattr(q, name) if name in names else self.KERNEL_FIXED[name]

        def per_mach(name, scale=1.0):
            return np.array([value(q, name) * scale for q in sched], dtype=float)

        names = set(p.names())
        cutout = value(p, "ua_cutout_deg") * DEG
        return UAContKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            variant=self.variant,
            form=FORM_INDICIAL if value(p, "form") == "indicial" else FORM_CONTINUOUS,
            integ=INTEG_ABM4 if p.integration == "abm4" else INTEG_RK4,
            kin=KINEMATICS[p.kinematics],
            d34=p.d34,
            of_limits=1 if p.openfast_limits else 0,
            drag=DRAG_RISO if value(p, "drag") == "riso" else DRAG_OPENFAST,
            use_cm=1 if p.use_cm else 0,
            shed=1 if value(p, "shed_effect") else 0,
            cl_alpha=per_mach("cl_alpha"),
            alpha0=per_mach("alpha0_deg", DEG),
            cd0=per_mach("cd0"),
            cd_alpha0=per_mach("cd_alpha0"),
            cn1=per_mach("cn1"),
            cn2=per_mach("cn2"),
            alpha_lower=np.array(extra["alpha_lower"], dtype=float),
            alpha_upper=np.array(extra["alpha_upper"], dtype=float),
            c_alpha_lower=np.array(extra["c_alpha_lower"], dtype=float),
            c_alpha_upper=np.array(extra["c_alpha_upper"], dtype=float),
            alpha_break_lower=np.array(extra["alpha_break_lower"], dtype=float),
            alpha_break_upper=np.array(extra["alpha_break_upper"], dtype=float),
            cn_break_lower=np.array(extra["cn_break_lower"], dtype=float),
            cn_break_upper=np.array(extra["cn_break_upper"], dtype=float),
            a1=value(p, "a1"),
            a2=value(p, "a2"),
            b1=value(p, "b1"),
            b2=value(p, "b2"),
            tau_p=value(p, "tau_p"),
            tau_f=self._tau_f(),
            t_v0=value(p, "t_v0"),
            t_vl=value(p, "t_vl"),
            cutout=cutout,
            cutout_blend=max(0.0, abs(cutout) - abs(value(p, "ua_cutout_delta_deg") * DEG)),
            alpha_grid=grid,
            cl=fam.table("cl"),
            cd=fam.table("cd"),
            cm=fam.table("cm"),
            fst=np.ascontiguousarray(np.array(rows["fst"])),
            cfs=np.ascontiguousarray(np.array(rows["cfs"])),
            cfa=np.ascontiguousarray(np.array(rows["cfa"])),
        )

    def _tau_f(self) -> float:
        """``T_f / T_u`` (the HAWC2 factor folded in)."""
        p = self.parameters
        return p.tau_f * p.tf_factor

    def max_step(self) -> float:
        p = self.parameters
        lags = [self._tau_f()]
        if self.variant != VARIANT_OYE:  # Øye's model has the one lag tau_f (no pressure lag, no shed wake)
            lags.append(p.tau_p)
            if p.shed_effect:
                lags += [1.0 / p.b1, 1.0 / p.b2]
        if self.variant == VARIANT_HGMV:
            lags.append(p.t_v0)  # vortex-lift decay x5' = ... - x5/(T_V0 T_u): resolved like the other lags
        return 0.5 * min(lags)

    def step_limit_reason(self) -> str:
        return "half the smallest time constant (in semichords): the explicit integration needs to resolve it"


class HGM(_ContinuousUA):
    """Hansen–Gaunaa–Madsen (Risø) 4-state model (registry name ``hgm``); OpenFAST's UAMod 4 with its settings.

    At constant input the states settle onto ``x = (A1 a34, A2 a34, C_lalpha (a34 - alpha0), f_st(a34))`` and the
    loads onto the static polar (the separation tables reproduce ``C_l`` at every table point where ``f_st < 1``;
    between table points the blend of linearly interpolated ``f_st`` and ``C_l,fs`` differs from the linearly
    interpolated ``C_l`` by a second-order amount).  Where the static ``C_l`` lies above the fitted line
    ``C_lalpha (alpha - alpha0)`` inside the attached range, ``f_st = 1`` and the model returns the line: the
    difference is the polar's linear-fit residual, 7.8e-4 at 4 deg on the NACA 0012 polar of the contract tests
    (hence ``steady_tolerance`` on ``C_l``; ``C_d`` and ``C_m`` are exact).
    """

    steady_tolerance = {"cl": 1e-3, "cd": 1e-6, "cm": 1e-6}
    #: meant for abs(alpha) <= 45 deg, as OpenFAST (its UACutout blends UA off beyond 45 deg); finite beyond
    alpha_limit_deg = 45.0

    variant = VARIANT_HGM
    KERNEL_FIXED = {"cn1": 0.0, "cn2": 0.0, "t_v0": 6.0, "t_vl": 11.0}  # no vortex module
    name = "hgm"
    title = "Hansen-Gaunaa-Madsen (Riso) 4-state model (OpenFAST UAMod 4)"
    family = "Riso / Beddoes-Leishman state space"
    references = (
        "M. H. Hansen, M. Gaunaa and H. A. Madsen, A Beddoes-Leishman type dynamic stall model in state-space and "
        "indicial formulations, Riso-R-1354(EN), Riso National Laboratory, 2004",
        "E. Branlard et al., OpenFAST UA linearization / HAWC2-consistent HGM, J. Phys. Conf. Ser. 2265, 032044, 2022",
        "OpenFAST v5.0.0 UnsteadyAero (UAMod 4), NREL",
    )
    Parameters = HGMParameters
    schedule_fields = ("cl_alpha", "alpha0_deg", "cd0", "cd_alpha0", "alpha_lower_deg", "alpha_upper_deg")

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> HGMParameters:
        """Airfoil quantities from ``polar`` (dynstall's rules: the Cl-based separation table); Risø defaults."""
        if polar is None:
            return cls.Parameters()
        sep = polar.separation("cl")
        lo, hi = polar.attached_range
        return cls.Parameters().replace(
            cl_alpha=sep.slope,
            alpha0_deg=sep.alpha0 / DEG,
            cd0=polar.cd0,
            cd_alpha0=float(polar.interp("cd", sep.alpha0)),
            alpha_lower_deg=lo / DEG,
            alpha_upper_deg=hi / DEG,
        )

    def _tables(self, polar, q):
        p = self.parameters
        if p.separation == "polar":
            sep = polar.separation("cl")
            return sep.f, sep.c_fs, sep.c_att, {}
        from ..openfast_tables import cl_separation

        cols, breaks = cl_separation(
            polar.alpha, polar.cl, q.cl_alpha, q.alpha0_deg * DEG, q.alpha_lower_deg * DEG, q.alpha_upper_deg * DEG
        )
        return cols.f_st, cols.fully_separated, cols.fully_attached, {}


@dataclass(frozen=True, kw_only=True)
class HGMVortexParameters(Parameters):
    """Parameters of OpenFAST's HGM with vortex lift (UAMod 5); OpenFAST's defaults.

    The airfoil quantities and the attached range come from the polar with OpenFAST's rules
    (:func:`dynstall.openfast_tables.ua_coefficients` with UAMod 5); the separation tables are OpenFAST's Cn-based
    360-degree tables (:func:`dynstall.openfast_tables.cn360_separation`).
    """

    cl_alpha: float = param(2 * math.pi, "1/rad", "lift slope (not used by the model; kept for reference)", lo=0.0)
    alpha0_deg: float = param(0.0, "deg", "zero-lift angle", lo=-180.0, hi=180.0)
    cd0: float = param(0.0, "-", "drag at zero lift C_d0 (minimum drag)", lo=-0.5, hi=2.0)
    cn1: float = param(1.4, "-", "critical lagged C_n for vortex onset, positive side [Cn1]")
    cn2: float = param(-1.0, "-", "critical lagged C_n, negative side [Cn2]")
    alpha_lower_deg: float = param(-8.0, "deg", "lower end of the attached range [alphaLower]")
    alpha_upper_deg: float = param(8.0, "deg", "upper end of the attached range [alphaUpper]")
    a1: float = param(0.3, "-", "Wagner amplitude A1", lo=0.0, hi=1.0)
    a2: float = param(0.7, "-", "Wagner amplitude A2", lo=0.0, hi=1.0)
    b1: float = param(0.14, "-", "Wagner exponent b1", lo=0.0, lo_open=True)
    b2: float = param(0.53, "-", "Wagner exponent b2", lo=0.0, lo_open=True)
    tau_p: float = param(1.7, "semichords", "pressure lag: T_p = tau_p c/(2U) [T_p]", lo=0.0, lo_open=True)
    tau_f: float = param(3.0, "semichords", "separation lag: T_f = tau_f c/(2U) [T_f0]", lo=0.0, lo_open=True)
    tf_factor: float = param(1.0, "-", "factor on T_f (2: HAWC2 convention)", lo=0.1, hi=4.0)
    t_v0: float = param(6.0, "semichords", "vortex-lift decay: T_V = t_v0 c/(2U) [T_V0]", lo=0.0, lo_open=True)
    t_vl: float = param(11.0, "semichords", "vortex feed duration [T_VL]", lo=0.0, lo_open=True)
    integration: str = param("rk4", doc="'rk4' or 'abm4' (OpenFAST)", choices=("rk4", "abm4"))
    kinematics: str = param("openfast", doc="see HGMParameters.kinematics", choices=tuple(KINEMATICS))
    d34: float = param(0.5, "chords", "distance from the aerodynamic centre to the 3/4-chord point", lo=0.0, hi=1.0)
    openfast_limits: bool = param(
        True, doc="OpenFAST's guards (T_u clip, T_u omega limit, cut-out)", choices=(True, False)
    )
    ua_cutout_deg: float = param(45.0, "deg", "|alpha| where UA is off [UACutout]", lo=0.0, hi=720.0)
    ua_cutout_delta_deg: float = param(5.0, "deg", "blend width below the cut-out [UACutout_delta]", lo=0.0, hi=720.0)
    use_cm: bool = param(True, doc="compute the moment (False: C_m = 0)", choices=(True, False))
    shed_effect: bool = param(True, doc="shed-wake lag states x1, x2 on", choices=(True, False))

    def check(self) -> None:
        if self.a1 + self.a2 > 1.0 + 1e-12:
            raise ParameterError(f"a1 + a2 must not exceed 1 (got {self.a1} + {self.a2})")
        if not self.cn2 < self.cn1:
            raise ParameterError(f"Cn2 must be less than Cn1, got cn2 = {self.cn2}, cn1 = {self.cn1}")
        if not self.alpha_lower_deg < self.alpha_upper_deg:
            raise ParameterError(
                f"alpha_lower_deg must be below alpha_upper_deg, got {self.alpha_lower_deg} and {self.alpha_upper_deg}"
            )


class HGMVortex(_ContinuousUA):
    """OpenFAST's HGM with a vortex-lift state (UAMod 5; registry name ``hgm-vortex``).

    Normal-force based: ``x3`` lags ``C_n,FA(alpha_E) + pi T_u omega`` of the fully attached 360-degree curve,
    ``alpha_F`` inverts that piecewise-linear curve, and ``x5`` (vortex lift) obeys
    ``x5' = c_v' - x5/(T_V0 T_u)`` with ``c_v'`` the rate of the Kirchhoff lift deficit while the vortex is fed;
    the feed starts when ``x3`` crosses ``C_n1`` (``C_n2``) and stops after ``T_VL T_u`` or when the pitch rate
    changes sign (``docs/theory/hgm.md``; OpenFAST's plan [41] is unpublished, hence a faithful copy of the code's
    logic).  ``C_c`` is the static chord force at ``alpha_E``; ``C_d`` Eq. 79 of [41].  Steady state: ``C_d`` and
    ``C_m`` static; ``C_n`` is the static ``C_l cos a + (C_d - C_d0) sin a`` (OpenFAST's tables) but ``C_c`` the
    static ``C_l sin a - C_d cos a`` (without ``C_d0``), so ``C_l`` differs from the static one by
    ``-C_d0 sin a cos a`` (at most ``C_d0/2``), as in OpenFAST.
    """

    steady_tolerance = {"cl": 5e-3, "cd": 1e-6, "cm": 1e-6}
    #: meant for abs(alpha) <= 45 deg, as OpenFAST (its UACutout blends UA off beyond 45 deg); finite beyond
    alpha_limit_deg = 45.0

    variant = VARIANT_HGMV
    KERNEL_FIXED = {"cd_alpha0": 0.0, "form": "continuous", "drag": "openfast"}  # OpenFAST's UAMod 5 only
    name = "hgm-vortex"
    title = "HGM with vortex lift, OpenFAST UAMod 5 (5 states)"
    family = "Riso / Beddoes-Leishman state space"
    references = (
        "M. H. Hansen, M. Gaunaa and H. A. Madsen, Riso-R-1354(EN), 2004",
        "E. Branlard, B. Jonkman and J. Jonkman, development plan for the OpenFAST UA 5-state model, 2020 "
        "(cited as [41] in OpenFAST's UnsteadyAero.f90; not published)",
        "OpenFAST v5.0.0 UnsteadyAero (UAMod 5), NREL",
    )
    Parameters = HGMVortexParameters
    schedule_fields = ("alpha0_deg", "cd0", "cn1", "cn2", "alpha_lower_deg", "alpha_upper_deg", "cl_alpha")

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> HGMVortexParameters:
        """OpenFAST's UA coefficients of ``polar`` for UAMod 5."""
        if polar is None:
            return cls.Parameters()
        from ..openfast_tables import polar_coefficients

        try:
            co = polar_coefficients(polar, 5)
        except (PolarError, ValueError, IndexError) as exc:
            raise PolarError(
                f"hgm-vortex: OpenFAST's UA coefficients cannot be computed from this polar: {exc}"
            ) from None
        return cls.Parameters().replace(**vortex_overrides(co))

    def _tau_f(self) -> float:
        p = self.parameters
        return p.tau_f * p.tf_factor

    def _tables(self, polar, q):
        from ..openfast_tables import cn360_separation

        cn = polar.cl * np.cos(polar.alpha) + (polar.cd - q.cd0) * np.sin(polar.alpha)
        cols, info = cn360_separation(polar.alpha, cn, q.alpha_lower_deg * DEG, q.alpha_upper_deg * DEG)
        extra = {
            "alpha_lower": info["alphaLower"],
            "alpha_upper": info["alphaUpper"],
            "c_alpha_lower": info["c_alphaLower"],
            "c_alpha_upper": info["c_alphaUpper"],
            "alpha_break_lower": info["alphaBreakLower"],
            "alpha_break_upper": info["alphaBreakUpper"],
            "cn_break_lower": info["CnBreakLower"],
            "cn_break_upper": info["CnBreakUpper"],
        }
        return cols.f_st, cols.fully_separated, cols.fully_attached, extra


def hgm_overrides(co) -> dict:
    """``hgm`` parameters that reproduce OpenFAST's UAMod 4 for the coefficients ``co`` (UAMod 4)."""
    v = co.values
    return {
        "cl_alpha": v["C_lalpha"],
        "alpha0_deg": v["alpha0"] / DEG,
        "cd0": v["Cd0"],
        "a1": v["A1"],
        "a2": v["A2"],
        "b1": v["b1"],
        "b2": v["b2"],
        "tau_p": v["T_p"],
        "tau_f": v["T_f0"],
        "tf_factor": 1.0,
        "separation": "openfast",
        "alpha_lower_deg": v["alphaLower"] / DEG,
        "alpha_upper_deg": v["alphaUpper"] / DEG,
        "drag": "openfast",
        "integration": "abm4",
        "openfast_limits": True,
        "ua_cutout_deg": v["UACutout"] / DEG,
        "ua_cutout_delta_deg": v["UACutout_delta"] / DEG,
        "use_cm": bool(co.has_cm),
    }


def vortex_overrides(co) -> dict:
    """``hgm-vortex`` parameters from OpenFAST's coefficients ``co`` (UAMod 5)."""
    v = co.values
    return {
        "cl_alpha": max(v["C_lalpha"], 0.0),
        "alpha0_deg": v["alpha0"] / DEG,
        "cd0": v["Cd0"],
        "cn1": v["Cn1"],
        "cn2": v["Cn2"],
        "alpha_lower_deg": v["alphaLower"] / DEG,
        "alpha_upper_deg": v["alphaUpper"] / DEG,
        "a1": v["A1"],
        "a2": v["A2"],
        "b1": v["b1"],
        "b2": v["b2"],
        "tau_p": v["T_p"],
        "tau_f": v["T_f0"],
        "t_v0": v["T_V0"],
        "t_vl": v["T_VL"],
        "ua_cutout_deg": v["UACutout"] / DEG,
        "ua_cutout_delta_deg": v["UACutout_delta"] / DEG,
        "use_cm": bool(co.has_cm),
    }
