"""Peters-He finite-state inflow: shape functions, the apparent-mass and inflow-gain matrices, steady solution.

The induced inflow (positive down, divided by ``Omega R``) is expanded in the normalised radial shape functions
``phi_j^r`` (Peters & He 1991)::

    lambda_i(x, psi) = sum_{r, j} phi_j^r(x) [alpha_j^r cos(r psi) + beta_j^r sin(r psi)],

    phi_j^r(x) = sqrt((2j + 1) H_j^r) sum_{q = r, r+2, ..., j-1} x^q (-1)^((q - r)/2) (j + q)!!
                 / [(q - r)!! (q + r)!! (j - q - 1)!!],

    H_n^m = (n + m - 1)!! (n - m - 1)!! / [(n + m)!! (n - m)!!],

with ``j = r + 1, r + 3, ...`` (``phi_j^r = Pbar_j^r(nu)/nu``, ``nu = sqrt(1 - x^2)``, the normalised associated
Legendre functions: orthonormal with the weight ``nu x dx``, checked in the tests).  The states obey (Peters & He
1991; Peters & He 1995)::

    [M] {alpha}' + [V] [L]^-1 {alpha} = 1/2 {tau},      (and the same for the sine states with [L^s])

with the apparent mass ``M = diag(K_n^m)``, ``K_n^m = (2/pi) H_n^m``, the mass-flow parameter
``V_n^m = V_T = sqrt(mu^2 + lambda^2)`` for the mean state (m = 0, n = 1) and
``V = (mu^2 + lambda (lambda + lambda_m))/V_T`` for all others, ``lambda_m = sqrt(3) alpha_1^0`` , and
the pressure (generalised force) coefficients from the blade loads ``L_q`` per unit span of blade ``q`` ::

    tau_n^0 = 1/(2 pi) sum_q int_0^1 L_q phi_n^0 dx / (rho Omega^2 R^3),
    tau_n^mc, tau_n^ms = 1/pi sum_q int_0^1 L_q phi_n^m dx (cos m psi_q, sin m psi_q) / (rho Omega^2 R^3).

The gain matrices in closed form, ``X = tan(chi/2)``, ``chi = atan(mu/lambda)``, ``l = min(r, m)`` (Peters & He
1991; Peters & He 1995; equation numbers not checked against the papers, see below)::

    [L^c]_jn^0m = X^m Gamma_jn^0m,
    [L^c]_jn^rm = [X^|m-r| + (-1)^l X^(m+r)] Gamma_jn^rm,      [L^s]_jn^rm = [X^|m-r| - (-1)^l X^(m+r)] Gamma_jn^rm,

    Gamma_jn^rm = (-1)^((n+j-2r)/2) 2 sqrt((2n+1)(2j+1)) / [sqrt(H_n^m H_j^r) (n+j)(n+j+2)((n-j)^2 - 1)]
                                                                                    (r + m even),
    Gamma_jn^rm = sgn(r - m) pi / [2 sqrt(H_n^m H_j^r) sqrt((2n+1)(2j+1))]           (r + m odd, |j - n| = 1),
    Gamma_jn^rm = 0                                                                   (r + m odd, |j - n| != 1).

(row ``(r, j)``, column ``(m, n)``).  The papers were not at hand while writing this module: the equations above
are a **reconstruction** from the published restatements of them, verified against closed forms instead
(``tests/test_rotor_peters_he.py``, ``docs/rotor.md``): in axial flow the states give the local momentum inflow
``Delta p/(2 rho V)`` of linearised actuator-disk theory for any axisymmetric pressure (this fixes the even
``Gamma``); with the uniform and linear pressure distributions of Pitt & Peters (1981) the states reproduce their
L matrix, ``15 pi X/64`` included (this fixes the odd ``Gamma`` between the harmonics 0 and 1, constant and sign;
the odd couplings between higher harmonics follow the same formula, not checked independently); the apparent
mass equals Pitt and Peters' ``8/(3 pi)`` and ``16/(45 pi)`` in the same variables.

Truncation: ``harmonics = Q`` keeps ``m = 0..Q`` and ``j <= Q + 1`` (the highest radial power of ``phi`` is ``Q``,
the truncation of Peters & He 1991): 1 -> 3 states (the Pitt-Peters set), 2 -> 6, 3 -> 10, 4 -> 15 (the default),
6 -> 28, 8 -> 45.

Two solutions are offered to the rotor solver, both updated once per revolution from the last revolution's blade
loads (as the steady Pitt-Peters model of :mod:`dynstall.rotor.inflow`):

* the *steady* solution, ``{alpha} = [L][V]^-1 (1/2){tau}`` with the revolution-mean pressure coefficients
  (:meth:`PetersHe.steady`);
* the *periodic dynamic* solution (:meth:`PetersHe.periodic`, ``[inflow] dynamic_harmonics`` > 0): the steady
  solution for the mean plus the forced periodic response of the state equations, apparent mass
  included, to the blade-passage harmonics of the pressure coefficients (orders ``k b`` per revolution for ``b``
  blades).  For harmonic ``k`` of the rotor azimuth ``psi = Omega t``, ``( )' = d/dpsi`` gives
  ``(i k [M] + [J]) {alpha_k} = 1/2 {tau_k}``, where ``[J]`` is the Jacobian of ``[V][L]^-1 {alpha}`` at the
  mean states: ``[V][L]^-1`` at the mean inflow, plus, in the column of the mean state, the change of ``[V]`` and
  ``[L]`` (through ``lambda_m``, ``V_T``, ``V`` and ``X``) applied to the mean states.  At a periodic solution of
  the rotor this is the periodic solution of the time-marched equations, linearised about the mean inflow; the
  tests check it against a direct time integration of the nonlinear equations (the difference is of second order
  in the harmonics).

The steady solution is the default: it is the actuator-disk limit (loads spread over the disk), as the momentum and
Pitt-Peters models are, and it converges with the number of harmonics.  The dynamic solution sees the blades as
discrete: with ``b`` blades, the states of order ``m >= b/2`` are driven at ``b``/rev by the blade-fixed part of
the loading (a blade's mean load gives ``tau^m`` at ``m``/rev for ``m = b``), which the blades then see as a
steady inflow.  On the UH-60A-like rotor at low thrust this moves the thrust by a few per cent, and the result no
longer converges with the number of harmonics (``docs/rotor.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, SimulationError
from ..numerics import damped_fixed_point

#: Largest accepted number of harmonics (and highest radial power).
MAX_HARMONICS = 12
#: Default truncation: 4 harmonics, highest radial power 4, 15 states (the truncation of Peters & He 1991).
DEFAULT_HARMONICS = 4
#: Default number of blade-passage harmonics of the periodic dynamic solution: 0, the steady (actuator-disk) solution
#: (see the module docstring and ``docs/rotor.md`` for why).
DEFAULT_DYNAMIC_HARMONICS = 0


def double_factorial(n: int) -> int:
    """``n!! = n (n - 2) (n - 4) ...``, with ``0!! = (-1)!! = 1``."""
    if n < -1:
        raise ParameterError(f"double factorial needs n >= -1, got {n}")
    out = 1
    while n > 1:
        out *= n
        n -= 2
    return out


def h_coefficient(n: int, m: int) -> float:
    """``H_n^m = (n+m-1)!! (n-m-1)!! / ((n+m)!! (n-m)!!)`` (Peters & He 1991), for ``n > m >= 0``."""
    return (
        double_factorial(n + m - 1) * double_factorial(n - m - 1) / (double_factorial(n + m) * double_factorial(n - m))
    )


def state_indices(harmonics: int) -> tuple[list[tuple[int, int]], list[tuple[int, int]]]:
    """``(cosine, sine)`` lists of ``(m, n)``: ``m = 0..Q``, ``n = m+1, m+3, ... <= Q+1`` (sine: ``m >= 1``)."""
    if int(harmonics) != harmonics or not 1 <= harmonics <= MAX_HARMONICS:
        raise ParameterError(f"Peters-He harmonics must be an integer in [1, {MAX_HARMONICS}], got {harmonics!r}")
    q = int(harmonics)
    cos = [(m, n) for m in range(q + 1) for n in range(m + 1, q + 2, 2)]
    return cos, [(m, n) for (m, n) in cos if m > 0]


def shape_coefficients(m: int, n: int) -> np.ndarray:
    """Polynomial coefficients ``c[q]`` of ``phi_n^m(x) = sum_q c[q] x^q`` (Peters & He 1991)."""
    c = np.zeros(n)
    norm = math.sqrt((2 * n + 1) * h_coefficient(n, m))
    for q in range(m, n, 2):
        c[q] = (
            norm
            * (-1) ** ((q - m) // 2)
            * double_factorial(n + q)
            / (double_factorial(q - m) * double_factorial(q + m) * double_factorial(n - q - 1))
        )
    return c


def shape_function(m: int, n: int, x) -> np.ndarray:
    """``phi_n^m(x)`` (Peters & He 1991)."""
    c = shape_coefficients(m, n)
    return np.polynomial.polynomial.polyval(np.asarray(x, dtype=float), c)


def gamma(r: int, j: int, m: int, n: int) -> float:
    """``Gamma_jn^rm`` (row ``(r, j)``, column ``(m, n)``; Peters & He 1991; reconstruction, see module)."""
    hh = math.sqrt(h_coefficient(n, m) * h_coefficient(j, r))
    if (r + m) % 2 == 0:
        sign = -1.0 if ((n + j - 2 * r) // 2) % 2 else 1.0
        return sign * 2.0 * math.sqrt((2 * n + 1) * (2 * j + 1)) / (hh * (n + j) * (n + j + 2) * ((n - j) ** 2 - 1))
    if abs(j - n) == 1:
        return math.copysign(1.0, r - m) * math.pi / (2.0 * hh * math.sqrt((2 * n + 1) * (2 * j + 1)))
    return 0.0


def _l_pattern(idx: list[tuple[int, int]], sine: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``Gamma`` and the powers and sign of ``X`` of every entry: ``L = Gamma (X^e1 + s X^e2)``."""
    k = len(idx)
    g, e1, e2, sg = np.zeros((k, k)), np.zeros((k, k)), np.zeros((k, k)), np.zeros((k, k))
    for a, (r, j) in enumerate(idx):
        for b, (m, n) in enumerate(idx):
            g[a, b] = gamma(r, j, m, n)
            if r == 0:
                e1[a, b] = m  # [L^c]_jn^0m = X^m Gamma_jn^0m
            else:
                e1[a, b], e2[a, b] = abs(m - r), m + r
                sg[a, b] = (-1.0 if sine else 1.0) * (-1) ** min(r, m)
    return g, e1, e2, sg


