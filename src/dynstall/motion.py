"""Prescribed motions: the time histories of angle of attack, pitch rate, speed and Mach number.

Every motion samples to a :class:`Kinematics` record that the models consume.  Conventions:

* ``alpha`` is the angle of attack at the quarter chord [rad], including the angle induced by
  plunge (``atan(h_dot / U)``, ``h`` positive down) and by pitching about an axis other than the
  quarter chord (``theta_dot c (1/4 - x_p) / U``, see :func:`quarter_chord_alpha`).
* ``pitch_rate`` is the rotation rate of the section ``d theta/dt`` [rad/s]; the models form the
  non-dimensional pitch rate ``q = pitch_rate c / U`` (Leishman & Crouse 1989 nomenclature).
* ``alpha_dot`` is ``d alpha/dt`` of the quarter-chord angle [rad/s].
* reduced frequency ``k = omega c / (2 U)``.

Speed of sound defaults to 340.3 m/s (ISA sea level).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .errors import DynstallWarning, MotionError

DEG = math.pi / 180.0
SPEED_OF_SOUND = 340.3
#: Mach number from which a warning is given: the compressible indicial functions of the attached-flow models
#: (Leishman 1988; Leishman & Beddoes 1989) are subsonic approximations, fitted up to about M = 0.8.
MACH_WARNING = 0.85
#: Largest absolute angle [deg] of a prescribed mean, amplitude or steady angle (beyond it the input is a mistake).
MAX_ANGLE_DEG = 360.0
#: Largest absolute angle [deg] of a ramp end or a tabulated sample (ten turns).
MAX_WOUND_ANGLE_DEG = 3600.0
#: Range of the pitch axis [fraction of chord from the leading edge].
PITCH_AXIS_RANGE = (-10.0, 10.0)


@dataclass(frozen=True)
class Kinematics:
    """Sampled inputs of a simulation (one row per time step).

    Attributes
    ----------
    t : ndarray
        Time [s], strictly increasing.
    alpha : ndarray
        Angle of attack at the quarter chord [rad].
    alpha_dot : ndarray
        Rate of ``alpha`` [rad/s].
    pitch_rate : ndarray
        Pitch (rotation) rate of the section [rad/s].
    speed : ndarray
        Relative speed [m/s].
    mach : ndarray
        Mach number [-].
    chord : float
        Chord [m].
    period : float or None
        Period of a periodic motion [s]; ``None`` otherwise.
    phase_deg : ndarray or None
        Phase ``omega t`` [deg] of a periodic motion (``alpha = mean + amp sin(phase)`` for pitch).
    flap, flap_rate, flap_acc : ndarray or None
        Trailing-edge flap deflection [rad] (positive trailing edge down), its rate [rad/s] and acceleration
        [rad/s^2]; ``None``: no flap (held at zero).  See :mod:`dynstall.flap`.
    """

    t: np.ndarray
    alpha: np.ndarray
    alpha_dot: np.ndarray
    pitch_rate: np.ndarray
    speed: np.ndarray
    mach: np.ndarray
    chord: float
    period: float | None = None
    phase_deg: np.ndarray | None = None
    flap: np.ndarray | None = None
    flap_rate: np.ndarray | None = None
    flap_acc: np.ndarray | None = None

    def __post_init__(self):
        n = self.t.size
        flaps = [k for k in ("flap", "flap_rate", "flap_acc") if getattr(self, k) is not None]
        if flaps and len(flaps) != 3:
            raise MotionError(f"give flap, flap_rate and flap_acc together (got only {', '.join(flaps)})")
        for name in ("alpha", "alpha_dot", "pitch_rate", "speed", "mach", *flaps):
            arr = getattr(self, name)
            if arr.shape != (n,):
                raise MotionError(f"{name} has shape {arr.shape}; expected ({n},) like t")
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                i = int(bad[0])
                raise MotionError(f"{name} is not finite ({arr[i]}) at sample {i} (t = {self.t[i]:g} s)")
        if n < 2:
            raise MotionError(f"a motion needs at least 2 time samples, got {n}")
        if np.any(np.diff(self.t) <= 0):
            i = int(np.flatnonzero(np.diff(self.t) <= 0)[0])
            raise MotionError(
                f"time must be strictly increasing; t[{i}] = {self.t[i]:g}, t[{i + 1}] = {self.t[i + 1]:g}"
            )
        if not (self.chord > 0 and math.isfinite(self.chord)):
            raise MotionError(f"chord must be a positive length in metres, got {self.chord}")
        if np.any(self.speed < 0):
            i = int(np.flatnonzero(self.speed < 0)[0])
            raise MotionError(f"speed must be >= 0 m/s, got {self.speed[i]:g} at t = {self.t[i]:g} s")
        if np.any(self.mach >= 1.0):
            i = int(np.argmax(self.mach))
            raise MotionError(
                f"Mach number must be below 1 (subsonic models), got M = {self.mach[i]:.4g} at t = {self.t[i]:g} s"
            )
        if n and np.max(self.mach) >= MACH_WARNING:
            import warnings

            i = int(np.argmax(self.mach))
            warnings.warn(
                f"Mach number {self.mach[i]:.3g} at t = {self.t[i]:g} s is at or above {MACH_WARNING}: beyond the "
                "range of the compressible indicial theory the attached-flow models use (Leishman, J. Aircraft "
                "25(10) 1988; Leishman & Beddoes, JAHS 34(3) 1989); results there are extrapolations",
                DynstallWarning,
                stacklevel=3,
            )

    @property
    def n(self) -> int:
        """Number of samples."""
        return self.t.size

    @property
    def dt(self) -> np.ndarray:
        """Time steps [s] (length n - 1)."""
        return np.diff(self.t)


# ----------------------------------------------------------------------------- the formulas of the motions
# Written once, for numpy arrays (``Motion.sample``) and for the scalars of the compiled input rows alike
# (:mod:`dynstall.kernels.inputs` compiles these same functions): numpy ufuncs on a float are the functions the
# compiled code calls, so a row made in the kernel is the sampled row to the last bit.
def quarter_chord_alpha(theta, theta_dot, speed, chord: float, pitch_axis: float):
    """Angle at the quarter chord of a section pitching about ``pitch_axis`` (fraction of chord from LE).

    A point at ``x`` (chords from the leading edge) of a section rotating nose-up at ``theta_dot`` about
    ``x_p`` moves up at ``theta_dot c (x_p - x)``, which induces ``theta_dot c (x - x_p) / U``; at the
    quarter chord this is ``theta_dot c (1/4 - x_p) / U`` (Theodorsen kinematics, NACA Report 496, 1935).
    """
    return theta + theta_dot * chord * (0.25 - pitch_axis) / np.maximum(speed, 1e-12)


def quarter_chord_alpha_rate(theta_dot, theta_ddot, speed, chord: float, pitch_axis: float):
    """Rate of :func:`quarter_chord_alpha` at constant ``speed``: ``theta_dot + theta_ddot c (1/4 - x_p) / U``."""
    return theta_dot + theta_ddot * chord * (0.25 - pitch_axis) / speed


def harmonic_pitch(phase, mean_deg: float, amplitude_deg: float, omega: float):
    """``theta = mean + amplitude sin(phase)`` [deg] at circular frequency ``omega`` [rad/s]: the angle, rate and
    acceleration ``(theta, theta_dot, theta_ddot)`` [rad, rad/s, rad/s^2]."""
    s = np.sin(phase)
    theta = (mean_deg + amplitude_deg * s) * DEG
    theta_dot = amplitude_deg * DEG * omega * np.cos(phase)
    theta_ddot = -amplitude_deg * DEG * omega * omega * s
    return theta, theta_dot, theta_ddot


def plunge_angle(alpha, alpha_dot, phase, amplitude: float, chord: float, omega: float, speed):
    """``alpha`` and its rate with the angle ``atan(h_dot / U)`` of a plunge ``h = h0 c sin(phase)`` (positive
    down; ``amplitude`` ``h0`` in chords) added: ``alpha + atan(h_dot / U)``, ``alpha_dot + (h_ddot / U) /
    (1 + (h_dot / U)^2)``."""
    h_dot = amplitude * chord * omega * np.cos(phase)
    h_ddot = -amplitude * chord * omega * omega * np.sin(phase)
    return alpha + np.arctan(h_dot / speed), alpha_dot + (h_ddot / speed) / (1.0 + (h_dot / speed) ** 2)


def harmonic_mach(phase, mean: float, amplitude: float):
    """Mach number ``M = mean + amplitude sin(phase)`` of :class:`HarmonicMotion`."""
    return mean + amplitude * np.sin(phase)


def pitching_section(t, theta, theta_dot, speed, mach, chord, pitch_axis, period=None, phase_deg=None) -> Kinematics:
    """Kinematics of a section pitching by ``theta(t)`` about ``pitch_axis`` at ``speed(t)``.

    The quarter-chord angle follows :func:`quarter_chord_alpha`; its rate is a second-order finite difference.
    """
    speed = np.broadcast_to(np.asarray(speed, dtype=float), np.shape(t)).copy()
    mach = np.broadcast_to(np.asarray(mach, dtype=float), np.shape(t)).copy()
    alpha = quarter_chord_alpha(theta, theta_dot, speed, chord, pitch_axis)
    return Kinematics(
        t=t,
        alpha=alpha,
        alpha_dot=np.gradient(alpha, t),
        pitch_rate=theta_dot,
        speed=speed,
        mach=mach,
        chord=chord,
        period=period,
        phase_deg=phase_deg,
    )


class Motion(ABC):
    """Base class of prescribed motions."""

    #: name used in case files (``[motion] type = ...``)
    type_name: str = ""

    @abstractmethod
    def sample(self) -> Kinematics:
        """Return the time histories of the motion."""

    def describe(self) -> dict:
        """Plain-data description (stored in result metadata)."""
        d = {"type": self.type_name}
        d.update({k: v for k, v in asdict(self).items() if not isinstance(v, np.ndarray)})  # type: ignore[arg-type]
        return d


def _speed_and_mach(mach, speed_m_s, speed_of_sound) -> tuple[float, float]:
    if not (speed_of_sound > 0 and math.isfinite(speed_of_sound)):
        raise MotionError(f"speed_of_sound must be positive, got {speed_of_sound} m/s")
    if (mach is None) == (speed_m_s is None):
        raise MotionError("give exactly one of mach and speed_m_s (got both or neither)")
    if mach is not None:
        if not (0 < mach < 1):
            raise MotionError(
                f"mach must be in (0, 1) for these subsonic models, got {mach}"
                + (" (a section needs a flow: its reduced frequency, rates and loads are per unit speed)" if mach == 0
                   else "")
            )  # fmt: skip
        return mach * speed_of_sound, mach
    if not (speed_m_s > 0 and math.isfinite(speed_m_s)):
        raise MotionError(f"speed_m_s must be positive for this motion, got {speed_m_s}")
    m = speed_m_s / speed_of_sound
    if m >= 1:
        raise MotionError(f"speed {speed_m_s} m/s is Mach {m:.3f} >= 1 at speed of sound {speed_of_sound} m/s")
    return speed_m_s, m


def _check_positive(**kw):
    for k, v in kw.items():
        if not (v > 0 and math.isfinite(v)):
            raise MotionError(f"{k} must be positive, got {v}")


def _check_count(name: str, value, minimum: int) -> int:
    """``value`` as an int if it is a whole number >= ``minimum`` (one-line error naming it otherwise)."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)
    if not ok or not math.isfinite(value) or value != int(value) or value < minimum:
        raise MotionError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _check_angles(limit: float = MAX_ANGLE_DEG, **kw):
    for k, v in kw.items():
        if not math.isfinite(v) or abs(v) > limit:
            raise MotionError(f"{k} must be a finite angle within +-{limit:g} deg, got {v!r}")


