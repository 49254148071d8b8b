"""Pitch–plunge typical section with dynamic stall aerodynamics (stall flutter), and pitch damping of oscillations.

Structure (per unit span; plunge ``h`` positive down, pitch ``theta`` nose-up, about the pitch axis at ``x_p`` chords
from the leading edge; centre of gravity ``x_theta`` chords aft of the axis)::

    m h_dd     + S theta_dd + c_h h_dot     + k_h h                = -L
    S h_dd     + I theta_dd + c_t theta_dot + k_t (theta - theta0) =  M_p

with ``S = m x_theta c`` (static imbalance), ``k_h = m omega_h^2``, ``k_t = I omega_t^2`` (uncoupled natural
frequencies), ``c_h = 2 zeta_h m omega_h``, ``c_t = 2 zeta_t I omega_t`` (structural damping ratios).  The section
is specified by its mean (static equilibrium) angle: the spring's neutral angle ``theta0`` and the static plunge are
those that hold the steady aerodynamic loads of the model at that angle, and the simulation starts there, at rest,
with a pitch or plunge offset.  Aerodynamic loads from any registered
model: ``L = q_inf c C_L``, ``M_p = q_inf c^2 [C_M + C_N (x_p - 1/4)]`` (``q_inf = rho V^2 / 2``; the normal force
acts at the quarter chord).  The model sees the quarter-chord angle and pitch rate of the section,
``alpha = theta + theta_dot c (1/4 - x_p)/V + atan(h_dot/V)``, ``q = theta_dot c/V``
(:func:`dynstall.motion.quarter_chord_alpha`, Theodorsen kinematics), with their rates from the accelerations.

Coupling:

* **monolithic** (continuous-time models): one hybrid ODE of the structural states and the model's states,
  integrated by :mod:`dynstall.integrate` (RK4 with switch location by default, or a ``solve_ivp`` method); the
  model's switching functions are events of the coupled system.  Where the model's loads depend on the rates
  ``alpha_dot``, ``q_dot`` (apparent-mass terms) the accelerations and the loads are solved together by fixed-point
  iteration (contraction ~ apparent mass / structural mass);
* **staggered** (discrete-time models, or continuous ones through their compiled step): per time step the structure
  is advanced by RK4 with the aerodynamic loads extrapolated linearly from the last two steps (second-order
  predictor), then the model's ``step`` is called with the new kinematics; the time loop is generated around the
  model's ``step`` (:func:`dynstall.kernels.codegen.coupled_module`, with :func:`typical_advance` and
  :func:`typical_loads`), as the time loop of :func:`dynstall.simulate` is.

``TypicalSection`` is the case-file motion type ``typical-section``; :func:`simulate_section` (called by
:func:`dynstall.simulate` for it) returns a :class:`~dynstall.results.Result` whose states include ``h`` [m],
``theta`` [rad] and their rates; :func:`limit_cycle` measures the final oscillation; :func:`pitch_damping` is the
aerodynamic damping (work per cycle, :func:`dynstall.metrics.aerodynamic_damping`) of a prescribed pitch
oscillation about the pitch axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .errors import MotionError, SimulationError
from .motion import DEG, SPEED_OF_SOUND, Motion, _check_positive, _speed_and_mach
from .numerics import interpreted, jit, jit_callee, jit_inline, rk4_row_stages

if TYPE_CHECKING:  # pragma: no cover
    from .results import Result

#: Fixed-point iterations for rate-dependent loads, and their tolerance on the accelerations (relative).
MAX_ITER = 30
ITER_TOL = 1e-12


@dataclass(frozen=True)
class TypicalSection(Motion):
    """A pitch–plunge typical section in a steady stream (case-file ``[motion] type = "typical-section"``).

    Parameters
    ----------
    chord_m : float
        Chord [m].
    pitch_axis : float
        Elastic (pitch) axis, fraction of chord from the leading edge.
    mass_kg_m : float
        Mass per unit span [kg/m].
    inertia_kg_m : float
        Pitch moment of inertia about the pitch axis per unit span [kg m^2/m].
    cg_offset : float
        Centre of gravity aft of the pitch axis [chords] (static imbalance ``S = m cg_offset c``).
    plunge_frequency_hz, pitch_frequency_hz : float
        Uncoupled natural frequencies [Hz] (springs ``k_h = m omega_h^2``, ``k_t = I omega_t^2``).
    plunge_damping, pitch_damping : float
        Structural damping ratios [-].
    mean_deg : float
        Static equilibrium pitch angle [deg] under the steady aerodynamic loads (the torsion spring's neutral angle
        is set to hold it).
    theta_init_deg, h_init : float
        Initial pitch [deg] and plunge [chords] offsets from the static equilibrium; the section starts at rest.
    mach, speed_m_s : float
        Give one (free stream).
    speed_of_sound : float
        [m/s].
    air_density : float
        [kg/m^3].
    cycles : int
        Duration in periods of the uncoupled pitch mode.
    steps_per_cycle : int
        Time steps per uncoupled pitch period.
    aero_factor : float
        Multiplies the aerodynamic loads (0: structure alone, e.g. to check the energy balance).
    """

    chord_m: float = 0.5
    pitch_axis: float = 0.25
    mass_kg_m: float = 40.0
    inertia_kg_m: float = 0.5
    cg_offset: float = 0.0
    plunge_frequency_hz: float = 2.0
    pitch_frequency_hz: float = 6.5
    plunge_damping: float = 0.05
    pitch_damping: float = 0.01
    mean_deg: float = 14.0
    theta_init_deg: float = 1.0
    h_init: float = 0.0
    mach: float | None = None
    speed_m_s: float | None = None
    speed_of_sound: float = SPEED_OF_SOUND
    air_density: float = 1.225
    cycles: int = 30
    steps_per_cycle: int = 360
    aero_factor: float = 1.0
    type_name: str = field(default="typical-section", init=False, repr=False)
    #: the response is computed with the aerodynamics: :func:`dynstall.simulate` calls :meth:`run`
    coupled: ClassVar[bool] = True

    def run(self, model, polar=None, *, parameters=None, parameter_set=None, engine="numba", integrator=None):
        """The coupled response with ``model`` (:func:`simulate_section`; :func:`dynstall.simulate` calls this)."""
        return simulate_section(model, polar, self, parameters=parameters, parameter_set=parameter_set,
                                engine=engine, integrator=integrator)  # fmt: skip

    def __post_init__(self):
        _check_positive(
            chord_m=self.chord_m,
            mass_kg_m=self.mass_kg_m,
            inertia_kg_m=self.inertia_kg_m,
            plunge_frequency_hz=self.plunge_frequency_hz,
            pitch_frequency_hz=self.pitch_frequency_hz,
            air_density=self.air_density,
        )
        _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)
        for name in ("plunge_damping", "pitch_damping", "aero_factor"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise MotionError(f"{name} must be >= 0, got {v}")
        if int(self.cycles) != self.cycles or self.cycles < 1:
            raise MotionError(f"cycles must be a positive integer, got {self.cycles}")
        if int(self.steps_per_cycle) != self.steps_per_cycle or self.steps_per_cycle < 8:
            raise MotionError(f"steps_per_cycle must be an integer >= 8, got {self.steps_per_cycle}")
        det = self.mass_kg_m * self.inertia_kg_m - self.static_imbalance**2
        if det <= 0:
            raise MotionError(
                f"the mass matrix is not positive definite: m I - S^2 = {det:.4g} with m = {self.mass_kg_m}, "
                f"I = {self.inertia_kg_m}, S = {self.static_imbalance:.4g} (reduce cg_offset or raise inertia_kg_m)"
            )

    # -- derived structural quantities
    @property
    def speed(self) -> float:
        return _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)[0]

    @property
    def mach_number(self) -> float:
        return _speed_and_mach(self.mach, self.speed_m_s, self.speed_of_sound)[1]

    @property
    def static_imbalance(self) -> float:
        """``S = m x_theta c`` [kg m/m]."""
        return self.mass_kg_m * self.cg_offset * self.chord_m

    @property
    def omega_h(self) -> float:
        return 2.0 * math.pi * self.plunge_frequency_hz

    @property
    def omega_t(self) -> float:
        return 2.0 * math.pi * self.pitch_frequency_hz

    @property
    def period(self) -> None:
        return None

    @property
    def reduced_frequency(self) -> float:
        """``k = omega_t c / (2 V)`` of the uncoupled pitch mode."""
        return self.omega_t * self.chord_m / (2.0 * self.speed)

    def mass_matrix(self) -> np.ndarray:
        s = self.static_imbalance
        return np.array([[self.mass_kg_m, s], [s, self.inertia_kg_m]])

    def time_grid(self) -> np.ndarray:
        n = int(self.cycles) * int(self.steps_per_cycle)
        return np.arange(n + 1) * (1.0 / self.pitch_frequency_hz / self.steps_per_cycle)

    def sample(self):
        raise MotionError(
            "a typical section's motion is the response to the aerodynamic loads: run it with "
            "dynstall.simulate(model, polar, section) (or dynstall.aeroelastic.simulate_section)"
        )


# packed section constants for the compiled helpers
(P_C, P_XP, P_V, P_MACH, P_QF, P_M00, P_M01, P_M11, P_KH, P_KT, P_CH, P_CT, P_TH0) = range(13)


@jit_inline
def section_input(sp, z, hdd, thdd, dt, out):
    """Model input row of the structural state ``z = (h, theta, h_dot, theta_dot)`` and accelerations."""
    v = sp[P_V]
    c = sp[P_C]
    arm = c * (0.25 - sp[P_XP]) / v
    r = z[2] / v
    out[0] = z[1] + z[3] * arm + math.atan(r)  # quarter-chord angle (pitch rate and plunge induced)
    out[1] = z[3] + thdd * arm + (hdd / v) / (1.0 + r * r)
    out[2] = z[3] * c / v
    out[3] = thdd * c / v
    out[4] = v
    out[5] = sp[P_MACH]
    out[6] = dt


@jit_inline
def section_loads(sp, y):
    """Lift [N/m] and moment about the pitch axis [N m/m] of an output row (cn, cc, cl, cd, cm, ...)."""
    qc = sp[P_QF] * sp[P_C]
    return qc * y[2], qc * sp[P_C] * (y[4] + y[0] * (sp[P_XP] - 0.25))


@jit_inline
def section_accelerations(sp, z, lift, moment):
    """``(h_dd, theta_dd)`` from the structural equations with the given loads."""
    f1 = -sp[P_CH] * z[2] - sp[P_KH] * z[0] - lift
    f2 = -sp[P_CT] * z[3] - sp[P_KT] * (z[1] - sp[P_TH0]) + moment
    return sp[P_M00] * f1 + sp[P_M01] * f2, sp[P_M01] * f1 + sp[P_M11] * f2


#: The three as plain Python (:func:`dynstall.numerics.interpreted`, the same numbers) for the few calls before the
#: coupled loop (steady state, first input row): the loop inlines them (:func:`typical_advance`), so compiled on
#: their own they would be three libraries that a staggered run uses only there.
_loads_py, _accelerations_py, _input_py = map(interpreted, (section_loads, section_accelerations, section_input))


class _Section:
    """Structural equations and kinematics of a :class:`TypicalSection` (SI, radians)."""

    def __init__(self, sec: TypicalSection):
        self.sec = sec
        self.c = sec.chord_m
        minv = np.linalg.inv(sec.mass_matrix())
        self.kh = sec.mass_kg_m * sec.omega_h**2
        self.kt = sec.inertia_kg_m * sec.omega_t**2
        # static equilibrium (set by :meth:`equilibrium`): angle, plunge and the spring's neutral angle
        self.theta_eq = sec.mean_deg * DEG
        self.h_eq = 0.0
        self.sp = np.array(
            [
                sec.chord_m,
                sec.pitch_axis,
                sec.speed,
                sec.mach_number,
                sec.aero_factor * 0.5 * sec.air_density * sec.speed**2,
                minv[0, 0],
                minv[0, 1],
                minv[1, 1],
                self.kh,
                self.kt,
                2.0 * sec.plunge_damping * sec.mass_kg_m * sec.omega_h,
                2.0 * sec.pitch_damping * sec.inertia_kg_m * sec.omega_t,
                self.theta_eq,
            ]
        )

    def equilibrium(self, y_steady) -> None:
        """Spring neutral angle and static plunge that hold the steady loads ``y_steady`` at the mean angle."""
        lift, moment = self.loads(y_steady)
        self.sp[P_TH0] = self.theta_eq - moment / self.kt
        self.h_eq = -lift / self.kh

    def energy(self, h, theta, h_dot, theta_dot) -> np.ndarray:
        """Structural energy of the motion about the static equilibrium (kinetic + springs) [J/m]."""
        sec = self.sec
        m, s, inertia = sec.mass_kg_m, sec.static_imbalance, sec.inertia_kg_m
        hd, td = np.asarray(h_dot), np.asarray(theta_dot)
        dh = np.asarray(h) - self.h_eq
        dt = np.asarray(theta) - self.theta_eq
        return 0.5 * m * hd**2 + s * hd * td + 0.5 * inertia * td**2 + 0.5 * self.kh * dh**2 + 0.5 * self.kt * dt**2

    def loads(self, y) -> tuple[float, float]:
        return _loads_py(self.sp, np.ascontiguousarray(y, dtype=float))

    def accelerations(self, z, lift, moment) -> np.ndarray:
        return np.array(_accelerations_py(self.sp, np.ascontiguousarray(z, dtype=float), lift, moment))

    def input_row(self, z, acc, dt=0.0) -> np.ndarray:
        out = np.empty(7)
        _input_py(self.sp, np.ascontiguousarray(z, dtype=float), float(acc[0]), float(acc[1]), dt, out)
        return out


def _rate_dependent(mdl, kp, x, u) -> bool:
    """Whether the model's loads change with alpha_dot or q_dot at fixed state (apparent-mass terms)."""
    cls = type(mdl)
    y0 = np.zeros(len(mdl.output_columns))
    y1 = np.zeros_like(y0)
    cls.outputs(kp, x.copy(), u, y0)
    u1 = u.copy()
    u1[1] += 1.0
    u1[3] += 1.0
    cls.outputs(kp, x.copy(), u1, y1)
    return bool(np.any(y0[:5] != y1[:5]))