def l_matrices(harmonics: int, x_skew: float) -> tuple[np.ndarray, np.ndarray]:
    """``(L^c, L^s)`` for ``X = tan(chi/2)`` (Peters & He 1991), in the order of :func:`state_indices`.

    ``[L^c]_jn^0m = X^m Gamma``, ``[L^c]_jn^rm = (X^|m-r| + (-1)^l X^(m+r)) Gamma``, ``[L^s]_jn^rm = (X^|m-r| -
    (-1)^l X^(m+r)) Gamma``, ``l = min(r, m)``.
    """
    cos, sin = state_indices(harmonics)
    return _l_from(_l_pattern(cos, False), x_skew), _l_from(_l_pattern(sin, True), x_skew)


def _l_from(pattern, x_skew: float) -> np.ndarray:
    g, e1, e2, sg = pattern
    return g * (x_skew**e1 + sg * x_skew**e2)


def mass_matrices(harmonics: int) -> tuple[np.ndarray, np.ndarray]:
    """Apparent mass ``diag(K_n^m)``, ``K_n^m = (2/pi) H_n^m`` (Peters & He 1991), cosine and sine."""
    cos, sin = state_indices(harmonics)
    return (
        np.diag([2.0 / math.pi * h_coefficient(n, m) for m, n in cos]),
        np.diag([2.0 / math.pi * h_coefficient(n, m) for m, n in sin]),
    )