def _check_pitch_axis(value):
    lo, hi = PITCH_AXIS_RANGE
    if not (math.isfinite(value) and lo <= value <= hi):
        raise MotionError(
            f"pitch_axis must be a fraction of the chord from the leading edge within [{lo:g}, {hi:g}], got {value!r}"
        )


def check_run_size(samples: float, what: str) -> None:
    """Refuse a motion of ``samples`` time samples whose run would exceed the memory limit (:mod:`dynstall.limits`)."""
    from .limits import BYTES_PER_STEP, check_memory

    check_memory(
        float(samples) * BYTES_PER_STEP,
        f"a run of {samples:.4g} time steps ({what})",
        "use fewer cycles or steps (dynstall run --keep-every and --last-cycles thin only what is written)",
        MotionError,
    )


@dataclass(frozen=True)
class SinusoidalPitch(Motion):
    """Sinusoidal pitch ``alpha = mean + amplitude sin(omega t)`` about ``pitch_axis``, optional plunge.

    Parameters
    ----------
    mean_deg, amplitude_deg : float
        Mean and amplitude of the pitch angle [deg].
    reduced_frequency : float
        ``k = omega c / (2 U)`` [-].
    mach, speed_m_s : float
        Give one: Mach number or speed [m/s].
    chord_m : float
        Chord [m].
    pitch_axis : float
        Pitch axis, fraction of chord from the leading edge (0.25: quarter chord).
    cycles, steps_per_cycle : int
        Length and resolution of the time grid.
    speed_of_sound : float
        [m/s].
    plunge_amplitude : float
        Plunge amplitude in chords (``h = h0 c sin(omega t + plunge_phase)``, positive down).
    plunge_phase_deg : float
        Phase of the plunge relative to pitch [deg].
    """

    mean_deg: float = 0.0
    amplitude_deg: float = 0.0
    reduced_frequency: float = 0.1
    mach: float | None = None
    speed_m_s: float | None = None
    chord_m: float = 1.0
    pitch_axis: float = 0.25
    cycles: int = 6
    steps_per_cycle: int = 720
    speed_of_sound: float = SPEED_OF_SOUND
    plunge_amplitude: float = 0.0
    plunge_phase_deg: float = 0.0
    type_name: str = field(default="sinusoidal-pitch", init=False, repr=False)

    def __post_init__(self):
        _check_positive(reduced_frequency=self.reduced_frequency, chord_m=self.chord_m)
        cycles = _check_count("cycles", self.cycles, 1)
        spc = _check_count("steps_per_cycle", self.steps_per_cycle, 8)
        _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)
        for name in ("mean_deg", "amplitude_deg", "pitch_axis", "plunge_amplitude", "plunge_phase_deg"):
            if not math.isfinite(getattr(self, name)):
                raise MotionError(f"{name} must be finite, got {getattr(self, name)}")
        _check_angles(mean_deg=self.mean_deg, amplitude_deg=self.amplitude_deg)
        _check_pitch_axis(self.pitch_axis)
        check_run_size(cycles * spc + 1, f"cycles = {self.cycles} x steps_per_cycle = {self.steps_per_cycle}")

    @property
    def speed(self) -> float:
        """Free-stream speed [m/s]."""
        return _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)[0]

    @property
    def omega(self) -> float:
        """Circular frequency [rad/s]."""
        return 2.0 * self.reduced_frequency * self.speed / self.chord_m

    @property
    def period(self) -> float:
        """Period [s]."""
        return 2.0 * math.pi / self.omega

    def sample(self) -> Kinematics:
        u, m = _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)
        n = int(self.cycles) * int(self.steps_per_cycle)
        phase = np.arange(n + 1) * (2.0 * math.pi / self.steps_per_cycle)
        w = self.omega
        t = phase / w
        theta, theta_dot, theta_ddot = harmonic_pitch(phase, self.mean_deg, self.amplitude_deg, w)
        speed = np.full(n + 1, u)
        alpha = quarter_chord_alpha(theta, theta_dot, speed, self.chord_m, self.pitch_axis)
        alpha_dot = quarter_chord_alpha_rate(theta_dot, theta_ddot, u, self.chord_m, self.pitch_axis)
        if self.plunge_amplitude:
            ph = phase + self.plunge_phase_deg * DEG
            alpha, alpha_dot = plunge_angle(alpha, alpha_dot, ph, self.plunge_amplitude, self.chord_m, w, u)
        return Kinematics(
            t=t,
            alpha=alpha,
            alpha_dot=alpha_dot,
            pitch_rate=theta_dot,
            speed=speed,
            mach=np.full(n + 1, m),
            chord=self.chord_m,
            period=self.period,
            phase_deg=np.degrees(phase),
        )