class CoupledSystem:
    """The monolithic hybrid ODE of the section and a continuous model (a :class:`dynstall.integrate.HybridSystem`)."""

    def __init__(self, mdl, section: _Section, x_model: np.ndarray):
        cls = type(mdl)
        self.cls = cls
        self.mdl = mdl
        self.sec = section
        self.kp = mdl.kp._replace(chord=float(section.c))
        self.nc = int(getattr(cls, "n_continuous", mdl.n_states))
        self.n = 4 + self.nc
        self.n_events = int(getattr(cls, "n_events", 0) or 0) if getattr(cls, "events", None) is not None else 0
        self.has_switch = getattr(cls, "switch", None) is not None
        self.work = x_model.copy()
        self.dx = np.zeros(mdl.n_states)
        self.y = np.zeros(len(mdl.output_columns))
        self.g = np.zeros(max(self.n_events, 1))
        self.acc = (0.0, 0.0)
        self.u = np.zeros(7)
        self._key = None  # state of the last evaluation (and its switch flags): repeated evaluations are free
        self._flags = None
        self.rates = _rate_dependent(mdl, self.kp, self.work, section.input_row(np.zeros(4), np.zeros(2)))

    def evaluate(self, x: np.ndarray):
        """(input row, accelerations) at the coupled state ``x``; the output row is left in ``self.y``."""
        key = x.tobytes()
        if key == self._key and self._flags == self.work[self.nc :].tobytes():
            return self.u, self.acc
        self._key = key
        self._flags = self.work[self.nc :].tobytes()
        z = x[:4]
        self.work[: self.nc] = x[4:]
        sp, u, y = self.sec.sp, self.u, self.y
        hdd, thdd = self.acc
        if self.rates:  # loads depend on the rates: solve loads and accelerations together
            for _ in range(MAX_ITER):
                section_input(sp, z, hdd, thdd, 0.0, u)
                self.cls.outputs(self.kp, self.work, u, y)
                a, b = section_accelerations(sp, z, *section_loads(sp, y))
                done = abs(a - hdd) <= ITER_TOL * (1.0 + abs(a)) and abs(b - thdd) <= ITER_TOL * (1.0 + abs(b))
                hdd, thdd = a, b
                if done:
                    break
            else:
                raise SimulationError(
                    "the aerodynamic apparent-mass loads and the accelerations did not converge (the added mass is "
                    "too large for the section's mass): raise mass_kg_m / inertia_kg_m"
                )
            section_input(sp, z, hdd, thdd, 0.0, u)
            self.cls.outputs(self.kp, self.work, u, y)
        else:  # loads from the state, the angle and the pitch rate alone
            section_input(sp, z, hdd, thdd, 0.0, u)
            self.cls.outputs(self.kp, self.work, u, y)
            hdd, thdd = section_accelerations(sp, z, *section_loads(sp, y))
            section_input(sp, z, hdd, thdd, 0.0, u)
        self.acc = (hdd, thdd)
        return u, self.acc

    def deriv(self, t, x):
        u, acc = self.evaluate(x)
        self.cls.rhs(self.kp, self.work, u, self.dx)
        out = np.empty(self.n)
        out[0] = x[2]
        out[1] = x[3]
        out[2] = acc[0]
        out[3] = acc[1]
        out[4:] = self.dx[: self.nc]
        return out

    def output(self, t, x, y):
        self.evaluate(x)
        y[:] = self.y

    def event_values(self, t, x):
        u, _ = self.evaluate(x)
        self.cls.events(self.kp, self.work, u, self.g)
        return self.g[: self.n_events].copy()

    def apply_switch(self, t, x):
        if not self.has_switch:
            return x
        u, _ = self.evaluate(x)
        self.cls.switch(self.kp, self.work, u)
        self._key = None
        out = x.copy()
        out[4:] = self.work[: self.nc]
        return out

    def stiffness(self):
        fn = getattr(self.mdl, "stiffness", None)
        if fn is None:
            return None
        u = self.sec.input_row(np.zeros(4), np.zeros(2))[None, :]
        return float(fn(u, self.sec.c))