@dataclass(frozen=True)
class PetersHeState:
    """Cosine and sine states ``alpha_n^m``, ``beta_n^m`` (order of :func:`state_indices`).

    ``alpha``, ``beta``: the mean states.  A periodic solution (:meth:`PetersHe.periodic`) adds the complex
    amplitudes ``alpha_k[k, :]``, ``beta_k[k, :]`` of the orders ``orders[k]`` of the rotor azimuth: the states at
    azimuth ``psi`` are ``alpha + Re(sum_k alpha_k e^(i orders[k] psi))``.
    """

    alpha: np.ndarray
    beta: np.ndarray
    orders: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    alpha_k: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), dtype=complex))
    beta_k: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), dtype=complex))

    @property
    def is_periodic(self) -> bool:
        """True when the state has harmonics in time."""
        return self.orders.size > 0

    def at(self, psi) -> tuple[np.ndarray, np.ndarray]:
        """The states at rotor azimuths ``psi`` [rad]: ``(alpha[len(psi), Sc], beta[len(psi), Ss])``."""
        psi = np.atleast_1d(np.asarray(psi, dtype=float))
        a = np.broadcast_to(self.alpha, (psi.size, self.alpha.size))
        b = np.broadcast_to(self.beta, (psi.size, self.beta.size))
        if not self.is_periodic:
            return a, b
        e = np.exp(1j * psi[:, None] * self.orders[None, :])  # [P, K]
        return a + (e @ self.alpha_k).real, b + (e @ self.beta_k).real

    def relaxed(self, target: PetersHeState, factor: float) -> PetersHeState:
        """``self + factor (target - self)``, term by term (harmonics missing on one side count as zero)."""

        def mix(old, new):
            return old + factor * (new - old)

        if not (self.is_periodic or target.is_periodic):
            return PetersHeState(mix(self.alpha, target.alpha), mix(self.beta, target.beta))
        orders = target.orders if target.is_periodic else self.orders
        ak_old, bk_old = self._harmonics_like(orders)
        ak_new, bk_new = target._harmonics_like(orders)
        return PetersHeState(
            mix(self.alpha, target.alpha), mix(self.beta, target.beta), orders, mix(ak_old, ak_new),
            mix(bk_old, bk_new),
        )  # fmt: skip

    def _harmonics_like(self, orders) -> tuple[np.ndarray, np.ndarray]:
        """The complex amplitudes of ``orders`` (zeros for a state without harmonics)."""
        if self.is_periodic:
            if not np.array_equal(self.orders, orders):
                raise SimulationError("Peters-He states with different time harmonics cannot be relaxed together")
            return self.alpha_k, self.beta_k
        return (
            np.zeros((orders.size, self.alpha.size), dtype=complex),
            np.zeros((orders.size, self.beta.size), dtype=complex),
        )