@dataclass(frozen=True)
class SinusoidalPlunge(Motion):
    """Plunge at fixed pitch: ``h = h0 c sin(omega t)`` (positive down), angle ``mean + atan(h_dot/U)``.

    ``plunge_amplitude`` is in chords; ``k = omega c / (2U)``.  ``equivalent_amplitude_deg`` gives the
    induced-angle amplitude ``atan(2 k h0)``.
    """

    mean_deg: float = 0.0
    plunge_amplitude: float = 0.1
    reduced_frequency: float = 0.1
    mach: float | None = None
    speed_m_s: float | None = None
    chord_m: float = 1.0
    cycles: int = 6
    steps_per_cycle: int = 720
    speed_of_sound: float = SPEED_OF_SOUND
    type_name: str = field(default="plunge", init=False, repr=False)

    def __post_init__(self):
        SinusoidalPitch.__post_init__(self._as_pitch())

    def _as_pitch(self) -> SinusoidalPitch:
        # Plunge leading pitch by -90 deg puts the peak induced angle at phase 0 -> alpha = mean + A sin(phase).
        return SinusoidalPitch(
            mean_deg=self.mean_deg,
            amplitude_deg=0.0,
            reduced_frequency=self.reduced_frequency,
            mach=self.mach,
            speed_m_s=self.speed_m_s,
            chord_m=self.chord_m,
            cycles=self.cycles,
            steps_per_cycle=self.steps_per_cycle,
            speed_of_sound=self.speed_of_sound,
            plunge_amplitude=self.plunge_amplitude,
            plunge_phase_deg=-90.0,
        )

    @property
    def equivalent_amplitude_deg(self) -> float:
        """Amplitude of the induced angle ``atan(2 k h0)`` [deg]."""
        return math.degrees(math.atan(2 * self.reduced_frequency * self.plunge_amplitude))

    @property
    def period(self) -> float:
        return self._as_pitch().period

    def sample(self) -> Kinematics:
        return self._as_pitch().sample()


