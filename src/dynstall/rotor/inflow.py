"""Quasi-steady inflow models: uniform momentum, first-harmonic linear models, steady Pitt-Peters.

All give the inflow ratio (positive down through the disk, divided by ``Omega R``) as

    lambda(x, psi) = lambda_0 + x (lambda_c cos psi + lambda_s sin psi),

with ``lambda_0`` the mean total inflow (induced plus the free-stream part ``-mu tan(alpha_s)``) and ``psi = 0``
over the tail (so ``lambda_c > 0`` means more downwash at the rear of the disk).  They are updated once per
revolution from the rotor's thrust ``C_T`` and first moments of the thrust distribution

    C_s = sum over blades of int x sin(psi) dC_T,   C_c = sum int x cos(psi) dC_T

(mean over the revolution; ``C_s > 0``: more thrust on the advancing side, ``C_c > 0``: more at the rear).

References
----------
H. Glauert, "A general theory of the autogyro", ARC R&M 1111, 1926 (momentum inflow); as in W. Johnson,
*Helicopter Theory* (1980) §4.1 and J. G. Leishman, *Principles of Helicopter Aerodynamics* (2006) §2.14.
Linear inflow models: R. T. N. Chen, "A survey of nonuniform inflow models for rotorcraft flight dynamics and
control applications", NASA TM-102219, 1989; Leishman (2006) §3.5 (table of k_x, k_y); the original papers are
Coleman, Feingold & Stempin (NACA WR L-126, 1945), Drees (J. Helicopter Assoc. GB 3(2), 1949), Payne (1959),
White & Blake (AHS 1979), Pitt & Peters (Vertica 5, 1981), Howlett (NASA CR-166309, 1981).
D. M. Pitt and D. A. Peters, "Theoretical prediction of dynamic-inflow derivatives", Vertica 5, 21-34, 1981;
D. A. Peters and N. HaQuang, "Dynamic inflow for practical applications", JAHS 33(4), 64-68, 1988.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from ..errors import ParameterError, SimulationError, closest
from ..numerics import damped_fixed_point

#: Names of the first-harmonic linear models.
LINEAR_MODELS = ("coleman", "drees", "payne", "white-blake", "pitt-peters-linear", "howlett")
#: Inflow models computed from a vortex wake (:mod:`dynstall.rotor.wake`).
WAKE_MODELS = ("rigid-wake",)
#: Finite-state models whose inflow is a map over the disk (:mod:`dynstall.rotor.peters_he`).
FINITE_STATE_MODELS = ("peters-he",)
#: Every inflow model name accepted by :class:`Inflow`.
INFLOW_MODELS = ("uniform", "constant", "pitt-peters", *LINEAR_MODELS, *WAKE_MODELS, *FINITE_STATE_MODELS)


@dataclass(frozen=True)
class InflowState:
    """Coefficients of ``lambda(x, psi) = lambda_0 + x (lambda_c cos psi + lambda_s sin psi)``."""

    lambda_0: float
    lambda_c: float = 0.0
    lambda_s: float = 0.0

    def at(self, x, psi):
        """Inflow ratio at ``x = r/R`` and azimuth ``psi`` [rad] (numpy broadcasting)."""
        import numpy as np

        return self.lambda_0 + x * (self.lambda_c * np.cos(psi) + self.lambda_s * np.sin(psi))

    def relaxed(self, target: InflowState, factor: float) -> InflowState:
        """``self + factor (target - self)``, component-wise."""
        return InflowState(
            self.lambda_0 + factor * (target.lambda_0 - self.lambda_0),
            self.lambda_c + factor * (target.lambda_c - self.lambda_c),
            self.lambda_s + factor * (target.lambda_s - self.lambda_s),
        )


def glauert_inflow(ct: float, mu: float, lambda_free: float, kappa: float = 1.0) -> float:
    """Total mean inflow ``lambda`` solving Glauert's momentum relation (Newton iteration).

    ``lambda = lambda_free + kappa C_T / (2 sqrt(mu^2 + lambda^2))``; hover (``mu = lambda_free = 0``) gives
    ``lambda = sqrt(kappa C_T / 2)`` (J80 §4.1, L06 eq. 2.125).
    """
    lam = lambda_free + math.copysign(math.sqrt(abs(kappa * ct) / 2.0), ct) + 1e-9
    for _ in range(100):
        vt2 = mu * mu + lam * lam
        vt = math.sqrt(vt2)
        g = lam - lambda_free - kappa * ct / (2.0 * vt)
        dg = 1.0 + kappa * ct * lam / (2.0 * vt2 * vt)
        step = g / dg
        lam -= step
        if abs(step) < 1e-14:
            return lam
    raise SimulationError(
        f"momentum inflow did not converge (C_T = {ct:g}, mu = {mu:g}, lambda_free = {lambda_free:g})"
    )


def wake_skew(mu: float, lam: float) -> float:
    """Wake skew angle ``chi = atan(mu / lambda)`` [rad] (0 in axial flow, 90 deg edgewise)."""
    return math.atan2(mu, lam)


def linear_coefficients(model: str, mu: float, lam: float) -> tuple[float, float]:
    """``(k_x, k_y)`` of the first-harmonic model ``lambda_i = lambda_i0 (1 + k_x x cos psi + k_y x sin psi)``.

    With ``chi = atan(mu/lambda)`` (``lambda`` the total mean inflow), as tabulated by Chen (1989) and
    Leishman (2006) §3.5:

    * ``coleman``: ``k_x = tan(chi/2)``, ``k_y = 0``
    * ``drees``: ``k_x = (4/3)(1 - cos chi - 1.8 mu^2)/sin chi``, ``k_y = -2 mu``
    * ``payne``: ``k_x = (4/3)(mu/lambda)/(1.2 + mu/lambda)``, ``k_y = 0``
    * ``white-blake``: ``k_x = sqrt(2) sin chi``, ``k_y = 0``
    * ``pitt-peters-linear``: ``k_x = (15 pi/32) tan(chi/2)``, ``k_y = 0`` -- the ratio ``lambda_c/lambda_0`` of
      the steady Pitt-Peters solution for a rotor without hub moments (the ``15 pi/64`` entry of its L matrix
      over the ``1/2`` entry); some textbook tables print ``15 pi/23``, which is not what the
      L matrix gives (OpenFAST's skewed-wake correction also uses ``15 pi/32``).
    * ``howlett``: ``k_x = sin^2 chi``, ``k_y = 0``

    In axial flow (``mu = 0``) every model gives ``k_x = k_y = 0``.
    """
    if model not in LINEAR_MODELS:
        raise ParameterError(
            f"unknown linear inflow model '{model}'{closest(model, LINEAR_MODELS)}; valid: {', '.join(LINEAR_MODELS)}"
        )
    if mu <= 0.0:
        return 0.0, 0.0
    chi = wake_skew(mu, lam)
    if model == "coleman":
        return math.tan(0.5 * chi), 0.0
    if model == "drees":
        return (4.0 / 3.0) * (1.0 - math.cos(chi) - 1.8 * mu * mu) / math.sin(chi), -2.0 * mu
    if model == "payne":
        if lam <= 0.0:
            return 4.0 / 3.0, 0.0
        ratio = mu / lam
        return (4.0 / 3.0) * ratio / (1.2 + ratio), 0.0
    if model == "white-blake":
        return math.sqrt(2.0) * math.sin(chi), 0.0
    if model == "pitt-peters-linear":
        return (15.0 * math.pi / 32.0) * math.tan(0.5 * chi), 0.0
    return math.sin(chi) ** 2, 0.0  # howlett


def pitt_peters_steady(
    ct: float, cs: float, cc: float, mu: float, lambda_free: float, kappa: float = 1.0
) -> InflowState:
    """Steady solution of the Pitt-Peters model for thrust ``C_T`` and thrust moments ``C_s``, ``C_c``.

    ``{lambda_i0, lambda_c, lambda_s} = [L] [V]^-1 {C_T, C_c, C_s}`` with (PP81, PH88; chi = atan(mu/lambda),
    X = tan(chi/2)):

        L = [[1/2,            -15 pi X/64,              0          ],
             [15 pi X/64,      4 cos chi/(1 + cos chi),  0          ],
             [0,               0,                        4/(1 + cos chi)]]

    and ``[V] = diag(V_T, V, V)``, ``V_T = sqrt(mu^2 + lambda^2)``, ``V = (mu^2 + lambda (lambda + lambda_i0))/V_T``.
    The signs are for this module's conventions (``psi = 0`` aft, ``C_c`` = moment of thrust toward the rear): a
    uniform thrust gives more downwash at the rear (``lambda_c > 0``), a thrust moment toward the rear lowers the
    mean downwash because the upwash trailed from the lightly loaded front passes under the disk -- the
    antisymmetric coupling of the published matrices (e.g. the steady targets in the dynbem documentation,
    ``lambda_0 = C_T/(2 mu_T) + L_off C_M/mu_T`` with ``C_M`` the nose-up pitching moment, ``= -C_c``).  With
    ``C_c = C_s = 0`` the ratio ``lambda_c/lambda_i0 = (15 pi/32) tan(chi/2)`` (see :func:`linear_coefficients`).
    Hover limit: ``lambda_0 = sqrt(C_T/2)``, ``lambda_s = C_s/lambda``, ``lambda_c = C_c/lambda``.
    ``kappa`` multiplies the thrust term of the mean inflow.
    """

    def update(lam: float) -> float:
        vt = math.sqrt(mu * mu + lam * lam)
        x = math.tan(0.5 * wake_skew(mu, lam))
        v = (mu * mu + lam * (lam + (lam - lambda_free))) / vt
        target_i0 = kappa * ct / (2.0 * vt) - (15.0 * math.pi * x / 64.0) * cc / v
        return lambda_free + target_i0

    lam = damped_fixed_point(update, glauert_inflow(kappa * ct, mu, lambda_free), max_iter=200)
    if lam is None:  # pragma: no cover - the fixed point contracts for physical inputs
        raise SimulationError(f"Pitt-Peters mean inflow did not converge (C_T = {ct:g}, mu = {mu:g})")
    vt = math.sqrt(mu * mu + lam * lam)
    chi = wake_skew(mu, lam)
    x = math.tan(0.5 * chi)
    lam_i0 = lam - lambda_free
    v = (mu * mu + lam * (lam + lam_i0)) / vt
    cos_chi = math.cos(chi)
    lam_c = (15.0 * math.pi * x / 64.0) * kappa * ct / vt + 4.0 * cos_chi / (1.0 + cos_chi) * cc / v
    lam_s = 4.0 / (1.0 + cos_chi) * cs / v
    return InflowState(lam, lam_c, lam_s)


@dataclass(frozen=True)
class Inflow:
    """An inflow model, updated once per revolution.

    Parameters
    ----------
    model : str
        ``uniform`` (Glauert momentum), ``constant`` (``lambda`` prescribed, for closed-form checks), one of
        :data:`LINEAR_MODELS` (momentum mean plus a first-harmonic gradient; ``drees`` is the default) or
        ``pitt-peters`` (steady Pitt-Peters, solved jointly with the airloads), ``rigid-wake`` (the prescribed
        helical vortex wake of :mod:`dynstall.rotor.wake`, convected by the momentum inflow of ``uniform``), or
        ``peters-he`` (the Peters-He finite-state inflow of :mod:`dynstall.rotor.peters_he`, solved jointly
        with the airloads: its steady solution, or with ``dynamic_harmonics`` its periodic dynamic solution).
    kappa : float
        Induced-power factor on the momentum inflow (1 = ideal; 1.15 is typical).
    value : float
        Total inflow ratio of the ``constant`` model.
    relaxation : float
        Under-relaxation of the per-revolution update, in (0, 1].
    wake : WakeSettings, optional
        Settings of the ``rigid-wake`` model (default :class:`~dynstall.rotor.wake.WakeSettings`).
    harmonics : int, optional
        ``peters-he``: highest harmonic and highest radial power of the shape functions (default 4: 15 states);
        must be None for the other models.
    dynamic_harmonics : int, optional
        ``peters-he``: number of blade-passage harmonics (orders ``b``, ``2 b``, ... per revolution for ``b``
        blades) in the periodic dynamic solution, with the apparent mass of the state equations (default 0: the
        steady solution, revolution-mean loads only; at most 8); must be None for the other models.
    """

    model: str = "drees"
    kappa: float = 1.0
    value: float = 0.0
    relaxation: float = 0.5
    wake: object = None
    harmonics: int | None = None
    dynamic_harmonics: int | None = None

    def __post_init__(self):
        if self.model not in INFLOW_MODELS:
            raise ParameterError(
                f"unknown inflow model '{self.model}'{closest(self.model, INFLOW_MODELS)}; "
                f"valid models: {', '.join(INFLOW_MODELS)}"
            )
        if not 0.5 <= self.kappa <= 3.0:
            raise ParameterError(f"inflow kappa must be in [0.5, 3], got {self.kappa!r}")
        if not 0.0 < self.relaxation <= 1.0:
            raise ParameterError(f"inflow relaxation must be in (0, 1], got {self.relaxation!r}")
        if self.model in WAKE_MODELS and self.wake is None:
            from .wake import WakeSettings

            object.__setattr__(self, "wake", WakeSettings())
        if self.model in FINITE_STATE_MODELS:
            from .peters_he import DEFAULT_DYNAMIC_HARMONICS, DEFAULT_HARMONICS, state_indices

            if self.harmonics is None:
                object.__setattr__(self, "harmonics", DEFAULT_HARMONICS)
            state_indices(self.harmonics)  # validates
            if self.dynamic_harmonics is None:
                object.__setattr__(self, "dynamic_harmonics", DEFAULT_DYNAMIC_HARMONICS)
            k = self.dynamic_harmonics
            if isinstance(k, bool) or not isinstance(k, numbers.Integral) or not 0 <= k <= 8:
                raise ParameterError(
                    f"Peters-He dynamic_harmonics must be an integer in [0, 8] (0: the steady solution), "
                    f"got {self.dynamic_harmonics!r}"
                )
            if self.kappa != 1.0:
                raise ParameterError(
                    f"inflow kappa applies to the momentum-based models, not to 'peters-he' "
                    f"(got kappa = {self.kappa!r})"
                )
        else:
            for name in ("harmonics", "dynamic_harmonics"):
                if getattr(self, name) is not None:
                    raise ParameterError(f"inflow {name} apply to 'peters-he' only, not to '{self.model}'")

    @property
    def is_wake(self) -> bool:
        """True for the vortex-wake models (the solver keeps an inflow map instead of three coefficients)."""
        return self.model in WAKE_MODELS

    @property
    def is_finite_state(self) -> bool:
        """True for the Peters-He model (the solver keeps its states and evaluates the inflow map from them)."""
        return self.model in FINITE_STATE_MODELS

    def target(self, ct: float, cs: float, cc: float, mu: float, lambda_free: float) -> InflowState:
        """The steady inflow for the given rotor loads (before relaxation)."""
        if self.model == "constant":
            return InflowState(self.value)
        if self.model == "pitt-peters":
            return pitt_peters_steady(ct, cs, cc, mu, lambda_free, self.kappa)
        lam = glauert_inflow(ct, mu, lambda_free, self.kappa)
        # momentum: also a wake's convection inflow and the finite-state model's starting value
        if self.model in ("uniform", *WAKE_MODELS, *FINITE_STATE_MODELS):
            return InflowState(lam)
        kx, ky = linear_coefficients(self.model, mu, lam)
        lam_i = lam - lambda_free
        return InflowState(lam, kx * lam_i, ky * lam_i)

    def initial(self, ct_guess: float, mu: float, lambda_free: float) -> InflowState:
        """Starting inflow from a guessed thrust coefficient."""
        return self.target(ct_guess, 0.0, 0.0, mu, lambda_free)
