"""Leishman–Beddoes over many sections at once, vectorised across sections (structure of arrays).

The generated batch kernels (:mod:`dynstall.kernels.codegen`) run the model's own readable step
(:func:`dynstall.models.beddoes_leishman.lb_step`) one section at a time: every ``exp``, ``sin`` and branch acts on
one value.  This module is the same model written for SIMD lanes: a block of sections advances one time step
together, with the state of each section in one column of a ``[row, lane]`` work array (flat, rows of
:data:`BLOCK` lanes), so that the loops over lanes have no calls and no branches and LLVM vectorises them (4
sections per AVX2 instruction).  To get there:

* ``exp``, ``log``, ``sin``/``cos`` are the branch-free functions of :mod:`dynstall.kernels.vmath`;
* every ``if`` of the step is computed both ways and selected (``a if c else b`` on values already loaded or
  computed), except two pieces that only some sections need (the exponential ``f`` fit and ``f''^m`` for
  ``m != 2``): they run in their own loops, for the blocks that have such a section;
* a step is three loops over lanes (inputs, attached flow, separated flow) and a scalar one for the table look-up,
  which LLVM cannot vectorise (its loads are at computed indices);
* the static ``f`` table is read without a binary search: a uniform bucket grid (half the smallest knot spacing)
  gives the knot interval directly, then one comparison either way corrects for rounding (the same interval,
  hence the same interpolated value, as :func:`dynstall.numerics.interp`);
* the harmonic motion is generated per lane (:func:`dynstall.kernels.inputs.harmonic_sample`'s formulas), with
  the finite differences of ``numpy.gradient`` whose time-grid coefficients are shared by all lanes.

**This is a second implementation of the model**, line for line the equations of ``lb_step`` (Leishman &
Beddoes 1989; Leishman & Crouse 1989; Doosttalab et al., Appendix 6; the equation numbers are given at each
block below, as in ``lb_step``).  It is kept equal to the readable step by tests (``tests/test_lb_simd.py``):
1e-10 on stall cycles of every option.  It differs from it only by rounding: its ``exp``/``sin``/``log`` are
within an ulp or two of the C library's and its multiply-adds are fused; a one-ulp change of every input moves
the outputs by at most 1.5e-14 (``benchmarks/rounding_sensitivity.py``).

Scope: what :func:`eligible` accepts -- ``beddoes-leishman`` with one polar per section (no Mach family),
``cm_mode = "fit"``, runs over :class:`~dynstall.motion.HarmonicMotion` or :class:`~dynstall.motion.SinusoidalPitch`
(no plunge) sharing one time grid (frequency and steps per cycle); every other option of the model may differ per
section.  :meth:`dynstall.kernels.Sections.run_motions` uses it for those runs and the generated kernel
otherwise (``kernel="auto"``, from :data:`dynstall.kernels.batch.SIMD_MIN_SECTIONS` sections).
"""

from __future__ import annotations

import math

import numpy as np

from ..models.base import SPEED_FLOOR, Y_CC, Y_CD, Y_CL, Y_CM, Y_CN, Y_F
from ..models.beddoes_leishman import (
    CC_LB89,
    CLOCK_LB89,
    FEED_OPENFAST,
    N_STATES,
    S_A34,
    S_ADOT,
    S_AE,
    S_CNP,
    S_CNV,
    S_CPV,
    S_CV,
    S_DA,
    S_DF,
    S_DM3,
    S_DM4,
    S_DMQ,
    S_DP,
    S_DQ,
    S_FP,
    S_FPP,
    S_KQ3,
    S_LESF,
    S_Q,
    S_QDOT,
    S_TAU,
    S_X1,
    S_X2,
    TC_LB89,
    Y_ALPHA_E,
    Y_CMV,
    Y_CN_PRIME,
    Y_CNI,
    Y_CNP,
    Y_CNV,
    Y_F_PRIME,
    Y_TAU,
    LBKernel,
    tc_rate_factors,
)
from ..motion import DEG
from ._jitting import njit_simd, njit_simd_inline, njit_simd_par, prange
from .inputs import (
    MP_CHORD,
    MP_DPSI,
    MP_FD,
    MP_H0,
    MP_M0,
    MP_M1,
    MP_OMEGA,
    MP_PHA,
    MP_PHM,
    MP_SOUND,
    MP_TH0,
    MP_TH1,
    MP_U0,
    MP_UNIFORM,
    MP_XP,
    gradient_coefficients,
)
from .vmath import vexp, vlog, vsincos, xmul

#: Sections advanced together by one thread (the lanes of a block; a multiple of the SIMD width).
BLOCK = 32

# ----------------------------------------------------------------------------- per-section parameter rows
#: Rows of the parameter array ``P [len(P_FIELDS), N]``: the kernel-tuple fields of ``LBKernel`` (one Mach
#: entry), the option switches as numbers, and where the section's ``f`` table and bucket grid start.
P_FIELDS = (
    "chord", "cn_alpha", "alpha0", "cd0", "cm0", "alpha1", "s1", "s2", "alpha2", "s3", "s4", "k0", "k1", "k2",
    "m", "cn1", "cn2", "eta", "df", "tp", "tf", "tv", "tvl", "st_sh", "x_cp_bar", "a1", "a2", "b1", "b2", "a3",
    "a4", "b3", "b4", "a5", "b5", "k_factor", "feed_limit", "f_mode", "vortex", "tc_mode", "secondary",
    "cc_drop", "moment_ref", "f_off", "f_n", "b_off", "b_x0", "b_inv", "b_n",
    # reciprocals and constant factors, so that the loop over lanes multiplies where lb_step divides
    "inv_chord", "inv_tp", "inv_tf", "inv_tv", "inv_tvl", "inv_st", "inv_cna", "inv_s1", "inv_s2", "inv_s3",
    "inv_s4", "kam_c", "inv_kf", "inv_kb3", "inv_kb4",
)  # fmt: skip
(
    P_CHORD, P_CNA, P_A0, P_CD0, P_CM0, P_AL1, P_S1, P_S2, P_AL2, P_S3, P_S4, P_K0, P_K1, P_K2, P_M, P_CN1,
    P_CN2, P_ETA, P_DF, P_TP, P_TF, P_TV, P_TVL, P_ST, P_XCP, P_A1, P_A2, P_B1, P_B2, P_A3, P_A4, P_B3, P_B4,
    P_A5, P_B5, P_KF, P_FEED, P_FMODE, P_VORTEX, P_TC, P_SEC, P_CCDROP, P_MREF, P_FOFF, P_FN, P_BOFF, P_BX0,
    P_BINV, P_BN, P_ICH, P_ITP, P_ITF, P_ITV, P_ITVL, P_IST, P_ICNA, P_IS1, P_IS2, P_IS3, P_IS4, P_KAMC, P_IKF,
    P_IKB3, P_IKB4,
) = range(len(P_FIELDS))  # fmt: skip