@dataclass(frozen=True)
class Ramp(Motion):
    """Constant-rate pitch ramp about ``pitch_axis`` from ``alpha_start_deg`` to ``alpha_end_deg``.

    The rate is given either as ``rate_deg_s`` or as the reduced pitch rate ``r = alpha_dot c / (2U)``.
    ``hold_before_s`` and ``hold_after_s`` add constant-angle segments.  ``steps`` samples the ramp.
    """

    alpha_start_deg: float = 0.0
    alpha_end_deg: float = 30.0
    rate_deg_s: float | None = None
    reduced_rate: float | None = None
    mach: float | None = None
    speed_m_s: float | None = None
    chord_m: float = 1.0
    pitch_axis: float = 0.25
    steps: int = 2000
    hold_before_s: float = 0.0
    hold_after_s: float = 0.0
    speed_of_sound: float = SPEED_OF_SOUND
    type_name: str = field(default="ramp", init=False, repr=False)

    def __post_init__(self):
        _check_positive(chord_m=self.chord_m)
        u, _ = _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)
        if (self.rate_deg_s is None) == (self.reduced_rate is None):
            raise MotionError("give exactly one of rate_deg_s and reduced_rate for a ramp")
        _check_angles(MAX_WOUND_ANGLE_DEG, alpha_start_deg=self.alpha_start_deg, alpha_end_deg=self.alpha_end_deg)
        _check_pitch_axis(self.pitch_axis)
        if not math.isfinite(self.rate_s) or self.rate_s == 0:
            raise MotionError(f"ramp rate must be finite and non-zero, got {self.rate_s / DEG:g} deg/s")
        steps = _check_count("steps", self.steps, 2)
        if not (self.hold_before_s >= 0 and self.hold_after_s >= 0) or not math.isfinite(
            self.hold_before_s + self.hold_after_s
        ):
            raise MotionError(f"hold times must be >= 0 s, got {self.hold_before_s} and {self.hold_after_s}")
        if self.alpha_end_deg != self.alpha_start_deg:
            dt = (self.alpha_end_deg - self.alpha_start_deg) * DEG / self.rate_s / steps
            if dt > 0:
                holds = (self.hold_before_s + self.hold_after_s) / dt
                check_run_size(steps + holds + 1, f"steps = {self.steps} plus the holds")
        if (self.alpha_end_deg - self.alpha_start_deg) * self.rate_s < 0:
            raise MotionError(
                f"ramp from {self.alpha_start_deg} to {self.alpha_end_deg} deg needs a rate of that sign, "
                f"got {self.rate_s / DEG:g} deg/s"
            )

    @property
    def rate_s(self) -> float:
        """Pitch rate [rad/s]."""
        if self.rate_deg_s is not None:
            return self.rate_deg_s * DEG
        u, _ = _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)
        sign = 1.0 if self.alpha_end_deg >= self.alpha_start_deg else -1.0
        return sign * abs(self.reduced_rate) * 2.0 * u / self.chord_m if self.reduced_rate else 0.0

    @property
    def period(self) -> None:
        return None

    def sample(self) -> Kinematics:
        u, m = _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)
        rate = self.rate_s
        t_ramp = (self.alpha_end_deg - self.alpha_start_deg) * DEG / rate
        dt = t_ramp / self.steps
        n_before = int(round(self.hold_before_s / dt))
        n_after = int(round(self.hold_after_s / dt))
        t = np.arange(n_before + self.steps + n_after + 1) * dt
        tr = np.clip(t - n_before * dt, 0.0, t_ramp)
        theta = self.alpha_start_deg * DEG + rate * tr
        on = (t >= n_before * dt - 1e-12 * dt) & (t < n_before * dt + t_ramp - 1e-9 * dt)
        theta_dot = np.where(on, rate, 0.0)
        return pitching_section(t, theta, theta_dot, u, m, self.chord_m, self.pitch_axis)


