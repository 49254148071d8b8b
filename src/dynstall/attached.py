"""Classical attached-flow theory: compressible indicial constants, Theodorsen, Wagner, Sears.

Compressible indicial functions after Leishman (1988) and Leishman & Beddoes (1989) (the equations are on the
Leishman–Beddoes theory page of the documentation, ``docs/theory/beddoes_leishman.md``):

* circulatory ``phi_C(s) = 1 - A1 exp(-b1 beta^2 s) - A2 exp(-b2 beta^2 s)``,
* non-circulatory time constants ``T_alpha = K_alpha T_I``, ``T_q = K_q T_I`` with ``T_I = c/a``,
* pitching-moment constants ``K_alphaM``, ``K_qM`` (Leishman 1988).

The scalar functions are numba-compiled (see :mod:`dynstall.numerics`) so the models call them
every step.  :func:`indicial_attached` is the one discrete-time attached-flow stage (circulatory lag of
``alpha_3/4``, impulsive normal force, attached pitching moment) of every model with a Beddoes front end: the
Leishman–Beddoes step and the rotorcraft models (Johnson, Gangwani-type, Sheng) call it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .numerics import deficiency, jit, jit_llvm_inline, wrap_pi


@dataclass(frozen=True)
class IndicialConstants:
    """Indicial-function constants of Leishman & Beddoes (1989) (defaults: NACA 0012, Beddoes).

    ``A1, A2, b1, b2``: circulatory lift. ``A3, A4, b3, b4``: non-circulatory moment
    (Leishman 1988). ``A5, b5``: circulatory pitch-rate moment. ``k_factor``: the 0.75 reduction of
    ``K_alpha`` and ``K_q`` (Leishman & Nguyen 1990 conclusion).
    """

    A1: float = 0.3
    A2: float = 0.7
    b1: float = 0.14
    b2: float = 0.53
    A3: float = 1.5
    A4: float = -0.5
    b3: float = 0.25
    b4: float = 0.1
    A5: float = 1.0
    b5: float = 0.5
    k_factor: float = 0.75


@jit
def k_alpha(mach: float, a1: float, b1: float, a2: float, b2: float, factor: float) -> float:
    """``K_alpha = factor / [(1 - M) + pi beta M^2 (A1 b1 + A2 b2)]`` (Leishman & Beddoes 1989)."""
    beta = math.sqrt(1.0 - mach * mach)
    return factor / ((1.0 - mach) + math.pi * beta * mach * mach * (a1 * b1 + a2 * b2))


@jit
def k_q(mach: float, a1: float, b1: float, a2: float, b2: float, factor: float) -> float:
    """``K_q = factor / [(1 - M) + 2 pi beta M^2 (A1 b1 + A2 b2)]`` (Leishman & Beddoes 1989)."""
    beta = math.sqrt(1.0 - mach * mach)
    return factor / ((1.0 - mach) + 2.0 * math.pi * beta * mach * mach * (a1 * b1 + a2 * b2))


@jit
def k_alpha_m(mach: float, a3: float, b3: float, a4: float, b4: float) -> float:
    """``K_alphaM = (A3 b4 + A4 b3) / (b3 b4 (1 - M))`` (Leishman 1988)."""
    return (a3 * b4 + a4 * b3) / (b3 * b4 * (1.0 - mach))


@jit
def k_q_m(mach: float, a5: float, b5: float) -> float:
    """``K_qM = 7 / [15 (1 - M) + 3 pi beta M^2 A5 b5]`` (Leishman 1988)."""
    beta = math.sqrt(1.0 - mach * mach)
    return 7.0 / (15.0 * (1.0 - mach) + 3.0 * math.pi * beta * mach * mach * a5 * b5)


def theodorsen(k):
    """Theodorsen's function ``C(k) = H1(k) / (H1(k) + i H0(k))`` (Hankel functions of the second kind).

    ``k = omega b / U`` (semichord based). Returns complex values (Theodorsen 1935, NACA Report 496).
    """
    from scipy.special import hankel2

    k = np.asarray(k, dtype=float)
    h1 = hankel2(1, k)
    h0 = hankel2(0, k)
    return h1 / (h1 + 1j * h0)


def sears(k):
    """Sears' function ``S(k) = [J0(k) - i J1(k)] C(k) + i J1(k)`` (gust referenced to mid-chord)."""
    from scipy.special import j0, j1

    k = np.asarray(k, dtype=float)
    return (j0(k) - 1j * j1(k)) * theodorsen(k) + 1j * j1(k)