#: the leading fields of P_FIELDS taken from the kernel tuple as they are
_N_KP = P_FIELDS.index("f_off")
#: kernel-tuple fields read per section whose other values the lanes do not implement: the values they do
SIMD_VALUES = {"feed_limit": (1.0, 2.0), "moment_ref": (0, 1)}
#: kernel-tuple fields the lanes do not read: the value they implement (a section with another value is refused)
SIMD_FIXED = {
    "cm_mode": 0,
    "clock": CLOCK_LB89,
    "onset": 0,
    "cv_source": 0,
    "cc_mode": CC_LB89,
    "k_ct": 0.0,
    "vortex_cc": 0,
    "nf_mode": 0,
    "kqm_sq": 0,
    "dalpha1": 0.0,
    "vortex_clip": 0,
    "tp_lo": 0.0,
    "tf_lo": 0.0,
}
#: kernel-tuple fields that are either read by :func:`pack` (the f table) or matter only for refused options
SIMD_UNUSED = ("mach_grid", "f_alpha", "f_value", "xcp_f", "xcp_value", "cnfs_value", "fc_value", "cm_value",
               "xcpa_value", "tm_factor", "cn_value", "cc_value")  # fmt: skip
#: kernel-tuple fields of the blend into the static polar far from attached flow, which the lanes do not compute:
#: a section whose motion reaches ``static_from`` (from its zero-lift angle) is refused
SIMD_RANGE = ("static_from", "static_beyond")
# every field of the model's kernel tuple is accounted for, both ways: a new option of lb_step must be added here
_ACCOUNTED = set(P_FIELDS[:_N_KP]) | set(SIMD_FIXED) | set(SIMD_UNUSED) | set(SIMD_RANGE)
assert _ACCOUNTED == set(LBKernel._fields), (
    f"lb_simd does not account for the kernel fields {sorted(set(LBKernel._fields) - _ACCOUNTED)}"
)
assert not set(SIMD_FIXED) & set(P_FIELDS) and FEED_OPENFAST not in SIMD_VALUES["feed_limit"]

# ----------------------------------------------------------------------------- per-lane work rows
# rows 0 .. N_STATES-1: the model state, same slots as lb_step's (S_X1 ...); then the generator window and the
# outputs of the step
_W0 = N_STATES
# generator window: alpha at n-1, n; q at n-2, n-1, n; speed, Mach and analytic alpha_dot at n; q at sample 2;
# then the input row of the step (alpha, alpha_dot, q, q_dot, speed, Mach)
(GA_M1, GA_0, GQ_M2, GQ_M1, GQ_0, GS_0, GM_0, GD_0, GQ_2) = range(_W0, _W0 + 9)
(GU_A, GU_AD, GU_Q, GU_QD, GU_S, GU_M) = range(_W0 + 9, _W0 + 15)
# a new sample (alpha, q, speed, Mach, analytic alpha_dot)
(GN_A, GN_Q, GN_S, GN_M, GN_D) = range(_W0 + 29, _W0 + 34)
# temporaries passed between the parts of a step
(T_ALPHA_E, T_CNC, T_CNI, T_CN_PRIME, T_LESF, T_INC, T_RF, T_RV, T_DS, T_CM_ATT, T_ALPHA_F, T_F_TABLE, T_F_EXP) = range(
    _W0 + 15, _W0 + 28
)
T_CN_REF = _W0 + 28
W_Y = _W0 + 34  # outputs: the 14 columns of lb_step's row, then the input angle
N_Y = 15
N_WORK = W_Y + N_Y


#: the parameter behind each kernel field of SIMD_FIXED and SIMD_VALUES (for the messages)
_PARAMETER_OF = {"cm_mode": "cm_mode", "clock": "vortex_clock", "onset": "onset", "cv_source": "vortex_source",
                 "cc_mode": "chord_force_model", "k_ct": "k_ct", "vortex_cc": "vortex_chord_force",
                 "nf_mode": "normal_force", "kqm_sq": "kqm_form", "dalpha1": "delta_alpha1_deg",
                 "vortex_clip": "vortex_clip", "feed_limit": "vortex_feed", "tp_lo": "tp_low_mach",
                 "tf_lo": "tf_low_mach",
                 "moment_ref": "moment_reference"}  # fmt: skip
assert set(_PARAMETER_OF) == set(SIMD_FIXED) | set(SIMD_VALUES)


def _option(model, field: str) -> str:
    name = _PARAMETER_OF[field]
    return f"{name}={getattr(model.parameters, name)!r}"


def eligible(sections, mp: np.ndarray) -> str:
    """Why the vectorised kernel cannot run these sections on these motions ('' when it can)."""
    from ..models.beddoes_leishman import BeddoesLeishman

    if sections.model_cls is not BeddoesLeishman:
        return f"the vectorised kernel implements beddoes-leishman, not {sections.model_cls.name}"
    for m in sections.models:
        kp = m.kp
        if kp.mach_grid.shape[0] != 1:
            return "a polar family (Mach-scheduled parameters) needs the generated kernel"
        for name, value in SIMD_FIXED.items():
            if getattr(kp, name) != value:
                return f"{_option(m, name)} is not vectorised: it needs the generated kernel"
        for name, values in SIMD_VALUES.items():
            if getattr(kp, name) not in values:
                return f"{_option(m, name)} is not vectorised: it needs the generated kernel"
    if np.any(mp[:, MP_H0] != 0.0):
        return "plunge needs the generated kernel"
    for i, k in enumerate(sections.index):  # the lanes do not blend into the static polar far from attached flow
        kp = sections.models[k].kp
        reach = (abs(mp[i, MP_TH0]) + abs(mp[i, MP_TH1])) * DEG + abs(float(kp.alpha0[0]))
        if reach >= kp.static_from:
            return (
                f"section {i} reaches {reach / DEG:.4g} deg from the zero-lift angle, where the loads blend into the "
                "static polar (static_from_deg): it needs the generated kernel"
            )
    for col, what in ((MP_DPSI, "steps per cycle"), (MP_OMEGA, "frequency"), (MP_FD, "motion type")):
        if np.any(mp[:, col] != mp[0, col]):
            return f"the vectorised kernel needs one {what} for all sections"
    return ""