@dataclass(frozen=True)
class HarmonicMotion(Motion):
    """First-harmonic pitch with time-varying speed (rotor-section-like or OA209-type cases).

    ``alpha = alpha_mean + alpha_amp sin(psi + alpha_phase)``, ``M = mach_mean + mach_amp sin(psi + mach_phase)``,
    ``psi = 2 pi frequency t``.  Example (the OA209 section of a URANS study at varying Mach number):
    ``alpha = 13 - 7 sin psi`` deg, ``M = 0.5 + 0.2 sin psi``, 7 Hz, ``c = 0.3`` m: ``alpha_mean_deg=13,
    alpha_amp_deg=-7, mach_mean=0.5, mach_amp=0.2, frequency_hz=7, chord_m=0.3``.  The pitch is about ``pitch_axis``.
    """

    frequency_hz: float = 7.0
    alpha_mean_deg: float = 13.0
    alpha_amp_deg: float = -7.0
    alpha_phase_deg: float = 0.0
    mach_mean: float = 0.5
    mach_amp: float = 0.2
    mach_phase_deg: float = 0.0
    chord_m: float = 0.3
    pitch_axis: float = 0.25
    cycles: int = 6
    steps_per_cycle: int = 720
    speed_of_sound: float = SPEED_OF_SOUND
    type_name: str = field(default="harmonic", init=False, repr=False)

    def __post_init__(self):
        _check_positive(frequency_hz=self.frequency_hz, chord_m=self.chord_m, speed_of_sound=self.speed_of_sound)
        lo = self.mach_mean - abs(self.mach_amp)
        hi = self.mach_mean + abs(self.mach_amp)
        if lo <= 0:
            raise MotionError(f"Mach number must stay positive; mach_mean - |mach_amp| = {lo:g}")
        if hi >= 1:
            raise MotionError(f"Mach number must stay below 1; mach_mean + |mach_amp| = {hi:g}")
        cycles = _check_count("cycles", self.cycles, 1)
        spc = _check_count("steps_per_cycle", self.steps_per_cycle, 8)
        _check_angles(alpha_mean_deg=self.alpha_mean_deg, alpha_amp_deg=self.alpha_amp_deg)
        _check_pitch_axis(self.pitch_axis)
        check_run_size(cycles * spc + 1, f"cycles = {self.cycles} x steps_per_cycle = {self.steps_per_cycle}")

    @property
    def period(self) -> float:
        return 1.0 / self.frequency_hz

    def sample(self) -> Kinematics:
        n = int(self.cycles) * int(self.steps_per_cycle)
        w = 2.0 * math.pi * self.frequency_hz
        psi = np.arange(n + 1) * (2.0 * math.pi / self.steps_per_cycle)
        t = psi / w
        pa = psi + self.alpha_phase_deg * DEG
        theta, theta_dot, _ = harmonic_pitch(pa, self.alpha_mean_deg, self.alpha_amp_deg, w)
        mach = harmonic_mach(psi + self.mach_phase_deg * DEG, self.mach_mean, self.mach_amp)
        speed = mach * self.speed_of_sound
        return pitching_section(
            t,
            theta,
            theta_dot,
            speed,
            mach,
            self.chord_m,
            self.pitch_axis,
            period=self.period,
            phase_deg=np.degrees(psi),
        )


