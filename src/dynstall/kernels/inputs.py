"""Input rows of the batch kernels, made inside the compiled loop so that no ``[N, T]`` input array is needed.

Every model consumes rows ``u = (alpha, alpha_dot, q, q_dot, speed, mach, dt)``
(:data:`dynstall.models.base.U_COLUMNS`); a model with flap terms (``flap_input = True``: ``ateflap``) reads three
more columns, ``(flap, flap_dot, flap_ddot)`` [rad, rad/s, rad/s^2], and its batch rows have all ten (the other
models keep their seven-column rows).  The batch kernels form them per section and per step from one of

* a **harmonic motion description** (one row of :data:`MP_COLUMNS` per section), the on-the-fly counterpart
  of :class:`~dynstall.motion.SinusoidalPitch` (with plunge and pitch axis; analytic ``alpha_dot``) and of
  :class:`~dynstall.motion.HarmonicMotion` (time-varying Mach; ``alpha_dot`` by finite differences): the same
  formulas as ``Motion.sample()`` followed by :func:`dynstall.simulate.inputs_from_kinematics`, evaluated
  sample by sample with a rolling window of four samples, so that ``q_dot`` (and ``alpha_dot`` for
  ``HarmonicMotion``) are the same second-order differences as :func:`numpy.gradient` gives there; a
  :class:`~dynstall.flap.SinusoidalFlap` on such a motion (:class:`~dynstall.flap.FlappedMotion`) is the
  ``MP_FLAP_*`` columns of the description, sampled as :meth:`SinusoidalFlap.sample
  <dynstall.flap.SinusoidalFlap.sample>` samples it (analytic rate and acceleration);
* **input arrays** (alpha, and optionally its rate, q, q_dot, speed, Mach), each of shape ``[N or 1, T or 1]``
  (broadcast inside the kernel, so a constant speed costs one number); missing rates are the same finite
  differences as :class:`~dynstall.motion.Tabulated` uses (``alpha_dot``: ``numpy.gradient``; ``q = alpha_dot
  c / U`` for pitch about the quarter chord; ``q_dot``: ``numpy.gradient(..., edge_order=2)``); the flap of a
  model with flap terms is a table ``[N or 1, 3 (T or 1)]`` of the deflection, its rate and acceleration side by
  side (:func:`flap_table`; rates not given are the second-order differences
  :class:`~dynstall.flap.TabulatedFlap` uses).

These functions are tested against ``Motion.sample()`` + ``inputs_from_kinematics`` sample by sample
(``tests/test_kernels.py``).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import MotionError
from ..flap import FlappedMotion, SinusoidalFlap, sinusoidal_flap
from ..models.base import (
    U_ALPHA,
    U_ALPHA_DOT,
    U_DT,
    U_FLAP,
    U_FLAP_DDOT,
    U_FLAP_DOT,
    U_MACH,
    U_Q,
    U_Q_DOT,
    U_SPEED,
    reduced_pitch_rate,
)
from ..motion import (
    DEG,
    HarmonicMotion,
    SinusoidalPitch,
    SinusoidalPlunge,
    harmonic_mach,
    harmonic_pitch,
    plunge_angle,
    quarter_chord_alpha,
    quarter_chord_alpha_rate,
)
from ..numerics import NO_JIT
from ._jitting import njit_inline, njit_seq

# ----------------------------------------------------------------------------- harmonic motion rows
#: Columns of a harmonic motion description (one row per section).
MP_COLUMNS = (
    "theta0_deg",  # mean pitch angle [deg]
    "theta1_deg",  # pitch amplitude [deg]
    "alpha_phase",  # phase of the pitch [rad]
    "omega",  # circular frequency [rad/s]
    "dpsi",  # phase step 2 pi / steps_per_cycle [rad]
    "mach0",  # mean Mach number
    "mach1",  # Mach amplitude (HarmonicMotion)
    "mach_phase",  # phase of the Mach number [rad]
    "sound",  # speed of sound [m/s]
    "pitch_axis",  # fraction of chord from the leading edge
    "plunge",  # plunge amplitude [chords]
    "plunge_phase",  # phase of the plunge [rad]
    "fd_rate",  # 1: HarmonicMotion (alpha_dot by finite differences); 0: SinusoidalPitch (analytic)
    "chord",  # [m]
    "speed0",  # speed [m/s] (SinusoidalPitch)
    "uniform",  # 1 when numpy.gradient sees a uniform time grid (it then uses its uniform formulas)
    # a sinusoidal trailing-edge flap (dynstall.flap.SinusoidalFlap), read by models with flap terms only
    "flap_phase_mode",  # 0: no flap; 1: phase omega_flap t; 2: the motion's own phase (np.radians(phase_deg))
    "flap_mean",  # mean deflection [rad]
    "flap_amp",  # amplitude [rad]
    "flap_phase",  # phase [rad]
    "flap_omega",  # circular frequency of the flap [rad/s]
)
(
    MP_TH0,
    MP_TH1,
    MP_PHA,
    MP_OMEGA,
    MP_DPSI,
    MP_M0,
    MP_M1,
    MP_PHM,
    MP_SOUND,
    MP_XP,
    MP_H0,
    MP_PHH,
    MP_FD,
    MP_CHORD,
    MP_U0,
    MP_UNIFORM,
    MP_FLAP_MODE,
    MP_FLAP_MEAN,
    MP_FLAP_AMP,
    MP_FLAP_PHASE,
    MP_FLAP_OMEGA,
) = range(len(MP_COLUMNS))
#: Phase conventions of ``MP_FLAP_MODE`` (as :meth:`dynstall.flap.SinusoidalFlap.sample` takes the phase).
FLAP_NONE, FLAP_PHASE_T, FLAP_PHASE_MOTION = 0, 1, 2

# rolling window (samples n-2 .. n+1) of a harmonic generator: alpha, q, and the sample's own values
(G_A, G_Q, G_ADOT, G_SPEED, G_MACH, G_T) = (0, 4, 8, 12, 16, 20)
GEN_SIZE = 24


# the formulas of the motions (dynstall.motion, dynstall.flap) and of q (dynstall.models.base), compiled
_harmonic_pitch = njit_inline(harmonic_pitch)
_harmonic_mach = njit_inline(harmonic_mach)
_quarter_chord_alpha = njit_inline(quarter_chord_alpha)
_quarter_chord_alpha_rate = njit_inline(quarter_chord_alpha_rate)
_plunge_angle = njit_inline(plunge_angle)
_reduced_pitch_rate = njit_inline(reduced_pitch_rate)
_sinusoidal_flap = njit_inline(sinusoidal_flap)


@njit_inline
def harmonic_sample(mp, n, out):
    """Sample ``n`` of a harmonic motion: ``out = (alpha, analytic alpha_dot, q, speed, mach, t)``.

    The functions ``SinusoidalPitch.sample`` / ``HarmonicMotion.sample`` (:mod:`dynstall.motion`) and
    ``inputs_from_kinematics`` evaluate, compiled (so that the rounding is the same: a rate that crosses zero
    switches the models' time constants, so its sign must not depend on how it was computed):
    :func:`~dynstall.motion.harmonic_pitch`, Mach :func:`~dynstall.motion.harmonic_mach` and ``U = M a``
    (``HarmonicMotion``) or constant (``SinusoidalPitch``), :func:`~dynstall.motion.quarter_chord_alpha` and its
    rate, the plunge angle (:func:`~dynstall.motion.plunge_angle`) and
    :func:`~dynstall.models.base.reduced_pitch_rate`.
    """
    psi = n * mp[MP_DPSI]
    w = mp[MP_OMEGA]
    c = mp[MP_CHORD]
    theta, theta_dot, theta_ddot = _harmonic_pitch(psi + mp[MP_PHA], mp[MP_TH0], mp[MP_TH1], w)
    if mp[MP_FD] != 0.0:
        mach = _harmonic_mach(psi + mp[MP_PHM], mp[MP_M0], mp[MP_M1])
        speed = mach * mp[MP_SOUND]
    else:
        mach = mp[MP_M0]
        speed = mp[MP_U0]
    alpha = _quarter_chord_alpha(theta, theta_dot, speed, c, mp[MP_XP])
    alpha_dot = _quarter_chord_alpha_rate(theta_dot, theta_ddot, speed, c, mp[MP_XP])
    if mp[MP_H0] != 0.0:
        alpha, alpha_dot = _plunge_angle(alpha, alpha_dot, psi + mp[MP_PHH], mp[MP_H0], c, w, speed)
    out[0] = alpha
    out[1] = alpha_dot
    out[2] = _reduced_pitch_rate(theta_dot, c, speed)
    out[3] = speed
    out[4] = mach
    out[5] = psi / w


@njit_inline
def _push(g, k, v):
    """Shift the window ``g[k:k+4]`` (samples n-2 .. n+1) by one and put ``v`` as the newest sample."""
    g[k] = g[k + 1]
    g[k + 1] = g[k + 2]
    g[k + 2] = g[k + 3]
    g[k + 3] = v


@njit_seq
def _advance(mp, g, m, n_samples, tmp):
    """Put sample ``m`` (NaN past the end) into the windows of ``g``."""
    if m < n_samples:
        harmonic_sample(mp, m, tmp)
    else:
        for j in range(6):
            tmp[j] = np.nan
    _push(g, G_A, tmp[0])
    _push(g, G_ADOT, tmp[1])
    _push(g, G_Q, tmp[2])
    _push(g, G_SPEED, tmp[3])
    _push(g, G_MACH, tmp[4])
    _push(g, G_T, tmp[5])


@njit_inline
def gradient_coefficients(n, n_samples, edge_order, dx, t_m2, t_m1, t_0, t_p1, t_2):
    """``numpy.gradient``'s formula at sample ``n`` as ``(c0, c1, c2, den)``.

    ``den != 0``: the difference form ``(v_hi - v_lo) / den`` (``v[1] - v[0]`` at the start, ``v[n] - v[n-1]`` at
    the end, ``v[n+1] - v[n-1]`` inside); else the three-point form ``c0 v_a + c1 v_b + c2 v_c`` on samples
    ``0, 1, 2`` at the start, ``n-2, n-1, n`` at the end, ``n-1, n, n+1`` inside.  ``dx > 0``: the grid is uniform
    with that spacing (numpy's uniform formulas); ``t_*``: the times of samples n-2 .. n+1 and of sample 2.
    Shared by :func:`_gradient` and the vectorised kernel (:mod:`dynstall.kernels.lb_simd`), which apply it with
    the same operations, so that a rate is the same number in both (its sign switches the models' time constants).
    """
    if n == 0:
        if edge_order == 1:
            return 0.0, 0.0, 0.0, (dx if dx > 0.0 else t_p1 - t_0)
        if dx > 0.0:
            return -1.5 / dx, 2.0 / dx, -0.5 / dx, 0.0
        dx1 = t_p1 - t_0
        dx2 = t_2 - t_p1
        a = -(2.0 * dx1 + dx2) / (dx1 * (dx1 + dx2))
        b = (dx1 + dx2) / (dx1 * dx2)
        c = -dx1 / (dx2 * (dx1 + dx2))
        return a, b, c, 0.0
    if n == n_samples - 1:
        if edge_order == 1:
            return 0.0, 0.0, 0.0, (dx if dx > 0.0 else t_0 - t_m1)
        if dx > 0.0:
            return 0.5 / dx, -2.0 / dx, 1.5 / dx, 0.0
        dx1 = t_m1 - t_m2
        dx2 = t_0 - t_m1
        a = dx2 / (dx1 * (dx1 + dx2))
        b = -(dx2 + dx1) / (dx1 * dx2)
        c = (2.0 * dx2 + dx1) / (dx2 * (dx1 + dx2))
        return a, b, c, 0.0
    if dx > 0.0:
        return 0.0, 0.0, 0.0, 2.0 * dx
    dx1 = t_0 - t_m1
    dx2 = t_p1 - t_0
    a = -dx2 / (dx1 * (dx1 + dx2))
    b = (dx2 - dx1) / (dx1 * dx2)
    c = dx1 / (dx2 * (dx1 + dx2))
    return a, b, c, 0.0


@njit_inline
def _gradient(g, k, n, n_samples, edge_order, dx, f2):
    """``numpy.gradient`` at sample ``n`` of the window ``g[k:k+4]`` (slots n-2 .. n+1; times in ``g[G_T:]``).

    ``dx`` > 0: the grid is uniform with that spacing (numpy's uniform formulas); else the non-uniform ones.
    ``f2`` is sample 2 and its time (needed at ``n = 0`` for ``edge_order = 2``).
    """
    gt = G_T
    c0, c1, c2, den = gradient_coefficients(n, n_samples, edge_order, dx, g[gt], g[gt + 1], g[gt + 2], g[gt + 3], f2[1])
    if n == 0:
        if den != 0.0:
            return (g[k + 3] - g[k + 2]) / den
        return c0 * g[k + 2] + c1 * g[k + 3] + c2 * f2[0]
    if n == n_samples - 1:
        if den != 0.0:
            return (g[k + 2] - g[k + 1]) / den
        return c0 * g[k] + c1 * g[k + 1] + c2 * g[k + 2]
    if den != 0.0:
        return (g[k + 3] - g[k + 1]) / den
    return c0 * g[k + 1] + c1 * g[k + 2] + c2 * g[k + 3]


@njit_inline
def harmonic_flap(fp, n, u):
    """The flap columns of row ``u`` at sample ``n`` from the ``MP_FLAP_*`` columns of the description ``fp``.

    As :meth:`dynstall.flap.SinusoidalFlap.sample` samples it (so that the rounding is the same): phase
    ``omega_f t`` with ``t = psi / omega`` (the motion's time), or the motion's own phase
    ``np.radians(np.degrees(psi))``, then :func:`dynstall.flap.sinusoidal_flap` (compiled) at that phase plus the
    flap's own.
    """
    mode = fp[MP_FLAP_MODE]
    if mode == FLAP_NONE:
        u[U_FLAP] = 0.0
        u[U_FLAP_DOT] = 0.0
        u[U_FLAP_DDOT] = 0.0
        return
    psi = n * fp[MP_DPSI]
    w = fp[MP_FLAP_OMEGA]
    if mode == FLAP_PHASE_MOTION:
        phase = (psi * (180.0 / math.pi)) * (math.pi / 180.0)  # np.radians(np.degrees(psi)), bit for bit
    else:
        phase = w * (psi / fp[MP_OMEGA])
    u[U_FLAP], u[U_FLAP_DOT], u[U_FLAP_DDOT] = _sinusoidal_flap(
        phase + fp[MP_FLAP_PHASE], fp[MP_FLAP_MEAN], fp[MP_FLAP_AMP], w
    )


@njit_seq
def harmonic_row(mp, g, n, n_samples, u, tmp, flap=None):
    """Fill the input row ``u`` for sample ``n`` of a harmonic motion; ``g`` is the generator window.

    Call with ``n = 0, 1, 2, ...`` in order (``g`` of length :data:`GEN_SIZE`, ``tmp`` of length 8).  ``flap``: for
    a model with flap terms, the description row again (its ``MP_FLAP_*`` columns; ``u`` then has the ten columns
    of :data:`dynstall.models.base.U_COLUMNS`), filling the flap columns (:func:`harmonic_flap`); ``None`` (the
    other models): the seven columns only.
    """
    if n == 0:
        for j in range(GEN_SIZE):
            g[j] = np.nan
        _advance(mp, g, 0, n_samples, tmp)
        _advance(mp, g, 1, n_samples, tmp)
    else:
        _advance(mp, g, n + 1, n_samples, tmp)
    # window slots now: 2 -> n, 3 -> n+1
    dx = 0.0
    if mp[MP_UNIFORM] != 0.0:
        dx = mp[MP_DPSI] / mp[MP_OMEGA]  # t[1] - t[0], the spacing numpy.gradient uses on a uniform grid
    f2 = tmp[6:8]
    if n == 0:
        harmonic_sample(mp, 2, tmp)  # sample 2, for the second-order start of q_dot
        tmp[6] = tmp[2]
        tmp[7] = tmp[5]
    if mp[MP_FD] != 0.0:
        adot = _gradient(g, G_A, n, n_samples, 1, dx, f2)
    else:
        adot = g[G_ADOT + 2]
    u[U_ALPHA] = g[G_A + 2]
    u[U_ALPHA_DOT] = adot
    u[U_Q] = g[G_Q + 2]
    u[U_Q_DOT] = _gradient(g, G_Q, n, n_samples, 2, dx, f2)
    u[U_SPEED] = g[G_SPEED + 2]
    u[U_MACH] = g[G_MACH + 2]
    u[U_DT] = 0.0 if n == 0 else g[G_T + 2] - g[G_T + 1]
    if flap is not None:
        harmonic_flap(flap, n, u)


_UNIFORM_CACHE: dict[tuple, bool] = {}


def _uniform_grid(n_samples: int, dpsi: float, omega: float) -> bool:
    """Whether ``numpy.gradient`` takes the time grid ``arange(n) * dpsi / omega`` for uniform."""
    key = (n_samples, dpsi, omega)
    if key not in _UNIFORM_CACHE:
        dt = np.diff(np.arange(n_samples) * dpsi / omega)
        _UNIFORM_CACHE[key] = bool((dt == dt[0]).all())
    return _UNIFORM_CACHE[key]


def _flap_columns(row: np.ndarray, flap, motion) -> None:
    """The ``MP_FLAP_*`` columns of ``row`` for the flap schedule ``flap`` of the periodic ``motion``.

    The constants of :meth:`dynstall.flap.SinusoidalFlap.sample`, computed as it computes them: with
    ``frequency_hz`` the phase is ``omega_f t``; without it the flap follows the motion's own phase at
    ``omega_f = 2 pi / period`` (the harmonic motions carry a phase).
    """
    if not isinstance(flap, SinusoidalFlap):
        raise MotionError(
            f"the batch kernels generate sinusoidal flap schedules (SinusoidalFlap) inside the kernel, got "
            f"{type(flap).__name__}; sample the motion and pass the flap as an array "
            "(Sections.run_arrays(..., flap=...))"
        )
    row[MP_FLAP_MEAN] = flap.mean_deg * DEG
    row[MP_FLAP_AMP] = flap.amplitude_deg * DEG
    row[MP_FLAP_PHASE] = flap.phase_deg * DEG
    if flap.frequency_hz is not None:
        row[MP_FLAP_MODE] = FLAP_PHASE_T
        row[MP_FLAP_OMEGA] = 2.0 * math.pi * flap.frequency_hz
    else:
        row[MP_FLAP_MODE] = FLAP_PHASE_MOTION
        row[MP_FLAP_OMEGA] = 2.0 * math.pi / motion.period


def harmonic_description(motion, chord: float | None = None) -> np.ndarray:
    """The :data:`MP_COLUMNS` row of a :class:`SinusoidalPitch`, :class:`SinusoidalPlunge` or
    :class:`HarmonicMotion`, or of one of them with a :class:`~dynstall.flap.SinusoidalFlap`
    (:class:`~dynstall.flap.FlappedMotion`); raises :class:`~dynstall.errors.MotionError` for other motions."""
    flap = None
    if isinstance(motion, FlappedMotion):
        flap, motion = motion.flap, motion.motion
    if isinstance(motion, SinusoidalPlunge):
        motion = motion._as_pitch()
    row = np.zeros(len(MP_COLUMNS))
    if isinstance(motion, SinusoidalPitch):
        row[MP_TH0] = motion.mean_deg
        row[MP_TH1] = motion.amplitude_deg
        row[MP_OMEGA] = motion.omega
        row[MP_U0], row[MP_M0] = motion.speed, motion.speed / motion.speed_of_sound
        if motion.mach is not None:
            row[MP_M0] = motion.mach
        row[MP_SOUND] = motion.speed_of_sound
        row[MP_XP] = motion.pitch_axis
        row[MP_H0] = motion.plunge_amplitude
        row[MP_PHH] = motion.plunge_phase_deg * DEG
        row[MP_FD] = 0.0
    elif isinstance(motion, HarmonicMotion):
        row[MP_TH0] = motion.alpha_mean_deg
        row[MP_TH1] = motion.alpha_amp_deg
        row[MP_PHA] = motion.alpha_phase_deg * DEG
        row[MP_OMEGA] = 2.0 * math.pi * motion.frequency_hz
        row[MP_M0] = motion.mach_mean
        row[MP_M1] = motion.mach_amp
        row[MP_PHM] = motion.mach_phase_deg * DEG
        row[MP_SOUND] = motion.speed_of_sound
        row[MP_XP] = motion.pitch_axis
        row[MP_FD] = 1.0
    else:
        raise MotionError(
            f"a harmonic description exists for SinusoidalPitch, SinusoidalPlunge and HarmonicMotion, "
            f"got {type(motion).__name__} (sample it and pass arrays instead)"
        )
    row[MP_DPSI] = 2.0 * math.pi / motion.steps_per_cycle
    row[MP_CHORD] = motion.chord_m if chord is None else chord
    n_samples = int(motion.cycles) * int(motion.steps_per_cycle) + 1
    row[MP_UNIFORM] = 1.0 if _uniform_grid(n_samples, row[MP_DPSI], row[MP_OMEGA]) else 0.0
    if flap is not None:
        _flap_columns(row, flap, motion)
    return row


# ----------------------------------------------------------------------------- array input rows
#: bits of the ``have`` flags of :func:`array_row`: which input channels were given
HAVE_ADOT, HAVE_Q, HAVE_QDOT, HAVE_SPEED, HAVE_MACH = 1, 2, 4, 8, 16


@njit_seq
def _at(a, i, n):
    """``a[i, n]`` with size-1 dimensions broadcast."""
    r = np.int64(i) if a.shape[0] > 1 else np.int64(0)  # (a prange index may be unsigned)
    c = np.int64(n) if a.shape[1] > 1 else np.int64(0)
    return a[r, c]


@njit_seq
def _alpha_dot_at(alpha, adot, have, i, n, n_samples, dt):
    if have & HAVE_ADOT:
        return _at(adot, i, n)
    if n == 0:
        return (_at(alpha, i, 1) - _at(alpha, i, 0)) / dt
    if n == n_samples - 1:
        return (_at(alpha, i, n) - _at(alpha, i, n - 1)) / dt
    return (_at(alpha, i, n + 1) - _at(alpha, i, n - 1)) / (2.0 * dt)


@njit_seq
def _speed_mach_at(speed, mach, have, i, n, sound):
    if have & HAVE_SPEED:
        s = _at(speed, i, n)
        m = _at(mach, i, n) if have & HAVE_MACH else s / sound
    else:
        m = _at(mach, i, n)
        s = m * sound
    return s, m


@njit_seq
def _q_at(alpha, adot, q, speed, mach, have, i, n, n_samples, dt, chord, sound):
    if have & HAVE_Q:
        return _at(q, i, n)
    s, _m = _speed_mach_at(speed, mach, have, i, n, sound)
    return _reduced_pitch_rate(_alpha_dot_at(alpha, adot, have, i, n, n_samples, dt), chord, s)


@njit_inline
def _flap_at(flap, i, n, u):
    """The flap columns of row ``u`` from the flap table (:func:`flap_table`) at section ``i``, sample ``n``."""
    tf = flap.shape[1] // 3
    r = np.int64(i) if flap.shape[0] > 1 else np.int64(0)
    c = np.int64(n) if tf > 1 else np.int64(0)
    u[U_FLAP] = flap[r, c]
    u[U_FLAP_DOT] = flap[r, tf + c]
    u[U_FLAP_DDOT] = flap[r, 2 * tf + c]


@njit_seq
def array_row(alpha, adot, q, qdot, speed, mach, have, i, n, n_samples, dt, chord, sound, restart, u, flap=None):
    """Fill the input row ``u`` for sample ``n`` of section ``i`` from input arrays (see the module docstring).

    ``dt`` is the section's (uniform) time step [s]; ``sound`` the speed of sound used to convert between speed
    and Mach when only one of them is given.  The first sample has ``dt = 0`` (a start) when ``restart``, else
    ``dt`` (it continues the previous chunk).  ``flap``: for a model with flap terms, the flap table
    (:func:`flap_table`; ``u`` then has the ten columns of :data:`dynstall.models.base.U_COLUMNS`); ``None`` (the
    other models): the seven columns only.
    """
    s, m = _speed_mach_at(speed, mach, have, i, n, sound)
    u[U_ALPHA] = _at(alpha, i, n)
    u[U_ALPHA_DOT] = _alpha_dot_at(alpha, adot, have, i, n, n_samples, dt)
    u[U_Q] = _q_at(alpha, adot, q, speed, mach, have, i, n, n_samples, dt, chord, sound)
    if have & HAVE_QDOT:
        u[U_Q_DOT] = _at(qdot, i, n)
    elif n == 0:
        q0 = u[U_Q]
        q1 = _q_at(alpha, adot, q, speed, mach, have, i, 1, n_samples, dt, chord, sound)
        q2 = _q_at(alpha, adot, q, speed, mach, have, i, 2, n_samples, dt, chord, sound)
        u[U_Q_DOT] = -1.5 / dt * q0 + 2.0 / dt * q1 + -0.5 / dt * q2  # numpy.gradient's uniform formulas
    elif n == n_samples - 1:
        q1 = _q_at(alpha, adot, q, speed, mach, have, i, n - 1, n_samples, dt, chord, sound)
        q2 = _q_at(alpha, adot, q, speed, mach, have, i, n - 2, n_samples, dt, chord, sound)
        u[U_Q_DOT] = 0.5 / dt * q2 + -2.0 / dt * q1 + 1.5 / dt * u[U_Q]
    else:
        qp = _q_at(alpha, adot, q, speed, mach, have, i, n + 1, n_samples, dt, chord, sound)
        qm = _q_at(alpha, adot, q, speed, mach, have, i, n - 1, n_samples, dt, chord, sound)
        u[U_Q_DOT] = (qp - qm) / (2.0 * dt)
    u[U_SPEED] = s
    u[U_MACH] = m
    u[U_DT] = 0.0 if (n == 0 and restart) else dt
    if flap is not None:
        _flap_at(flap, i, n, u)


def _flap_rates(beta: np.ndarray, dts: np.ndarray) -> np.ndarray:
    """``numpy.gradient(beta, dt, edge_order=2)`` along the samples of each row (:class:`~dynstall.flap.TabulatedFlap`'s
    rates), per section where the sections' time steps differ; ``beta`` is ``[N or 1, T or 1]``."""
    if beta.shape[1] == 1:
        return np.zeros_like(beta)
    if beta.shape[0] == 1 and np.all(dts == dts[0]):
        return np.gradient(beta[0], float(dts[0]), edge_order=2)[None, :]
    rows = np.broadcast_to(beta, (dts.shape[0], beta.shape[1]))
    return np.array([np.gradient(rows[i], float(dts[i]), edge_order=2) for i in range(dts.shape[0])])


def flap_table(beta: np.ndarray, beta_dot: np.ndarray | None, beta_ddot: np.ndarray | None, dts: np.ndarray):
    """The flap table of the batch kernels: deflection, rate and acceleration side by side, ``[N or 1, 3 (T or 1)]``.

    ``beta`` [rad] (and the rates when given, [rad/s], [rad/s^2]) are input channels of shape ``[N or 1, T or 1]``;
    ``dts`` the sections' time steps [s].  A rate not given is ``numpy.gradient(..., dt, edge_order=2)`` of the
    deflection (and the acceleration that of the rate), as :class:`~dynstall.flap.TabulatedFlap` gives them on a
    uniform time grid.
    """
    rate = _flap_rates(beta, dts) if beta_dot is None else beta_dot
    acc = _flap_rates(rate, dts) if beta_ddot is None else beta_ddot
    parts = [beta, rate, acc]
    n = max(p.shape[0] for p in parts)
    t = max(p.shape[1] for p in parts)
    return np.ascontiguousarray(np.concatenate([np.broadcast_to(p, (n, t)) for p in parts], axis=1))


# ----------------------------------------------------------------------------- stepper rows
#: history columns of the stepper (per section): previous two alpha and q values and the previous step
H_A1, H_A2, H_Q1, H_Q2, H_DT1, H_COUNT = range(6)
HIST_SIZE = 6


@njit_seq
def backward_rate(v0, v1, v2, h1, h2, count, order):
    """Backward difference of ``v`` at the newest sample: ``v0`` now, ``v1`` one step (``h1``) and ``v2`` two
    steps (``h1 + h2``) back; first order until two earlier samples exist (``count``) or when ``order`` is 1."""
    if count < 1:
        return 0.0
    if order == 1 or count < 2:
        return (v0 - v1) / h1
    # second-order three-point formula on a non-uniform grid
    return (2.0 * h1 + h2) / (h1 * (h1 + h2)) * v0 - (h1 + h2) / (h1 * h2) * v1 + h1 / (h2 * (h1 + h2)) * v2


@njit_seq
def stepper_rows(u, hist, chord, have, order, sound):
    """Complete the stepper's input rows ``u [N, 7]`` in place and update the rate history ``hist [N, 6]``.

    Columns not flagged in ``have`` (bits of :data:`HAVE_ADOT` ...) are estimated: ``alpha_dot`` and ``q_dot``
    by backward differences (:func:`backward_rate`), ``q = alpha_dot c / U``; speed from Mach or Mach from
    speed with ``sound``.  ``u[:, U_DT] = 0`` marks a (re)start: the history is reset.
    """
    for i in range(u.shape[0]):
        row = u[i]
        h = hist[i]
        if not have & HAVE_SPEED:
            row[U_SPEED] = row[U_MACH] * sound
        elif not have & HAVE_MACH:
            row[U_MACH] = row[U_SPEED] / sound
        dt = row[U_DT]
        if dt <= 0.0:
            h[H_COUNT] = 0.0
        count = h[H_COUNT]
        if not have & HAVE_ADOT:
            row[U_ALPHA_DOT] = backward_rate(row[U_ALPHA], h[H_A1], h[H_A2], dt, h[H_DT1], count, order)
        if not have & HAVE_Q:
            row[U_Q] = _reduced_pitch_rate(row[U_ALPHA_DOT], chord[i], row[U_SPEED])
        if not have & HAVE_QDOT:
            row[U_Q_DOT] = backward_rate(row[U_Q], h[H_Q1], h[H_Q2], dt, h[H_DT1], count, order)
        h[H_A2] = h[H_A1]
        h[H_A1] = row[U_ALPHA]
        h[H_Q2] = h[H_Q1]
        h[H_Q1] = row[U_Q]
        h[H_DT1] = dt
        h[H_COUNT] = min(count + 1.0, 2.0)


# ----------------------------------------------------------------------------- the stepper's compiled call
#: What a refused stepper call reports (:func:`stepper_fill`): the first entry of the stepper's control array
#: ``ctl`` is set to one of these, the second to the section concerned (or the input, for ``STEP_BAD_LENGTH``).
(
    STEP_OK,
    STEP_NOT_STARTED,
    STEP_BAD_DT,
    STEP_NO_ALPHA,
    STEP_NO_SPEED,
    STEP_BAD_LENGTH,
    STEP_NON_FINITE,
    STEP_OUT_OF_RANGE,
    STEP_TOO_LARGE,
) = range(9)
#: entries of the stepper's control array ``ctl`` (int64): what a refused call reports, the input's length for
#: ``STEP_BAD_LENGTH``, whether ``start`` ran, and the number of committed steps
C_ERROR, C_WHERE, C_LENGTH, C_STARTED, C_STEPS = range(5)
CTL_SIZE = 5
#: the stepper's inputs in the order of :func:`stepper_fill` (``C_WHERE`` of ``STEP_BAD_LENGTH`` indexes this)
STEP_INPUTS = ("alpha", "speed", "mach", "alpha_dot", "q", "q_dot")


def given(v) -> bool:
    """Whether an optional stepper input was given (it is not ``None``)."""
    return v is not None


def value_at(v, i: int) -> float:
    """Section ``i``'s value of a stepper input: a scalar (every section's) or an array of shape ``[N]``."""
    return float(v) if np.ndim(v) == 0 else float(v[i if len(v) != 1 else 0])


def length_of(v) -> int:
    """``-1`` for a scalar or ``None`` (broadcast to every section), else the length of the 1-D array ``v``."""
    return -1 if v is None or np.ndim(v) == 0 else int(np.shape(v)[0])


if not NO_JIT:
    from numba import types
    from numba.extending import overload

    def _absent(t) -> bool:
        return isinstance(t, (types.NoneType, types.Omitted))

    def _scalar(t) -> bool:
        return isinstance(t, (types.Float, types.Integer)) and not isinstance(t, types.Boolean)

    def _vector(t) -> bool:  # an array [N] of numbers, or a tuple of them (lists: converted by the Python side)
        if isinstance(t, types.Array):
            return t.ndim == 1 and _scalar(t.dtype)
        return isinstance(t, types.UniTuple) and _scalar(t.dtype)

    @overload(given)
    def _given_nb(v):
        flag = not _absent(v)
        return lambda v: flag

    @overload(value_at)
    def _value_at_nb(v, i):
        if _absent(v):
            return lambda v, i: 0.0
        if _scalar(v):
            return lambda v, i: float(v)
        if _vector(v):
            return lambda v, i: float(v[i if len(v) != 1 else 0])
        return None  # anything else is a typing error (the stepper's Python side converts or explains it)

    @overload(length_of)
    def _length_of_nb(v):
        if _absent(v) or _scalar(v):
            return lambda v: -1
        if _vector(v):
            return lambda v: len(v)
        return None


@njit_seq
def _bad_length(ctl, k, v, n) -> bool:
    """Record ``STEP_BAD_LENGTH`` for input ``k`` (:data:`STEP_INPUTS`) unless ``v`` is a scalar or has 1 or ``n``
    values (one value is every section's, as numpy broadcasts it)."""
    m = length_of(v)
    if m < 0 or m == n or m == 1:
        return False
    ctl[C_ERROR] = STEP_BAD_LENGTH
    ctl[C_WHERE] = k
    ctl[C_LENGTH] = m
    return True


@njit_seq
def stepper_fill(u, hist, saved, chord, ctl, alpha, speed, mach, alpha_dot, q, q_dot, dt, order, sound, limit,
                 restart, commit):  # fmt: skip
    """Check a stepper call and fill its input rows ``u [N, 7]``; :data:`STEP_OK`, or why the call is refused.

    The inputs are scalars, arrays of shape ``[N]`` or ``None`` (not given: estimated as :func:`stepper_rows`
    does).  ``dt`` [s] is the step (``restart``: a start at the steady state, no step); ``limit`` the largest
    accepted ``2 U dt / c`` (``inf``: not checked).  A refused call (``ctl[C_ERROR]``, ``ctl[C_WHERE]``) leaves
    the rate history ``hist`` as it was (its copy is kept in the last :data:`HIST_SIZE` columns of ``saved``).
    """
    n = u.shape[0]
    ctl[C_ERROR] = STEP_OK
    ctl[C_WHERE] = 0
    if not restart and ctl[C_STARTED] == 0:
        ctl[C_ERROR] = STEP_NOT_STARTED
        return STEP_NOT_STARTED
    if not restart and not dt > 0.0:
        ctl[C_ERROR] = STEP_BAD_DT
        return STEP_BAD_DT
    if not given(alpha):
        ctl[C_ERROR] = STEP_NO_ALPHA
        return STEP_NO_ALPHA
    if not given(speed) and not given(mach):
        ctl[C_ERROR] = STEP_NO_SPEED
        return STEP_NO_SPEED
    if (
        _bad_length(ctl, 0, alpha, n)
        or _bad_length(ctl, 1, speed, n)
        or _bad_length(ctl, 2, mach, n)
        or _bad_length(ctl, 3, alpha_dot, n)
        or _bad_length(ctl, 4, q, n)
        or _bad_length(ctl, 5, q_dot, n)
    ):
        return STEP_BAD_LENGTH
    have = 0
    if given(speed):
        have |= HAVE_SPEED
    if given(mach):
        have |= HAVE_MACH
    if given(alpha_dot):
        have |= HAVE_ADOT
    if given(q):
        have |= HAVE_Q
    if given(q_dot):
        have |= HAVE_QDOT
    h0 = saved.shape[1] - HIST_SIZE
    for i in range(n):
        row = u[i]
        row[U_ALPHA] = value_at(alpha, i)
        if have & HAVE_SPEED:
            row[U_SPEED] = value_at(speed, i)
        if have & HAVE_MACH:
            row[U_MACH] = value_at(mach, i)
        if have & HAVE_ADOT:
            row[U_ALPHA_DOT] = value_at(alpha_dot, i)
        if have & HAVE_Q:
            row[U_Q] = value_at(q, i)
        if have & HAVE_QDOT:
            row[U_Q_DOT] = value_at(q_dot, i)
        row[U_DT] = 0.0 if restart else dt
        for j in range(HIST_SIZE):
            saved[i, h0 + j] = hist[i, j]
    stepper_rows(u, hist, chord, have, order, sound)
    code = STEP_OK
    for i in range(n):  # the first section with a non-finite input, else the first out of range
        finite = True
        for j in range(u.shape[1]):
            finite = finite and math.isfinite(u[i, j])
        if not finite:
            code = STEP_NON_FINITE
            ctl[C_WHERE] = i
            break
    if code == STEP_OK:
        for i in range(n):
            if u[i, U_MACH] >= 1.0 or u[i, U_SPEED] < 0.0:
                code = STEP_OUT_OF_RANGE
                ctl[C_WHERE] = i
                break
    if code == STEP_OK and not restart and math.isfinite(limit):
        worst = 0
        ds_max = -math.inf
        for i in range(n):
            ds = 2.0 * u[i, U_SPEED] * dt / chord[i]
            if ds > ds_max:
                ds_max = ds
                worst = i
        if ds_max > limit:
            code = STEP_TOO_LARGE
            ctl[C_WHERE] = worst
    if code != STEP_OK:
        ctl[C_ERROR] = code
        for i in range(n):
            for j in range(HIST_SIZE):
                hist[i, j] = saved[i, h0 + j]
    return code


@njit_seq
def stepper_save(x, saved) -> None:
    """Copy the states ``x`` into the leading columns of ``saved`` (before a step that is not committed)."""
    for i in range(x.shape[0]):
        for j in range(x.shape[1]):
            saved[i, j] = x[i, j]


@njit_seq
def stepper_finish(x, hist, saved, ctl, clock, dt, restart, commit) -> None:
    """After the model's step: a start resets the clock (``clock[0]``, ``ctl[C_STEPS]``), a committed step
    advances it, a step that is not committed puts the states and the rate history back from ``saved``."""
    if restart:
        ctl[C_STARTED] = 1
        ctl[C_STEPS] = 0
        clock[0] = 0.0
    elif commit:
        ctl[C_STEPS] += 1
        clock[0] += dt
    else:
        ns = x.shape[1]
        for i in range(x.shape[0]):
            for j in range(ns):
                x[i, j] = saved[i, j]
            for j in range(HIST_SIZE):
                hist[i, j] = saved[i, ns + j]