def _bucket_grid(xs: np.ndarray) -> tuple[np.ndarray, float, float]:
    """Bucket grid of the knots ``xs``: ``(start index per bucket, x0, 1/h)``, ``h`` half the smallest spacing.

    Bucket ``k`` covers ``[x0 + k h, x0 + (k + 1) h)`` and holds at most one knot; its entry is the largest knot
    index ``i <= n - 2`` with ``xs[i] <= x0 + k h``.
    """
    h = 0.5 * float(np.min(np.diff(xs)))
    nb = int(math.ceil((xs[-1] - xs[0]) / h)) + 1
    if nb > 2_000_000:
        from ..errors import PolarError

        raise PolarError(f"the f table's knots are too unevenly spaced for the bucket grid ({nb} buckets)")
    edges = xs[0] + h * np.arange(nb)
    idx = np.clip(np.searchsorted(xs, edges, side="right") - 1, 0, xs.size - 2)
    return idx.astype(np.int64), float(xs[0]), 1.0 / h


def pack(sections) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(P [n_fields, N], f knots, f values, bucket starts)`` for the sections (one column per section)."""
    cols = []
    fx, fy, bk = [], [], []
    f_at, b_at = 0, 0
    for m in sections.models:
        kp = m.kp
        row = {}
        for name in P_FIELDS[:_N_KP]:
            v = getattr(kp, name)
            row[name] = float(v[0]) if isinstance(v, np.ndarray) else float(v)
        xs = np.asarray(kp.f_alpha, dtype=float)
        ys = np.asarray(kp.f_value[0], dtype=float)
        idx, x0, inv = _bucket_grid(xs)
        row.update(f_off=f_at, f_n=xs.size, b_off=b_at, b_x0=x0, b_inv=inv, b_n=idx.size)
        for name in ("tp", "tf", "tv", "tvl", "st_sh", "s1", "s2", "s3", "s4", "k_factor"):
            key = {"st_sh": "inv_st", "k_factor": "inv_kf"}.get(name, "inv_" + name)
            row[key] = 1.0 / row[name]
        row["inv_cna"] = 1.0 / row["cn_alpha"]
        row["kam_c"] = (row["a3"] * row["b4"] + row["a4"] * row["b3"]) / (row["b3"] * row["b4"])  # K_alphaM (1 - M)
        with np.errstate(divide="ignore"):  # K_alphaM = 0 (A3 b4 + A4 b3 = 0): those decays are 1e30, as in lb_step
            row["inv_kb3"] = float(np.float64(1.0) / (row["kam_c"] * row["b3"]))
            row["inv_kb4"] = float(np.float64(1.0) / (row["kam_c"] * row["b4"]))
        row["inv_chord"] = 0.0  # the section's own chord, set below (sections of one model may differ in chord)
        fx.append(xs)
        fy.append(ys)
        bk.append(idx)
        f_at += xs.size
        b_at += idx.size
        cols.append([row[name] for name in P_FIELDS])
    table = np.array(cols, dtype=float).T  # [field, distinct model]
    p = np.ascontiguousarray(table[:, sections.index])
    p[P_CHORD] = sections.chord
    p[P_ICH] = 1.0 / sections.chord
    return p, np.concatenate(fx), np.concatenate(fy), np.concatenate(bk)


# ----------------------------------------------------------------------------- lane helpers
@njit_simd_inline
def _deficiency(d_prev, dx, decay):
    """The recursive deficiency of :func:`dynstall.numerics.deficiency`: ``(D e^{-r/2} + dx) e^{-r/2}``."""
    half = vexp(-0.5 * decay)
    return (d_prev * half + dx) * half


@njit_simd_inline
def _rate_decay(half_ds_over_m, inv_k, k_mach):
    """``dt / T = half_ds / (K M)`` of the impulsive lags, as :func:`dynstall.attached.decay_ratio` (a large value
    for a vanishing constant ``K M``), from ``half_ds / M`` and ``1 / K``."""
    r = half_ds_over_m * inv_k
    return r if k_mach > 1e-300 else 1e30


@njit_simd_inline
def _wrap(x):
    """:func:`dynstall.numerics.wrap_pi` without the modulo (``x - 2 pi floor((x + pi) / 2 pi)`` out of range)."""
    two_pi = 2.0 * math.pi
    w = (x + math.pi) - two_pi * np.floor((x + math.pi) / two_pi) - math.pi
    return x if (x >= -math.pi) & (x < math.pi) else w


@njit_simd_inline
def _f_exponential(x_abs, a_break, inv_lo, inv_hi):
    """LC89 Eq. (21) on one side of alpha0 (``x_abs``: distance from alpha0, ``a_break``: alpha1 - alpha0;
    ``inv_*``: the reciprocals of its constants)."""
    below = x_abs <= a_break
    e = vexp((x_abs - a_break) * (inv_lo if below else -inv_hi))
    return (1.0 - 0.3 * e) if below else (0.04 + 0.66 * e)


@njit_simd_inline
def _sample(psi, w, fd, c, th0, th1, pha, m0, m1, phm, sound, xp, u0, z):
    """Harmonic motion sample at phase ``psi``: the formulas of :func:`dynstall.kernels.inputs.harmonic_sample`
    without plunge (scalars: chord and the ``MP_*`` entries of the section).  Returns ``(alpha, q, speed, mach,
    analytic alpha_dot)``."""
    s, co = vsincos(psi + pha)
    theta = xmul(th0 + xmul(th1, s, z), DEG, z)  # xmul: products that feed a sum round as in the reference
    theta_dot = xmul(th1 * DEG * w, co, z)
    sm, _cm = vsincos(psi + phm)
    mach_fd = m0 + xmul(m1, sm, z)
    mach = mach_fd if fd else m0
    speed = (mach_fd * sound) if fd else u0
    arm = 0.25 - xp
    alpha = theta + theta_dot * c * arm / (speed if speed > 1e-12 else 1e-12)
    theta_ddot = -th1 * DEG * w * w * s
    q = theta_dot * c / (speed if speed > SPEED_FLOOR else SPEED_FLOOR)
    return alpha, q, speed, mach, theta_dot + theta_ddot * c * arm / speed


# ----------------------------------------------------------------------------- the motion generator
# Products that feed a sum go through xmul (never fused into a multiply-add): at a turning point of the motion the
# finite-difference rate is zero exactly in the generated kernel (equal samples either side), and the model's
# time constants switch on its sign; a fused three-point formula rounds differently and can give -1e-17 instead,
# which moves f'' by 1e-3 for a while.  So the samples and differences below round as in kernels/inputs.py.
@njit_simd_inline
def sample_rows(mp, W, psi, w, fd, zero):
    """The harmonic motion at phase ``psi`` for every lane, into the new-sample rows of ``W`` (see ``_sample``)."""
    for j in range(BLOCK):
        a, q, s, m, d = _sample(
            psi,
            w,
            fd,
            mp[MP_CHORD * BLOCK + j],
            mp[MP_TH0 * BLOCK + j],
            mp[MP_TH1 * BLOCK + j],
            mp[MP_PHA * BLOCK + j],
            mp[MP_M0 * BLOCK + j],
            mp[MP_M1 * BLOCK + j],
            mp[MP_PHM * BLOCK + j],
            mp[MP_SOUND * BLOCK + j],
            mp[MP_XP * BLOCK + j],
            mp[MP_U0 * BLOCK + j],
            zero,
        )
        W[GN_A * BLOCK + j] = a
        W[GN_Q * BLOCK + j] = q
        W[GN_S * BLOCK + j] = s
        W[GN_M * BLOCK + j] = m
        W[GN_D * BLOCK + j] = d


@njit_simd_inline
def generate_start(mp, W, dpsi, w, fd, zero):
    """Sample 0 into the window of every lane, and q of sample 2 (for the second-order start of q_dot)."""
    sample_rows(mp, W, 2 * dpsi, w, fd, zero)
    for j in range(BLOCK):
        W[GQ_2 * BLOCK + j] = W[GN_Q * BLOCK + j]
    sample_rows(mp, W, 0 * dpsi, w, fd, zero)
    for j in range(BLOCK):
        W[GA_M1 * BLOCK + j] = 0.0
        W[GQ_M2 * BLOCK + j] = 0.0
        W[GQ_M1 * BLOCK + j] = 0.0
        W[GA_0 * BLOCK + j] = W[GN_A * BLOCK + j]
        W[GQ_0 * BLOCK + j] = W[GN_Q * BLOCK + j]
        W[GS_0 * BLOCK + j] = W[GN_S * BLOCK + j]
        W[GM_0 * BLOCK + j] = W[GN_M * BLOCK + j]
        W[GD_0 * BLOCK + j] = W[GN_D * BLOCK + j]


@njit_simd_inline
def generate(mp, W, n, n_samples, dpsi, w, fd, dx, t_m2, t_m1, t_0, t_p1, t_2, zero):
    """The input row of sample ``n`` for every lane (the input rows of ``W``); the window moves on by one sample.

    As :func:`dynstall.kernels.inputs.harmonic_row`: ``alpha_dot`` by ``numpy.gradient`` of alpha (edge order 1;
    analytic for ``SinusoidalPitch``), ``q_dot`` by ``numpy.gradient`` of q (edge order 2).
    """
    # the same coefficients, and below the same operations, as kernels/inputs.py (_gradient)
    ca0, ca1, ca2, aden = gradient_coefficients(n, n_samples, 1, dx, t_m2, t_m1, t_0, t_p1, t_2)
    cq0, cq1, cq2, qden = gradient_coefficients(n, n_samples, 2, dx, t_m2, t_m1, t_0, t_p1, t_2)
    case = 0.0 if n == 0 else (2.0 if n == n_samples - 1 else 1.0)  # first sample, last, interior
    sample_rows(mp, W, (n + 1) * dpsi, w, fd, zero)  # sample n + 1
    for j in range(BLOCK):
        ap1 = W[GN_A * BLOCK + j]
        qp1 = W[GN_Q * BLOCK + j]
        sp1 = W[GN_S * BLOCK + j]
        mp1 = W[GN_M * BLOCK + j]
        dp1 = W[GN_D * BLOCK + j]
        am1 = W[GA_M1 * BLOCK + j]
        a_n = W[GA_0 * BLOCK + j]
        hi = a_n if case == 2.0 else ap1
        lo_ = a_n if case == 0.0 else am1
        adot_diff = (hi - lo_) / aden
        adot_3 = xmul(ca0, am1, zero) + xmul(ca1, a_n, zero) + xmul(ca2, ap1, zero)
        adot_fd = adot_diff if aden != 0.0 else adot_3
        qm2 = W[GQ_M2 * BLOCK + j]
        qm1 = W[GQ_M1 * BLOCK + j]
        q = W[GQ_0 * BLOCK + j]
        va = q if case == 0.0 else (qm2 if case == 2.0 else qm1)
        vb = qp1 if case == 0.0 else (qm1 if case == 2.0 else q)
        vc = W[GQ_2 * BLOCK + j] if case == 0.0 else (q if case == 2.0 else qp1)
        qdot_3 = xmul(cq0, va, zero) + xmul(cq1, vb, zero) + xmul(cq2, vc, zero)
        qdot_diff = (qp1 - qm1) / qden
        W[GU_A * BLOCK + j] = a_n
        adot_an = W[GD_0 * BLOCK + j]
        W[GU_AD * BLOCK + j] = adot_fd if fd else adot_an
        W[GU_Q * BLOCK + j] = q
        W[GU_QD * BLOCK + j] = qdot_diff if qden != 0.0 else qdot_3
        W[GU_S * BLOCK + j] = W[GS_0 * BLOCK + j]
        W[GU_M * BLOCK + j] = W[GM_0 * BLOCK + j]
        W[GA_M1 * BLOCK + j] = a_n
        W[GA_0 * BLOCK + j] = ap1
        W[GQ_M2 * BLOCK + j] = qm1
        W[GQ_M1 * BLOCK + j] = q
        W[GQ_0 * BLOCK + j] = qp1
        W[GS_0 * BLOCK + j] = sp1
        W[GM_0 * BLOCK + j] = mp1
        W[GD_0 * BLOCK + j] = dp1


# ----------------------------------------------------------------------------- the lane step
@njit_simd_inline
def lanes_attached(Pb, W, first, dt):
    """First part of one Leishman-Beddoes step for every lane of the block, on the input rows made by
    :func:`generate`: the equations of ``lb_step`` in the same order, up to the angle ``alpha_f`` at which the
    static ``f`` is read.  Writes its part of the new state and the temporaries for the rest of the step."""
    for j in range(BLOCK):
        alpha = W[GU_A * BLOCK + j]
        adot = W[GU_AD * BLOCK + j]
        q = W[GU_Q * BLOCK + j]
        qdot = W[GU_QD * BLOCK + j]
        speed = W[GU_S * BLOCK + j]
        speed = speed if speed > SPEED_FLOOR else SPEED_FLOOR
        mach = W[GU_M * BLOCK + j]

        chord = Pb[P_CHORD * BLOCK + j]
        c_over_v = chord / speed
        ds = 2.0 * dt * speed * Pb[P_ICH * BLOCK + j]  # semichords travelled, ds = 2 V dt / c
        beta2 = 1.0 - mach * mach
        cn_alpha = Pb[P_CNA * BLOCK + j]
        alpha0 = Pb[P_A0 * BLOCK + j]
        cn1 = Pb[P_CN1 * BLOCK + j]
        cn2 = Pb[P_CN2 * BLOCK + j]
        a1 = Pb[P_A1 * BLOCK + j]
        a2 = Pb[P_A2 * BLOCK + j]
        b1 = Pb[P_B1 * BLOCK + j]
        b2 = Pb[P_B2 * BLOCK + j]
        a3 = Pb[P_A3 * BLOCK + j]
        a4 = Pb[P_A4 * BLOCK + j]
        b3 = Pb[P_B3 * BLOCK + j]
        b4 = Pb[P_B4 * BLOCK + j]
        a5 = Pb[P_A5 * BLOCK + j]
        b5 = Pb[P_B5 * BLOCK + j]

        # --- attached flow, circulatory: App. 6 Eqs. (4)-(9); LC89 Eq. (9)
        a34 = alpha + 0.5 * q
        da34 = 0.0 if first else _wrap(a34 - W[S_A34 * BLOCK + j])
        x1 = _deficiency(W[S_X1 * BLOCK + j], a1 * da34, b1 * beta2 * ds)
        x2 = _deficiency(W[S_X2 * BLOCK + j], a2 * da34, b2 * beta2 * ds)
        alpha_e = a34 - x1 - x2
        cnc = cn_alpha * (alpha_e - alpha0)

        # --- impulsive normal force: App. 6 Eqs. (10)-(11); attached.k_alpha, k_q
        beta = math.sqrt(1.0 - mach * mach)
        ab = a1 * b1 + a2 * b2
        kf = Pb[P_KF * BLOCK + j]
        ikf = Pb[P_IKF * BLOCK + j]
        den_a = (1.0 - mach) + math.pi * beta * mach * mach * ab
        den_q = (1.0 - mach) + 2.0 * math.pi * beta * mach * mach * ab
        ka = kf / den_a
        kq = kf / den_q
        dadot = 0.0 if first else adot - W[S_ADOT * BLOCK + j]
        dqdot = 0.0 if first else qdot - W[S_QDOT * BLOCK + j]
        half_ds = 0.5 * ds
        hm = half_ds / (mach if mach > 0.0 else 1.0)  # half_ds / M (M = 0: the decays below are 1e30)
        da = _deficiency(W[S_DA * BLOCK + j], dadot, _rate_decay(hm, den_a * ikf, ka * mach))
        dq_ = _deficiency(W[S_DQ * BLOCK + j], dqdot, _rate_decay(hm, den_q * ikf, kq * mach))
        cni_a = 4.0 * ka * c_over_v * (adot - da)  # (lb_step)
        cni_q = kq * c_over_v * (qdot - dq_)  # D&H Eqn 1.19a with a plus sign (piston theory)
        cni = cni_a + cni_q
        cnp = cnc + cni  # (lb_step)

        # --- attached pitching moment: App. 6 Eqs. (13)-(22); attached.k_alpha_m, k_q_m
        kam_c = Pb[P_KAMC * BLOCK + j]
        kam = kam_c / (1.0 - mach)
        den_qm = 15.0 * (1.0 - mach) + 3.0 * math.pi * beta * mach * mach * a5 * b5
        kqm = 7.0 / den_qm
        ib3 = (1.0 - mach) * Pb[P_IKB3 * BLOCK + j]  # 1 / (b3 K_alphaM)
        ib4 = (1.0 - mach) * Pb[P_IKB4 * BLOCK + j]
        dm3 = _deficiency(W[S_DM3 * BLOCK + j], dadot, _rate_decay(hm, ib3, b3 * kam * mach))
        dm4 = _deficiency(W[S_DM4 * BLOCK + j], dadot, _rate_decay(hm, ib4, b4 * kam * mach))
        cmi_a = -c_over_v * kam * (a3 * b3 * (adot - dm3) + a4 * b4 * (adot - dm4))  # App. 6 Eq. (16)
        dmq = _deficiency(W[S_DMQ * BLOCK + j], dqdot, _rate_decay(hm, den_qm * (1.0 / 7.0), kqm * mach))
        cmi_q = -(7.0 / 12.0) * kqm * c_over_v * (qdot - dmq)  # App. 6 Eq. (20)
        dq = 0.0 if first else q - W[S_Q * BLOCK + j]
        kq3 = _deficiency(W[S_KQ3 * BLOCK + j], a5 * dq, b5 * beta2 * ds)
        cmc_q = -(cn_alpha / 16.0) * (q - kq3)  # App. 6 Eqs. (13)-(14)

        # --- leading-edge pressure lag: LC89 Eqs. (17)-(18); time-constant factors (tc_rate_factors)
        dcnp = 0.0 if first else cnp - W[S_CNP * BLOCK + j]
        lesf_prev = W[S_LESF * BLOCK + j] > 0.5
        kafactor = adot * (alpha - alpha0)
        increasing = kafactor >= 0.0
        away = kafactor > 0.0
        tvl = Pb[P_TVL * BLOCK + j]
        tc = Pb[P_TC * BLOCK + j]
        fp_prev = W[S_FP * BLOCK + j]
        fpp_prev = W[S_FPP * BLOCK + j]
        tesf = fp_prev < fpp_prev
        q_toward = W[S_QDOT * BLOCK + j] * (W[S_A34 * BLOCK + j] - alpha0) < 0.0
        rf, rv = tc_rate_factors(tc, tvl, W[S_TAU * BLOCK + j], lesf_prev, increasing, away, tesf, fpp_prev, q_toward)
        rf = 1.0 if first else rf
        rv = 1.0 if first else rv
        dp = _deficiency(W[S_DP * BLOCK + j], dcnp, ds * Pb[P_ITP * BLOCK + j])
        cn_prime = cnp - dp
        lesf = (Pb[P_VORTEX * BLOCK + j] == 1.0) & ((cn_prime > cn1) | (cn_prime < cn2))

        # --- trailing-edge separation: LC89 Eqs. (21), (24)-(25); App. 6 Eqs. (26)-(29)
        alpha_f = cn_prime * Pb[P_ICNA * BLOCK + j] + alpha0

        W[T_ALPHA_E * BLOCK + j] = alpha_e
        W[T_CNC * BLOCK + j] = cnc
        W[T_CNI * BLOCK + j] = cni
        W[T_CN_PRIME * BLOCK + j] = cn_prime
        W[T_LESF * BLOCK + j] = 1.0 if lesf else 0.0
        W[T_INC * BLOCK + j] = 1.0 if increasing else 0.0
        W[T_RF * BLOCK + j] = rf
        W[T_RV * BLOCK + j] = rv
        W[T_DS * BLOCK + j] = ds
        W[T_CM_ATT * BLOCK + j] = cmc_q + cmi_a + cmi_q
        W[T_ALPHA_F * BLOCK + j] = alpha_f
        W[S_X1 * BLOCK + j] = x1
        W[S_X2 * BLOCK + j] = x2
        W[S_DA * BLOCK + j] = da
        W[S_DQ * BLOCK + j] = dq_
        W[S_DM3 * BLOCK + j] = dm3
        W[S_DM4 * BLOCK + j] = dm4
        W[S_DMQ * BLOCK + j] = dmq
        W[S_KQ3 * BLOCK + j] = kq3
        W[S_DP * BLOCK + j] = dp
        W[S_A34 * BLOCK + j] = a34
        W[S_ADOT * BLOCK + j] = adot
        W[S_Q * BLOCK + j] = q
        W[S_QDOT * BLOCK + j] = qdot
        W[S_CNP * BLOCK + j] = cnp
        W[(W_Y + Y_CNP) * BLOCK + j] = cnp


@njit_simd_inline
def lookup(Pb, fx, fy, bk, W):
    """The static ``f`` table at ``alpha_f`` for every lane (its own loop: a look-up at a computed index keeps LLVM
    from vectorising the loop it is in, so the other two parts stay vectorised)."""
    for j in range(BLOCK):
        alpha_f = W[T_ALPHA_F * BLOCK + j]
        # static f from the table: the interval of numerics.interp found on the bucket grid, end values held
        off = int(Pb[P_FOFF * BLOCK + j])
        n_f = int(Pb[P_FN * BLOCK + j])
        x0 = Pb[P_BX0 * BLOCK + j]
        kb = int((alpha_f - x0) * Pb[P_BINV * BLOCK + j]) if alpha_f > x0 else 0
        nb_last = int(Pb[P_BN * BLOCK + j]) - 1
        kb = kb if kb < nb_last else nb_last
        k_lo = bk[int(Pb[P_BOFF * BLOCK + j]) + kb]
        k_lo = k_lo - 1 if (fx[off + k_lo] > alpha_f) & (k_lo > 0) else k_lo
        k_lo = k_lo + 1 if (fx[off + k_lo + 1] <= alpha_f) & (k_lo < n_f - 2) else k_lo
        xa_ = fx[off + k_lo]
        ya_ = fy[off + k_lo]
        t_f = (alpha_f - xa_) / (fx[off + k_lo + 1] - xa_)
        f_tab = ya_ + t_f * (fy[off + k_lo + 1] - ya_)
        f_first = fy[off]
        f_last = fy[off + n_f - 1]
        f_tab = f_first if alpha_f <= fx[off] else f_tab
        f_tab = f_last if alpha_f >= fx[off + n_f - 1] else f_tab
        W[T_F_TABLE * BLOCK + j] = f_tab


@njit_simd_inline
def f_exponential_rows(Pb, W):
    """The exponential fit of the static ``f`` (LC89 Eq. 21, ``f_mode = "exponential"``) at ``alpha_f`` for every
    lane; run only for blocks with such a section (two ``exp`` that the table sections need not pay)."""
    for j in range(BLOCK):
        alpha0 = Pb[P_A0 * BLOCK + j]
        xa = W[T_ALPHA_F * BLOCK + j] - alpha0
        f_pos = _f_exponential(xa, Pb[P_AL1 * BLOCK + j] - alpha0, Pb[P_IS1 * BLOCK + j], Pb[P_IS2 * BLOCK + j])
        f_neg = _f_exponential(-xa, alpha0 - Pb[P_AL2 * BLOCK + j], Pb[P_IS3 * BLOCK + j], Pb[P_IS4 * BLOCK + j])
        W[T_F_EXP * BLOCK + j] = f_pos if xa >= 0.0 else f_neg


@njit_simd_inline
def moment_pow_rows(Pb, W):
    """The pitching moment again with ``f''^m`` for the lanes whose ``m`` is not 2 (LC89 Eq. 22; ``lanes_separated``
    uses ``f''^2``); run only for blocks with such a section."""
    for j in range(BLOCK):
        m = Pb[P_M * BLOCK + j]
        fpp = W[(W_Y + Y_F) * BLOCK + j]
        fm = vexp(m * vlog(fpp))  # f''^m
        s_m, _c = vsincos(math.pi * fm)
        xcp = Pb[P_K0 * BLOCK + j] + Pb[P_K1 * BLOCK + j] * (1.0 - fpp) + Pb[P_K2 * BLOCK + j] * s_m
        cmf = xcp * W[T_CN_REF * BLOCK + j] + Pb[P_CM0 * BLOCK + j]
        cm = cmf + W[(W_Y + Y_CMV) * BLOCK + j] + W[T_CM_ATT * BLOCK + j]
        cm_2 = W[(W_Y + Y_CM) * BLOCK + j]
        W[(W_Y + Y_CM) * BLOCK + j] = cm if m != 2.0 else cm_2


@njit_simd_inline
def lanes_separated(Pb, W, first):
    """Second part of the step for every lane of the block: separation point, vortex, chord force, moment and the
    outputs (``lb_step`` from Eq. 1.9 on)."""
    for j in range(BLOCK):
        alpha = W[GU_A * BLOCK + j]
        alpha0 = Pb[P_A0 * BLOCK + j]
        cn_alpha = Pb[P_CNA * BLOCK + j]
        cn1 = Pb[P_CN1 * BLOCK + j]
        cn2 = Pb[P_CN2 * BLOCK + j]
        tvl = Pb[P_TVL * BLOCK + j]
        tc = Pb[P_TC * BLOCK + j]
        alpha_e = W[T_ALPHA_E * BLOCK + j]
        cnc = W[T_CNC * BLOCK + j]
        cni = W[T_CNI * BLOCK + j]
        cn_prime = W[T_CN_PRIME * BLOCK + j]
        lesf = W[T_LESF * BLOCK + j] > 0.5
        increasing = W[T_INC * BLOCK + j] > 0.5
        rf = W[T_RF * BLOCK + j]  # multipliers of dt/T_f and dt/T_v
        rv = W[T_RV * BLOCK + j]
        ds = W[T_DS * BLOCK + j]
        f_tab = W[T_F_TABLE * BLOCK + j]
        fp_prev = W[S_FP * BLOCK + j]
        f_exp = W[T_F_EXP * BLOCK + j]  # loaded before the select: a load inside it stops the vectoriser
        fp = f_tab if Pb[P_FMODE * BLOCK + j] == 0.0 else f_exp
        dfp = 0.0 if first else fp - fp_prev
        dff = _deficiency(W[S_DF * BLOCK + j], dfp, ds * Pb[P_ITF * BLOCK + j] * rf)
        fpp = fp - dff
        fpp = 0.0 if fpp < 0.0 else (1.0 if fpp > 1.0 else fpp)  # numerics.clip
        sqf = math.sqrt(fpp)
        kn = 0.25 * (1.0 + sqf) * (1.0 + sqf)
        cnf = cn_alpha * kn * (alpha_e - alpha0) + cni  # (lb_step)

        # --- vortex clock (semichords), secondary shedding (D&H Eqn 1.54)
        tau_prev = W[S_TAU * BLOCK + j]
        tau_lesf = tau_prev + ds
        shed = (Pb[P_SEC * BLOCK + j] == 1.0) & (tau_lesf >= tvl + 2.0 * (1.0 - fpp) * Pb[P_IST * BLOCK + j])
        tau_lesf = 0.0 if shed else tau_lesf
        tau_conv = (tau_prev + ds) if ((tau_prev > 0.0) & (tau_prev <= tvl)) else 0.0
        tau = tau_lesf if lesf else tau_conv
        tau = 0.0 if first else tau

        # --- vortex lift: LC89 Eq. (32); App. 6 Eqs. (34)-(35)
        cv = cnc * (1.0 - kn)
        dcv = 0.0 if first else cv - W[S_CV * BLOCK + j]
        feeding = (tau > 0.0) & (tau <= Pb[P_FEED * BLOCK + j] * tvl)
        feeding = (feeding & increasing) if tc == TC_LB89 else feeding
        r_v = ds * Pb[P_ITV * BLOCK + j] * rv
        h_v = vexp(-0.5 * r_v)
        cnv_prev = W[S_CNV * BLOCK + j]
        cnv = ((cnv_prev * h_v + dcv) * h_v) if feeding else (cnv_prev * h_v * h_v)  # e^{-r} = (e^{-r/2})^2

        # --- vortex centre of pressure and moment: App. 6 Eq. (39)
        ratio = tau * Pb[P_ITVL * BLOCK + j]
        _s, cos_v = vsincos(math.pi * (ratio if ratio < 1.0 else 1.0))
        cpv_prev = W[S_CPV * BLOCK + j]
        cpv = (Pb[P_XCP * BLOCK + j] * (1.0 - cos_v)) if tau > 0.0 else cpv_prev
        cmv = -cpv * cnv

        # --- chord force: App. 6 Eqs. (12), (31), post-stall drop f''^phi
        ae_t = -1.047 if alpha_e < -1.047 else (1.047 if alpha_e > 1.047 else alpha_e)
        s_e, c_e = vsincos(ae_t)
        ccp = cn_alpha * (alpha_e - alpha0) * (s_e / c_e)
        cc = Pb[P_ETA * BLOCK + j] * ccp * sqf
        df_ = Pb[P_DF * BLOCK + j]
        phi = (df_ * (cn_prime - cn1)) if cn_prime > cn1 else ((df_ * (cn2 - cn_prime)) if cn_prime < cn2 else 0.0)
        log_f = vlog(fpp)
        drop = vexp(phi * log_f)  # f''^phi
        cc = (cc * drop) if ((Pb[P_CCDROP * BLOCK + j] == 1.0) & (phi > 0.0)) else cc

        # --- pitching moment: LC89 Eqs. (22), (28); App. 6 Eqs. (32)-(33), (44)
        cn_ref = (cn_alpha * kn * (alpha_e - alpha0)) if Pb[P_MREF * BLOCK + j] == 0.0 else cnc
        fm = fpp * fpp  # f''^m for m = 2; moment_pow_rows redoes the moment of the lanes with another m
        s_m, _c = vsincos(math.pi * fm)
        xcp = Pb[P_K0 * BLOCK + j] + Pb[P_K1 * BLOCK + j] * (1.0 - fpp) + Pb[P_K2 * BLOCK + j] * s_m
        cmf = xcp * cn_ref + Pb[P_CM0 * BLOCK + j]
        cm = cmf + cmv + W[T_CM_ATT * BLOCK + j]

        # --- totals: App. 6 Eqs. (40)-(43)
        cn = cnf + cnv
        sa, ca = vsincos(alpha)
        W[(W_Y + Y_CN) * BLOCK + j] = cn
        W[(W_Y + Y_CC) * BLOCK + j] = cc
        W[(W_Y + Y_CL) * BLOCK + j] = cn * ca + cc * sa
        W[(W_Y + Y_CD) * BLOCK + j] = cn * sa - cc * ca + Pb[P_CD0 * BLOCK + j]
        W[(W_Y + Y_CM) * BLOCK + j] = cm
        W[T_CN_REF * BLOCK + j] = cn_ref
        W[(W_Y + Y_F) * BLOCK + j] = fpp
        W[(W_Y + Y_ALPHA_E) * BLOCK + j] = alpha_e
        W[(W_Y + Y_CN_PRIME) * BLOCK + j] = cn_prime
        W[(W_Y + Y_F_PRIME) * BLOCK + j] = fp
        W[(W_Y + Y_CNV) * BLOCK + j] = cnv
        W[(W_Y + Y_CMV) * BLOCK + j] = cmv
        W[(W_Y + Y_TAU) * BLOCK + j] = tau
        W[(W_Y + Y_CNI) * BLOCK + j] = cni
        W[(W_Y + 14) * BLOCK + j] = alpha

        W[S_DF * BLOCK + j] = dff
        W[S_TAU * BLOCK + j] = tau
        W[S_CNV * BLOCK + j] = cnv
        W[S_CPV * BLOCK + j] = cpv
        W[S_FP * BLOCK + j] = fp
        W[S_CV * BLOCK + j] = cv
        W[S_FPP * BLOCK + j] = fpp
        W[S_AE * BLOCK + j] = alpha_e
        W[S_LESF * BLOCK + j] = 1.0 if lesf else 0.0


# ----------------------------------------------------------------------------- the block and the batch
@njit_simd
def run_block(P, mp, fx, fy, bk, lo, hi, n_samples, dpsi, w, fd, dx, cols, start, every, x_out, out, zero):
    """Sections ``lo`` to ``hi - 1`` over all samples, as one block of lanes (see the module docstring)."""
    nb = hi - lo
    # The block's own arrays have rows of BLOCK lanes and the loops over lanes always run BLOCK times (lanes past
    # the last section repeat the block's first section and are not kept): with the row length and the trip count
    # known at compile time LLVM sees that rows do not overlap, and vectorises the loops without run-time checks.
    W = np.zeros(N_WORK * BLOCK)  # row k of lane j at k * BLOCK + j (a flat index LLVM can analyse)
    pb = np.zeros(P.shape[0] * BLOCK)
    mpb = np.zeros(mp.shape[0] * BLOCK)
    for j in range(BLOCK):
        src = lo + j if j < nb else lo
        for r in range(P.shape[0]):
            pb[r * BLOCK + j] = P[r, src]
        for r in range(mp.shape[0]):
            mpb[r * BLOCK + j] = mp[r, src]
    any_f_exp = False  # work that only some sections need runs in its own loop, for the blocks that have them
    any_m_pow = False
    for j in range(BLOCK):
        any_f_exp = any_f_exp or pb[P_FMODE * BLOCK + j] != 0.0
        any_m_pow = any_m_pow or pb[P_M * BLOCK + j] != 2.0
    generate_start(mpb, W, dpsi, w, fd, zero)
    t_2 = (2 * dpsi) / w
    t_m2 = 0.0
    t_m1 = 0.0
    countdown = start  # samples to go until the next kept one
    k = 0
    for n in range(n_samples):
        t_0 = (n * dpsi) / w  # the time of sample n as harmonic_sample computes it (psi / omega)
        t_p1 = ((n + 1) * dpsi) / w
        generate(mpb, W, n, n_samples, dpsi, w, fd, dx, t_m2, t_m1, t_0, t_p1, t_2, zero)
        dt = 0.0 if n == 0 else t_0 - t_m1
        first = n == 0
        lanes_attached(pb, W, first, dt)
        lookup(pb, fx, fy, bk, W)
        if any_f_exp:
            f_exponential_rows(pb, W)
        lanes_separated(pb, W, first)
        if any_m_pow:
            moment_pow_rows(pb, W)
        if countdown == 0:
            for c in range(cols.shape[0]):
                row = W_Y + 14 if cols[c] < 0 else W_Y + cols[c]
                for j in range(nb):
                    out[c, lo + j, k] = W[row * BLOCK + j]
            k += 1
            countdown = every
        countdown -= 1
        t_m2 = t_m1
        t_m1 = t_0
    for j in range(nb):
        for s_ in range(N_STATES):
            x_out[lo + j, s_] = W[s_ * BLOCK + j]


@njit_simd_par
def run(P, mp, fx, fy, bk, n_samples, dpsi, w, fd, dx, cols, start, every, size, x_out, out, zero):
    """All sections, in blocks of ``size`` (= :data:`BLOCK`) sections spread over numba's threads."""
    n = P.shape[1]
    n_blocks = (n + size - 1) // size
    for b in prange(n_blocks):
        lo = b * size
        hi = min(lo + size, n)
        run_block(P, mp, fx, fy, bk, lo, hi, n_samples, dpsi, w, fd, dx, cols, start, every, x_out, out, zero)


def run_motions(sections, mp: np.ndarray, n_samples: int, cols, start: int, every: int, out, x_out):
    """Run the vectorised kernel for :meth:`dynstall.kernels.Sections.run_motions` (inputs already checked)."""
    if sections._simd_pack is None:
        sections._simd_pack = pack(sections)
    p, fx, fy, bk = sections._simd_pack
    mpt = np.ascontiguousarray(mp.T)
    dpsi = float(mp[0, MP_DPSI])
    w = float(mp[0, MP_OMEGA])
    dx = dpsi / w if mp[0, MP_UNIFORM] != 0.0 else 0.0
    run(
        p, mpt, fx, fy, bk, int(n_samples), dpsi, w, bool(mp[0, MP_FD] != 0.0), dx, np.asarray(cols, dtype=np.int64),
        int(start), int(every), BLOCK, x_out, out, 0,
    )  # fmt: skip