@dataclass(frozen=True)
class Tabulated(Motion):
    """Measured or user-given time series ``alpha(t)`` (and optionally speed or Mach).

    Angles are pitch angles about ``pitch_axis``; rates are central finite differences
    (``numpy.gradient``, second order).  ``period`` may be given for periodic data (last-cycle metrics).
    """

    t_s: tuple = ()
    alpha_deg: tuple = ()
    speed_m_s: tuple | float | None = None
    mach: tuple | float | None = None
    chord_m: float = 1.0
    pitch_axis: float = 0.25
    speed_of_sound: float = SPEED_OF_SOUND
    period_s: float | None = None
    source: str = ""
    type_name: str = field(default="tabulated", init=False, repr=False)

    def __post_init__(self):
        t = np.asarray(self.t_s, dtype=float)
        a = np.asarray(self.alpha_deg, dtype=float)
        if t.ndim != 1 or a.shape != t.shape:
            raise MotionError(f"t_s and alpha_deg must be 1-D of the same length, got {t.shape} and {a.shape}")
        if t.size < 3:
            raise MotionError(f"a tabulated motion needs at least 3 samples, got {t.size}")
        for name, arr in (("t_s", t), ("alpha_deg", a)):
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise MotionError(
                    f"{name} is not finite ({arr[bad[0]]}) at sample {int(bad[0])}"
                    + (f" of {self.source}" if self.source else "")
                )
        if np.any(np.diff(t) <= 0):
            i = int(np.flatnonzero(np.diff(t) <= 0)[0])
            raise MotionError(f"t_s must be strictly increasing; t[{i}] = {t[i]:g}, t[{i + 1}] = {t[i + 1]:g}")
        if (self.speed_m_s is None) == (self.mach is None):
            raise MotionError("give exactly one of speed_m_s and mach for a tabulated motion")
        _check_positive(chord_m=self.chord_m)
        _check_pitch_axis(self.pitch_axis)
        big = np.flatnonzero(np.abs(a) > MAX_WOUND_ANGLE_DEG)
        if big.size:
            raise MotionError(
                f"alpha_deg must stay within +-{MAX_WOUND_ANGLE_DEG:g} deg, got {a[big[0]]:g} at sample {int(big[0])}"
                + (f" of {self.source}" if self.source else "")
            )

    @classmethod
    def from_csv(cls, path: str | Path, **kwargs) -> Tabulated:
        """Read ``t_s, alpha_deg[, speed_m_s | mach]`` columns from a CSV file."""
        from .io.csv import read_table

        cols, _, _ = read_table(path, required=("t_s", "alpha_deg"))
        extra = {}
        if "speed_m_s" in cols and "speed_m_s" not in kwargs and "mach" not in kwargs:
            extra["speed_m_s"] = tuple(cols["speed_m_s"])
        elif "mach" in cols and "mach" not in kwargs and "speed_m_s" not in kwargs:
            extra["mach"] = tuple(cols["mach"])
        return cls(t_s=tuple(cols["t_s"]), alpha_deg=tuple(cols["alpha_deg"]), source=str(path), **extra, **kwargs)

    @property
    def period(self) -> float | None:
        return self.period_s

    def describe(self) -> dict:
        return {
            "type": self.type_name,
            "source": self.source,
            "samples": len(self.t_s),
            "chord_m": self.chord_m,
            "pitch_axis": self.pitch_axis,
            "period_s": self.period_s,
        }

    def sample(self) -> Kinematics:
        t = np.asarray(self.t_s, dtype=float)
        n = t.size
        if self.mach is not None:
            mach = np.broadcast_to(np.asarray(self.mach, dtype=float), (n,)).copy()
            speed = mach * self.speed_of_sound
        else:
            speed = np.broadcast_to(np.asarray(self.speed_m_s, dtype=float), (n,)).copy()
            mach = speed / self.speed_of_sound
        theta = np.asarray(self.alpha_deg, dtype=float) * DEG
        theta_dot = np.gradient(theta, t)
        phase = None
        if self.period_s:
            phase = np.degrees(2 * math.pi * t / self.period_s)
        return pitching_section(
            t, theta, theta_dot, speed, mach, self.chord_m, self.pitch_axis, period=self.period_s, phase_deg=phase
        )


@dataclass(frozen=True)
class Steady(Motion):
    """Constant angle of attack held for ``duration_s`` (settling checks)."""

    alpha_deg: float = 0.0
    mach: float | None = None
    speed_m_s: float | None = None
    chord_m: float = 1.0
    duration_s: float = 1.0
    steps: int = 1000
    speed_of_sound: float = SPEED_OF_SOUND
    type_name: str = field(default="steady", init=False, repr=False)

    def __post_init__(self):
        _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)
        _check_positive(chord_m=self.chord_m, duration_s=self.duration_s)
        _check_angles(alpha_deg=self.alpha_deg)
        check_run_size(_check_count("steps", self.steps, 1) + 1, f"steps = {self.steps}")

    @property
    def period(self) -> None:
        return None

    def sample(self) -> Kinematics:
        u, m = _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)
        t = np.linspace(0.0, self.duration_s, self.steps + 1)
        z = np.zeros_like(t)
        return Kinematics(
            t=t,
            alpha=np.full_like(t, self.alpha_deg * DEG),
            alpha_dot=z,
            pitch_rate=z.copy(),
            speed=np.full_like(t, u),
            mach=np.full_like(t, m),
            chord=self.chord_m,
        )