def steady_init(cls):
    """The model's ``init`` as plain Python (:func:`dynstall.numerics.interpreted`: the same operations, the same
    numbers), for the few steady states a coupled section starts from: compiled, it would be a library that the
    coupled run needs nowhere else (the coupled loop, :func:`dynstall.kernels.codegen.coupled_module`, compiles
    the step as part of itself, and a step that starts from ``init`` on a row with ``dt <= 0`` inlines it)."""
    fn = _STEADY_INITS.get(cls)
    if fn is None:
        fn = _STEADY_INITS[cls] = interpreted(cls.init)
    return fn


_STEADY_INITS: dict[type, object] = {}


def _steady_loads(mdl, sec: TypicalSection, section: _Section) -> np.ndarray:
    """The model's steady output row at the mean angle; sets the section's static equilibrium from it."""
    kp = mdl.kp._replace(chord=float(sec.chord_m))
    x = np.zeros(mdl.n_states)
    y = np.zeros(len(mdl.output_columns))
    rest = np.array([0.0, section.theta_eq, 0.0, 0.0])
    steady_init(type(mdl))(kp, x, section.input_row(rest, np.zeros(2)), y)
    section.equilibrium(y)
    return y


def _initial(mdl, sec: TypicalSection, section: _Section):
    """The structural state at rest at the initial offsets from the equilibrium, and the model's steady state there."""
    kp = mdl.kp._replace(chord=float(sec.chord_m))
    x = np.zeros(mdl.n_states)
    y = np.zeros(len(mdl.output_columns))
    s0 = np.array([section.h_eq + sec.h_init * sec.chord_m, section.theta_eq + sec.theta_init_deg * DEG, 0.0, 0.0])
    u = section.input_row(s0, np.zeros(2))
    steady_init(type(mdl))(kp, x, u, y)
    acc = section.accelerations(s0, *section.loads(y))
    return s0, kp, x, y, acc


@jit_inline
def _structure_deriv(sp, z, f, out):
    """``z' = (h_dot, theta_dot, h_dd, theta_dd)`` of the structure alone under the loads ``f = (lift, moment)``;
    inlined into the RK4 of :func:`typical_advance` (its only caller)."""
    hdd, thdd = section_accelerations(sp, z, f[0], f[1])
    out[0] = z[2]
    out[1] = z[3]
    out[2] = hdd
    out[3] = thdd


# rows of the loads record of the staggered typical section (lift, moment): the last step, the one before, the
# extrapolation to the end of the step, and the middle of the step
(F_NOW, F_PREV, F_NEXT, F_MID) = range(4)


@jit
def typical_advance(data, t, n, u):
    """Staggered coupling, structure side (:func:`dynstall.kernels.codegen.coupled_module`): the loads at ``t[n]``
    extrapolated linearly from the last two steps, the structure advanced to ``t[n]`` by RK4
    (:data:`dynstall.numerics.rk4_row_stages`) with the loads linear over the step, and the model's input row ``u`` from
    its state and the accelerations at the extrapolated loads.  ``data = (sp, z, f, struct, alpha)``: section
    constants, structural state, loads record (rows ``F_*``), and the records of the state and the angle."""
    sp, z, f = data[0], data[1], data[2]
    dt = t[n] - t[n - 1]
    for i in range(2):
        f[F_NEXT, i] = 2.0 * f[F_NOW, i] - f[F_PREV, i]
        f[F_MID, i] = 0.5 * f[F_NOW, i] + 0.5 * f[F_NEXT, i]
    w = np.empty(20)  # the RK4's stage state, then k1 .. k4
    rk4_row_stages(_structure_deriv, None, sp, (f[F_NOW], f[F_MID], f[F_NEXT]), z, 0, w, 0, 4, 4, 4, dt)
    hdd, thdd = section_accelerations(sp, z, f[F_NEXT, 0], f[F_NEXT, 1])
    section_input(sp, z, hdd, thdd, dt, u)


@jit
def typical_loads(data, t, n, u, y):
    """Staggered coupling, load side: the section loads of the model's outputs ``y`` at ``t[n]`` into the loads
    record, and the structural state and the angle into their records (see :func:`typical_advance`)."""
    sp, z, f, struct, alpha = data
    lift, moment = section_loads(sp, y)
    f[F_PREV, 0] = f[F_NOW, 0]
    f[F_PREV, 1] = f[F_NOW, 1]
    f[F_NOW, 0] = lift
    f[F_NOW, 1] = moment
    for i in range(4):  # element by element: an array assignment compiles numba's generic setitem (seconds)
        struct[n, i] = z[i]
    alpha[n] = u[0]


