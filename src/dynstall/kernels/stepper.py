"""The stepping interface: advance N sections by one time step from their current inputs.

This is how an aeroelastic code, a rotor model or any outer time loop calls dynstall: it owns the time loop,
and at every step hands the current angle of attack (and speed or Mach, optionally the rates) of each section
and gets the loads back.  The model states live in the :class:`Stepper` as an array ``[N, n_states]``.

Example: a typical section free to pitch on a torsion spring, driven by its own aerodynamic moment::

    import numpy as np
    import dynstall as ds
    from dynstall.cases import shipped_data
    from dynstall.kernels import Sections

    polar = ds.Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))
    sections = Sections("beddoes-leishman", polar, n=1, chord=0.5)
    st = sections.stepper()
    U, rho, c, dt = 60.0, 1.225, 0.5, 2e-4
    inertia, k_theta, theta0 = 0.05, 400.0, np.radians(10.0)  # per unit span; spring at rest at 10 deg
    theta, omega = np.radians(16.0), 0.0                         # released from 16 deg
    st.start(alpha=theta, speed=U)
    history = []
    for n in range(5000):
        # structure: semi-implicit Euler with the moment about the quarter chord from the last step
        m_aero = 0.5 * rho * U**2 * c**2 * st.outputs["cm"][0]
        omega += dt * (m_aero - k_theta * (theta - theta0)) / inertia
        theta += dt * omega
        # aerodynamics: one step at the new angle; the rates come from backward differences
        st.step(dt, alpha=theta, speed=U)
        history.append((theta, st.outputs["cl"][0]))

Rates: give ``alpha_dot``, ``q`` and ``q_dot`` when the outer code knows them (the most accurate); otherwise
``alpha_dot`` and ``q_dot`` are second-order backward differences over the last three steps (first order on
the first step after :meth:`Stepper.start`) and ``q = alpha_dot c / U`` (pitch about the quarter chord, no
plunge).  ``commit=False`` evaluates a step without keeping it (predictor-corrector and sub-iterations), and
:meth:`Stepper.save` / :meth:`Stepper.restore` take and put back the whole state.
"""

from __future__ import annotations

import numpy as np

from ..errors import SimulationError
from ..models.base import U_ALPHA, U_ALPHA_DOT, U_DT, U_MACH, U_Q, U_Q_DOT, U_SPEED
from ..motion import SPEED_OF_SOUND
from .batch import MODE_STEP
from .inputs import HAVE_ADOT, HAVE_MACH, HAVE_Q, HAVE_QDOT, HAVE_SPEED, HIST_SIZE, stepper_rows

#: Sections from which the stepper uses numba's threads by default (below, thread start-up costs more).  Measured
#: per step call on the 2-core development machine (13 Dec 2026): serial against threaded kernel, LB 87 / 90 us at
#: 10 sections, 105 / 98 at 30, 246 / 173 at 200; HGM 114 / 101 at 10, 170 / 112 at 30 (about 80 us of each
#: call is the stepper's own input handling in Python).
PARALLEL_THRESHOLD = 16


class _Outputs(dict):
    """The current outputs by name, each an array of shape [N] (views of the stepper's output rows)."""