def wagner_jones(s):
    """R. T. Jones' approximation of Wagner's function ``1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s}``."""
    s = np.asarray(s, dtype=float)
    return 1.0 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)


def indicial_transfer(k, amplitudes, exponents):
    """Frequency response of ``phi(s) = 1 - sum A_i exp(-b_i s)``: ``1 - sum A_i i k / (b_i + i k)``.

    ``k`` is the reduced frequency per semichord; for compressible constants pass ``b_i beta^2``.
    """
    k = np.asarray(k, dtype=float)
    out = np.ones_like(k, dtype=complex)
    for a, b in zip(amplitudes, exponents, strict=True):
        out -= a * 1j * k / (b + 1j * k)
    return out


# ----------------------------------------------------------------------------- the discrete-time attached stage
#: The state slots :func:`indicial_attached` reads and writes, in the order of its ``slots`` argument.
ATTACHED_SLOTS = ("x1", "x2", "d_alpha_dot", "d_q_dot", "d_m3", "d_m4", "d_mq", "x_q")


@jit_llvm_inline
def decay_ratio(dt_over, tconst):
    """``dt/T`` of a lag with time constant ``tconst`` (``dt_over`` = ``dt`` in the same units); a large value when
    ``tconst`` vanishes (the lag then follows its input at once)."""
    if tconst <= 1e-300:
        return 1e30
    return dt_over / tconst


@jit_llvm_inline
def lag_rate(d_prev, x_now, dx, decay):
    """Deficiency of a rate input and the lagged difference ``x - D`` (Doosttalab et al., App. 6, Eqs. 10-11)."""
    d = deficiency(d_prev, dx, decay)
    return d, x_now - d