def _coupled_loop(cls, advance, loads, engine: str, args: tuple):
    """The staggered coupled loop of model class ``cls`` with a structure's ``advance`` and ``loads``
    (:func:`dynstall.kernels.codegen.coupled_function`) and the engine that runs it: ``"auto"`` is the compiled
    loop unless it is not compiled yet (for the arguments ``args``) and the run (time grid ``args[4]``) has at most
    ``AUTO_INTERPRETED_STEPS`` steps, as :meth:`dynstall.models.base.Model.run` resolves a loop not built yet.  The
    coupled loop is one call, so a built loop is always loaded (it cannot go on compiled part-way as
    ``Model.run`` does)."""
    from .kernels.codegen import coupled_function, coupled_module
    from .models.base import AUTO_INTERPRETED_STEPS
    from .numerics import is_compiled

    t = args[4]
    bad = np.flatnonzero(~(np.diff(t) > 0.0))  # the loop's step has no steady start (models.base.STARTS)
    if bad.size:
        i = int(bad[0]) + 1
        raise SimulationError(
            f"the coupled loop needs a strictly increasing time grid, got t[{i}] = {t[i]!r} s after "
            f"t[{i - 1}] = {t[i - 1]!r} s"
        )
    if engine == "auto":
        loop = coupled_module(cls, advance, loads).coupled_loop
        engine = "numba" if t.shape[0] > AUTO_INTERPRETED_STEPS or is_compiled(loop, args) else "python"
    return coupled_function(cls, advance, loads, engine), engine


def _staggered(mdl, sec, section, t, engine):
    s, kp, x, y0, acc = _initial(mdl, sec, section)
    ncol = len(mdl.output_columns)
    y = np.zeros((t.size, ncol))
    y[0] = y0
    struct = np.zeros((t.size, 4))
    struct[0] = s
    alpha = np.zeros(t.size)
    alpha[0] = section.input_row(s, acc)[0]
    f = np.zeros((4, 2))
    f[F_NOW] = f[F_PREV] = section.loads(y0)
    args = (kp, x, np.zeros(7), y, t, (section.sp, np.array(s, dtype=float), f, struct, alpha), 1, t.size)
    loop, _ = _coupled_loop(type(mdl), typical_advance, typical_loads, engine, args)
    loop(*args)
    return y, struct, alpha


def _monolithic(mdl, sec, section, t, method):
    from .integrate import solve

    s0, kp, x, y0, acc = _initial(mdl, sec, section)
    system = CoupledSystem(mdl, section, x)
    system.acc = (float(acc[0]), float(acc[1]))
    nc = system.nc
    y = np.zeros((t.size, len(mdl.output_columns)))
    y[0] = y0
    struct = np.zeros((t.size, 4))
    alpha = np.zeros(t.size)
    z0 = np.concatenate([s0, x[:nc]])

    def record(i, z):
        struct[i] = z[:4]
        alpha[i] = system.evaluate(z)[0][0]

    solve(system, t, z0, y, method=method, on_sample=record)
    return y, struct, alpha


def _section_result(mdl, polar, sec, t, alpha, speed, mach, y, engine: str) -> Result:
    """The :class:`Result` of a coupled section run: the model's outputs ``y`` (its diagnostics as states) and the
    metadata of the run; the callers add the structure's states."""
    from . import _version
    from .results import Result

    cols = {name: y[:, j] for j, name in enumerate(mdl.output_columns)}
    return Result(
        t=t,
        alpha=alpha,
        speed=speed,
        mach=mach,
        **{c: cols[c] for c in ("cn", "cc", "cl", "cd", "cm", "f")},
        states={k: v for k, v in cols.items() if k not in Result.COEFFICIENTS},
        metadata={
            "model": mdl.name,
            "model_title": mdl.title,
            "parameters": mdl.parameters.to_dict(),
            "motion": sec.describe(),
            "polar": getattr(polar if polar is not None else mdl.polar, "name", ""),
            "version": _version.__version__,
            "references": list(mdl.references),
            "engine": engine,
            "chord_m": sec.chord_m,
        },
    )


def simulate_section(
    model,
    polar=None,
    section: TypicalSection | None = None,
    *,
    parameters=None,
    parameter_set=None,
    engine: str = "numba",
    integrator: str | None = None,
    coupling: str = "auto",
):
    """Response of a typical section with the aerodynamics of ``model`` (see the module docstring).

    Parameters
    ----------
    model, polar, parameters, parameter_set :
        As for :func:`dynstall.simulate`.
    section : TypicalSection
    engine : {"numba", "python", "auto"}
        Engine of the staggered coupling's loop (:func:`dynstall.kernels.codegen.coupled_function`): compiled, or
        interpreted around the model's plain ``step``; ``auto`` as for :meth:`dynstall.models.base.Model.run`
        (:func:`_coupled_loop`).
    integrator : str, optional
        Monolithic coupling: ``"rk4"`` (default) or a ``solve_ivp`` method.
    coupling : {"auto", "monolithic", "staggered"}
        ``auto``: monolithic for continuous-time models, staggered for discrete ones.

    Returns
    -------
    Result
        Loads and the model's diagnostics; states ``h`` [m], ``theta`` [rad], ``h_dot``, ``theta_dot``,
        ``energy`` [J/m] (structural); metadata ``section`` and ``limit_cycle`` (:func:`limit_cycle`).
    """
    from .registry import build_model

    if isinstance(section, ElasticSection):
        if integrator is not None or coupling not in ("auto", "staggered"):
            raise SimulationError("an elastic section is coupled as OpenFAST's driver couples it (staggered, RK4)")
        return simulate_elastic_section(
            model, polar, section, parameters=parameters, parameter_set=parameter_set, engine=engine
        )
    if not isinstance(section, TypicalSection):
        raise SimulationError(
            f"simulate_section needs a TypicalSection or an ElasticSection, got {type(section).__name__}"
        )
    sec = section
    mdl = build_model(model, polar, parameters=parameters, parameter_set=parameter_set, mach=sec.mach_number)
    cont = mdl.rhs is not None and mdl.outputs is not None
    if coupling not in ("auto", "monolithic", "staggered"):
        raise SimulationError(f"coupling must be 'auto', 'monolithic' or 'staggered', got {coupling!r}")
    if coupling == "auto":
        coupling = "monolithic" if cont else "staggered"
    if coupling == "monolithic" and not cont:
        raise SimulationError(
            f"{mdl.name} is a discrete-time model: it has no right-hand side for a monolithic coupling "
            "(use coupling='staggered')"
        )
    if coupling == "staggered" and integrator is not None:
        raise SimulationError(f"integrator={integrator!r} applies to the monolithic coupling, not the staggered one")
    t = sec.time_grid()
    section_eq = _Section(sec)
    y_eq = _steady_loads(mdl, sec, section_eq)
    if coupling == "staggered":
        y, struct, alpha = _staggered(mdl, sec, section_eq, t, engine)
    else:
        y, struct, alpha = _monolithic(mdl, sec, section_eq, t, integrator or "rk4")
    if not np.all(np.isfinite(y[:, :5])) or not np.all(np.isfinite(struct)):
        raise SimulationError(f"the typical section with {mdl.name} diverged (non-finite response)")
    res = _section_result(
        mdl, polar, sec, t, alpha, np.full(t.size, sec.speed), np.full(t.size, sec.mach_number), y,
        f"typical-section:{coupling}" + (f":{integrator or 'rk4'}" if coupling == "monolithic" else ""),
    )  # fmt: skip
    res.states.update(h=struct[:, 0], theta=struct[:, 1], h_dot=struct[:, 2], theta_dot=struct[:, 3])
    res.states["energy"] = section_eq.energy(struct[:, 0], struct[:, 1], struct[:, 2], struct[:, 3])
    lift_eq, moment_eq = section_eq.loads(y_eq)
    res.metadata["equilibrium"] = {
        "theta_deg": sec.mean_deg,
        "h_m": section_eq.h_eq,
        "spring_neutral_deg": float(section_eq.sp[P_TH0] / DEG),
        "lift_n_m": float(lift_eq),
        "moment_nm_m": float(moment_eq),
    }
    res.metadata["limit_cycle"] = limit_cycle(res)
    return res


