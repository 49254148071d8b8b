"""Prescribed trailing-edge flap deflections: the flap angle ``beta(t)``, its rate and acceleration over a motion.

A flap schedule is sampled on the time samples of a motion (:class:`FlappedMotion`, :func:`with_flap`) into the
``flap``, ``flap_rate`` and ``flap_acc`` fields of :class:`~dynstall.motion.Kinematics`, which become the flap
columns of the model input rows (:data:`dynstall.models.base.U_COLUMNS`).  Convention: ``beta`` positive trailing
edge down (the lift-increasing direction), in degrees at the interface and radians in the rows.  Only models with
flap terms (``ateflap``) accept a non-zero flap; the others refuse it.  A flap driven by a controller, step by step,
goes through :class:`dynstall.kernels.stepper.Stepper` (its ``flap`` argument).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .errors import MotionError
from .motion import Kinematics, Motion

DEG = math.pi / 180.0
#: Largest flap deflection [deg] a schedule may prescribe.
MAX_FLAP_DEG = 90.0


def sinusoidal_flap(phase, mean: float, amplitude: float, omega: float):
    """``beta = mean + amplitude sin(phase)`` [rad] at circular frequency ``omega`` [rad/s]: the deflection, rate
    and acceleration ``(beta, beta_dot, beta_ddot)``, for numpy arrays (:meth:`SinusoidalFlap.sample_on`) and for
    the scalars of the compiled input rows alike (:func:`dynstall.kernels.inputs.harmonic_flap` compiles it)."""
    s = np.sin(phase)
    return mean + amplitude * s, amplitude * omega * np.cos(phase), -amplitude * omega * omega * s


@dataclass(frozen=True)
class SinusoidalFlap:
    """``beta = mean_deg + amplitude_deg sin(omega t + phase_deg)``.

    ``frequency_hz`` defaults to the frequency of the periodic motion it is applied to (then the phase is taken
    against the motion's own phase, so ``phase_deg = 0`` deflects the flap in phase with a sinusoidal pitch).
    """

    amplitude_deg: float = 0.0
    phase_deg: float = 0.0
    mean_deg: float = 0.0
    frequency_hz: float | None = None
    type_name: str = field(default="sinusoidal", init=False, repr=False)

    def __post_init__(self):
        for name in ("amplitude_deg", "phase_deg", "mean_deg"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise MotionError(f"flap {name} must be a finite number, got {v!r}")
        if abs(self.mean_deg) + abs(self.amplitude_deg) > MAX_FLAP_DEG:
            raise MotionError(
                f"flap deflection |mean_deg| + |amplitude_deg| = {abs(self.mean_deg) + abs(self.amplitude_deg):g} deg "
                f"exceeds {MAX_FLAP_DEG:g} deg"
            )
        if self.frequency_hz is not None and not (self.frequency_hz > 0 and math.isfinite(self.frequency_hz)):
            raise MotionError(f"flap frequency_hz must be positive, got {self.frequency_hz}")

    def sample(self, kin: Kinematics) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(beta, beta_dot, beta_ddot)`` [rad, rad/s, rad/s^2] on the samples of ``kin``."""
        return self.sample_on(kin.t, kin.period, kin.phase_deg)

    def sample_on(
        self, t: np.ndarray, period: float | None = None, phase_deg: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(beta, beta_dot, beta_ddot)`` at times ``t`` [s] of a motion of period ``period`` [s] (None: not
        periodic) and phase ``phase_deg`` (None: ``omega t``); :meth:`sample` with a motion's samples.  The batch
        kernels generate the same numbers inside the kernel (:func:`dynstall.kernels.inputs.harmonic_flap`)."""
        if self.frequency_hz is not None:
            w = 2.0 * math.pi * self.frequency_hz
            phase = w * t
        elif period:
            w = 2.0 * math.pi / period
            phase = np.radians(phase_deg) if phase_deg is not None else w * t
        elif self.amplitude_deg == 0.0:
            w, phase = 0.0, np.zeros_like(t)
        else:
            raise MotionError("a sinusoidal flap on a motion without a period needs frequency_hz")
        return sinusoidal_flap(phase + self.phase_deg * DEG, self.mean_deg * DEG, self.amplitude_deg * DEG, w)

    def describe(self) -> dict:
        return {k: v for k, v in dataclasses.asdict(self).items()}


@dataclass(frozen=True)
class TabulatedFlap:
    """A flap angle given at times ``t_s`` [s], linearly interpolated onto the motion's samples.

    Rate and acceleration by second-order finite differences (``numpy.gradient``) on the motion's samples.  The
    table must cover the motion's time span (it is not extrapolated).
    """

    t_s: tuple = ()
    flap_deg: tuple = ()
    source: str = ""
    type_name: str = field(default="tabulated", init=False, repr=False)

    def __post_init__(self):
        t = np.asarray(self.t_s, dtype=float)
        b = np.asarray(self.flap_deg, dtype=float)
        where = f" ({self.source})" if self.source else ""
        if t.ndim != 1 or b.shape != t.shape or t.size < 2:
            raise MotionError(f"flap t_s and flap_deg must be 1-D of one length >= 2{where}, got {t.shape}, {b.shape}")
        for name, arr in (("t_s", t), ("flap_deg", b)):
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise MotionError(f"flap {name} is not finite ({arr[bad[0]]}) at sample {int(bad[0])}{where}")
        if np.any(np.diff(t) <= 0):
            i = int(np.flatnonzero(np.diff(t) <= 0)[0])
            raise MotionError(f"flap t_s must be strictly increasing; t[{i}] = {t[i]:g}, t[{i + 1}] = {t[i + 1]:g}")
        big = np.flatnonzero(np.abs(b) > MAX_FLAP_DEG)
        if big.size:
            raise MotionError(
                f"flap_deg must stay within +-{MAX_FLAP_DEG:g} deg, got {b[big[0]]:g} at sample {int(big[0])}{where}"
            )

    def sample(self, kin: Kinematics) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.asarray(self.t_s, dtype=float)
        tol = 1e-9 * max(1.0, abs(float(kin.t[-1])))
        if kin.t[0] < t[0] - tol or kin.t[-1] > t[-1] + tol:
            raise MotionError(
                f"the flap table covers t = {t[0]:g}..{t[-1]:g} s but the motion runs over "
                f"{kin.t[0]:g}..{kin.t[-1]:g} s; the flap table is not extrapolated"
            )
        beta = np.interp(kin.t, t, np.asarray(self.flap_deg, dtype=float)) * DEG
        order = 2 if kin.n >= 3 else 1
        rate = np.gradient(beta, kin.t, edge_order=order)
        return beta, rate, np.gradient(rate, kin.t, edge_order=order)

    def describe(self) -> dict:
        return {"type": self.type_name, "samples": len(self.t_s), "source": self.source}


def with_flap(kin: Kinematics, flap: SinusoidalFlap | TabulatedFlap) -> Kinematics:
    """``kin`` with the flap schedule ``flap`` sampled on its time samples."""
    beta, rate, acc = flap.sample(kin)
    return dataclasses.replace(kin, flap=beta, flap_rate=rate, flap_acc=acc)


@dataclass(frozen=True)
class FlappedMotion(Motion):
    """A motion with a prescribed trailing-edge flap deflection (``flap``: :class:`SinusoidalFlap` or
    :class:`TabulatedFlap`)."""

    motion: Motion = None
    flap: SinusoidalFlap | TabulatedFlap = None
    type_name: str = field(default="flapped", init=False, repr=False)

    def __post_init__(self):
        if not isinstance(self.motion, Motion):
            raise MotionError(f"FlappedMotion needs a motion, got {type(self.motion).__name__}")
        if not isinstance(self.flap, (SinusoidalFlap, TabulatedFlap)):
            raise MotionError(f"FlappedMotion needs a SinusoidalFlap or TabulatedFlap, got {type(self.flap).__name__}")
        if getattr(self.motion, "coupled", False):
            raise MotionError(
                "a prescribed flap on a coupled (elastic) section is not supported: the flap input runs with "
                "prescribed motions and the Stepper"
            )

    @property
    def period(self):
        return self.motion.period

    def sample(self) -> Kinematics:
        return with_flap(self.motion.sample(), self.flap)

    def describe(self) -> dict:
        out = dict(self.motion.describe())
        out["flap"] = self.flap.describe()
        return out

    def __getattr__(self, name):
        # the wrapped motion's attributes (omega, speed, ...) for code written against it
        if name.startswith("__") or name in ("motion", "flap"):
            raise AttributeError(name)
        return getattr(self.motion, name)