@jit_llvm_inline
def indicial_attached(
    kp,
    x,
    slots,
    a34_prev,
    adot_prev,
    q_prev,
    qdot_prev,
    alpha,
    adot,
    q,
    qdot,
    mach,
    ds,
    c_over_v,
    first,
    cn_alpha,
    kqm_squared,
):
    """One step of the compressible indicial attached-flow response (Leishman & Beddoes 1989; Leishman 1988).

    The equations are those of Doosttalab et al. (App. 6), collected on the Leishman–Beddoes theory page
    (``docs/theory/beddoes_leishman.md``).  ``kp`` carries ``a1, a2, b1, b2`` (circulatory lift), ``a3, a4, b3,
    b4`` (impulsive moment), ``a5, b5`` (circulatory pitch-rate moment) and ``k_factor``; ``slots`` are the indices
    in ``x`` of the eight deficiencies named in :data:`ATTACHED_SLOTS`, which are advanced in place.  The
    ``*_prev`` values are the previous step's ``alpha_3/4``, ``alpha_dot``, ``q`` and ``q_dot`` (the caller keeps
    them, since it may read them after this stage); ``ds = 2 V dt / c``, ``c_over_v = c / V``; ``first``
    evaluates the steady state (all deficiencies zero); ``kqm_squared`` uses ``K_qM^2`` in the pitch-rate
    moment's time constant (Damiani & Hayman 2019 Eqn 1.29) instead of ``K_qM`` (Leishman & Nguyen 1990).

    Returns ``(a34, alpha_e, cni, cmc_q, cmi_a, cmi_q)``: ``alpha_3/4 = alpha + q/2`` (Leishman & Crouse 1989
    Eq. 9), the effective angle of the circulatory lift *not wrapped* (each caller keeps it on its own branch of
    the angle), the impulsive normal force, and the circulatory pitch-rate, impulsive-alpha and impulsive-q
    pitching moments about c/4.
    """
    s_x1, s_x2, s_da, s_dq, s_dm3, s_dm4, s_dmq, s_kq3 = slots
    beta2 = 1.0 - mach * mach
    # circulatory lag of alpha_3/4: App. 6 Eqs. (4)-(9); increments wrapped across +-180 deg
    a34 = alpha + 0.5 * q
    da34 = 0.0 if first else wrap_pi(a34 - a34_prev)
    x[s_x1] = deficiency(x[s_x1], kp.a1 * da34, kp.b1 * beta2 * ds)  # App. 6 Eq. (8)
    x[s_x2] = deficiency(x[s_x2], kp.a2 * da34, kp.b2 * beta2 * ds)  # App. 6 Eq. (9)
    alpha_e = a34 - x[s_x1] - x[s_x2]  # App. 6 Eq. (7)
    # impulsive normal force: App. 6 Eqs. (10)-(11); 4 T_alpha/M = 4 K_alpha c/V
    ka = k_alpha(mach, kp.a1, kp.b1, kp.a2, kp.b2, kp.k_factor)
    kq = k_q(mach, kp.a1, kp.b1, kp.a2, kp.b2, kp.k_factor)
    dadot = 0.0 if first else adot - adot_prev
    dqdot = 0.0 if first else qdot - qdot_prev
    half_ds = 0.5 * ds  # = V dt / c; dt/(K T_I) = half_ds/(K M)
    x[s_da], ra = lag_rate(x[s_da], adot, dadot, decay_ratio(half_ds, ka * mach))
    x[s_dq], rq = lag_rate(x[s_dq], qdot, dqdot, decay_ratio(half_ds, kq * mach))
    cni_a = 4.0 * ka * c_over_v * ra  # App. 6 Eq. (10)
    cni_q = kq * c_over_v * rq  # Damiani & Hayman 2019 Eqn 1.19a with a plus sign (piston theory)
    cni = cni_a + cni_q
    # attached pitching moment: Leishman (1988) indicial set, App. 6 Eqs. (13)-(22)
    kam = k_alpha_m(mach, kp.a3, kp.b3, kp.a4, kp.b4)
    kqm = k_q_m(mach, kp.a5, kp.b5)
    x[s_dm3], r3 = lag_rate(x[s_dm3], adot, dadot, decay_ratio(half_ds, kp.b3 * kam * mach))
    x[s_dm4], r4 = lag_rate(x[s_dm4], adot, dadot, decay_ratio(half_ds, kp.b4 * kam * mach))
    cmi_a = -c_over_v * kam * (kp.a3 * kp.b3 * r3 + kp.a4 * kp.b4 * r4)  # App. 6 Eq. (16)
    if kqm_squared:
        kqm = kqm * kqm  # K_qM^2 T_I (Damiani & Hayman 2019 Eqn 1.29)
    x[s_dmq], rmq = lag_rate(x[s_dmq], qdot, dqdot, decay_ratio(half_ds, kqm * mach))
    cmi_q = -(7.0 / 12.0) * kqm * c_over_v * rmq  # App. 6 Eq. (20); K_qM not squared (LN90) unless kqm_squared
    dq = 0.0 if first else q - q_prev
    x[s_kq3] = deficiency(x[s_kq3], kp.a5 * dq, kp.b5 * beta2 * ds)
    cmc_q = -(cn_alpha / 16.0) * (q - x[s_kq3])  # App. 6 Eqs. (13)-(14)
    return a34, alpha_e, cni, cmc_q, cmi_a, cmi_q
