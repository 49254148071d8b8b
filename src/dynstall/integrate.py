"""ODE integration of continuous-time models (and of any hybrid system with the same hooks).

:func:`integrate_model` integrates a model's right-hand side over the input rows of a simulation and returns a
:class:`~dynstall.models.base.ModelRun`, as :meth:`Model.run` does; ``simulate(..., integrator=...)`` calls it.

Methods
-------
``"rk4"``
    Classical fixed-step Runge–Kutta, one step per sample interval (``substeps`` more), with the inputs
    interpolated between samples (below).  Switching functions are checked after every step; at a sign change the
    crossing is located by Brent's method on the step's cubic Hermite interpolant, the step is repeated up to just
    past it, the switch is applied there and the step completed, so the switch timing is as accurate as the step
    itself instead of first order.  Explicit: the step must resolve the fastest rate of the model (a model may
    provide ``stiffness(u, chord)`` [1/s]; the step is refused beyond the RK4 stability limit ``|lambda| dt <
    2.78``).
any :func:`scipy.integrate.solve_ivp` method
    ``"RK45"``, ``"RK23"``, ``"DOP853"`` (explicit), ``"Radau"``, ``"BDF"`` (implicit, for the stiff impulsive
    states of compressible indicial models), ``"LSODA"`` (switching).  The switching functions are passed as
    terminal ``events``: the solver stops at each located switch, the model's ``switch`` is applied, and the
    integration restarts from there — an adaptive solver therefore never steps over a vortex onset or the end of
    the vortex clock.  ``rtol``, ``atol`` and ``max_step`` are passed through (``max_step`` defaults to four sample
    intervals so that no switch shorter than that is stepped over unseen).

A switching function that crosses zero again right after its switch (a sliding mode of the logic: in the coupled
typical section a time-constant change can flip the sign of the pitch acceleration's rate that the flag depends on)
switches at most once per RK4 step, or per sample interval with ``solve_ivp`` — the discrete models' behaviour.

Inputs between samples: angle of attack and pitch rate ``q`` are cubic Hermite interpolants of the samples and
their rates (the ``alpha_dot`` and ``q_dot`` columns, which are then the exact derivatives of the interpolants);
speed and Mach are linear.  The integrators need a continuous angle: input angles that wrap through +-180 deg are
refused (the models' own compiled steps handle the wrap).

The hooks a model (or any system) provides
------------------------------------------
``rhs(kp, x, u, dx)`` and ``outputs(kp, x, u, y)`` (the continuous-model contract of :mod:`dynstall.models.base`);
optionally ``n_continuous`` (the leading entries of ``x`` that are integrated; the rest are discrete flags and
memory, held between switches), ``n_events`` and ``events(kp, x, u, g)`` (switching functions: a sign change of
``g[k]`` is a switch), and ``switch(kp, x, u)`` (applies the discrete logic in place).  A model with ``switch``
but no events gets its switch applied after every sample interval.  The aeroelastic typical section
(:mod:`dynstall.aeroelastic`) builds a :class:`HybridSystem` of the structure and the aerodynamics and uses the
same solvers.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import SimulationError
from .models.base import U_ALPHA, U_ALPHA_DOT, U_DT, U_MACH, U_Q, U_Q_DOT, U_SPEED, ModelRun
from .numerics import jit

#: solve_ivp methods accepted by name (case-sensitive, as scipy spells them).
SCIPY_METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
METHODS = ("rk4", *SCIPY_METHODS)
_METHOD_NAMES = {m.lower(): m for m in METHODS}
#: RK4 stability limit on ``|lambda| dt`` along the negative real axis.
RK4_LIMIT = 2.78
#: Most switches accepted within one sample interval or in a row at one instant (chattering guard).
MAX_SWITCHES = 50


@jit
def input_at(t, tg, u, out):
    """Input row at time ``t`` (Hermite alpha and q with their rates, linear speed and Mach; ``dt`` set to 0)."""
    n = tg.shape[0]
    if t <= tg[0]:
        i = 0
    elif t >= tg[n - 1]:
        i = n - 2
    else:
        lo = 0
        hi = n - 1
        while hi - lo > 1:
            mid = (lo + hi) >> 1
            if tg[mid] <= t:
                lo = mid
            else:
                hi = mid
        i = lo
    h = tg[i + 1] - tg[i]
    s = (t - tg[i]) / h
    s2 = s * s
    s3 = s2 * s
    h00 = 2.0 * s3 - 3.0 * s2 + 1.0
    h10 = s3 - 2.0 * s2 + s
    h01 = -2.0 * s3 + 3.0 * s2
    h11 = s3 - s2
    d00 = (6.0 * s2 - 6.0 * s) / h
    d10 = 3.0 * s2 - 4.0 * s + 1.0
    d01 = (-6.0 * s2 + 6.0 * s) / h
    d11 = 3.0 * s2 - 2.0 * s
    for col, dcol in ((U_ALPHA, U_ALPHA_DOT), (U_Q, U_Q_DOT)):
        v0 = u[i, col]
        v1 = u[i + 1, col]
        r0 = u[i, dcol]
        r1 = u[i + 1, dcol]
        out[col] = h00 * v0 + h10 * h * r0 + h01 * v1 + h11 * h * r1
        out[dcol] = d00 * v0 + d10 * r0 + d01 * v1 + d11 * r1
    for col in (U_SPEED, U_MACH):
        out[col] = u[i, col] + s * (u[i + 1, col] - u[i, col])
    out[U_DT] = 0.0


class HybridSystem:
    """A piecewise-smooth ODE ``x_dot = f(t, x)`` with switching functions and a switch (jump) map.

    Subclasses implement :meth:`deriv`, :meth:`output`; optionally :meth:`event_values` and :meth:`apply_switch`.
    ``n`` is the number of integrated states, ``n_events`` the number of switching functions.
    """

    n: int = 0
    n_events: int = 0
    has_switch: bool = False

    def deriv(self, t: float, x: np.ndarray) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError

    def output(self, t: float, x: np.ndarray, y: np.ndarray) -> None:  # pragma: no cover - interface
        raise NotImplementedError

    def event_values(self, t: float, x: np.ndarray) -> np.ndarray:
        return np.zeros(0)

    def apply_switch(self, t: float, x: np.ndarray) -> np.ndarray:
        """Apply the discrete logic at ``(t, x)``; return the (possibly reset) continuous state."""
        return x

    def stiffness(self) -> float | None:
        """Largest rate [1/s] of the system, or None if unknown."""
        return None


class ModelSystem(HybridSystem):
    """A continuous model driven by interpolated input rows (see the module docstring)."""

    def __init__(self, model, u: np.ndarray, t: np.ndarray, chord: float):
        cls = type(model)
        if cls.rhs is None or cls.outputs is None:
            raise SimulationError(
                f"{model.name} has no right-hand side (rhs/outputs): only continuous-time models can be integrated"
            )
        self.cls = cls
        self.model = model
        self.kp = model.kp._replace(chord=float(chord))
        self.u = u
        self.t = t
        self.chord = float(chord)
        self.n_states = model.n_states
        self.n = int(getattr(cls, "n_continuous", model.n_states))
        self.n_events = int(getattr(cls, "n_events", 0) or 0) if getattr(cls, "events", None) is not None else 0
        self.has_switch = getattr(cls, "switch", None) is not None
        self.work = np.zeros(self.n_states)
        self.dx = np.zeros(self.n_states)
        self.g = np.zeros(max(self.n_events, 1))
        self.row = np.zeros(u.shape[1])

    def initial_state(self, y0: np.ndarray) -> np.ndarray:
        """Steady state of the first input row (the model's ``init``); fills ``y0``; returns the continuous part."""
        self.cls.init(self.kp, self.work, self.u[0], y0)
        return self.work[: self.n].copy()

    def _input(self, t: float) -> np.ndarray:
        input_at(t, self.t, self.u, self.row)
        return self.row

    def deriv(self, t, x):
        self.work[: self.n] = x
        self.cls.rhs(self.kp, self.work, self._input(t), self.dx)
        return self.dx[: self.n].copy()

    def output(self, t, x, y):
        self.work[: self.n] = x
        self.cls.outputs(self.kp, self.work, self._input(t), y)

    def event_values(self, t, x):
        self.work[: self.n] = x
        self.cls.events(self.kp, self.work, self._input(t), self.g)
        return self.g[: self.n_events].copy()

    def apply_switch(self, t, x):
        if not self.has_switch:
            return x
        self.work[: self.n] = x
        self.cls.switch(self.kp, self.work, self._input(t))
        return self.work[: self.n].copy()

    def stiffness(self):
        fn = getattr(self.model, "stiffness", None)
        return None if fn is None else float(fn(self.u, self.chord))


def _check_inputs(u: np.ndarray, t: np.ndarray) -> None:
    if u.ndim != 2 or u.shape[0] != t.size:
        raise SimulationError(f"input rows u have shape {u.shape}; expected ({t.size}, 7) matching t")
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise SimulationError("the time samples must be strictly increasing (at least two)")
    jumps = np.abs(np.diff(u[:, U_ALPHA]))
    if jumps.size and np.max(jumps) > math.pi:
        i = int(np.argmax(jumps))
        raise SimulationError(
            f"the angle of attack jumps by {math.degrees(jumps[i]):.1f} deg between samples {i} and {i + 1} "
            "(a wrap through +-180 deg): the ODE integrators need a continuous angle; use the model's own step "
            "(integrator=None), which handles the wrap"
        )


def integrate_model(
    model,
    u: np.ndarray,
    chord: float,
    method: str = "rk4",
    t: np.ndarray | None = None,
    *,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    max_step: float | None = None,
    substeps: int = 1,
) -> ModelRun:
    """Integrate a continuous-time model's right-hand side over the input rows ``u``.

    Parameters
    ----------
    model : Model
        A configured model with ``rhs`` and ``outputs`` (``kind = "continuous"``).
    u : ndarray
        Input rows ``[n, 7]`` (columns :data:`dynstall.models.base.U_COLUMNS`).
    chord : float
        Chord [m].
    method : str
        ``"rk4"`` or a :func:`scipy.integrate.solve_ivp` method (module docstring).
    t : ndarray, optional
        Sample times [s] (default: the cumulative sum of the ``dt`` column).
    rtol, atol, max_step :
        Passed to ``solve_ivp`` (``max_step`` default: four sample intervals).
    substeps : int
        RK4 steps per sample interval.

    Returns
    -------
    ModelRun
        Output rows at the sample times, starting from the steady state of the first row.
    """
    u = np.ascontiguousarray(u, dtype=float)
    if t is None:
        t = np.concatenate([[0.0], np.cumsum(u[1:, U_DT])])
    t = np.ascontiguousarray(t, dtype=float)
    _check_inputs(u, t)
    system = ModelSystem(model, u, t, chord)
    y = np.zeros((t.size, len(model.output_columns)))
    x0 = system.initial_state(y[0])
    solve(system, t, x0, y, method=method, rtol=rtol, atol=atol, max_step=max_step, substeps=substeps)
    return ModelRun(y=y, columns=model.output_columns)


def solve(
    system: HybridSystem,
    t: np.ndarray,
    x0: np.ndarray,
    y: np.ndarray,
    *,
    method: str = "rk4",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    max_step: float | None = None,
    substeps: int = 1,
    on_sample=None,
) -> np.ndarray:
    """Integrate ``system`` from ``x0`` at ``t[0]``; write the outputs at ``t[1:]`` into ``y[1:]``.

    ``on_sample(i, x)`` (optional) is called with the state at every sample.  Returns the final state.
    """
    method = _METHOD_NAMES.get(str(method).lower(), method)
    if method == "rk4":
        if int(substeps) != substeps or substeps < 1:
            raise SimulationError(f"substeps must be a positive integer, got {substeps}")
        return _solve_rk4(system, t, x0, y, int(substeps), on_sample)
    if method in SCIPY_METHODS:
        return _solve_scipy(system, t, x0, y, method, rtol, atol, max_step, on_sample)
    from .errors import closest

    raise SimulationError(f"unknown integrator '{method}'{closest(method, list(METHODS))}; valid: {', '.join(METHODS)}")


# ----------------------------------------------------------------------------- fixed-step RK4 with switches
def _rk4(system: HybridSystem, t0: float, x: np.ndarray, h: float, k1: np.ndarray | None = None) -> np.ndarray:
    """One classical RK4 step of a :class:`HybridSystem` from ``t0`` over ``h`` (``k1``: its derivative at the start,
    when known).

    The Python twin of the compiled :func:`dynstall.numerics.rk4_step`, with the same stages and the same
    operation order (``x + (h/6)(k1 + 2 k2 + 2 k3 + k4)``): a hybrid system's ``deriv`` is any Python callable
    (the coupled section's fixed-point iteration of the apparent-mass loads, a model's ``rhs`` through the input
    interpolation), which compiled code cannot call, and the switch location needs the state after partial
    steps.
    """
    if k1 is None:
        k1 = system.deriv(t0, x)
    k2 = system.deriv(t0 + 0.5 * h, x + 0.5 * h * k1)
    k3 = system.deriv(t0 + 0.5 * h, x + 0.5 * h * k2)
    k4 = system.deriv(t0 + h, x + h * k3)
    return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def _hermite(x0, f0, x1, f1, h, s):
    """Cubic Hermite interpolant of a step at fraction ``s`` (fourth-order accurate, like the RK4 step)."""
    s2 = s * s
    s3 = s2 * s
    return (2 * s3 - 3 * s2 + 1) * x0 + (s3 - 2 * s2 + s) * h * f0 + (3 * s2 - 2 * s3) * x1 + (s3 - s2) * h * f1


def _crossing(g0: np.ndarray, g1: np.ndarray, fired=()) -> tuple[int, float]:
    """Index and linear-interpolation fraction of the earliest sign change from ``g0`` to ``g1`` (-1 if none).

    A function that starts exactly at zero (just switched there), or is in ``fired``, is not counted.
    """
    best, frac = -1, 2.0
    for k in range(g0.size):
        if k in fired:
            continue
        a, b = g0[k], g1[k]
        if (a < 0.0 <= b) or (a > 0.0 >= b):
            th = a / (a - b)
            if th < frac:
                best, frac = k, th
    return best, frac


def _advance_rk4(system: HybridSystem, t0: float, x: np.ndarray, h: float) -> np.ndarray:
    """One RK4 interval from ``t0`` over ``h`` with the switches located inside it."""
    if system.n_events == 0:
        x = _rk4(system, t0, x, h)
        return system.apply_switch(t0 + h, x) if system.has_switch else x
    from scipy.optimize import brentq

    t_end = t0 + h
    g0 = system.event_values(t0, x)
    fired: set[int] = set()  # each switching function switches at most once per step (sliding modes)
    for _ in range(MAX_SWITCHES):
        rem = t_end - t0
        f0 = system.deriv(t0, x)
        x1 = _rk4(system, t0, x, rem, f0)
        g1 = system.event_values(t_end, x1)
        k, th = _crossing(g0, g1, fired)
        if k < 0:
            return x1
        fired.add(k)
        if th < 1.0:
            # crossing instant of g_k on the step's cubic Hermite interpolant (Brent's method), just past the root
            f1 = system.deriv(t_end, x1)

            def g_of(tau, k=k, t0=t0, x=x, f0=f0, x1=x1, f1=f1, rem=rem, gk=g0[k], g1k=g1[k]):
                if tau <= 0.0:
                    return gk
                if tau >= rem:
                    return g1k
                return system.event_values(t0 + tau, _hermite(x, f0, x1, f1, rem, tau / rem))[k]

            xtol = max(1e-15, 1e-9 * rem)
            root = brentq(g_of, 0.0, rem, xtol=xtol)
            delta = 2.0 * xtol
            for _ in range(30):  # the RK4 state must be past the root (the interpolant's root is O(h^4) off)
                hb = min(root + delta, rem)
                xs = _rk4(system, t0, x, hb, f0)
                if hb >= rem or np.sign(system.event_values(t0 + hb, xs)[k]) != np.sign(g0[k]):
                    break
                delta *= 4.0
        else:
            hb = rem
            xs = x1
        t0 = t0 + hb
        x = system.apply_switch(t0, xs)
        g0 = system.event_values(t0, x)
        if hb >= rem:
            return x
    raise SimulationError(f"more than {MAX_SWITCHES} switches within one step at t = {t0:g} s (chattering logic)")


def _solve_rk4(system, t, x0, y, substeps, on_sample):
    dt = np.diff(t)
    rate = system.stiffness()
    if rate is not None and rate * float(np.max(dt)) / substeps > RK4_LIMIT:
        need = int(math.ceil(rate * float(np.max(dt)) / RK4_LIMIT))
        raise SimulationError(
            f"RK4 step too large for this model's fastest rate {rate:.4g} 1/s: |lambda| dt = "
            f"{rate * float(np.max(dt)) / substeps:.3g} > {RK4_LIMIT} (stability limit); use substeps >= {need}, "
            "an implicit method ('BDF', 'Radau', 'LSODA') or the model's own step (integrator=None)"
        )
    x = np.asarray(x0, dtype=float).copy()
    if on_sample is not None:
        on_sample(0, x)
    for i in range(1, t.size):
        h = (t[i] - t[i - 1]) / substeps
        t0 = t[i - 1]
        for j in range(substeps):
            x = _advance_rk4(system, t0 + j * h, x, h)
        if not np.all(np.isfinite(x)):
            raise SimulationError(f"RK4 integration produced a non-finite state at t = {t[i]:g} s")
        system.output(t[i], x, y[i])
        if on_sample is not None:
            on_sample(i, x)
    return x


# ----------------------------------------------------------------------------- scipy solve_ivp with events
class _EventCache:
    """Evaluate all switching functions once per (t, x) for solve_ivp's per-event callables."""

    def __init__(self, system: HybridSystem):
        self.system = system
        self.key = None
        self.g = None
        #: per-segment offsets of functions that start exactly at zero (see :meth:`start_segment`)
        self.offset = np.zeros(system.n_events)

    def value(self, k: int, t: float, x: np.ndarray) -> float:
        key = (t, x.tobytes())
        if key != self.key:
            self.g = self.system.event_values(t, x)
            self.key = key
        return float(self.g[k] - self.offset[k])

    def start_segment(self, t: float, x: np.ndarray, span: float) -> np.ndarray:
        """Switching functions at a segment start; those exactly zero are offset by a tiny amount to the side
        they are heading (probed by an Euler step), so that leaving zero is not taken for a crossing while a later
        return through zero still is."""
        self.offset[:] = 0.0
        g = self.system.event_values(t, x)
        zero = np.flatnonzero(g == 0.0)
        if zero.size:
            delta = max(1e-12 * max(1.0, abs(t)), 1e-10 * span)
            probe = self.system.event_values(t + delta, x + delta * self.system.deriv(t, x))
            for k in zero:
                self.offset[k] = -1e-300 * (np.sign(probe[k]) if probe[k] != 0.0 else 1.0)
        return g


def _past_root(system, k, te, xe, g_before, span):
    """Move a located switching instant just past the root (explicit Euler over a tiny, growing interval).

    solve_ivp returns the root within its tolerance, possibly still on the old side; the switch must see the
    new side, or the same event would be found again at once.
    """
    if g_before == 0.0:
        return te, xe
    f = system.deriv(te, xe)
    delta = max(1e-14 * max(1.0, abs(te)), 1e-13 * span)
    for _ in range(60):
        xp = xe + delta * f
        if np.sign(system.event_values(te + delta, xp)[k]) != np.sign(g_before):
            return te + delta, xp
        delta *= 2.0
    return te, xe


def _solve_scipy(system, t, x0, y, method, rtol, atol, max_step, on_sample):
    from scipy.integrate import solve_ivp

    if max_step is None:
        max_step = 4.0 * float(np.max(np.diff(t)))
    cache = _EventCache(system)
    all_events = []
    for k in range(system.n_events):

        def ev(tt, xx, k=k):
            return cache.value(k, tt, xx)

        ev.terminal = True
        all_events.append(ev)
    x = np.asarray(x0, dtype=float).copy()
    if on_sample is not None:
        on_sample(0, x)
    t_now = float(t[0])
    t_end = float(t[-1])
    nxt = 1  # next sample to write
    n_switches_here = 0
    span = t_end - t_now
    disarmed: dict[int, float] = {}  # switching function -> time it is watched again (the next sample)
    while nxt < t.size:
        disarmed = {k: tk for k, tk in disarmed.items() if tk > t_now}
        armed = [k for k in range(system.n_events) if k not in disarmed]
        events = [all_events[k] for k in armed]
        if not all_events and system.has_switch:
            seg_end = float(t[nxt])  # switch applied at every sample interval
        else:
            seg_end = min([t_end, *disarmed.values()])
        t_eval = t[nxt:][t[nxt:] <= seg_end]
        g_start = cache.start_segment(t_now, x, span) if all_events else None
        sol = solve_ivp(
            system.deriv,
            (t_now, seg_end),
            x,
            method=method,
            t_eval=t_eval,
            events=events or None,
            rtol=rtol,
            atol=atol,
            max_step=max_step,
            dense_output=False,
        )
        if sol.status < 0:
            raise SimulationError(
                f"solve_ivp ({method}) failed at t = {sol.t[-1] if sol.t.size else t_now:g} s: {sol.message}"
            )
        for j, tj in enumerate(sol.t):
            xj = sol.y[:, j]
            system.output(tj, xj, y[nxt])
            if on_sample is not None:
                on_sample(nxt, xj)
            nxt += 1
        if sol.status == 1:  # a switching function crossed zero: switch just past it and restart
            pairs = enumerate(zip(sol.t_events, sol.y_events, strict=True))
            hits = [(armed[j], ti[0], yi[0]) for j, (ti, yi) in pairs if ti.size]
            k, te, xe = min(hits, key=lambda h: h[1])
            te, xe = _past_root(system, k, float(te), np.asarray(xe, dtype=float), g_start[k], span)
            n_switches_here = n_switches_here + 1 if te - t_now <= 1e-9 * span else 0
            if n_switches_here > MAX_SWITCHES:
                raise SimulationError(f"more than {MAX_SWITCHES} switches at t = {te:g} s (chattering logic)")
            x = system.apply_switch(te, xe)
            t_now = te
            later = t[t > te]
            disarmed[k] = float(later[0]) if later.size else t_end  # a sliding mode switches once per sample
        else:
            x = sol.y[:, -1].copy() if sol.y.size else x
            if seg_end < t_end or system.has_switch:
                x = system.apply_switch(seg_end, x)
            t_now = seg_end
            if t_now >= t_end:
                break
    return x