def limit_cycle(result, periods: int = 5) -> dict:
    """The final pitch oscillation: half range and mean [deg] over the last ``periods`` periods, period [s], growth.

    The period is the mean spacing of the up-crossings of the mean angle; ``growth`` is the half range over the
    last ``periods`` periods divided by that over the ``periods`` before (1 for a limit cycle, < 1 decaying, > 1
    growing).  The half range includes any slow modulation of a quasi-periodic cycle.
    """
    theta = np.asarray(result["theta"]) / DEG
    t = np.asarray(result.t)
    mean = float(np.mean(theta[theta.size // 2 :]))
    up = np.flatnonzero((theta[:-1] < mean) & (theta[1:] >= mean))
    if up.size < 2 * periods + 1:
        tail = theta[theta.size // 2 :]
        return {"amplitude_deg": 0.5 * float(np.ptp(tail)), "mean_deg": mean, "period_s": math.nan, "growth": math.nan}
    last = theta[up[-periods - 1] : up[-1] + 1]
    prev = theta[up[-2 * periods - 1] : up[-periods - 1] + 1]
    return {
        "amplitude_deg": 0.5 * float(np.ptp(last)),
        "mean_deg": float(np.mean(last)),
        "period_s": float((t[up[-1]] - t[up[-periods - 1]]) / periods),
        "growth": float(np.ptp(last) / np.ptp(prev)) if np.ptp(prev) > 0 else math.nan,
    }


#: Parameter overrides that reduce the Leishman-type models (``beddoes-leishman``, ``leishman-crouse``) to their
#: attached-flow part: no leading-edge vortex and a separation point that stays at 1 (exponential f with the break
#: at 60 deg), i.e. the linear indicial (Leishman & Nguyen 1990) system with a fixed centre of pressure.
ATTACHED_FLOW = {
    "vortex": False,
    "f_mode": "exponential",
    "alpha1_deg": 60.0,
    "alpha2_deg": -60.0,
    "s1_deg": 1.0,
    "s3_deg": 1.0,
}


def pitch_damping(
    model,
    polar,
    mean_deg: float,
    amplitude_deg: float,
    reduced_frequency: float,
    *,
    mach: float = 0.3,
    chord_m: float = 0.5,
    pitch_axis: float = 0.25,
    cycles: int = 4,
    steps_per_cycle: int = 720,
    parameters=None,
) -> float:
    """Aerodynamic pitch damping ``Xi = -(1/(pi A^2)) loop-integral C_M,p d theta`` of a prescribed oscillation.

    ``theta = mean + A sin(omega t)`` about ``pitch_axis``; ``C_M,p = C_M + C_N (x_p - 1/4)`` is the moment about the
    axis; last of ``cycles`` cycles.  Positive: the flow damps the motion; negative: it feeds energy into it
    (stall flutter).  :func:`dynstall.metrics.aerodynamic_damping` does the loop integral.
    """
    from .metrics import aerodynamic_damping
    from .motion import SinusoidalPitch
    from .simulate import simulate

    m = SinusoidalPitch(
        mean_deg=mean_deg,
        amplitude_deg=amplitude_deg,
        reduced_frequency=reduced_frequency,
        mach=mach,
        chord_m=chord_m,
        pitch_axis=pitch_axis,
        cycles=cycles,
        steps_per_cycle=steps_per_cycle,
    )
    cyc = simulate(model, polar, m, parameters=parameters).last_cycle()
    theta = (mean_deg + amplitude_deg * np.sin(np.radians(cyc.phase_deg))) * DEG
    cm_axis = cyc.cm + cyc.cn * (pitch_axis - 0.25)
    return aerodynamic_damping(theta, cm_axis, amplitude=amplitude_deg * DEG)


# ------------------------------------------------------------------------------------------------------------------
# Three-degree-of-freedom elastic section (flap, edge, torsion), as OpenFAST's UnsteadyAero driver SimMod 3
# ------------------------------------------------------------------------------------------------------------------
#: Names of the elastic degrees of freedom (OpenFAST LinDyn): flap ``x`` [m], edge ``y`` [m], torsion ``th`` [rad].
DOF_NAMES = ("x", "y", "th")


def _matrix(name: str, value) -> np.ndarray:
    """A 3 x 3 float matrix from nested sequences (one-line error naming ``name`` and the shape received)."""
    arr = np.asarray(value, dtype=float)
    if arr.shape != (3, 3):
        raise MotionError(f"{name} must be a 3 x 3 matrix, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise MotionError(f"{name} must be finite, got {arr.tolist()}")
    return arr


def _vector(name: str, value, n: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (n,) or not np.all(np.isfinite(arr)):
        raise MotionError(f"{name} must be {n} finite numbers, got {value!r}")
    return arr


@dataclass(frozen=True)
class ElasticSection(Motion):
    """A section on flap, edge and torsion springs and dampers in a stream: OpenFAST's UA driver SimMod 3.

    Structure (OpenFAST LinDyn, per unit span): ``M q'' + C q' + K q = G f_A`` with ``q = (x, y, theta)``:
    ``x`` along the chord normal (flap, towards the suction side), ``y`` along the chord (edge, towards the
    trailing edge), ``theta`` the torsion, positive nose-down; ``f_A = (F_x, F_y, -tau_A)`` the aerodynamic forces
    at the reference point A and the moment about it (``tau`` positive nose-up), ``G`` the generalized-force
    scaling (``GFScaling``).  Inactive degrees of freedom keep their initial position and velocity.

    Kinematics and loads as OpenFAST's ``UA_Dvr_Subs.f90`` (``AeroKinematics``, ``AeroKinetics``): the point Q
    (aerodynamic centre, ``vec_aq`` chords from A in the section frame) moves with
    ``V_st,Q = (x', y') + theta' R'(phi_t) r_AQ``; the relative velocity ``V_rel,Q = U_0 - V_st,Q``, the flow angle
    ``phi_Q = atan2(V_rel,x, V_rel,y)``, the twist ``phi_t = theta + twist`` and the angle of attack
    ``alpha_Q = phi_Q - phi_t``; the model sees ``alpha_Q``, ``|V_rel,Q|`` and the nose-up pitch rate
    ``-theta'``.  ``L, D = (rho c |V_rel,Q|^2 / 2) (C_L, C_D)``, ``tau_Q = (rho c^2 |V_rel,Q|^2 / 2) C_M``;
    ``F_x = L cos phi_Q + D sin phi_Q``, ``F_y = -L sin phi_Q + D cos phi_Q``, ``tau_A = tau_Q - F_x r_x + F_y r_y``
    with ``(r_x, r_y)`` the rotated arm from A to Q.

    Parameters
    ----------
    chord_m : float
        Chord [m].
    mass_matrix, damping_matrix, stiffness_matrix : 3 x 3 nested sequences
        ``M`` [kg/m, kg m/m, kg m^2/m], ``C`` and ``K`` in the units of ``q``; ``M`` symmetric positive definite.
    gf_scaling : 3 x 3 nested sequence
        Generalized-force scaling ``G`` (identity: the section loads themselves).
    active_dofs : three bools
        Degrees of freedom that move (``x, y, theta``).
    init_pos, init_vel : three numbers
        Initial ``(x [m], y [m], theta [rad])`` and their rates.
    twist_deg : float
        Fixed twist [deg] (the torsion adds to it).
    inflow_m_s : two numbers
        Free stream ``(U_x, U_y)`` [m/s] (``InflowMod = 1``).
    inflow_table : rows ``(t [s], U_x, U_y)``, optional
        A time series of the free stream, interpolated linearly and held beyond its ends (``InflowMod = 2``).
    vec_aq, vec_at : two numbers
        From A to the aerodynamic centre Q and to the three-quarter-chord point T, in chords, section frame
        ``(x, y)`` (OpenFAST's ``Vec_AQ``, ``Vec_AT``; ``(0, -0.25)``, ``(0, 0.25)`` for A at mid-chord).
    air_density, speed_of_sound : float
        [kg/m^3], [m/s].
    duration_s, dt_s : float
        Run time and time step [s] (``TMax``, ``DT``): ``int(duration_s/dt_s)`` samples from ``t = 0``.
    aero_factor : float
        Multiplies the aerodynamic loads (0: free vibration of the structure).
    """

    chord_m: float = 1.0
    mass_matrix: tuple = ((100.0, 0.0, 0.0), (0.0, 100.0, 0.0), (0.0, 0.0, 100.0))
    damping_matrix: tuple = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    stiffness_matrix: tuple = ((100.0, 0.0, 0.0), (0.0, 100.0, 0.0), (0.0, 0.0, 100.0))
    gf_scaling: tuple = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    active_dofs: tuple = (True, True, True)
    init_pos: tuple = (0.0, 0.0, 0.0)
    init_vel: tuple = (0.0, 0.0, 0.0)
    twist_deg: float = 0.0
    inflow_m_s: tuple = (0.0, 10.0)
    inflow_table: tuple | None = None
    vec_aq: tuple = (0.0, -0.25)
    vec_at: tuple = (0.0, 0.25)
    air_density: float = 1.225
    speed_of_sound: float = SPEED_OF_SOUND
    duration_s: float = 10.0
    dt_s: float = 0.01
    aero_factor: float = 1.0
    type_name: str = field(default="elastic-section", init=False, repr=False)
    #: the response is computed with the aerodynamics: :func:`dynstall.simulate` calls :meth:`run`
    coupled: ClassVar[bool] = True

    def run(self, model, polar=None, *, parameters=None, parameter_set=None, engine="numba", integrator=None):
        """The coupled response with ``model`` (:func:`simulate_section`; :func:`dynstall.simulate` calls this)."""
        return simulate_section(model, polar, self, parameters=parameters, parameter_set=parameter_set,
                                engine=engine, integrator=integrator)  # fmt: skip

    def __post_init__(self):
        _check_positive(chord_m=self.chord_m, duration_s=self.duration_s, dt_s=self.dt_s,
                        speed_of_sound=self.speed_of_sound)  # fmt: skip
        for name in ("air_density", "aero_factor"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise MotionError(f"{name} must be >= 0, got {v}")
        m = _matrix("mass_matrix", self.mass_matrix)
        for name in ("damping_matrix", "stiffness_matrix", "gf_scaling"):
            _matrix(name, getattr(self, name))
        if not np.allclose(m, m.T, rtol=1e-12, atol=1e-12 * np.max(np.abs(m))):
            raise MotionError(f"mass_matrix must be symmetric, got {m.tolist()}")
        eig = np.linalg.eigvalsh(m)
        if eig[0] <= 0.0:
            raise MotionError(
                f"mass_matrix must be positive definite, got {m.tolist()} (smallest eigenvalue {eig[0]:.4g})"
            )
        if len(self.active_dofs) != 3 or not all(isinstance(a, (bool, np.bool_)) for a in self.active_dofs):
            raise MotionError(f"active_dofs must be three booleans (x, y, theta), got {self.active_dofs!r}")
        for name in ("init_pos", "init_vel", "inflow_m_s", "vec_aq", "vec_at"):
            _vector(name, getattr(self, name), 3 if name.startswith("init") else 2)
        if self.inflow_table is not None:
            tab = np.asarray(self.inflow_table, dtype=float)
            if tab.ndim != 2 or tab.shape[1] != 3 or tab.shape[0] < 1 or not np.all(np.isfinite(tab)):
                raise MotionError(f"inflow_table must be rows (t, U_x, U_y), got shape {tab.shape}")
            if np.any(np.diff(tab[:, 0]) <= 0):
                raise MotionError("inflow_table: the time column must increase strictly")
        if self.n_steps < 2:
            raise MotionError(
                f"duration_s / dt_s gives {self.n_steps} time step(s) ({self.duration_s} / {self.dt_s}); at least 2"
            )

    @property
    def n_steps(self) -> int:
        """``int(duration_s/dt_s)`` (OpenFAST's ``numSteps``)."""
        return int(self.duration_s / self.dt_s)

    @property
    def period(self) -> None:
        return None

    def time_grid(self) -> np.ndarray:
        return np.arange(self.n_steps) * self.dt_s

    def inflow(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Free stream ``(U_x, U_y)`` at ``t`` and its rate (linear in time between table rows)."""
        u0, rate = self.inflow_series(np.array([float(t)]))
        return u0[0], rate[0]

    def inflow_series(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`inflow` at the times ``t``: arrays ``[n, 2]`` of ``(U_x, U_y)`` and of their rates."""
        t = np.asarray(t, dtype=float)
        rate = np.zeros((t.size, 2))
        if self.inflow_table is None:
            return np.tile(np.asarray(self.inflow_m_s, dtype=float), (t.size, 1)), rate
        tab = np.asarray(self.inflow_table, dtype=float)
        u0 = np.stack([np.interp(t, tab[:, 0], tab[:, 1]), np.interp(t, tab[:, 0], tab[:, 2])], axis=1)
        if tab.shape[0] > 1:
            inside = (tab[0, 0] <= t) & (t < tab[-1, 0])
            i = np.searchsorted(tab[:, 0], t[inside], side="right") - 1
            rate[inside] = (tab[i + 1, 1:] - tab[i, 1:]) / (tab[i + 1, 0] - tab[i, 0])[:, None]
        return u0, rate

    def modes(self) -> list[dict]:
        """Free vibration of the active degrees of freedom without aerodynamics: the eigenvalues ``s`` of
        ``M s^2 + C s + K = 0`` as damped frequency [Hz], undamped frequency [Hz] and damping ratio, lowest first."""
        act = np.asarray(self.active_dofs, dtype=bool)
        k = int(np.count_nonzero(act))
        if k == 0:
            return []
        m = _matrix("mass_matrix", self.mass_matrix)[np.ix_(act, act)]
        c = _matrix("damping_matrix", self.damping_matrix)[np.ix_(act, act)]
        kk = _matrix("stiffness_matrix", self.stiffness_matrix)[np.ix_(act, act)]
        minv = np.linalg.inv(m)
        a = np.block([[np.zeros((k, k)), np.eye(k)], [-minv @ kk, -minv @ c]])
        out = []
        for s in np.linalg.eigvals(a):
            if s.imag < -1e-12 * max(1.0, abs(s)):
                continue  # one of each conjugate pair
            wn = abs(s)
            out.append(
                {"frequency_hz": s.imag / (2 * math.pi), "natural_frequency_hz": wn / (2 * math.pi),
                 "damping_ratio": -s.real / wn if wn > 0 else math.nan, "eigenvalue": complex(s)}
            )  # fmt: skip
        return sorted(out, key=lambda d: d["natural_frequency_hz"])

    def sample(self):
        raise MotionError(
            "an elastic section's motion is the response to the aerodynamic loads: run it with "
            "dynstall.simulate(model, polar, section) (or dynstall.aeroelastic.simulate_elastic_section)"
        )

    def describe(self) -> dict:
        d = {"type": self.type_name}
        for f in self.__dataclass_fields__:
            if f != "type_name":
                v = getattr(self, f)
                d[f] = np.asarray(v).tolist() if isinstance(v, (tuple, list, np.ndarray)) else v
        return d


# The elastic section's data for the compiled loop, five arrays (each array an argument of the loop and of its
# helpers costs compile time: an array is a structure of seven fields in the machine code, unboxed, passed on and
# reference-counted one by one).
# ``sp``, constants: chord, twist, dynamic-pressure factor, arm A->Q, speed of sound, then the active degrees of
# freedom (1 or 0)
(E_C, E_TWIST, E_QF, E_AQX, E_AQY, E_SOUND, E_ACT) = range(7)
# ``mat[k]``, the 3x3 matrices: M^-1, damping, stiffness, the generalized-force scaling
(M_INV, M_C, M_K, M_GF) = range(4)
# ``st``, the structure's work vector: the state ``z = (q, q')`` first (``N_Z`` values), then the accelerations
# and the loads of the last step ``(L, D, tau_Q, F_x, F_y, tau_A)``
S_ACC = 6
S_EXTRA = S_ACC + 3
N_ST = S_EXTRA + 6
# ``rec[n]``, the record of sample ``n``: the free stream and its rate (4), the kinematics (5: ``R_KIN + K_*``), the
# structure's state and accelerations (9), the loads (10)
(K_PHI, K_ALPHA, K_SPEED, K_RX, K_RY) = range(5)
R_FLOW = 0
R_KIN = R_FLOW + 4
R_STRUCT = R_KIN + 5
R_LOADS = R_STRUCT + 9
N_REC = R_LOADS + 10
#: the structural state of the elastic section, ``(x, y, theta, x', y', theta')``: a constant of the compiled code,
#: so that its loops have a known trip count (fully unrolled, no vectorized and remainder copies for LLVM to build)
N_Z = 2 * len(DOF_NAMES)


@jit_callee
def elastic_accelerations(sp, mat, z, gf, out):
    """``q'' = M^-1 (G f - C q' - K q)`` into ``out``, zero for the inactive degrees of freedom
    (``LD_CalcContStateDeriv``); ``z = (q, q')`` is ``z[:6]``.  Every call passes arrays of the same types (no
    literal offset either), so that it is compiled once."""
    for i in range(3):
        r = gf[i]
        for j in range(3):
            r -= mat[M_C, i, j] * z[3 + j] + mat[M_K, i, j] * z[j]
        out[i] = r
    a0, a1, a2 = out[0], out[1], out[2]
    for i in range(3):
        out[i] = (mat[M_INV, i, 0] * a0 + mat[M_INV, i, 1] * a1 + mat[M_INV, i, 2] * a2) * sp[E_ACT + i]


@jit_inline
def _elastic_deriv(p, z, gf, out):
    """``z' = (q', q'')`` under the generalized loads ``gf``, zero for the inactive degrees of freedom
    (``LD_CalcContStateDeriv``); ``p = (sp, mat)``.  Inlined into the RK4 of :func:`elastic_advance`, its only
    caller."""
    sp, mat = p
    acc = np.empty(3)
    elastic_accelerations(sp, mat, z, gf, acc)
    for i in range(3):
        out[i] = z[3 + i] * sp[E_ACT + i]
        out[3 + i] = acc[i]


@jit_callee
def elastic_input_row(sp, st, rec, n, dt, row):
    """Kinematics at Q (``AeroKinematics``) into ``rec[n, R_KIN:]`` and the model's input row into ``row``, from the
    state and accelerations in ``st`` and the free stream in ``rec[n, R_FLOW:]``: quarter-chord angle
    ``alpha_Q``, its rate, ``q = omega c/U`` with the nose-up rate ``omega = -theta'``, ``q'``, ``U``, Mach,
    ``dt``."""
    z2, z3, z4, z5 = st[2], st[3], st[4], st[5]
    acc0, acc1, acc2 = st[S_ACC], st[S_ACC + 1], st[S_ACC + 2]
    phi_t = z2 + sp[E_TWIST]
    st_ = math.sin(phi_t)
    ct = math.cos(phi_t)
    ax = sp[E_AQX]
    ay = sp[E_AQY]
    rx = -ax * st_ + ay * ct
    ry = ax * ct + ay * st_
    vx = rec[n, R_FLOW] - (z3 + z5 * rx)
    vy = rec[n, R_FLOW + 1] - (z4 + z5 * ry)
    ex = rec[n, R_FLOW + 2] - (acc0 + acc2 * rx + z5 * z5 * (-ax * ct - ay * st_))
    ey = rec[n, R_FLOW + 3] - (acc1 + acc2 * ry + z5 * z5 * rx)
    v2 = vx * vx + vy * vy
    speed = math.sqrt(v2)
    phi = math.atan2(vx, vy)
    alpha = phi - phi_t
    rec[n, R_KIN + K_PHI] = phi
    rec[n, R_KIN + K_ALPHA] = alpha
    rec[n, R_KIN + K_SPEED] = speed
    rec[n, R_KIN + K_RX] = rx
    rec[n, R_KIN + K_RY] = ry
    v = max(speed, 0.01)
    omega = -z5
    speed_dot = (vx * ex + vy * ey) / v
    c = sp[E_C]
    row[0] = (alpha + math.pi) % (2.0 * math.pi) - math.pi
    row[1] = (vy * ex - vx * ey) / max(v2, 1e-300) - z5
    row[2] = omega * c / v
    row[3] = c * (-acc2 * v - omega * speed_dot) / (v * v)
    row[4] = speed
    row[5] = speed / sp[E_SOUND]
    row[6] = dt


@jit_callee
def elastic_loads(sp, mat, rec, n, y, gf, st):
    """Generalized loads ``gf`` of an output row ``y = (cn, cc, cl, cd, cm, ...)`` with the kinematics of
    ``rec[n, R_KIN:]``, and ``(L, D, tau_Q, F_x, F_y, tau_A)`` into ``st[S_EXTRA:]`` (``AeroKinetics``)."""
    speed = rec[n, R_KIN + K_SPEED]
    q = sp[E_QF] * speed * speed
    lift = q * y[2]
    drag = q * y[3]
    tau_q = q * sp[E_C] * y[4]
    sp_ = math.sin(rec[n, R_KIN + K_PHI])
    cp = math.cos(rec[n, R_KIN + K_PHI])
    fx = lift * cp + drag * sp_
    fy = -lift * sp_ + drag * cp
    tau_a = tau_q - fx * rec[n, R_KIN + K_RX] + fy * rec[n, R_KIN + K_RY]
    for i in range(3):
        gf[i] = mat[M_GF, i, 0] * fx + mat[M_GF, i, 1] * fy - mat[M_GF, i, 2] * tau_a
    st[S_EXTRA] = lift
    st[S_EXTRA + 1] = drag
    st[S_EXTRA + 2] = tau_q
    st[S_EXTRA + 3] = fx
    st[S_EXTRA + 4] = fy
    st[S_EXTRA + 5] = tau_a


# rows of the generalized-loads record of the staggered elastic section: the last step, the one before, the
# extrapolation to the end of the step, and the middle of the step
(G_NOW, G_PREV, G_NEXT, G_MID) = range(4)


@jit_inline
def elastic_record(data, n):
    """Sample ``n`` of the record: state and accelerations at the last loads, the loads, the flow angle.  Inlined
    into :func:`elastic_loads_record`; the first sample, before the loop, is recorded by :data:`_record_py`."""
    sp, mat, st, gf, rec = data
    elastic_accelerations(sp, mat, st, gf[G_NOW], st[S_ACC : S_ACC + 3])
    for i in range(6):  # element by element: an array assignment compiles numba's generic setitem (seconds)
        rec[n, R_STRUCT + i] = st[i]
        rec[n, R_LOADS + i] = st[S_EXTRA + i]
    for i in range(3):
        rec[n, R_STRUCT + 6 + i] = st[S_ACC + i]
        rec[n, R_LOADS + 6 + i] = gf[G_NOW, i]
    rec[n, R_LOADS + 9] = rec[n, R_KIN + K_PHI]


@jit
def elastic_advance(data, t, n, u):
    """Staggered coupling of the elastic section, structure side (:func:`dynstall.kernels.codegen.coupled_module`,
    OpenFAST's UA driver SimMod 3): the generalized loads at ``t[n]`` extrapolated linearly from the last two
    steps (``LD_Input_ExtrapInterp``), the structure advanced by RK4 (:data:`dynstall.numerics.rk4_row_stages`) with the
    loads linear over the step (``LD_RK4``), and the kinematics and the model's input row ``u`` at ``t[n]`` with
    the accelerations at the extrapolated loads.  ``data = (sp, mat, st, gf, rec)``: the packed constants of
    :class:`_Elastic`, the structure's work vector (``S_*``), the loads record (rows ``G_*``) and the record of
    every sample (``R_*``)."""
    sp, mat, st, gf, rec = data
    dt = t[n] - t[n - 1]
    for i in range(3):
        gf[G_NEXT, i] = 2.0 * gf[G_NOW, i] - gf[G_PREV, i]
        gf[G_MID, i] = 0.5 * (gf[G_NOW, i] + gf[G_NEXT, i])
    w = np.empty(5 * N_Z)  # the RK4's stage state, then k1 .. k4
    g3 = (gf[G_NOW], gf[G_MID], gf[G_NEXT])
    rk4_row_stages(_elastic_deriv, None, (sp, mat), g3, st, 0, w, 0, N_Z, N_Z, N_Z, dt)  # LD_RK4
    elastic_accelerations(sp, mat, st, gf[G_NEXT], st[S_ACC : S_ACC + 3])
    elastic_input_row(sp, st, rec, n, dt, u)


@jit
def elastic_loads_record(data, t, n, u, y):
    """Staggered coupling of the elastic section, load side: the generalized loads of the model's outputs ``y``
    at ``t[n]`` (:func:`elastic_loads`) into the loads record, and sample ``n`` of the record
    (:func:`elastic_record`; see :func:`elastic_advance`)."""
    sp, mat, st, gf, rec = data
    for i in range(3):
        gf[G_PREV, i] = gf[G_NOW, i]
    elastic_loads(sp, mat, rec, n, y, gf[G_NOW], st)
    elastic_record(data, n)


#: :func:`elastic_record` as plain Python (:func:`dynstall.numerics.interpreted`, the same numbers) for the first
#: sample: compiled on its own, for its one call before the loop, it would be a library of its own (0.65 billion
#: instructions less at Snel's first run with the structure's derivative inlined as well, Zen 3 VM).
_record_py = interpreted(elastic_record)


class _Elastic:
    """The packed constants of an :class:`ElasticSection` for the compiled helpers (SI, radians): ``sp`` and
    ``mat`` (indices ``E_*`` and ``M_*``)."""

    def __init__(self, sec: ElasticSection):
        self.sec = sec
        c = sec.chord_m
        self.sp = np.concatenate([
            [c, sec.twist_deg * DEG, sec.aero_factor * 0.5 * sec.air_density * c, sec.vec_aq[0] * c,
             sec.vec_aq[1] * c, sec.speed_of_sound],
            np.asarray(sec.active_dofs, dtype=float),
        ])  # fmt: skip
        self.mat = np.stack([
            np.linalg.inv(np.asarray(sec.mass_matrix, dtype=float)),
            np.asarray(sec.damping_matrix, dtype=float),
            np.asarray(sec.stiffness_matrix, dtype=float),
            np.asarray(sec.gf_scaling, dtype=float),
        ])  # fmt: skip


def simulate_elastic_section(
    model,
    polar=None,
    section: ElasticSection | None = None,
    *,
    parameters=None,
    parameter_set=None,
    engine: str = "numba",
):
    """Response of an :class:`ElasticSection` with the aerodynamics of ``model`` (any registered model).

    The coupling is OpenFAST's UA driver's (``UnsteadyAero_Driver.f90``, SimMod 3): at each step the loads from the
    model's outputs at ``t`` and those of the previous step give, by linear extrapolation, the loads at
    ``t + dt``; the structure is advanced by RK4 with the loads linear over the step (``LD_RK4``); then the model's
    ``step`` is called with the kinematics at ``t + dt`` (explicit, no iteration).  The accelerations for
    the rates in the input row come from the structure at the extrapolated loads.  The time loop is the generated
    coupled loop of the model (:func:`dynstall.kernels.codegen.coupled_module`, with :func:`elastic_advance` and
    :func:`elastic_loads_record`).

    Parameters
    ----------
    model, polar, parameters, parameter_set :
        As for :func:`dynstall.simulate`.
    section : ElasticSection
    engine : {"numba", "python", "auto"}
        As for :func:`simulate_section`; ``metadata["engine"]`` says which ran.

    Returns
    -------
    Result
        Loads and the model's diagnostics at ``t = 0, dt, ...``; states ``x, y, th`` and their rates ``dx, dy, dth``
        and accelerations ``ddx, ddy, ddth``, the loads ``L, D, M`` (at Q), ``Fx_A, Fy_A, M_A`` (at A),
        ``GFx, GFy, GFM``, ``phi_Q`` [rad]; metadata ``modes`` (:meth:`ElasticSection.modes`).
    """
    from .registry import build_model

    if not isinstance(section, ElasticSection):
        raise SimulationError(f"simulate_elastic_section needs an ElasticSection, got {type(section).__name__}")
    sec = section
    t = sec.time_grid()
    el = _Elastic(sec)
    flow = np.concatenate(sec.inflow_series(t), axis=1)  # U_x, U_y and their rates at every sample (R_FLOW)
    speed0 = float(np.hypot(flow[0, 0], flow[0, 1]))
    mdl = build_model(
        model, polar, parameters=parameters, parameter_set=parameter_set, mach=max(speed0, 0.01) / sec.speed_of_sound
    )
    cls = type(mdl)
    kp = mdl.kp._replace(chord=float(sec.chord_m))
    ncol = len(mdl.output_columns)
    y = np.zeros((t.size, ncol))
    x = np.zeros(mdl.n_states)
    st = np.zeros(N_ST)  # the state, the accelerations, the loads (S_*)
    st[: N_Z // 2] = np.asarray(sec.init_pos, dtype=float)
    st[N_Z // 2 : N_Z] = np.asarray(sec.init_vel, dtype=float)
    rec = np.zeros((t.size, N_REC))
    rec[:, R_FLOW : R_FLOW + 4] = flow
    row = np.empty(7)
    gf = np.zeros((4, 3))  # the generalized loads record (rows G_*)
    sp, mat = el.sp, el.mat
    data = (sp, mat, st, gf, rec)
    args = (kp, x, row, y, t, data, 1, t.size)
    loop, engine = _coupled_loop(cls, elastic_advance, elastic_loads_record, engine, args)
    init = steady_init(cls)
    # the first row: rates from the accelerations at the loads of the steady initial state (one pass)
    elastic_input_row(sp, st, rec, 0, 0.0, row)
    init(kp, x, row, y[0])
    elastic_loads(sp, mat, rec, 0, y[0], gf[G_NOW], st)
    elastic_accelerations(sp, mat, st, gf[G_NOW], st[S_ACC : S_ACC + 3])
    elastic_input_row(sp, st, rec, 0, 0.0, row)
    init(kp, x, row, y[0])
    elastic_loads(sp, mat, rec, 0, y[0], gf[G_NOW], st)
    gf[G_PREV] = gf[G_NOW]
    _record_py(data, 0)
    loop(*args)
    kins = rec[:, R_KIN : R_KIN + 5]
    struct = rec[:, R_STRUCT : R_STRUCT + 9]
    loads = rec[:, R_LOADS : R_LOADS + 10]
    alpha = kins[:, K_ALPHA]
    speed = kins[:, K_SPEED]
    if not np.all(np.isfinite(y[:, :5])) or not np.all(np.isfinite(struct)):
        raise SimulationError(f"the elastic section with {mdl.name} diverged (non-finite response)")
    res = _section_result(mdl, polar, sec, t, alpha, speed, speed / sec.speed_of_sound, y, f"elastic-section:{engine}")
    for j, name in enumerate(DOF_NAMES):
        res.states[name] = struct[:, j]
        res.states["d" + name] = struct[:, 3 + j]
        res.states["dd" + name] = struct[:, 6 + j]
    for j, name in enumerate(("L", "D", "M", "Fx_A", "Fy_A", "M_A", "GFx", "GFy", "GFM", "phi_Q")):
        res.states[name] = loads[:, j]
    res.metadata["modes"] = [{k: v for k, v in m.items() if k != "eigenvalue"} for m in sec.modes()]
    return res
