"""Compiled helpers shared by the models that reproduce OpenFAST UnsteadyAero (UA) conventions.

Facts from OpenFAST v5.0.0 ``modules/aerodyn/src/UnsteadyAero.f90``, ``UA_Dvr_Subs.f90`` and
``nwtc-library/src/NWTC_Num.f90`` (summarised in ``docs/openfast_parity.md``); the numbers in the comments
name OpenFAST routines, not equations.

Kinematics modes (the ``kinematics`` parameter of the models):

* ``KIN_LINEAR`` (0): the thin-airfoil 3/4-chord angle ``alpha_34 = alpha + q d_34`` of a section pitching
  about the quarter chord (``q = omega c / U``, Leishman & Crouse 1989 Eq. 9 with ``d_34 = 1/2``);
* ``KIN_AERODYN`` (1): OpenFAST's ``Get_Alpha34`` with the velocity at the aerodynamic centre
  ``v_ac = U (sin alpha, cos alpha)`` (AeroDyn: ``U`` is the speed at the AC);
* ``KIN_DRIVER`` (2): as 1, but the input speed is the speed at the 3/4-chord point, as OpenFAST's UA driver
  gives it in its reduced-frequency mode (``UA_Dvr_Subs.f90`` ``setUAinputsAlphaSim``,
  ``VelocityAt34``): ``U = |v_ac + (omega c / 2, 0)|``; ``v_ac`` is recovered from ``alpha``, ``U`` and ``omega``.
"""

from __future__ import annotations

import math

import numpy as np

from ..numerics import deficiency, jit
from .base import SPEED_FLOOR, U_ALPHA, U_MACH, U_Q, U_SPEED

KIN_LINEAR, KIN_AERODYN, KIN_DRIVER = 0, 1, 2
KINEMATICS = {"linear": KIN_LINEAR, "openfast": KIN_AERODYN, "openfast-driver": KIN_DRIVER}
#: OpenFAST's floor on the relative speed (``UA_u_min``) [m/s]
UA_U_MIN = 0.01
#: OpenFAST's limit on ``T_u omega`` (``MaxTuOmega``)
MAX_TU_OMEGA = 1.5
TWO_PI = 2.0 * math.pi
#: single-precision machine epsilon (OpenFAST compares some angles with ``EqualRealNos`` on ``SiKi`` values)
EPS_SINGLE = 1.1920928955078125e-07
EPS_DOUBLE = 2.220446049250313e-16


@jit
def mpi2pi(a):
    """``a`` wrapped to (-pi, pi] (``MPi2Pi``).

    For ``0 < |a| < 2 pi`` the modulo is done without the floating-point ``%`` (a library call in numba, 7 % of an
    HGM step): the remainder there is ``a`` or ``a + 2 pi``, the same value ``%`` gives, bit for bit.
    """
    if 0.0 < a < TWO_PI:
        pass
    elif -TWO_PI < a < 0.0:
        a = a + TWO_PI
    else:
        a = a % TWO_PI
    if a > math.pi:
        a -= TWO_PI
    return a


@jit
def add_or_sub_2pi(old, new):
    """``new`` shifted by multiples of 2 pi to lie within pi of ``old`` (``AddOrSub2Pi``)."""
    d = old - new
    n = int(d / TWO_PI)
    new = new + n * TWO_PI
    d = old - new
    i = 0
    while abs(d) > math.pi and not equal_double(old, new) and i < 10:
        new = new + math.copysign(TWO_PI, d)
        d = old - new
        i += 1
    return new


@jit
def equal_double(a, b):
    """``EqualRealNos`` in double precision."""
    return abs(a - b) <= max(abs(a + b), 1.0) * 50.0 * EPS_DOUBLE


@jit
def equal_single(a, b):
    """``EqualRealNos(real(a, SiKi), real(b, SiKi))``: the comparison OpenFAST makes in single precision."""
    a32 = np.float32(a)
    b32 = np.float32(b)
    return (
        abs(np.float64(a32) - np.float64(b32)) <= max(abs(np.float64(a32) + np.float64(b32)), 1.0) * 50.0 * EPS_SINGLE
    )


@jit
def exp_eqn(dt, tconst, y_prev, x, x_prev):
    """OpenFAST ``Get_ExpEqn``: ``Y_prev e^{-dt/T} + (x - x_prev) e^{-dt/(2T)}``, the deficiency recursion of
    Leishman & Beddoes (1989) (:func:`dynstall.numerics.deficiency`; equal to OpenFAST's to rounding)."""
    return deficiency(y_prev, x - x_prev, dt / tconst)


@jit
def blend_cosine(x, lower, upper):
    """Half-cosine ramp from 0 at ``lower`` to 1 at ``upper`` (``BlendCosine``)."""
    if x >= upper:
        return 1.0
    if x <= lower:
        return 0.0
    if lower < upper:
        return 0.5 * (1.0 - math.cos((x - lower) / (upper - lower) * math.pi))
    return 0.0


@jit
def ua_weight(alpha, speed, cutout_blend, cutout):
    """UA on/off weight (``UA_BlendSteady``): 0 beyond ``cutout`` and below ``UA_u_min``, cosine blends between."""
    w1 = 1.0 - blend_cosine(abs(alpha), cutout_blend, cutout)
    w2 = blend_cosine(abs(speed), UA_U_MIN, 1.0)
    return w1 * w2