class PetersHe:
    """The Peters-He model of a rotor with given stations (shape functions tabulated once).

    Parameters
    ----------
    harmonics : int
        Highest harmonic and highest radial power ``Q`` (module docstring; 4: 15 states).
    x : array_like
        Station radii ``r/R``.
    dx : array_like
        Panel widths (the span integrals of the pressure coefficients are midpoint sums over the panels).
    """

    def __init__(self, harmonics: int, x, dx):
        self.harmonics = int(harmonics)
        self.cos_idx, self.sin_idx = state_indices(harmonics)
        self.x = np.asarray(x, dtype=float)
        self.dx = np.asarray(dx, dtype=float)
        self.phi_c = np.array([shape_function(m, n, self.x) for m, n in self.cos_idx])  # [Sc, ns]
        self.phi_s = np.array([shape_function(m, n, self.x) for m, n in self.sin_idx])  # [Ss, ns]
        self.m_c = np.array([m for m, _ in self.cos_idx])
        self.m_s = np.array([m for m, _ in self.sin_idx])
        self.mean_index = self.cos_idx.index((0, 1))
        self._pattern_c = _l_pattern(self.cos_idx, False)
        self._pattern_s = _l_pattern(self.sin_idx, True)

    @property
    def n_states(self) -> int:
        return len(self.cos_idx) + len(self.sin_idx)

    def zero_state(self) -> PetersHeState:
        return PetersHeState(np.zeros(len(self.cos_idx)), np.zeros(len(self.sin_idx)))

    def uniform_state(self, lambda_i: float) -> PetersHeState:
        """A state whose lowest term is the uniform inflow ``lambda_i`` (``alpha_1^0 = lambda_i / sqrt(3)``)."""
        st = self.zero_state()
        st.alpha[self.mean_index] = lambda_i / math.sqrt(3.0)
        return st

    def pressure_coefficients(self, lift: np.ndarray, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Revolution means of ``tau_n^mc``, ``tau_n^ms`` (Peters & He 1991).

        ``lift[t, k, i]``: load normal to the disk per unit span of blade ``k`` at station ``i`` and time ``t``,
        already divided by ``rho Omega^2 R^3``; ``psi[t, k]`` the blades' azimuths [rad].
        """
        sum_c, sum_s = self._blade_sums(lift, psi)
        return self._fac_c * sum_c.mean(axis=0), sum_s.mean(axis=0) / math.pi

    def pressure_history(self, lift: np.ndarray, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``tau_n^mc``, ``tau_n^ms`` at every time of ``lift`` (``[t, Sc]``, ``[t, Ss]``; arguments as
        :meth:`pressure_coefficients`, whose values are the means of these)."""
        sum_c, sum_s = self._blade_sums(lift, psi)
        return self._fac_c * sum_c, sum_s / math.pi

    @property
    def _fac_c(self) -> np.ndarray:
        return np.where(self.m_c == 0, 1.0 / (2.0 * math.pi), 1.0 / math.pi)

    def _blade_sums(self, lift, psi):
        """``sum_q int L_q phi dx (cos m psi_q, sin m psi_q)`` at every time: ``[t, Sc]``, ``[t, Ss]``."""
        span_c = np.einsum("tki,si->tks", lift * self.dx, self.phi_c)  # int L_q phi dx
        span_s = np.einsum("tki,si->tks", lift * self.dx, self.phi_s)
        cos_m = np.cos(self.m_c[None, None, :] * psi[:, :, None])
        sin_m = np.sin(self.m_s[None, None, :] * psi[:, :, None])
        return (span_c * cos_m).sum(axis=1), (span_s * sin_m).sum(axis=1)

    def steady(self, tau_c: np.ndarray, tau_s: np.ndarray, mu: float, lambda_free: float) -> PetersHeState:
        """Steady states ``{alpha} = [L][V]^-1 (1/2){tau}`` (Peters & He 1991, without the rate terms).

        ``lambda = lambda_free + lambda_m`` with ``lambda_m = sqrt(3) alpha_1^0`` enters ``V_T``, ``V`` and the
        skew angle ``chi = atan(mu/lambda)``: solved by a damped fixed-point iteration (as the steady Pitt-Peters
        mean inflow in :mod:`dynstall.rotor.inflow`), started from the hover momentum inflow of the thrust
        ``C_T = 2 tau_1^0/sqrt(3)``.
        """
        ct = 2.0 * tau_c[self.mean_index] / math.sqrt(3.0)
        lam = lambda_free + math.copysign(math.sqrt(abs(ct) / 2.0), ct) + 1e-9
        col_mean = np.array([(m, n) == (0, 1) for m, n in self.cos_idx])

        def update(lam: float) -> float:
            alpha, _ = self._solve(tau_c, tau_s, mu, lam, lam - lambda_free, col_mean)
            return lambda_free + math.sqrt(3.0) * alpha[self.mean_index]

        lam = damped_fixed_point(update, lam, max_iter=300)
        if lam is None:  # pragma: no cover - the fixed point contracts for physical inputs
            raise SimulationError(f"Peters-He mean inflow did not converge (C_T = {ct:g}, mu = {mu:g})")
        alpha, beta = self._solve(tau_c, tau_s, mu, lam, lam - lambda_free, col_mean)
        return PetersHeState(alpha, beta)

    def periodic(
        self, tau_c: np.ndarray, tau_s: np.ndarray, psi: np.ndarray, orders, mu: float, lambda_free: float
    ) -> PetersHeState:
        """The periodic solution of the state equations for pressure coefficients over one revolution.

        ``tau_c[t, Sc]``, ``tau_s[t, Ss]`` (:meth:`pressure_history`) at the rotor azimuths ``psi[t]``, equally
        spaced over one revolution; ``orders``: the harmonics of ``psi`` to resolve (each below half the number of
        samples).  The mean states are :meth:`steady` of the mean coefficients; harmonic ``k`` solves
        ``(i k [M] + [J]) {alpha_k} = 1/2 {tau_k}`` (module docstring), ``[J]`` the Jacobian of ``[V][L]^-1
        {alpha}`` at the mean states (:meth:`_jacobian`), ``tau_k = (2/N) sum_t tau(t) e^(-i k psi_t)``.
        """
        psi = np.asarray(psi, dtype=float)
        orders = np.asarray(orders, dtype=int)
        n = psi.size
        if orders.size and (orders.min() < 1 or 2 * orders.max() >= n):
            raise SimulationError(
                f"Peters-He time harmonics {orders.tolist()} need 1 <= k < {n / 2:g} with {n} samples per revolution"
            )
        mean = self.steady(tau_c.mean(axis=0), tau_s.mean(axis=0), mu, lambda_free)
        if not orders.size:
            return mean
        jac = self._jacobian(mean, mu, lambda_free)
        mass = np.diag(np.concatenate([np.diag(m) for m in mass_matrices(self.harmonics)]))
        e = np.exp(-1j * orders[:, None] * psi[None, :]) * (2.0 / n)  # [K, t]
        tau_k = np.concatenate([e @ tau_c, e @ tau_s], axis=1)  # [K, Sc + Ss]
        x_k = np.array([np.linalg.solve(1j * k * mass + jac, 0.5 * t) for k, t in zip(orders, tau_k, strict=True)])
        sc = len(self.cos_idx)
        return PetersHeState(mean.alpha, mean.beta, orders, x_k[:, :sc], x_k[:, sc:])

    def _rates_matrix(self, mu: float, lambda_free: float, lam_m: float) -> np.ndarray:
        """``[V][L]^-1`` of all states (cosine then sine) at the mean inflow ``lambda_free + lam_m``; ``V_T`` for
        the mean state, ``V`` for the others (the state equations of the module docstring)."""
        vt, v, x_skew = self._flow(mu, lambda_free + lam_m, lam_m)
        blocks = []
        for pattern, idx in ((self._pattern_c, self.cos_idx), (self._pattern_s, self.sin_idx)):
            if not idx:
                continue
            d = np.array([vt if mn == (0, 1) else v for mn in idx])
            blocks.append(d[:, None] * np.linalg.inv(_l_from(pattern, x_skew)))
        out = np.zeros((self.n_states, self.n_states))
        k = 0
        for blk in blocks:
            out[k : k + len(blk), k : k + len(blk)] = blk
            k += len(blk)
        return out

    def _jacobian(self, mean: PetersHeState, mu: float, lambda_free: float) -> np.ndarray:
        """Jacobian of ``[V][L]^-1 {alpha}`` at the mean states: the matrix at the mean inflow plus, in the column
        of the mean state, the change of ``[V]`` and ``[L]`` with ``lambda_m = sqrt(3) alpha_1^0`` (central
        difference) applied to the mean states."""
        x0 = np.concatenate([mean.alpha, mean.beta])
        lam_m = math.sqrt(3.0) * mean.alpha[self.mean_index]
        jac = self._rates_matrix(mu, lambda_free, lam_m)
        h = 1e-6 * max(abs(lam_m), 1e-3)
        dg = (self._rates_matrix(mu, lambda_free, lam_m + h) - self._rates_matrix(mu, lambda_free, lam_m - h)) @ x0
        jac[:, self.mean_index] += math.sqrt(3.0) * dg / (2.0 * h)
        return jac

    @staticmethod
    def _flow(mu: float, lam: float, lam_m: float) -> tuple[float, float, float]:
        """``(V_T, V, X)``: total flow, mass-flow parameter and ``tan(chi/2)`` (Peters & He 1991)."""
        vt = math.sqrt(mu * mu + lam * lam)
        if vt <= 0.0:
            raise SimulationError("Peters-He inflow needs a nonzero mass flow (mu = lambda = 0)")
        v = (mu * mu + lam * (lam + lam_m)) / vt  # Peters & He 1991 (mass-flow parameter)
        x_skew = math.tan(0.5 * math.atan2(mu, lam))  # X = tan(chi/2)
        return vt, v, x_skew

    def _solve(self, tau_c, tau_s, mu, lam, lam_m, col_mean):
        vt, v, x_skew = self._flow(mu, lam, lam_m)
        l_c, l_s = _l_from(self._pattern_c, x_skew), _l_from(self._pattern_s, x_skew)
        v_c = np.where(col_mean, vt, v)
        alpha = l_c @ (0.5 * tau_c / v_c)
        beta = l_s @ (0.5 * tau_s / v) if tau_s.size else np.zeros(0)
        return alpha, beta

    def induced(self, state: PetersHeState, psi, time=None) -> np.ndarray:
        """Induced inflow ``[len(psi), n_stations]`` at the stations for blade azimuths ``psi`` [rad].

        ``time``: the rotor azimuth ``Omega t`` [rad] of each entry of ``psi`` (a scalar for all), which a periodic
        state needs; ``None`` uses the mean states.
        """
        psi = np.atleast_1d(np.asarray(psi, dtype=float))
        if time is None or not state.is_periodic:
            a, b = state.alpha[None, :], state.beta[None, :]
        else:
            a, b = state.at(np.broadcast_to(np.asarray(time, dtype=float), psi.shape))
        c = np.cos(psi[:, None] * self.m_c[None, :]) * a
        out = c @ self.phi_c
        if self.phi_s.size:
            s = np.sin(psi[:, None] * self.m_s[None, :]) * b
            out = out + s @ self.phi_s
        return out

    def first_harmonic(self, state: PetersHeState) -> tuple[float, float, float]:
        """``(lambda_i0, lambda_c, lambda_s)`` in Pitt-Peters' variables: ``sqrt(3) alpha_1^0``,
        ``sqrt(15/2) alpha_2^1``, ``sqrt(15/2) beta_2^1`` (the weighted projections of the map, docs/rotor.md)."""
        k = math.sqrt(7.5)
        lc = state.alpha[self.cos_idx.index((1, 2))] * k
        ls = state.beta[self.sin_idx.index((1, 2))] * k
        return math.sqrt(3.0) * state.alpha[self.mean_index], lc, ls