class Stepper:
    """Advance N sections one step at a time (see the module docstring for an example).

    Parameters
    ----------
    sections : Sections
        The packed sections (model, chords, polars, parameters).
    rate_order : {2, 1}
        Order of the backward differences used for rates that are not given.
    speed_of_sound : float
        [m/s], to convert between speed and Mach when only one is given.
    parallel : bool, optional
        Use numba's threads (default: from :data:`PARALLEL_THRESHOLD` sections).
    allow_large_step : bool
        Skip the check of the step against the model's limit.
    """

    def __init__(
        self,
        sections,
        *,
        rate_order: int = 2,
        speed_of_sound: float = SPEED_OF_SOUND,
        parallel: bool | None = None,
        allow_large_step: bool = False,
    ):
        if rate_order not in (1, 2):
            raise SimulationError(f"rate_order must be 1 or 2, got {rate_order!r}")
        if not speed_of_sound > 0:
            raise SimulationError(f"speed_of_sound must be positive, got {speed_of_sound}")
        self.sections = sections
        self.n = sections.n
        self.rate_order = rate_order
        self.speed_of_sound = float(speed_of_sound)
        self.allow_large_step = allow_large_step
        self.x = np.zeros((self.n, sections.n_states))
        self.u = np.zeros((self.n, 7))
        self.y = np.zeros((self.n, len(sections.output_columns)))
        self.hist = np.zeros((self.n, HIST_SIZE))
        self.t = 0.0
        self.steps = 0
        self.started = False
        self.parallel = self.n >= PARALLEL_THRESHOLD if parallel is None else bool(parallel)
        self.outputs = _Outputs({name: self.y[:, j] for j, name in enumerate(sections.output_columns)})

    @property
    def y_columns(self) -> tuple[str, ...]:
        return tuple(self.sections.output_columns)

    def _fill(self, dt, alpha, speed, mach, alpha_dot, q, q_dot) -> int:
        u = self.u
        if alpha is None:
            raise SimulationError("the stepper needs alpha (rad) at every step")
        if speed is None and mach is None:
            raise SimulationError("give speed (m/s) or mach at every step")
        have = 0
        try:
            u[:, U_ALPHA] = alpha
            for col, value, bit in (
                (U_SPEED, speed, HAVE_SPEED),
                (U_MACH, mach, HAVE_MACH),
                (U_ALPHA_DOT, alpha_dot, HAVE_ADOT),
                (U_Q, q, HAVE_Q),
                (U_Q_DOT, q_dot, HAVE_QDOT),
            ):
                if value is not None:
                    u[:, col] = value
                    have |= bit
        except ValueError as exc:
            raise SimulationError(f"stepper inputs must be scalars or arrays of shape ({self.n},): {exc}") from None
        u[:, U_DT] = dt
        stepper_rows(u, self.hist, self.sections.chord, have, self.rate_order, self.speed_of_sound)
        if not np.all(np.isfinite(u)):
            i = int(np.flatnonzero(~np.all(np.isfinite(u), axis=1))[0])
            values = dict(zip(("alpha", "alpha_dot", "q", "q_dot", "speed", "mach", "dt"), u[i], strict=True))
            raise SimulationError(f"non-finite input in section {i}: {values}")
        if np.any(u[:, U_MACH] >= 1.0) or np.any(u[:, U_SPEED] < 0.0):
            i = int(np.flatnonzero((u[:, U_MACH] >= 1.0) | (u[:, U_SPEED] < 0.0))[0])
            raise SimulationError(
                f"section {i}: need 0 <= speed and Mach < 1, got speed {u[i, U_SPEED]:g} m/s, Mach {u[i, U_MACH]:g}"
            )
        return have

    def _run(self, restart: bool) -> None:
        self.sections.call(self.parallel, MODE_STEP, restart=restart, x=self.x, u_rows=self.u, y_rows=self.y)

    def start(self, alpha, *, speed=None, mach=None, alpha_dot=None, q=None, q_dot=None) -> _Outputs:
        """Set every section to the steady state of these inputs (the model's ``init``); returns the outputs.

        Rates default to zero here (a steady start).
        """
        self._fill(
            0.0,
            alpha,
            speed,
            mach,
            0.0 if alpha_dot is None else alpha_dot,
            q,
            0.0 if q_dot is None else q_dot,
        )
        self._run(restart=True)
        self.t = 0.0
        self.steps = 0
        self.started = True
        return self.outputs

    def step(self, dt: float, alpha, *, speed=None, mach=None, alpha_dot=None, q=None, q_dot=None, commit=True):
        """Advance every section by ``dt`` [s] to these inputs; returns the outputs (``{name: [N]}``).

        Inputs are scalars or arrays of shape ``[N]``.  With ``commit=False`` the states (and the rate history)
        are put back afterwards, so the step can be repeated with other inputs.
        """
        if not self.started:
            raise SimulationError("call start(alpha, speed=...) before the first step")
        dt = float(dt)
        if not dt > 0:
            raise SimulationError(f"dt must be positive, got {dt}")
        saved = self.save() if not commit else None
        self._fill(dt, alpha, speed, mach, alpha_dot, q, q_dot)
        if not self.allow_large_step:
            self.sections.check_step(self.u[:, U_SPEED], dt)
        self._run(restart=False)
        if commit:
            self.t += dt
            self.steps += 1
        else:
            self.restore(saved)
        return self.outputs

    def save(self):
        """A copy of the state: ``(x, rate history, t, steps)`` for :meth:`restore`."""
        return self.x.copy(), self.hist.copy(), self.t, self.steps

    def restore(self, saved) -> None:
        """Put back a state taken with :meth:`save`."""
        x, hist, t, steps = saved
        self.x[:] = x
        self.hist[:] = hist
        self.t = t
        self.steps = steps

    def advance(self, alpha, *, dt: float, speed=None, mach=None, alpha_dot=None, q=None, q_dot=None, outputs=None):
        """Step through a chunk of ``T`` samples (inputs ``[N, T]``, ``[N]``, ``[T]`` or scalar); returns
        ``{name: [N, T]}``.  Chunks continue each other (stream a long run in pieces of bounded memory)."""
        names = tuple(outputs) if outputs is not None else self.y_columns
        alpha = np.asarray(alpha, dtype=float)
        n_t = alpha.shape[-1] if alpha.ndim else 1

        def col(v, k):
            if v is None:
                return None
            a = np.asarray(v, dtype=float)
            if a.ndim == 2:
                return a[:, k]
            if a.ndim == 1 and a.shape[0] == n_t and n_t != self.n:
                return a[k]
            return a

        res = {name: np.empty((self.n, n_t)) for name in names}
        idx = [self.y_columns.index(name) for name in names]
        for k in range(n_t):
            self.step(
                dt,
                col(alpha, k),
                speed=col(speed, k),
                mach=col(mach, k),
                alpha_dot=col(alpha_dot, k),
                q=col(q, k),
                q_dot=col(q_dot, k),
            )
            for name, j in zip(names, idx, strict=True):
                res[name][:, k] = self.y[:, j]
        return res