@jit
def get_tu(speed, chord):
    """``T_u = c / (2 max(U, 0.01))`` clipped to [0.001, 50] s (``Get_Tu``)."""
    tu = chord / (2.0 * max(speed, UA_U_MIN))
    return max(min(tu, 50.0), 0.001)


@jit
def raw_inputs(mode, chord, u, out):
    """OpenFAST's UA inputs of row ``u`` before ``UA_fixInputs``: ``out = (alpha, U, v_ac,x, v_ac,y, omega)``.

    ``omega = q max(U, 0.01) / c`` inverts the row's ``q = pitch_rate c / max(U, 0.01)``.  For ``KIN_DRIVER``
    the AC velocity magnitude ``r`` solves ``U^2 = (r sin a + w)^2 + (r cos a)^2`` with ``w = omega c / 2``.
    """
    alpha = u[U_ALPHA]
    speed = u[U_SPEED]
    omega = u[U_Q] * max(speed, SPEED_FLOOR) / chord
    r = speed
    if mode == KIN_DRIVER:
        w = 0.5 * omega * chord
        ca = math.cos(alpha)
        sa = math.sin(alpha)
        disc = speed * speed - w * w * ca * ca
        r = -w * sa + math.sqrt(max(disc, 0.0))
    out[0] = alpha
    out[1] = speed
    out[2] = r * math.sin(alpha)
    out[3] = r * math.cos(alpha)
    out[4] = omega


@jit
def fix_inputs(raw, fixed):
    """``UA_fixInputs``: alpha wrapped to (-pi, pi], ``|U| >= 0.01`` (then ``v_ac = U (sin a, cos a)``).

    ``raw`` and ``fixed`` hold ``(alpha, U, v_ac,x, v_ac,y, omega[, Mach])``.
    """
    alpha = mpi2pi(raw[0])
    speed = raw[1]
    fixed[0] = alpha
    fixed[1] = speed
    for k in range(2, raw.shape[0]):  # v_ac, omega (and a Mach number in slot 5, passed through)
        fixed[k] = raw[k]
    if abs(speed) < UA_U_MIN:
        speed = math.copysign(UA_U_MIN, speed) if speed != 0.0 else UA_U_MIN
        fixed[1] = speed
        fixed[2] = math.sin(alpha) * speed
        fixed[3] = math.cos(alpha) * speed


@jit
def interp_inputs(x, a, b, w, out):
    """Inputs at fraction ``w`` of the step from the row at offset ``a`` of ``x`` to the row at ``b``, into the
    row at ``out`` (``UA_Input_ExtrapInterp1``).

    ``U``, ``v_ac`` and ``omega`` linearly; ``alpha`` through ``Angles_ExtrapInterp`` (2 pi unwrapped).  Offsets
    into one array, not views of its rows: a view taken at every stage of a step costs a reference to ``x``.
    """
    if x[a] == x[b]:
        x[out] = x[a]
    else:
        b_mod = add_or_sub_2pi(x[a], x[b])
        x[out] = x[a] + (b_mod - x[a]) * w
    for k in range(1, 5):
        x[out + k] = (1.0 - w) * x[a + k] + w * x[b + k]


@jit
def alpha34(mode, d34, chord, fixed):
    """3/4-chord angle of attack: ``alpha + q d_34`` (linear) or ``atan2(v_x + omega d_34 c, v_y)`` (OpenFAST)."""
    if mode == KIN_LINEAR:
        return fixed[0] + fixed[4] * chord / max(fixed[1], SPEED_FLOOR) * d34
    return math.atan2(fixed[2] + fixed[4] * d34 * chord, fixed[3])


@jit
def mach_of(u, speed, default_sound_speed):
    """Mach number ``U / a_s`` with ``a_s`` from the row (``speed / mach``) or the default speed of sound."""
    if u[U_MACH] > 1e-12 and u[U_SPEED] > 0.0:
        a_s = u[U_SPEED] / u[U_MACH]
    else:
        a_s = default_sound_speed
    return speed / a_s, a_s


@jit
def bracket(x, xs):
    """Table segment ``(lo, t)`` of ``x`` on the increasing grid ``xs``, ends held (as :func:`numerics.interp`).

    With :func:`at` this interpolates several columns on one search; the values are bit-identical to
    :func:`dynstall.numerics.interp` / :func:`~dynstall.numerics.interp2` column by column.
    """
    n = xs.shape[0]
    if x <= xs[0]:
        return 0, 0.0
    if x >= xs[n - 1]:
        return n - 1, 0.0
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - xs[lo]) / (xs[hi] - xs[lo])


@jit
def at(table, im, wm, lo, t):
    """Value of a ``[n_mach, n_alpha]`` table at the segment ``(lo, t)`` of :func:`bracket` and Mach weight."""
    if t == 0.0:
        v = table[im, lo]
    else:
        v = table[im, lo] + t * (table[im, lo + 1] - table[im, lo])
    if wm == 0.0:
        return v
    if t == 0.0:
        v2 = table[im + 1, lo]
    else:
        v2 = table[im + 1, lo] + t * (table[im + 1, lo + 1] - table[im + 1, lo])
    return (1.0 - wm) * v + wm * v2
