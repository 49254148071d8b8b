"""Rotor geometry, operating condition and controls (``docs/rotor.md``).

Conventions (stated once, used everywhere in :mod:`dynstall.rotor`):

* hub/shaft axes: ``z`` up along the shaft, ``x`` aft (over the tail), ``y`` to the advancing side; rotation
  counter-clockwise seen from above; azimuth ``psi = Omega t`` with ``psi = 0`` over the tail and the
  advancing blade at ``psi = 90 deg``;
* shaft angle ``alpha_s > 0`` tilts the shaft aft (forward flight has ``alpha_s < 0``); advance ratio
  ``mu = V cos(alpha_s) / (Omega R)``; inflow ratio ``lambda`` positive down through the disk,
  ``lambda = lambda_i - mu tan(alpha_s)``;
* flap ``beta > 0`` up, ``beta = beta0 + beta1c cos psi + beta1s sin psi + ...``; pitch
  ``theta(x, psi) = theta75 + [theta_tw(x) - theta_tw(0.75)] + theta1c cos psi + theta1s sin psi (+ torsion)``;
* ``x = r/R``, ``e`` = hinge offset / R, velocities divided by ``Omega R``.

References: W. Johnson, *Helicopter Theory* (1980), ch. 5; J. G. Leishman, *Principles of Helicopter Aerodynamics*
(2nd ed., 2006), ch. 4; the equations used are collected in ``docs/rotor.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError, PolarError

DEG = math.pi / 180.0


def _positive(name: str, value: float, unit: str) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ParameterError(f"{name} must be a positive number [{unit}], got {value!r}")
    return value


@dataclass(frozen=True)
class Torsion:
    """Optional torsion degree of freedom of each blade: the rigid pitch-link mode or the first elastic mode.

    ``q'' + 2 zeta nu q' + nu^2 q = Q / (I* Omega^2)`` for the modal coordinate ``q`` (the elastic twist at the
    tip), with the elastic twist ``theta_el(x) = phi(x) q`` about the feathering axis (taken at the quarter chord);
    ``nu`` is the rotating torsion frequency including the propeller moment [/rev], ``Q = sum phi M_pitch dr`` the
    generalized aerodynamic quarter-chord moment of every station and ``I* = I_theta int phi^2 dx / int dx`` the
    generalized inertia, the section inertia taken uniform over the stations.

    The mode shape ``phi`` is the first torsion mode of a uniform blade (torsional stiffness and inertia uniform)
    restrained at its root by the pitch-link and control-system spring and free at its tip: ``GJ theta'' + (omega^2
    - Omega^2) i_theta theta = 0`` with ``theta'(tip) = 0`` gives ``phi(s) = cos(gamma (1 - s))`` over the blade's
    span fraction ``s`` from the root (hinge) to the tip, and ``root_ratio = phi(0) = cos(gamma)`` sets the spring
    against the blade's stiffness (``gamma tan(gamma) = k_s L / GJ``): the torsional vibration of a uniform bar
    with an elastic end restraint (e.g. Meirovitch 1967, *Analytical Methods in Vibrations*, torsional vibration of
    bars), reduced to one mode by Galerkin's method with that mode.  ``root_ratio = 1`` (the default) is the rigid
    pitch mode (an infinitely stiff blade on its spring: ``phi = 1``).

    Parameters
    ----------
    frequency_per_rev : float
        Rotating torsion frequency ``nu_theta`` [/rev] (UH-60A: 4.1, Nguyen & Johnson 1998).
    inertia_kg_m2 : float
        Blade inertia about the feathering axis ``I_theta`` [kg m^2].
    damping_ratio : float
        Structural damping ratio ``zeta`` [-].
    root_ratio : float
        Elastic twist at the root over that at the tip, in (0, 1] (1: the rigid pitch mode).
    """

    frequency_per_rev: float
    inertia_kg_m2: float
    damping_ratio: float = 0.0
    root_ratio: float = 1.0

    def __post_init__(self):
        _positive("torsion frequency_per_rev", self.frequency_per_rev, "/rev")
        _positive("torsion inertia_kg_m2", self.inertia_kg_m2, "kg m^2")
        if not 0.0 <= self.damping_ratio < 1.0:
            raise ParameterError(f"torsion damping_ratio must be in [0, 1), got {self.damping_ratio!r}")
        if not (math.isfinite(self.root_ratio) and 0.0 < self.root_ratio <= 1.0):
            raise ParameterError(
                f"torsion root_ratio (elastic twist at the root over that at the tip) must be in (0, 1], got "
                f"{self.root_ratio!r}; 1 is the rigid pitch mode"
            )

    @property
    def is_rigid(self) -> bool:
        """True for the rigid pitch mode (``phi = 1``)."""
        return self.root_ratio == 1.0

    def shape(self, x, hinge_offset: float) -> np.ndarray:
        """``phi`` at the stations ``x = r/R`` (span fraction from the hinge ``hinge_offset`` to the tip)."""
        x = np.asarray(x, dtype=float)
        if self.is_rigid:
            return np.ones_like(x)
        gamma = math.acos(self.root_ratio)  # phi(0) = cos(gamma)
        s = (x - hinge_offset) / (1.0 - hinge_offset)
        return np.cos(gamma * (1.0 - s))  # GJ phi'' = -(omega^2 - Omega^2) i_theta phi, phi'(1) = 0

    def generalized_inertia(self, x, dx, hinge_offset: float) -> float:
        """``I* = I_theta sum phi^2 dx / sum dx`` [kg m^2] over the stations (``I_theta`` for the rigid mode)."""
        if self.is_rigid:
            return self.inertia_kg_m2
        phi = self.shape(x, hinge_offset)
        dx = np.asarray(dx, dtype=float)
        return self.inertia_kg_m2 * float(np.sum(phi * phi * dx) / np.sum(dx))


@dataclass
class Blade:
    """A rigid, articulated blade discretized into radial stations (panel mid-points).

    Parameters
    ----------
    r : array_like
        Station radii ``x = r/R`` (panel mid-points), strictly increasing, in ``(e, 1]``.
    dr : array_like
        Panel widths in ``x`` (the integration weights).
    chord_m : array_like
        Chord at each station [m].
    twist_deg : array_like
        Built-in twist ``theta_tw(x)`` at each station [deg] (any reference: only differences to 0.75 R matter).
    airfoil : array_like of int
        Index into ``airfoils`` for each station.
    airfoils : list
        Polar families (:class:`~dynstall.polar.PolarFamily` or :class:`~dynstall.polar.Polar`) spanning +-180 deg.
    airfoil_names : list of str
    hinge_offset : float
        Flap hinge offset ``e/R`` [-].
    flap_inertia_kg_m2 : float
        Flap inertia about the hinge ``I_beta`` [kg m^2].
    flap_moment_kg_m : float
        First mass moment about the hinge ``S_beta`` [kg m].
    flap_spring_n_m_rad : float
        Flap spring ``K_beta`` [N m/rad] (an equivalent hinge spring for hingeless rotors).
    precone_deg : float
        Undeflected position of the flap spring [deg].
    twist_075_deg : float, optional
        ``theta_tw(0.75)`` [deg]; by default interpolated from the stations.
    torsion : Torsion, optional
    """

    r: np.ndarray
    dr: np.ndarray
    chord_m: np.ndarray
    twist_deg: np.ndarray
    airfoil: np.ndarray
    airfoils: list = field(default_factory=list)
    airfoil_names: list = field(default_factory=list)
    hinge_offset: float = 0.0
    flap_inertia_kg_m2: float = 1.0
    flap_moment_kg_m: float = 0.0
    flap_spring_n_m_rad: float = 0.0
    precone_deg: float = 0.0
    twist_075_deg: float | None = None
    torsion: Torsion | None = None

    def __post_init__(self):
        from ..polar import PolarFamily

        self.r = np.asarray(self.r, dtype=float)
        n = self.r.size
        self.dr = self._per_station("dr", self.dr)
        self.chord_m = self._per_station("chord_m", self.chord_m)
        self.twist_deg = self._per_station("twist_deg", self.twist_deg)
        self.airfoil = np.broadcast_to(np.asarray(self.airfoil, dtype=np.int64), (n,)).copy()
        if n < 1:
            raise ParameterError("a blade needs at least one station")
        if np.any(np.diff(self.r) <= 0):
            raise ParameterError(f"station radii r/R must be strictly increasing, got {self.r.tolist()}")
        if not (0.0 <= self.hinge_offset < self.r[0]):
            raise ParameterError(
                f"hinge offset e/R = {self.hinge_offset:g} must be >= 0 and inside the first station "
                f"(r/R = {self.r[0]:g})"
            )
        if self.r[-1] > 1.0 + 1e-12:
            raise ParameterError(f"station radii must not exceed r/R = 1, got {self.r[-1]:g}")
        for name in ("dr", "chord_m"):
            v = getattr(self, name)
            if np.any(v <= 0) or not np.all(np.isfinite(v)):
                raise ParameterError(f"{name} must be positive and finite at every station, got {v.tolist()}")
        _positive("flap_inertia_kg_m2", self.flap_inertia_kg_m2, "kg m^2")
        if self.flap_moment_kg_m < 0 or self.flap_spring_n_m_rad < 0:
            raise ParameterError("flap_moment_kg_m and flap_spring_n_m_rad must not be negative")
        fams = []
        for k, af in enumerate(self.airfoils):
            if af is None:  # linear-airfoil test mode
                fams.append(None)
                continue
            fam = PolarFamily.of(af)
            bad = [p for p in fam.polars if not p.is_360]
            if bad:
                name = self.airfoil_names[k] if k < len(self.airfoil_names) else fam.name
                raise PolarError(
                    f"airfoil '{name}': polar '{bad[0].name}' spans {bad[0].alpha_deg[0]:g}..{bad[0].alpha_deg[-1]:g} "
                    "deg; a rotor needs +-180 deg (reverse flow): extend it (extrapolate_360 = true in the rotor "
                    "file, or Polar.extrapolate_360())"
                )
            fams.append(fam)
        self.airfoils = fams
        if not self.airfoil_names:
            self.airfoil_names = [getattr(f, "name", f"airfoil{k}") for k, f in enumerate(fams)]
        if self.airfoils and (self.airfoil.min() < 0 or self.airfoil.max() >= len(self.airfoils)):
            raise ParameterError(
                f"station airfoil indices must be in 0..{len(self.airfoils) - 1}, got {sorted(set(self.airfoil))}"
            )
        if self.twist_075_deg is None:
            self.twist_075_deg = float(np.interp(0.75, self.r, self.twist_deg))

    def _per_station(self, name, value) -> np.ndarray:
        v = np.asarray(value, dtype=float)
        if v.ndim == 0:
            return np.full(self.r.size, float(v))
        if v.shape != self.r.shape:
            raise ParameterError(f"{name} has {v.size} values but there are {self.r.size} stations")
        return v.copy()

    @property
    def n_stations(self) -> int:
        return int(self.r.size)

    @staticmethod
    def stations(n: int, root: float, tip: float = 1.0, spacing: str = "uniform") -> tuple[np.ndarray, np.ndarray]:
        """Panel mid-points and widths between ``root`` and ``tip`` (``x``), ``uniform`` or ``cosine`` (finer at both
        ends) spacing."""
        if n < 1:
            raise ParameterError(f"stations must be at least 1, got {n}")
        if not 0.0 <= root < tip <= 1.0:
            raise ParameterError(f"need 0 <= root < tip <= 1, got root {root:g}, tip {tip:g}")
        if spacing == "uniform":
            edges = np.linspace(root, tip, n + 1)
        elif spacing == "cosine":
            edges = root + (tip - root) * 0.5 * (1.0 - np.cos(np.linspace(0.0, math.pi, n + 1)))
        else:
            raise ParameterError(f"station spacing must be 'uniform' or 'cosine', got {spacing!r}")
        return 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)


@dataclass
class Rotor:
    """An isolated rotor of identical rigid blades.

    Parameters
    ----------
    blade : Blade
    n_blades : int
    radius_m : float
    omega_rad_s : float
        Rotational speed ``Omega`` [rad/s].
    tip_loss : {"none", "b-factor", "prandtl"}
        ``b-factor``: no lift beyond ``x = B`` (drag kept; GenHel uses B = 0.97); ``prandtl``: lift times the
        Prandtl factor ``F = (2/pi) acos(exp(-N_b (1 - x) / (2 lambda)))`` (the hover form with the local inflow
        ratio, an approximation in forward flight, Leishman 2006 §3.3.9).
    tip_loss_factor : float
        ``B`` of the b-factor model.
    name : str
    """

    blade: Blade
    n_blades: int
    radius_m: float
    omega_rad_s: float
    tip_loss: str = "none"
    tip_loss_factor: float = 0.97
    name: str = "rotor"

    def __post_init__(self):
        if int(self.n_blades) != self.n_blades or self.n_blades < 1:
            raise ParameterError(f"n_blades must be a positive integer, got {self.n_blades!r}")
        self.n_blades = int(self.n_blades)
        _positive("radius_m", self.radius_m, "m")
        _positive("omega_rad_s", self.omega_rad_s, "rad/s")
        if self.tip_loss not in ("none", "b-factor", "prandtl"):
            raise ParameterError(f"tip_loss must be 'none', 'b-factor' or 'prandtl', got {self.tip_loss!r}")
        if not 0.5 < self.tip_loss_factor <= 1.0:
            raise ParameterError(f"tip_loss_factor must be in (0.5, 1], got {self.tip_loss_factor!r}")

    @property
    def tip_speed(self) -> float:
        """``Omega R`` [m/s]."""
        return self.omega_rad_s * self.radius_m

    @property
    def disk_area(self) -> float:
        return math.pi * self.radius_m**2

    @property
    def solidity(self) -> float:
        """Thrust-weighted solidity ``sigma = N_b c_e / (pi R)`` with ``c_e = 3 int c x^2 dx`` over the stations
        (the plain chord-over-radius ratio for a constant chord from root to tip)."""
        b = self.blade
        c_e = 3.0 * np.sum(b.chord_m * b.r**2 * b.dr) / np.sum(3.0 * b.r**2 * b.dr)
        return self.n_blades * c_e / (math.pi * self.radius_m)

    @property
    def nu_beta_squared(self) -> float:
        """Rotating flap frequency squared ``nu_beta^2 = 1 + e S_beta/I_beta + K_beta/(I_beta Omega^2)``."""
        b = self.blade
        e_m = b.hinge_offset * self.radius_m
        return (
            1.0
            + e_m * b.flap_moment_kg_m / b.flap_inertia_kg_m2
            + b.flap_spring_n_m_rad / (b.flap_inertia_kg_m2 * self.omega_rad_s**2)
        )

    def lock_number(self, density: float, lift_slope: float = 5.73) -> float:
        """``gamma = rho a c R^4 / I_beta`` with the thrust-weighted chord (J80 ch. 5)."""
        c_e = self.solidity * math.pi * self.radius_m / self.n_blades
        return density * lift_slope * c_e * self.radius_m**4 / self.blade.flap_inertia_kg_m2


@dataclass(frozen=True)
class FlightCondition:
    """Operating condition of the rotor (wind-tunnel style: the shaft angle is prescribed).

    Parameters
    ----------
    advance_ratio : float
        ``mu = V cos(alpha_s) / (Omega R)`` [-].
    shaft_tilt_deg : float
        ``alpha_s`` [deg], positive aft (forward flight: negative).
    density_kg_m3 : float
    speed_of_sound_m_s : float
    climb_inflow : float
        Extra inflow ratio (positive down) added to ``-mu tan(alpha_s)``, e.g. a climb rate; default 0.
    """

    advance_ratio: float
    shaft_tilt_deg: float = 0.0
    density_kg_m3: float = 1.225
    speed_of_sound_m_s: float = 340.3
    climb_inflow: float = 0.0

    def __post_init__(self):
        if not (0.0 <= self.advance_ratio < 1.0):
            raise ParameterError(f"advance_ratio must be in [0, 1), got {self.advance_ratio!r}")
        if not -45.0 <= self.shaft_tilt_deg <= 45.0:
            raise ParameterError(f"shaft_tilt_deg must be within +-45 deg, got {self.shaft_tilt_deg!r}")
        _positive("density_kg_m3", self.density_kg_m3, "kg/m^3")
        _positive("speed_of_sound_m_s", self.speed_of_sound_m_s, "m/s")

    @property
    def freestream_inflow(self) -> float:
        """``-mu tan(alpha_s)`` plus ``climb_inflow``: the part of ``lambda`` not induced by the rotor."""
        return -self.advance_ratio * math.tan(self.shaft_tilt_deg * DEG) + self.climb_inflow


@dataclass(frozen=True)
class Controls:
    """Blade pitch controls [deg]: collective at 0.75 R and first-harmonic cyclic (``theta1c cos + theta1s sin``).

    ``harmonics`` adds prescribed higher-harmonic pitch ``sum theta_nc cos(n psi) + theta_ns sin(n psi)`` as
    ``((n, theta_nc_deg, theta_ns_deg), ...)`` with ``n >= 2`` (higher-harmonic control, or a measured elastic
    torsion applied as a rigid pitch); the trim leaves it unchanged.
    """

    theta75_deg: float
    theta1c_deg: float = 0.0
    theta1s_deg: float = 0.0
    harmonics: tuple = ()

    def __post_init__(self):
        hs = []
        for h in self.harmonics:
            if len(h) != 3 or int(h[0]) != h[0] or int(h[0]) < 2:
                raise ParameterError(f"pitch harmonics must be (n >= 2, cos_deg, sin_deg) triples, got {h!r}")
            hs.append((int(h[0]), float(h[1]), float(h[2])))
        object.__setattr__(self, "harmonics", tuple(hs))

    def as_array(self) -> np.ndarray:
        return np.array([self.theta75_deg, self.theta1c_deg, self.theta1s_deg])

    @classmethod
    def from_array(cls, v, harmonics: tuple = ()) -> Controls:
        return cls(float(v[0]), float(v[1]), float(v[2]), harmonics)

    def with_values(self, v) -> Controls:
        """These controls with collective and cyclic replaced by ``v`` (harmonics kept)."""
        return Controls.from_array(v, self.harmonics)

    def harmonic_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(n, cos [rad], sin [rad])`` arrays of the higher harmonics (for the compiled kernel)."""
        n = np.array([h[0] for h in self.harmonics], dtype=np.int64)
        c = np.array([h[1] * DEG for h in self.harmonics], dtype=float)
        s = np.array([h[2] * DEG for h in self.harmonics], dtype=float)
        return n, c, s
