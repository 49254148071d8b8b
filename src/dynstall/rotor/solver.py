"""Time marching of the rotor to a periodic solution (equations in ``docs/rotor.md``).

Per azimuth step ``h`` (``dt = h/Omega``) and for every blade ``k`` (azimuth ``psi_k = psi + 2 pi k/N_b``):

1. flap (and optional torsion) advanced by the Newmark average-acceleration rule on the structural terms, with the
   aerodynamic forcing extrapolated linearly from the two previous steps (explicit coupling, second order;
   adequate for ``h <= 2.5 deg``);
2. section velocities from the full components (J80 ch. 5; ``exact`` kinematics keep ``cos beta``,
   ``sin beta``):

       u_T = e + (x - e) cos(beta) + mu sin(psi),
       u_P = lambda cos(beta) + mu cos(psi) sin(beta) + (x - e) beta',
       U = Omega R sqrt(u_T^2 + u_P^2),  phi = atan2(u_P, u_T),  alpha = theta - phi  (wrapped to +-180 deg),

   the radial component ``mu cos(psi)`` being left out of alpha, U and M (yawed-flow independence principle);
3. section coefficients from the dynamic stall model (input rows ``alpha, alpha_dot, q, q_dot, U, M, dt``;
   ``alpha_dot`` and ``q_dot`` by second-order backward differences of each section's history, ``q = theta_dot c/U``
   with the geometric pitch rate ``theta_dot``, or ``alpha_dot c/U`` with ``pitch_rate = "alpha-dot"``), or from
   the static +-180 deg tables for sections in reverse flow (``u_T < 0``), beyond ``|alpha| >
   ds_alpha_limit_deg`` or slower than ``ds_min_speed_ratio`` times the tip speed (their model states and rate
   histories restart from the steady state when they come back);
4. loads: ``L = q_dyn c F c_l`` (``F`` the tip-loss factor), ``D = q_dyn c c_d``, ``M_1/4 = q_dyn c^2 c_m``;
   ``F_n = L cos(phi) - D sin(phi)`` normal to the disk-plane-projected velocity, ``F_x = L sin(phi) + D cos(phi)``
   in-plane against the rotation; flap forcing ``int (r - e) F_n dr / (I_beta Omega^2)``.

The flap equation (J80 ch. 5, P86 ch. 7):
``beta'' + (e S_beta/I_beta + cos beta) sin beta + K_beta (beta - beta_p)/(I_beta Omega^2) = M_beta/(I_beta Omega^2)``
(``exact``), linearized to ``beta'' + nu_beta^2 beta = ...`` with ``small-angle`` kinematics; gravity and lag
are left out.

Periodicity (the convergence test): after each revolution the flap harmonics ``beta_0, beta_1c, beta_1s`` of every
blade and the mean thrust coefficient are compared with the previous revolution; the solution is periodic when,
after at least ``min_revolutions``, every harmonic changed by less than ``flap_tolerance_rad`` and ``C_T`` by less
than ``thrust_tolerance`` (relative).  The inflow is updated (under-relaxed) once per revolution and its change
enters the thrust test.  The solution is reported as not converged (never hidden) after ``max_revolutions``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ParameterError
from ..kernels.inputs import STEP_OK
from ..models.base import U_DT, U_MACH, U_SPEED, Y_CD, Y_CL, Y_CM, Y_F
from ..numerics import jit, jit_inline
from .geometry import DEG, Controls, FlightCondition, Rotor
from .inflow import Inflow, InflowState
from .results import RotorResult, first_harmonics
from .sections import SectionBank, _first_nonfinite, _harmless_rows, _partition, static_lookup

SPEED_FLOOR = 0.01

#: Bound in the generated module of :func:`_model_march` (its template :func:`_march_model` never runs here).
_model_step = _model_init = None


@dataclass(frozen=True)
class SolverSettings:
    """Numerical settings of the rotor solution.

    Parameters
    ----------
    azimuth_step_deg : float
        Azimuth step ``h`` [deg]; 1 deg is recommended with dynamic stall, 2.5-5 deg suffice for quasi-static aero.
    max_revolutions, min_revolutions : int
    flap_tolerance_rad : float
        Largest accepted per-revolution change of any flap harmonic [rad].
    thrust_tolerance : float
        Largest accepted per-revolution relative change of ``C_T``.
    kinematics : {"exact", "small-angle"}
        ``small-angle``: ``u_T = x + mu sin psi``, ``u_P = lambda + (x - e) beta' + mu beta cos psi`` and the
        linear flap restoring moment (the form of the textbook closed forms).
    aerodynamics : {"tables", "linear"}
        ``linear``: the thin-airfoil test mode, ``L = rho/2 (Omega R)^2 c a (theta u_T^2 -
        u_P u_T)``, ``F_n = L``, ``F_x = rho/2 (Omega R)^2 c [a (theta u_T u_P - u_P^2) + c_d0 u_T |u_T|]``, no
        moment, no dynamic stall model (the lift is that of the reversed section in reverse flow).
    linear_lift_slope, linear_cd0 : float
        ``a`` [1/rad] and ``c_d0`` of the linear mode.
    ds_alpha_limit_deg : float
        Sections with ``|alpha|`` above this (or in reverse flow) bypass the dynamic stall model.
    ds_min_speed_ratio : float
        Sections slower than this fraction of the tip speed also bypass it: next to the reverse-flow circle the
        angle of attack sweeps through tens of degrees within a few steps at almost no dynamic pressure, where a
        two-dimensional model's indicial and separation lags are meaningless (and its coefficients explode).
    pitch_rate : {"geometric", "alpha-dot"}
        Source of the model's pitch-rate input ``q``.
    allow_large_step : bool
        Run even when the azimuth step exceeds the model's step limit at the fastest section.
    engine : {"numba", "python"}
    section_loops : {"generated", "batch-stepper"}
        How the model steps the sections: :class:`dynstall.kernels.Stepper` (default; the generated loops for a
        model the batch kernels cannot pack) or the per-model loops of
        :func:`dynstall.rotor.sections.batch_functions` (see :class:`~dynstall.rotor.sections.SectionBank`).  The
        maps are the same to the last bit (tested).
    """

    azimuth_step_deg: float = 1.0
    max_revolutions: int = 40
    min_revolutions: int = 3
    flap_tolerance_rad: float = 1e-4
    thrust_tolerance: float = 1e-4
    kinematics: str = "exact"
    aerodynamics: str = "tables"
    linear_lift_slope: float = 5.73
    linear_cd0: float = 0.0
    ds_alpha_limit_deg: float = 45.0
    ds_min_speed_ratio: float = 0.1
    pitch_rate: str = "geometric"
    allow_large_step: bool = False
    engine: str = "numba"
    section_loops: str = "batch-stepper"

    def __post_init__(self):
        n = 360.0 / self.azimuth_step_deg if self.azimuth_step_deg > 0 else 0.0
        if not (0.05 <= self.azimuth_step_deg <= 15.0) or abs(n - round(n)) > 1e-9:
            raise ParameterError(
                f"azimuth_step_deg must divide 360 and lie in [0.05, 15] deg, got {self.azimuth_step_deg!r}"
            )
        for name, choices in (
            ("kinematics", ("exact", "small-angle")),
            ("aerodynamics", ("tables", "linear")),
            ("pitch_rate", ("geometric", "alpha-dot")),
            ("engine", ("numba", "python")),
            ("section_loops", ("generated", "batch-stepper")),
        ):
            if getattr(self, name) not in choices:
                raise ParameterError(f"{name} must be one of {list(choices)}, got {getattr(self, name)!r}")
        if self.max_revolutions < 1 or not 1 <= self.min_revolutions <= self.max_revolutions:
            raise ParameterError(
                f"need 1 <= min_revolutions <= max_revolutions, got {self.min_revolutions}, {self.max_revolutions}"
            )
        if not 0.0 <= self.ds_min_speed_ratio < 1.0:
            raise ParameterError(f"ds_min_speed_ratio must be in [0, 1), got {self.ds_min_speed_ratio!r}")
        if not 5.0 <= self.ds_alpha_limit_deg <= 90.0:
            raise ParameterError(f"ds_alpha_limit_deg must be in [5, 90], got {self.ds_alpha_limit_deg!r}")

    @property
    def steps_per_rev(self) -> int:
        return int(round(360.0 / self.azimuth_step_deg))


@dataclass
class _March:
    """Everything that carries over from one azimuth step to the next (a snapshot restores it)."""

    psi: float
    beta: np.ndarray
    dbeta: np.ndarray
    acc_beta: np.ndarray
    f_beta: np.ndarray
    f_beta_prev: np.ndarray
    theta_el: np.ndarray
    dtheta_el: np.ndarray
    acc_theta: np.ndarray
    f_theta: np.ndarray
    f_theta_prev: np.ndarray
    alpha_hist: np.ndarray  # [2, n]: previous and the one before
    q_hist: np.ndarray
    n_hist: np.ndarray  # [n]: valid history entries of each section (0 after a bypass)
    inflow: InflowState
    wake_map: np.ndarray | None = None  # [n_psi, n_stations]: induced inflow of the prescribed wake
    ph: object = None  # Peters-He states (a PetersHeState: immutable, shared by copies)
    bank_x: np.ndarray | None = None
    bank_active: np.ndarray | None = None
    revolutions: int = 0

    def copy(self) -> _March:
        out = replace(self)
        for name in (
            "beta",
            "dbeta",
            "acc_beta",
            "f_beta",
            "f_beta_prev",
            "theta_el",
            "dtheta_el",
            "acc_theta",
            "f_theta",
            "f_theta_prev",
            "alpha_hist",
            "q_hist",
            "n_hist",
            "wake_map",
            "bank_x",
            "bank_active",
        ):
            v = getattr(self, name)
            setattr(out, name, None if v is None else v.copy())
        return out


#: Per-step section quantities recorded over the last revolution (arrays ``[steps, n_blades * n_stations]``).
SECTION_FIELDS = (
    "alpha",
    "mach",
    "speed",
    "cl",
    "cd",
    "cm",
    "cn",
    "cc",
    "f",
    "theta",
    "inflow",
    "u_t",
    "u_p",
    "f_n",
    "f_x",
    "m_pitch",
    "ds_active",
    "reverse",
)


class RotorSolver:
    """March a rotor to its periodic solution for given controls.

    Parameters
    ----------
    rotor : Rotor
    condition : FlightCondition
    inflow : Inflow
    model : str or None
        Registry name of the dynamic stall model (``dynstall models``), or None / ``"static"`` for the static
        (quasi-steady) tables.
    parameters : dict, optional
        Model parameter overrides.
    settings : SolverSettings
    """

    def __init__(
        self,
        rotor: Rotor,
        condition: FlightCondition,
        inflow: Inflow | None = None,
        model: str | None = None,
        parameters: dict | None = None,
        settings: SolverSettings | None = None,
    ):
        self.rotor = rotor
        self.condition = condition
        self.inflow = inflow or Inflow()
        self.settings = settings or SolverSettings()
        if model in ("static", "quasi-static"):
            model = None
        self.parameters = dict(parameters or {})
        b = rotor.blade
        self.nb, self.ns = rotor.n_blades, b.n_stations
        self.n = self.nb * self.ns
        if self.settings.aerodynamics == "tables":
            if any(f is None for f in b.airfoils) or not b.airfoils:
                raise ParameterError("aerodynamics = 'tables' needs an airfoil (polar family) at every station")
            self.bank = SectionBank(
                b.airfoils,
                b.airfoil,
                b.chord_m,
                self.nb,
                model=model,
                parameters=parameters,
                engine=self.settings.engine,
                use_kernels=self.settings.section_loops == "batch-stepper",
            )
            self.model_name = self.bank.model_name or "static"
        else:
            if model is not None:
                raise ParameterError("aerodynamics = 'linear' runs without a dynamic stall model (model = 'static')")
            self.bank = None
            self.model_name = "linear"
        self._state: _March | None = None
        self._precompute()

    # ------------------------------------------------------------------------------------------------ set-up
    def _precompute(self):
        r, b, s = self.rotor, self.rotor.blade, self.settings
        self.h = s.azimuth_step_deg * DEG
        self.dt = self.h / r.omega_rad_s
        self.x = np.tile(b.r, self.nb)
        self.dx = np.tile(b.dr, self.nb)
        self.chord = np.tile(b.chord_m, self.nb)
        self.tw = np.tile((b.twist_deg - b.twist_075_deg) * DEG, self.nb)
        self.blade_of = np.repeat(np.arange(self.nb), self.ns)
        self.blade_offset = 2.0 * math.pi * np.arange(self.nb) / self.nb
        self.e = b.hinge_offset
        self.nu2 = r.nu_beta_squared
        self.es_over_i = b.hinge_offset * r.radius_m * b.flap_moment_kg_m / b.flap_inertia_kg_m2
        self.k_over_i = b.flap_spring_n_m_rad / (b.flap_inertia_kg_m2 * r.omega_rad_s**2)
        self.precone = b.precone_deg * DEG
        # torsion mode shape at every section (ones: the rigid pitch mode, or no torsion) and its generalized inertia
        tor = b.torsion
        self.phi_t = np.ones(self.n) if tor is None else np.tile(tor.shape(b.r, b.hinge_offset), self.nb)
        self.torsion_inertia = None if tor is None else tor.generalized_inertia(b.r, b.dr, b.hinge_offset)
        # tip-loss factor on lift for the B-factor model: fraction of each panel inside x <= B
        lo = self.x - 0.5 * self.dx
        if r.tip_loss == "b-factor":
            self.tip_factor = np.clip((r.tip_loss_factor - lo) / self.dx, 0.0, 1.0)
        else:
            self.tip_factor = np.ones(self.n)
        n = self.n
        self._work = {k: np.zeros(n) for k in ("phi", "theta", "lam", "u_t", "u_p", "f_n", "f_x", "m_p", "cn", "cc")}
        self._work["cl_eff"] = np.zeros(n)
        self._work["zeros"] = np.zeros(n)
        self._work["nan"] = np.full(n, np.nan)
        self._work["false"] = np.zeros(n, dtype=bool)
        self._work["use"] = np.zeros(n, dtype=bool)
        self._work["u"] = np.zeros((n, 7))
        self._work["blade_sums"] = np.zeros((3, self.nb))
        self._arguments = None  # (controls, the kernels' fixed arguments): see _step_arguments
        self._no_outputs = np.zeros((1, 1, 1))
        self.wake = None
        if self.inflow.is_wake:
            from .wake import PrescribedWake

            c_r = float(np.sum(b.chord_m * b.dr) / np.sum(b.dr)) / r.radius_m
            self.wake = PrescribedWake(b.r, b.dr, c_r, self.nb, self.inflow.wake)
        self.peters_he = None
        if self.inflow.is_finite_state:
            from .peters_he import PetersHe

            self.peters_he = PetersHe(self.inflow.harmonics, b.r, b.dr)
        if self.bank is not None and self.bank.has_model:
            mu = self.condition.advance_ratio
            u_max = r.tip_speed * (self.x + mu)
            self.bank.check_time_step(u_max, self.dt, s.allow_large_step)

    @property
    def lambda_free(self) -> float:
        return self.condition.freestream_inflow

    def _cold_state(self, controls: Controls, ct_guess: float | None = None) -> _March:
        r = self.rotor
        if ct_guess is None:
            ct_guess = 0.1 * r.solidity * 0.5  # C_T/sigma ~ 0.05
        infl = self.inflow.initial(ct_guess, self.condition.advance_ratio, self.lambda_free)
        nb = self.nb
        z = np.zeros(nb)
        ph0 = None if self.peters_he is None else self.peters_he.uniform_state(infl.lambda_0 - self.lambda_free)
        return _March(
            psi=0.0,
            beta=np.full(nb, self.precone if self.k_over_i > 0 else 0.0),
            dbeta=z.copy(),
            acc_beta=z.copy(),
            f_beta=z.copy(),
            f_beta_prev=z.copy(),
            theta_el=z.copy(),
            dtheta_el=z.copy(),
            acc_theta=z.copy(),
            f_theta=z.copy(),
            f_theta_prev=z.copy(),
            alpha_hist=np.zeros((2, self.n)),
            q_hist=np.zeros((2, self.n)),
            n_hist=np.zeros(self.n, dtype=np.int64),
            inflow=infl,
            wake_map=None
            if self.wake is None
            else np.full((self.wake.n_psi, self.ns), infl.lambda_0 - self.lambda_free),  # momentum start
            ph=ph0,
        )

    # ------------------------------------------------------------------------------------------------ state
    def snapshot(self) -> _March | None:
        """A copy of the marching state (for restarts from the same point, e.g. trim Jacobians)."""
        if self._state is None:
            return None
        st = self._state.copy()
        if self.bank is not None:
            st.bank_x = self.bank.X.copy()
            st.bank_active = self.bank.active.copy()
        return st

    def restore(self, state: _March | None) -> None:
        """Continue from a :meth:`snapshot` (None: start cold at the next :meth:`solve`)."""
        self._state = None if state is None else state.copy()
        if self.bank is not None:
            if state is None or state.bank_x is None:
                self.bank.reset()
            else:
                self.bank.X[:] = state.bank_x
                self.bank.active[:] = state.bank_active

    # ------------------------------------------------------------------------------------------------ physics
    def _inflow_coefficients(self, st: _March) -> tuple[float, float, float]:
        """``(lambda_0, lambda_c, lambda_s)`` of the kernel: the inflow state, or the free-stream part alone when a
        wake map supplies the induced inflow."""
        if self.wake is not None or self.peters_he is not None:
            return self.lambda_free, 0.0, 0.0
        return st.inflow.lambda_0, st.inflow.lambda_c, st.inflow.lambda_s

    def _wake_inflow(self, st: _March, psi: float) -> np.ndarray:
        """Induced inflow of the wake map or the Peters-He states at every section (zeros without either)."""
        if self.peters_he is not None:
            return self.peters_he.induced(st.ph, psi + self.blade_offset, time=psi).ravel()
        if self.wake is None:
            return self._work["zeros"]
        return self.wake.at(st.wake_map, psi + self.blade_offset).ravel()

    def _update_wake(self, st: _March, rec: dict, psi: np.ndarray, ct: float) -> tuple[float, float]:
        """New wake map from the last revolution's bound circulation (under-relaxed).

        Returns the change of the reported coefficients ``lambda_0, lambda_c, lambda_s`` (summed magnitudes: the
        measure of the other inflow models, which enters the periodicity test) and the RMS change of the map (in
        the history as ``d_wake_rms``: stall cells keep it from vanishing while the loads are periodic).

        ``Gamma = U c c_l / 2`` [divided by ``Omega R^2``] of the reference blade, the periodic circulation the
        wake was trailed with (:mod:`dynstall.rotor.wake`); the wake is convected by Glauert's momentum inflow
        for the revolution's thrust.
        """
        from .inflow import glauert_inflow

        wk, r = self.wake, self.rotor
        ns = self.ns
        gam = 0.5 * (rec["speed"][:, :ns] / r.tip_speed) * (self.chord[:ns] / r.radius_m) * rec["cl"][:, :ns]
        ps = np.mod(psi, 2.0 * math.pi)
        order = np.argsort(ps)
        grid = np.empty((wk.n_psi, ns))
        for i in range(ns):
            grid[:, i] = np.interp(wk.psi, ps[order], gam[order, i], period=2.0 * math.pi)
        mu = self.condition.advance_ratio
        lam_conv = glauert_inflow(ct, mu, self.lambda_free, self.inflow.kappa)
        target = wk.induced(grid, mu, lam_conv)
        change = self.inflow.relaxation * (target - st.wake_map)
        st.wake_map = st.wake_map + change
        # reported coefficients: area-weighted mean and first-harmonic gradients of the total inflow map
        lam = self.lambda_free + st.wake_map
        w = (self.x[:ns] * self.dx[:ns])[None, :]
        c, s_ = np.cos(wk.psi)[:, None], np.sin(wk.psi)[:, None]
        xx = self.x[:ns][None, :]
        lam0 = float(np.sum(lam * w) / (np.sum(w) * wk.n_psi))
        lamc = float(np.sum((lam - lam0) * xx * c * w) / np.sum(xx * xx * c * c * w))
        lams = float(np.sum((lam - lam0) * xx * s_ * w) / np.sum(xx * xx * s_ * s_ * w))
        old = st.inflow
        st.inflow = InflowState(lam0, lamc, lams)
        d_coef = abs(lam0 - old.lambda_0) + abs(lamc - old.lambda_c) + abs(lams - old.lambda_s)
        return d_coef, float(np.sqrt(np.mean(change * change)))

    def _update_peters_he(self, st: _March, rec: dict, psi: np.ndarray) -> float:
        """New Peters-He states from the last revolution's blade loads (under-relaxed like the other inflow models).

        The pressure coefficients (:meth:`~dynstall.rotor.peters_he.PetersHe.pressure_history`) come from the thrust
        component ``F_n cos(beta)`` of every station's normal force (the load the hub thrust sums).  With
        ``dynamic_harmonics`` > 0 the states are the periodic dynamic solution
        (:meth:`~dynstall.rotor.peters_he.PetersHe.periodic`: the orders ``b, 2 b, ...`` per revolution below half
        the steps of a revolution), else the steady solution ``[L][V]^-1 (1/2){tau}`` of the revolution means
        (Peters & He 1991).  Returns the largest change of the induced inflow over the reference blade's stations
        on a 10 deg azimuth grid (the measure that enters the periodicity test); ``st.inflow`` reports Pitt-Peters'
        coefficients of the mean states (:meth:`~dynstall.rotor.peters_he.PetersHe.first_harmonic`).
        """
        ph, r, cond = self.peters_he, self.rotor, self.condition
        nps = psi.size
        cosb = np.cos(rec["beta"]) if self.settings.kinematics == "exact" else np.ones_like(rec["beta"])
        lift = rec["f_n"].reshape(nps, self.nb, self.ns) * cosb[:, :, None]
        lift = lift / (cond.density_kg_m3 * r.omega_rad_s**2 * r.radius_m**3)
        blades = psi[:, None] + self.blade_offset[None, :]
        orders = self.nb * np.arange(1, self.inflow.dynamic_harmonics + 1)
        orders = orders[2 * orders < nps]
        if orders.size:
            tau_c, tau_s = ph.pressure_history(lift, blades)
            target = ph.periodic(tau_c, tau_s, psi, orders, cond.advance_ratio, self.lambda_free)
        else:
            tau_c, tau_s = ph.pressure_coefficients(lift, blades)
            target = ph.steady(tau_c, tau_s, cond.advance_ratio, self.lambda_free)
        old = st.ph
        new = old.relaxed(target, self.inflow.relaxation)
        grid = np.arange(36) * (math.pi / 18.0)
        change = float(np.max(np.abs(ph.induced(new, grid, time=grid) - ph.induced(old, grid, time=grid))))
        st.ph = new
        lam_i0, lam_c, lam_s = ph.first_harmonic(new)
        st.inflow = InflowState(self.lambda_free + lam_i0, lam_c, lam_s)
        return change

    def _step_arguments(self, ctl: Controls) -> tuple:
        """The arguments of the compiled kernels that stay fixed over a solve (``ctl``'s pitch terms among them),
        built once per controls object."""
        cached = self._arguments
        if cached is not None and cached[0] is ctl:
            return cached[1]
        r, cond, s, w = self.rotor, self.condition, self.settings, self._work
        b = r.blade
        exact = s.kinematics == "exact"
        kin_a = (self.x, self.e, self.ns, cond.advance_ratio)
        kin_b = (
            ctl.theta75_deg * DEG,
            ctl.theta1c_deg * DEG,
            ctl.theta1s_deg * DEG,
            *ctl.harmonic_arrays(),
            self.tw,
            self.chord,
            r.omega_rad_s,
            r.tip_speed,
            cond.speed_of_sound_m_s,
            exact,
            s.pitch_rate == "geometric",
            s.ds_alpha_limit_deg * DEG,
            s.ds_min_speed_ratio * r.tip_speed,
            self.dt,
            self.phi_t,
        )
        kin_out = (w["u"], w["phi"], w["theta"], w["lam"], w["u_t"], w["u_p"], w["use"])
        loads_a = (self.bank is None, s.linear_lift_slope, s.linear_cd0)
        loads_b = (self.tip_factor, w["u"], w["phi"], w["theta"], w["lam"], w["u_t"], w["u_p"])
        loads_c = (
            exact,
            self.x,
            self.dx,
            self.e,
            self.chord,
            self.ns,
            r.radius_m,
            r.tip_speed,
            cond.density_kg_m3,
            self.lambda_free,
            w["f_n"],
            w["f_x"],
            w["m_p"],
            w["cn"],
            w["cc"],
            w["cl_eff"],
            w["blade_sums"],
            self.phi_t,
        )
        tor = b.torsion
        forcing = (
            b.flap_inertia_kg_m2 * r.omega_rad_s**2,
            self.k_over_i,
            self.precone,
            exact,
            self.nu2,
            self.es_over_i,
            tor is not None,
            self.torsion_inertia * r.omega_rad_s**2 if tor is not None else 1.0,
        )
        args = (kin_a, kin_b, kin_out, loads_a, loads_b, loads_c, forcing)
        self._arguments = (ctl, args)
        return args

    def _aero(self, st: _March, ctl: Controls, psi: float, record: dict | None, row: int, full: bool = True):
        """Loads at azimuth ``psi``: returns flap and torsion forcing per blade and the hub load sums.

        ``record`` receives row ``row`` of the section and blade fields; with ``full`` false only those that the
        convergence test of :meth:`solve` reads (flapping, hub loads, C_N), for a revolution that cannot be the
        last one.
        """
        w = self._work
        kin_a, kin_b, kin_out, loads_a, loads_b, loads_c, forcing = self._step_arguments(ctl)
        psib = psi + self.blade_offset
        _kinematics_kernel(
            psib,
            st.beta,
            st.dbeta,
            st.theta_el,
            st.dtheta_el,
            *kin_a,
            *self._inflow_coefficients(st),
            self._wake_inflow(st, psi),
            *kin_b,
            st.alpha_hist,
            st.q_hist,
            st.n_hist,
            *kin_out,
        )
        u = w["u"]
        if self.bank is None:
            cl = cd = cm = w["zeros"]
            y = None
        else:
            cl, cd, cm, _cn, _cc, _f, y = self.bank.evaluate(u, w["use"])
        blade_sums = w["blade_sums"]
        hub = np.zeros(8)
        _loads_kernel(*loads_a, cl, cd, cm, *loads_b, psib, st.beta, *loads_c, hub)
        f_beta, f_theta = np.empty(self.nb), np.empty(self.nb)
        _forcing_kernel(blade_sums, st.beta, *forcing, f_beta, f_theta)
        if record is not None:
            has_y = y is not None and "model_outputs" in record
            _record_kernel(
                row,
                full,
                u,
                w["nan"] if y is None else y[:, Y_F],
                self._no_outputs[0] if y is None else y,
                cd,
                cm,
                w["cl_eff"],
                w["cn"],
                w["cc"],
                w["theta"],
                w["lam"],
                w["u_t"],
                w["u_p"],
                w["f_n"],
                w["f_x"],
                w["m_p"],
                w["use"] if y is not None else w["false"],
                hub,
                st.beta,
                st.theta_el,
                blade_sums,
                has_y,
                record["model_outputs"] if has_y else self._no_outputs,
                *(record[k] for k in _RECORD_ORDER),
            )
        return f_beta, f_theta, hub

    def _advance(self, st: _March, ctl: Controls, record, row, full: bool = True):
        tor = self.rotor.blade.torsion
        # 1. structure, with the forcing extrapolated from the two previous steps
        if tor is None:
            nu2_t, c_t = 0.0, 0.0
        else:
            nu, zeta = tor.frequency_per_rev, tor.damping_ratio
            nu2_t, c_t = nu * nu, 2.0 * zeta * nu
        st.beta, st.dbeta = _extrapolated_newmark(
            st.beta, st.dbeta, st.acc_beta, st.f_beta, st.f_beta_prev, self.nu2, 0.0, self.h
        )
        if tor is not None:
            st.theta_el, st.dtheta_el = _extrapolated_newmark(
                st.theta_el, st.dtheta_el, st.acc_theta, st.f_theta, st.f_theta_prev, nu2_t, c_t, self.h
            )
        st.psi += self.h
        # 2-4. kinematics, section aerodynamics, loads at the new azimuth
        f_beta, f_theta, hub = self._aero(st, ctl, st.psi, record, row, full)
        st.f_beta_prev, st.f_beta = st.f_beta, f_beta
        st.acc_beta = f_beta - self.nu2 * st.beta
        if tor is not None:
            st.f_theta_prev, st.f_theta = st.f_theta, f_theta
            st.acc_theta = f_theta - nu2_t * st.theta_el - c_t * st.dtheta_el
        return hub

    #: March the static tables (one airfoil) and the linear mode a revolution at a time in one compiled loop
    #: (:func:`_march_static`; False: step by step through :meth:`_advance`, the same numbers).
    compiled_march = True

    def _revolution(self, st: _March, ctl: Controls, record: dict, full: bool) -> None:
        """One revolution of :meth:`_advance` steps (rows 0 .. steps - 1 of ``record``)."""
        nps = self.settings.steps_per_rev
        bank = self.bank
        static = bank is None or (not bank.has_model and len(bank.tables) == 1)
        march = None
        if self.compiled_march and not static and bank.has_model:
            march = _model_march(bank)
        if not self.compiled_march or not (static or march is not None):
            for j in range(nps):
                self._advance(st, ctl, record, j, full)
            return
        first = 0
        if march is not None and not bank._kernel_started:
            self._advance(st, ctl, record, 0, full)  # the batch stepper starts from Python (Stepper.start)
            first = 1
        w = self._work
        kin_a, kin_b, kin_out, loads_a, loads_b, loads_c, forcing = self._step_arguments(ctl)
        if self.wake is not None or self.peters_he is not None:
            lam_extra = np.empty((nps - first, self.n))
            psi = st.psi
            for j in range(nps - first):
                psi += self.h
                lam_extra[j] = self._wake_inflow(st, psi)
        else:
            lam_extra = w["zeros"][None, :]
        tor = self.rotor.blade.torsion
        nu2_t = c_t = 0.0
        if tor is not None:
            nu, zeta = tor.frequency_per_rev, tor.damping_ratio
            nu2_t, c_t = nu * nu, 2.0 * zeta * nu
        common = (
            nps - first,
            st.psi,
            self.h,
            self.blade_offset,
            st.beta,
            st.dbeta,
            st.acc_beta,
            st.f_beta,
            st.f_beta_prev,
            st.theta_el,
            st.dtheta_el,
            st.acc_theta,
            st.f_theta,
            st.f_theta_prev,
            self.nu2,
            tor is not None,
            nu2_t,
            c_t,
            lam_extra,
            self.wake is not None or self.peters_he is not None,
            *self._inflow_coefficients(st),
            kin_a,
            kin_b,
            st.alpha_hist,
            st.q_hist,
            st.n_hist,
            kin_out,
        )
        fields = tuple(record[k][first:] for k in _RECORD_ORDER)
        if bank is None or not bank.has_model:
            if bank is None:
                tables, tables_y = None, self._no_outputs[0]
            else:
                tab = bank.tables[0]
                if bank._all is None:
                    bank._all = np.arange(bank.n, dtype=np.int64)
                tables, tables_y = (tab.alpha, tab.mach, tab.cl, tab.cd, tab.cm, bank._all), bank.Y
            out = _march_static(
                *common,
                tables,
                tables_y,
                loads_a,
                w["zeros"],
                loads_b,
                loads_c,
                forcing,
                full,
                w["nan"],
                self._no_outputs,
                w["false"],
                fields,
            )
        else:
            tab = bank.tables[0]
            if bank._index is None:
                bank._index = np.empty((3, bank.n), dtype=np.int64)
            if bank._rows is None:
                bank._rows = np.empty_like(w["u"])
            status = np.zeros(3, dtype=np.int64)
            out = march(
                *common,
                (tab.alpha, tab.mach, tab.cl, tab.cd, tab.cm),
                loads_a,
                loads_b,
                loads_c,
                forcing,
                full,
                fields,
                record["model_outputs"][first:],
                bank.groups[0][0],
                bank.X,
                bank.Y,
                bank.active,
                bank._index,
                bank._rows,
                bank.stepper.numba_step().data,
                status,
            )
            if status[0] == 1:
                bank.stepper.check(int(status[1]), dt=self.dt)
            elif status[0] == 2:
                bank.raise_non_finite(int(status[1]), w["u"])
        st.psi, st.beta, st.dbeta, st.acc_beta, st.f_beta, st.f_beta_prev = out[:6]
        if tor is not None:
            st.theta_el, st.dtheta_el, st.acc_theta, st.f_theta, st.f_theta_prev = out[6:]

    def _start(self, st: _March, ctl: Controls):
        """Loads at the initial azimuth (models initialized at their steady state) to seed the forcing history."""
        f_beta, f_theta, _ = self._aero(st, ctl, st.psi, None, 0)
        st.f_beta = st.f_beta_prev = f_beta
        st.acc_beta = f_beta - self.nu2 * st.beta
        st.f_theta = st.f_theta_prev = f_theta
        tor = self.rotor.blade.torsion
        if tor is not None:
            nu = tor.frequency_per_rev
            st.acc_theta = f_theta - nu * nu * st.theta_el

    # ------------------------------------------------------------------------------------------------ solve
    def _new_record(self, n_steps):
        rec = {
            k: np.zeros((n_steps, self.n), dtype=bool if k in ("ds_active", "reverse") else float)
            for k in SECTION_FIELDS
        }
        if self.bank is not None and self.bank.has_model:
            rec["model_outputs"] = np.zeros((n_steps, self.n, self.bank.Y.shape[1]))
        rec["hub"] = np.zeros((n_steps, 8))
        for k in ("beta", "theta_el", "m_beta", "m_theta", "blade_thrust"):
            rec[k] = np.zeros((n_steps, self.nb))
        return rec

    def solve(self, controls: Controls, warm: bool = True, ct_guess: float | None = None, progress=None):
        """March to the periodic solution for ``controls``; returns a :class:`~dynstall.rotor.results.RotorResult`.

        ``warm`` continues from the current state (the previous solution), else the rotor starts cold (flap at
        rest, models at their steady states, inflow from ``ct_guess``).  ``progress(rev, info)`` is called after
        every revolution.
        """
        s = self.settings
        if self._state is None or not warm:
            if self.bank is not None:
                self.bank.reset()
            self._state = self._cold_state(controls, ct_guess)
            self._start(self._state, controls)
        st = self._state
        nps = s.steps_per_rev
        rho_a = self.condition.density_kg_m3 * self.rotor.disk_area
        omr = self.rotor.tip_speed
        f_norm = rho_a * omr * omr
        history = []
        prev_h = None
        prev_ct = None
        converged = False
        rec = self._new_record(nps)
        prev_cn = None
        for rev in range(1, s.max_revolutions + 1):
            # an earlier revolution is never the one returned (but a wake needs every revolution's circulation)
            full = rev >= s.min_revolutions or self.wake is not None or self.peters_he is not None
            self._revolution(st, controls, rec, full)
            st.revolutions += 1
            psi = st.psi - self.h * (nps - 1 - np.arange(nps))
            harm = first_harmonics(rec["beta"], psi[:, None] + self.blade_offset[None, :])
            mean = rec["hub"].mean(axis=0)
            ct = mean[0] / f_norm
            cs, cc = mean[4] / f_norm, mean[5] / f_norm
            d_wake = None
            if self.wake is not None:
                d_inflow, d_wake = self._update_wake(st, rec, psi, ct)
            elif self.peters_he is not None:
                d_inflow = self._update_peters_he(st, rec, psi)
            else:
                target = self.inflow.target(ct, cs, cc, self.condition.advance_ratio, self.lambda_free)
                new_inflow = st.inflow.relaxed(target, self.inflow.relaxation)
                old = st.inflow
                d_inflow = abs(new_inflow.lambda_0 - old.lambda_0)
                d_inflow += abs(new_inflow.lambda_c - old.lambda_c) + abs(new_inflow.lambda_s - old.lambda_s)
                st.inflow = new_inflow
            d_beta = np.inf if prev_h is None else float(np.max(np.abs(harm - prev_h)))
            d_ct = np.inf if prev_ct is None else abs(ct - prev_ct) / max(abs(ct), 1e-6)
            cn0 = rec["cn"][:, : self.ns]
            d_cn = np.inf if prev_cn is None else float(np.max(np.abs(cn0 - prev_cn)))
            info = {
                "revolution": st.revolutions,
                "ct": ct,
                "beta0_deg": harm[0, 0] / DEG,
                "beta1c_deg": harm[0, 1] / DEG,
                "beta1s_deg": harm[0, 2] / DEG,
                "d_beta_rad": d_beta,
                "d_ct_rel": d_ct,
                "d_inflow": d_inflow,
                "d_cn_max": d_cn,
            }
            if d_wake is not None:
                info["d_wake_rms"] = d_wake
            history.append(info)
            if progress is not None:
                progress(rev, info)
            prev_h, prev_ct, prev_cn = harm, ct, cn0.copy()
            ok_beta = d_beta < s.flap_tolerance_rad
            ok_ct = d_ct < s.thrust_tolerance and d_inflow < s.thrust_tolerance * max(abs(st.inflow.lambda_0), 1e-3)
            if rev >= s.min_revolutions and ok_beta and ok_ct:
                converged = True
                break
        return RotorResult.from_record(self, controls, rec, psi, history, converged, inflow=st.inflow)


@jit
def _extrapolated_newmark(y, dy, acc, f, f_prev, k, c, h):
    """One average-acceleration Newmark step of ``y'' + c y' + k y = f`` per blade (module docstring, step 1),
    the forcing at the next step extrapolated linearly as ``2 f - f_prev``; returns the new ``(y, y')`` (the new
    ``y''`` follows from the new forcing, :meth:`RotorSolver._advance`)."""
    n = y.shape[0]
    y_next, dy_next = np.empty(n), np.empty(n)
    den = 1.0 + 0.5 * c * h + 0.25 * k * h * h
    for i in range(n):
        f_next = 2.0 * f[i] - f_prev[i]
        a = (f_next - k * (y[i] + h * dy[i] + 0.25 * h * h * acc[i]) - c * (dy[i] + 0.5 * h * acc[i])) / den
        dy_next[i] = dy[i] + 0.5 * h * (acc[i] + a)
        y_next[i] = y[i] + h * dy[i] + 0.25 * h * h * (acc[i] + a)
    return y_next, dy_next


@jit
def _forcing_kernel(
    blade_sums, beta, flap_scale, k_over_i, precone, exact, nu2, es_over_i, torsion, torsion_scale, f_beta, f_theta
):
    """Flap and torsion forcing per blade from the span integrals of :func:`_loads_kernel`: the flap equation of
    the module docstring divided by ``I_beta Omega^2`` (with ``exact`` kinematics its nonlinear restoring terms
    on the right-hand side, against the linear ``nu_beta^2 beta`` of the Newmark rule), the quarter-chord moment
    divided by ``I_theta Omega^2``."""
    for k in range(beta.shape[0]):
        fb = blade_sums[0, k] / flap_scale + k_over_i * precone
        if exact:
            bb = beta[k]
            fb = fb + nu2 * bb - ((es_over_i + math.cos(bb)) * math.sin(bb) + k_over_i * bb)
        f_beta[k] = fb
        f_theta[k] = blade_sums[1, k] / torsion_scale if torsion else 0.0


#: Order of the record fields after the model outputs in the arguments of :func:`_record_kernel`.
_RECORD_ORDER = (*SECTION_FIELDS, "hub", "beta", "theta_el", "m_beta", "m_theta", "blade_thrust")


@jit
def _record_kernel(
    row,
    full,
    u,
    fsep,
    y,
    cd,
    cm,
    cl_eff,
    cn,
    cc,
    theta,
    lam,
    ut,
    up,
    fn,
    fx,
    mp,
    use,
    hub,
    beta,
    theta_el,
    blade_sums,
    has_y,
    model_outputs,
    r_alpha,
    r_mach,
    r_speed,
    r_cl,
    r_cd,
    r_cm,
    r_cn,
    r_cc,
    r_f,
    r_theta,
    r_inflow,
    r_ut,
    r_up,
    r_fn,
    r_fx,
    r_mp,
    r_ds,
    r_reverse,
    r_hub,
    r_beta,
    r_theta_el,
    r_m_beta,
    r_m_theta,
    r_thrust,
):
    """Row ``row`` of the record: :data:`SECTION_FIELDS`, the model outputs (with ``has_y``), the hub and blade
    fields; with ``full`` false only C_N, the hub loads and the flapping (what the convergence test reads)."""
    n = u.shape[0]
    for i in range(n):
        r_cn[row, i] = cn[i]
    for j in range(hub.shape[0]):
        r_hub[row, j] = hub[j]
    for k in range(beta.shape[0]):
        r_beta[row, k] = beta[k]
    if not full:
        return
    for i in range(n):
        r_alpha[row, i] = u[i, 0]
        r_mach[row, i] = u[i, 5]
        r_speed[row, i] = u[i, 4]
        r_cl[row, i] = cl_eff[i]
        r_cd[row, i] = cd[i]
        r_cm[row, i] = cm[i]
        r_cc[row, i] = cc[i]
        r_f[row, i] = fsep[i]
        r_theta[row, i] = theta[i]
        r_inflow[row, i] = lam[i]
        r_ut[row, i] = ut[i]
        r_up[row, i] = up[i]
        r_fn[row, i] = fn[i]
        r_fx[row, i] = fx[i]
        r_mp[row, i] = mp[i]
        r_ds[row, i] = use[i]
        r_reverse[row, i] = ut[i] < 0.0
    if has_y:
        for i in range(n):
            for j in range(y.shape[1]):
                model_outputs[row, i, j] = y[i, j]
    for k in range(beta.shape[0]):
        r_theta_el[row, k] = theta_el[k]
        r_m_beta[row, k] = blade_sums[0, k]
        r_m_theta[row, k] = blade_sums[1, k]
        r_thrust[row, k] = blade_sums[2, k]


@jit_inline
def _march_kinematics(
    j, psi, h, blade_offset, beta, dbeta, acc_beta, f_beta, f_beta_prev, nu2, theta_el, dtheta_el, acc_theta, f_theta,
    f_theta_prev, torsion, nu2_t, c_t, lam_extra, per_step, lam0, lamc, lams, kin_a, kin_b, alpha_hist, q_hist,
    n_hist, kin_out,
):  # fmt: skip
    """The start of azimuth step ``j`` of a compiled march: the Newmark predictor of the flap (and torsion) states,
    the new azimuth and the section kinematics (:func:`_kinematics_kernel`, into ``kin_out``), as
    :meth:`RotorSolver._advance` does them.  Returns ``(psi, psib, beta, dbeta, theta_el, dtheta_el)``."""
    beta, dbeta = _extrapolated_newmark(beta, dbeta, acc_beta, f_beta, f_beta_prev, nu2, 0.0, h)
    if torsion:
        theta_el, dtheta_el = _extrapolated_newmark(
            theta_el, dtheta_el, acc_theta, f_theta, f_theta_prev, nu2_t, c_t, h
        )
    psi += h
    psib = psi + blade_offset
    lam_row = lam_extra[j] if per_step else lam_extra[0]
    _kinematics_kernel(
        psib, beta, dbeta, theta_el, dtheta_el, *kin_a, lam0, lamc, lams, lam_row, *kin_b, alpha_hist, q_hist, n_hist,
        *kin_out,
    )  # fmt: skip
    return psi, psib, beta, dbeta, theta_el, dtheta_el


@jit_inline
def _march_loads(loads_a, cl, cd, cm, loads_b, psib, beta, loads_c, forcing):
    """The section loads, their span and hub sums (:func:`_loads_kernel`) and the flap and torsion forcing
    (:func:`_forcing_kernel`) of a compiled march's step: ``(hub, f_beta_new, f_theta_new)``."""
    hub = np.zeros(8)
    _loads_kernel(*loads_a, cl, cd, cm, *loads_b, psib, beta, *loads_c, hub)
    fb_new, ft_new = np.empty(beta.shape[0]), np.empty(beta.shape[0])
    _forcing_kernel(loads_c[16], beta, *forcing, fb_new, ft_new)
    return hub, fb_new, ft_new


@jit_inline
def _march_forcing(fb_new, ft_new, beta, f_beta, nu2, torsion, theta_el, dtheta_el, f_theta, f_theta_prev, acc_theta,
                   nu2_t, c_t):  # fmt: skip
    """The end of a compiled march's step: the forcing history and the accelerations of the Newmark rule.
    Returns ``(f_beta_prev, f_beta, acc_beta, f_theta_prev, f_theta, acc_theta)``."""
    f_beta_prev, f_beta = f_beta, fb_new
    acc_beta = fb_new - nu2 * beta
    if torsion:
        f_theta_prev, f_theta = f_theta, ft_new
        acc_theta = ft_new - nu2_t * theta_el - c_t * dtheta_el
    return f_beta_prev, f_beta, acc_beta, f_theta_prev, f_theta, acc_theta


@jit
def _march_static(
    n_steps,
    psi,
    h,
    blade_offset,
    beta,
    dbeta,
    acc_beta,
    f_beta,
    f_beta_prev,
    theta_el,
    dtheta_el,
    acc_theta,
    f_theta,
    f_theta_prev,
    nu2,
    torsion,
    nu2_t,
    c_t,
    lam_extra,
    per_step,
    lam0,
    lamc,
    lams,
    kin_a,
    kin_b,
    alpha_hist,
    q_hist,
    n_hist,
    kin_out,
    tables,
    tables_y,
    loads_a,
    zeros,
    loads_b,
    loads_c,
    forcing,
    full,
    nan,
    no_outputs,
    false,
    record,
):
    """``n_steps`` azimuth steps of :meth:`RotorSolver._advance` in one compiled loop, for the static tables (one
    airfoil) or the linear mode (``tables`` None): the same kernels in the same order, so the same numbers.

    ``lam_extra`` holds the wake or Peters-He inflow of every step (``per_step``) or one row of zeros.  Returns
    the state that :meth:`RotorSolver._advance` leaves in the :class:`_March` (``psi`` and the per-blade arrays).
    """
    u, use = kin_out[0], kin_out[6]
    for j in range(n_steps):
        psi, psib, beta, dbeta, theta_el, dtheta_el = _march_kinematics(
            j, psi, h, blade_offset, beta, dbeta, acc_beta, f_beta, f_beta_prev, nu2, theta_el, dtheta_el, acc_theta,
            f_theta, f_theta_prev, torsion, nu2_t, c_t, lam_extra, per_step, lam0, lamc, lams, kin_a, kin_b,
            alpha_hist, q_hist, n_hist, kin_out,
        )  # fmt: skip
        if tables is None:
            cl = cd = cm = zeros
            y = no_outputs[0]
            fsep = nan
            flags = false
        else:
            y = tables_y
            static_lookup(u[:, 0], u[:, U_MACH], *tables, y)
            cl, cd, cm = y[:, Y_CL], y[:, Y_CD], y[:, Y_CM]
            fsep = y[:, Y_F]
            flags = use
        hub, fb_new, ft_new = _march_loads(loads_a, cl, cd, cm, loads_b, psib, beta, loads_c, forcing)
        _record_kernel(
            j,
            full,
            u,
            fsep,
            y,
            cd,
            cm,
            loads_c[15],
            loads_c[13],
            loads_c[14],
            loads_b[3],
            loads_b[4],
            loads_b[5],
            loads_b[6],
            loads_c[10],
            loads_c[11],
            loads_c[12],
            flags,
            hub,
            beta,
            theta_el,
            loads_c[16],
            False,
            no_outputs,
            *record,
        )
        f_beta_prev, f_beta, acc_beta, f_theta_prev, f_theta, acc_theta = _march_forcing(
            fb_new,
            ft_new,
            beta,
            f_beta,
            nu2,
            torsion,
            theta_el,
            dtheta_el,
            f_theta,
            f_theta_prev,
            acc_theta,
            nu2_t,
            c_t,
        )
    return psi, beta, dbeta, acc_beta, f_beta, f_beta_prev, theta_el, dtheta_el, acc_theta, f_theta, f_theta_prev


def _march_model(
    n_steps,
    psi,
    h,
    blade_offset,
    beta,
    dbeta,
    acc_beta,
    f_beta,
    f_beta_prev,
    theta_el,
    dtheta_el,
    acc_theta,
    f_theta,
    f_theta_prev,
    nu2,
    torsion,
    nu2_t,
    c_t,
    lam_extra,
    per_step,
    lam0,
    lamc,
    lams,
    kin_a,
    kin_b,
    alpha_hist,
    q_hist,
    n_hist,
    kin_out,
    tables,
    loads_a,
    loads_b,
    loads_c,
    forcing,
    full,
    record,
    model_outputs,
    kp,
    x_states,
    y,
    active,
    index,
    rows,
    step_data,
    status,
):
    """``n_steps`` azimuth steps of :meth:`RotorSolver._advance` with a dynamic stall model in one compiled loop:
    the section bank's batch-stepper path (:meth:`~dynstall.rotor.sections.SectionBank.evaluate`) with the same
    kernels in the same order, so the same numbers.

    The template of the generated module of :func:`_model_march` (``_model_step`` the compiled step of the batch
    stepper, :meth:`dynstall.kernels.Stepper.numba_step`, which needs a started stepper; ``_model_init`` the model's
    ``init_many``).  ``status`` receives ``(0, 0, 0)``, or where the loop stopped:
    ``(1, code, step)`` for a step the batch stepper refused, ``(2, section, step)`` for a non-finite load.
    """
    u, use = kin_out[0], kin_out[6]
    status[0] = 0
    for j in range(n_steps):
        psi, psib, beta, dbeta, theta_el, dtheta_el = _march_kinematics(
            j, psi, h, blade_offset, beta, dbeta, acc_beta, f_beta, f_beta_prev, nu2, theta_el, dtheta_el, acc_theta,
            f_theta, f_theta_prev, torsion, nu2_t, c_t, lam_extra, per_step, lam0, lamc, lams, kin_a, kin_b,
            alpha_hist, q_hist, n_hist, kin_out,
        )  # fmt: skip
        n_start, _n_cont, n_static = _partition(use, active, False, index)
        _harmless_rows(u, use, rows)
        code = _model_step(
            step_data, rows[0, U_DT], rows[:, 0], rows[:, U_SPEED], rows[:, U_MACH], rows[:, 1], rows[:, 2], rows[:, 3],
            True,
        )  # fmt: skip
        if code != STEP_OK:
            status[0], status[1], status[2] = 1, code, j
            break
        if n_start > 0:
            _model_init(kp, x_states, u, y, index[0, :n_start])
        if n_static > 0:
            static_lookup(u[:, 0], u[:, U_MACH], *tables, index[2, :n_static], y)
        bad = _first_nonfinite(y, Y_F)
        if bad >= 0:
            status[0], status[1], status[2] = 2, bad, j
            break
        cl, cd, cm = y[:, Y_CL], y[:, Y_CD], y[:, Y_CM]
        hub, fb_new, ft_new = _march_loads(loads_a, cl, cd, cm, loads_b, psib, beta, loads_c, forcing)
        _record_kernel(
            j, full, u, y[:, Y_F], y, cd, cm, loads_c[15], loads_c[13], loads_c[14], loads_b[3], loads_b[4],
            loads_b[5], loads_b[6], loads_c[10], loads_c[11], loads_c[12], use, hub, beta, theta_el, loads_c[16], True,
            model_outputs, *record,
        )  # fmt: skip
        f_beta_prev, f_beta, acc_beta, f_theta_prev, f_theta, acc_theta = _march_forcing(
            fb_new,
            ft_new,
            beta,
            f_beta,
            nu2,
            torsion,
            theta_el,
            dtheta_el,
            f_theta,
            f_theta_prev,
            acc_theta,
            nu2_t,
            c_t,
        )
    return psi, beta, dbeta, acc_beta, f_beta, f_beta_prev, theta_el, dtheta_el, acc_theta, f_theta, f_theta_prev


#: The names the generated module of :func:`_model_march` takes from this module and :mod:`.sections`.
_MARCH_NAMES = ("_march_kinematics", "_march_loads", "_march_forcing", "_record_kernel")
_MARCH_SECTION_NAMES = ("_partition", "_harmless_rows", "_first_nonfinite", "static_lookup")
_MARCHES: dict = {}


def _model_march(bank: SectionBank):
    """The compiled model march (:func:`_march_model` in a generated module around the bank's batch stepper and the
    model's ``init_many``), or None where it does not apply (no batch stepper, several airfoils or chords, a model
    with flap inputs, no generated harness module, no writable cache folder, ``DYNSTALL_NO_JIT``).

    Generated like the kernels of :mod:`dynstall.kernels.codegen` into the private cache folder, so that numba
    caches it on disk; its name carries a hash of its text.
    """
    import inspect

    from ..numerics import NO_JIT

    st = bank.stepper
    if NO_JIT or st is None or st.flap_input or len(bank.groups) != 1 or len(bank.tables) != 1:
        return None
    init = bank.init_many
    step_mod = getattr(getattr(st.numba_step().function, "py_func", None), "__module__", None)
    init_mod = getattr(getattr(init, "py_func", None), "__module__", None)
    if step_mod is None or init_mod is None or not init_mod.startswith("dynstall_harness_"):
        return None
    key = (step_mod, init_mod)
    if key in _MARCHES:
        return _MARCHES[key]
    from ..kernels.cache import load_module
    from ..kernels.codegen import cache_dir, dependency_digest

    body = inspect.getsource(_march_model)
    head = (
        '"""The rotor march of dynstall.rotor.solver around one batch kernel (generated; do not edit)."""\n\n'
        "import numpy as np\n\n"
        "from dynstall.kernels.inputs import STEP_OK\n"
        "from dynstall.models.base import U_DT, U_MACH, U_SPEED, Y_CD, Y_CL, Y_CM, Y_F\n"
        "from dynstall.numerics import jit\n"
        f"from dynstall.rotor.sections import {', '.join(_MARCH_SECTION_NAMES)}\n"
        f"from dynstall.rotor.solver import {', '.join(_MARCH_NAMES)}\n"
        f"from {step_mod} import {st.numba_step().function.py_func.__name__} as _model_step\n"
        f"from {init_mod} import init_many as _model_init\n\n\n"
    )
    src = head + "@jit\n" + body
    digest = dependency_digest([_march_model], src)  # every source the march compiles, and its own text
    try:
        mod = load_module(f"dynstall_rotor_march_{digest}", cache_dir(), src)
    except (OSError, ImportError):  # pragma: no cover - no writable cache folder: the step-by-step path
        _MARCHES[key] = None
    else:
        _MARCHES[key] = mod._march_model
    return _MARCHES[key]


@jit
def _wrap(a):
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@jit
def _kinematics_kernel(
    psib,
    beta,
    dbeta,
    th_el,
    dth_el,
    x,
    e,
    ns,
    mu,
    lam0,
    lamc,
    lams,
    lam_extra,
    th75,
    th1c,
    th1s,
    hn,
    hc,
    hs,
    tw,
    chord,
    omega,
    omr,
    a_sound,
    exact,
    geometric,
    alpha_limit,
    min_speed,
    dt,
    phi_t,
    alpha_hist,
    q_hist,
    n_hist,
    u,
    phi_out,
    theta_out,
    lam_out,
    ut_out,
    up_out,
    use_out,
):
    """Section velocities, angles and model input rows ``u`` of every section (module docstring, steps 2-3).

    Updates the per-section histories of alpha and q used for the backward-difference rates.
    """
    n = x.shape[0]
    k_trig = -1  # the blade whose azimuth and flap functions are below (sections run blade by blade)
    ps = cps = sps = cb = sb = 0.0
    for i in range(n):
        k = i // ns
        if k != k_trig:
            k_trig = k
            ps = psib[k]
            cps = math.cos(ps)
            sps = math.sin(ps)
            cb = math.cos(beta[k])
            sb = math.sin(beta[k])
        lam = lam0 + x[i] * (lamc * cps + lams * sps) + lam_extra[i]
        xe = x[i] - e
        if exact:
            ut = e + xe * cb + mu * sps  # exact rigid-blade components (J80 ch. 5)
            up = lam * cb + mu * cps * sb + xe * dbeta[k]
        else:
            ut = x[i] + mu * sps  # small angles (J80 ch. 5)
            up = lam + xe * dbeta[k] + mu * beta[k] * cps
        theta = th75 + tw[i] + th1c * cps + th1s * sps + phi_t[i] * th_el[k]  # elastic twist phi(x) q
        theta_rate = omega * (-th1c * sps + th1s * cps + phi_t[i] * dth_el[k])
        for j in range(hn.shape[0]):  # prescribed higher-harmonic pitch
            cn_ = math.cos(hn[j] * ps)
            sn_ = math.sin(hn[j] * ps)
            theta += hc[j] * cn_ + hs[j] * sn_
            theta_rate += omega * hn[j] * (-hc[j] * sn_ + hs[j] * cn_)
        speed = omr * math.sqrt(ut * ut + up * up)
        phi = math.atan2(up, ut)
        alpha = _wrap(theta - phi)
        nh = n_hist[i]
        if nh >= 2:
            adot = (3.0 * _wrap(alpha - alpha_hist[0, i]) - _wrap(alpha_hist[0, i] - alpha_hist[1, i])) / (2.0 * dt)
        elif nh == 1:
            adot = _wrap(alpha - alpha_hist[0, i]) / dt
        else:
            adot = 0.0
        spd = max(speed, SPEED_FLOOR)
        q = (theta_rate if geometric else adot) * chord[i] / spd
        if nh >= 2:
            qdot = (3.0 * q - 4.0 * q_hist[0, i] + q_hist[1, i]) / (2.0 * dt)
        elif nh == 1:
            qdot = (q - q_hist[0, i]) / dt
        else:
            qdot = 0.0
        alpha_hist[1, i] = alpha_hist[0, i]
        alpha_hist[0, i] = alpha
        q_hist[1, i] = q_hist[0, i]
        q_hist[0, i] = q
        u[i, 0] = alpha
        u[i, 1] = adot
        u[i, 2] = q
        u[i, 3] = qdot
        u[i, 4] = speed
        u[i, 5] = speed / a_sound
        u[i, 6] = dt
        phi_out[i] = phi
        theta_out[i] = theta
        lam_out[i] = lam
        ut_out[i] = ut
        up_out[i] = up
        use = ut > 0.0 and abs(alpha) <= alpha_limit and speed >= min_speed
        use_out[i] = use
        # a section outside the model's domain restarts its rate history: it re-enters at a steady state
        n_hist[i] = min(nh + 1, 2) if use else 0


@jit
def _loads_kernel(
    linear,
    a_lin,
    cd0_lin,
    cl,
    cd,
    cm,
    tip,
    u,
    phi,
    theta,
    lam,
    ut,
    up,
    psib,
    beta,
    exact,
    x,
    dx,
    e,
    chord,
    ns,
    radius,
    omr,
    rho,
    lambda_free,
    f_n,
    f_x,
    m_p,
    cn_out,
    cc_out,
    cl_out,
    blade_sums,
    phi_t,
    hub,
):
    """Section loads (module docstring, step 4), their span integrals per blade and the hub sums.

    ``blade_sums`` rows: flap moment about the hinge, quarter-chord moment (weighted by the torsion mode shape
    ``phi_t``: the generalized force of the torsion mode), blade thrust.  ``hub``: thrust,
    torque, H force, Y force, thrust moments (sin, cos), induced power, profile power.
    """
    n = x.shape[0]
    blade_sums[:, :] = 0.0
    hub[:] = 0.0
    k_trig = -1  # the blade whose azimuth and flap functions are below (sections run blade by blade)
    cb = sb = cps = sps = 0.0
    for i in range(n):
        k = i // ns
        if k != k_trig:
            k_trig = k
            if exact:
                cb = math.cos(beta[k])
                sb = math.sin(beta[k])
            else:
                cb = 1.0
                sb = beta[k]
            cps = math.cos(psib[k])
            sps = math.sin(psib[k])
        alpha = u[i, 0]
        speed = u[i, 4]
        q_dyn = 0.5 * rho * speed * speed
        if linear:
            q0 = 0.5 * rho * omr * omr * chord[i]
            lift = q0 * a_lin * (theta[i] * ut[i] * ut[i] - up[i] * ut[i]) * tip[i]  # linear (thin-airfoil) mode
            fn = lift
            fx = q0 * a_lin * (theta[i] * ut[i] * up[i] - up[i] * up[i]) * tip[i] + q0 * cd0_lin * ut[i] * abs(ut[i])
            mp = 0.0
            cl_e = lift / (q_dyn * chord[i]) if q_dyn > 0.0 else 0.0
            cd_e = cd0_lin
            p_prof = q0 * cd0_lin * abs(ut[i]) ** 3 * omr
        else:
            cl_e = cl[i] * tip[i]
            cd_e = cd[i]
            lift = q_dyn * chord[i] * cl_e
            drag = q_dyn * chord[i] * cd_e
            cph = math.cos(phi[i])
            sph = math.sin(phi[i])
            fn = lift * cph - drag * sph  # normal force from lift and drag
            fx = lift * sph + drag * cph
            mp = q_dyn * chord[i] * chord[i] * cm[i]
            p_prof = drag * speed
        ca = math.cos(alpha)
        sa = math.sin(alpha)
        cn_out[i] = cl_e * ca + cd_e * sa
        cc_out[i] = cl_e * sa - cd_e * ca
        cl_out[i] = cl_e
        f_n[i] = fn
        f_x[i] = fx
        m_p[i] = mp
        w = dx[i] * radius
        xe = x[i] - e
        d_t = fn * cb * w
        blade_sums[0, k] += fn * xe * radius * w
        blade_sums[1, k] += phi_t[i] * mp * w  # generalized moment of the torsion mode (Galerkin, geometry.Torsion)
        blade_sums[2, k] += d_t
        hub[0] += d_t  # thrust
        hub[1] += fx * (e + xe * cb) * radius * w  # torque
        hub[2] += (fx * sps - fn * sb * cps) * w  # H force (aft)
        hub[3] += (-fx * cps - fn * sb * sps) * w  # Y force (advancing side)
        hub[4] += x[i] * sps * d_t  # thrust moment toward the advancing side (times 1/R)
        hub[5] += x[i] * cps * d_t  # thrust moment toward the rear (times 1/R)
        hub[6] += (lam[i] - lambda_free) * omr * d_t  # induced power
        hub[7] += p_prof * w  # profile power
