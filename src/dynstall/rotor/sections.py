"""Blade-section aerodynamics for the rotor: every station of every blade through a registered model, stepped in batch.

One :class:`SectionBank` holds the states of all ``N = n_blades x n_stations`` sections and advances them one time
step at a time from per-section input rows (the model input layout :data:`dynstall.models.base.U_COLUMNS`).
Sections flagged as outside the dynamic-stall model's domain (reverse flow, ``|alpha|`` beyond a limit; see
:class:`dynstall.rotor.solver.SolverSettings`) are evaluated from the static +-180 deg tables instead and their
model states are re-initialized (steady state of the current input) when they come back.

With ``use_kernels`` (the rotor solver's default, ``section_loops = "batch-stepper"``) the model steps every
section with the batch :class:`dynstall.kernels.Stepper` (the sections outside its domain on harmless rows, their
outputs discarded), and the sections that come back into the domain are initialized by the model's ``init``
through the indexed-subset loops of its generated harness module (:func:`dynstall.kernels.codegen.harness_module`);
without it those loops also step the model, one compiled call per section (:func:`batch_functions`).  The maps
are the same to the last bit either way.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import SimulationError
from ..models.base import U_DT, U_MACH, U_SPEED, Y_CC, Y_CD, Y_CL, Y_CM, Y_CN, Y_F
from ..numerics import NO_JIT, interp2, jit, mach_weight

_BATCH: dict = {}


def _generated(cls):
    """The loops of :func:`batch_functions`: the indexed-subset mode of the model's generated harness module."""
    from ..kernels.codegen import harness_module

    mod = harness_module(cls)
    return mod.step_many, mod.init_many


def batch_functions(cls):
    """``(step_many, init_many)`` for a model class: loops ``fn(kp, X[i], U[i], Y[i])`` over an index array.

    Compiled with numba around the class's compiled ``step``/``init``.  The loops are the indexed-subset mode of the
    model's harness module (:func:`dynstall.kernels.codegen.harness_module`), generated in the private cache of
    :mod:`dynstall.kernels.cache` (``$DYNSTALL_CACHE_DIR/kernels`` or ``~/.cache/dynstall/kernels``) so that numba
    caches them on disk (a closure could not be cached: about 10 s of compilation per process and model); when no
    module can be generated they are compiled as closures.
    Interpreted loops over the plain Python functions when ``DYNSTALL_NO_JIT=1``.
    """
    key = cls
    if key in _BATCH:
        return _BATCH[key]
    if NO_JIT:
        _BATCH[key] = python_batch_functions(cls)
        return _BATCH[key]
    try:
        _BATCH[key] = _generated(cls)
        return _BATCH[key]
    except (OSError, ImportError, AttributeError):  # pragma: no cover - read-only home, exotic class
        pass
    import numba

    step, init = cls.step, cls.init

    def step_many(kp, X, U, Y, idx):
        for k in range(idx.shape[0]):
            i = idx[k]
            step(kp, X[i], U[i], Y[i])

    def init_many(kp, X, U, Y, idx):
        for k in range(idx.shape[0]):
            i = idx[k]
            init(kp, X[i], U[i], Y[i])

    _BATCH[key] = (numba.njit(nogil=True)(step_many), numba.njit(nogil=True)(init_many))
    return _BATCH[key]


def python_batch_functions(cls):
    """The interpreted reference loops (``engine="python"``) over the models' plain step functions."""
    step = getattr(cls.step, "py_func", cls.step)
    init = getattr(cls.init, "py_func", cls.init)

    def step_many(kp, X, U, Y, idx):
        for i in idx:
            step(kp, X[i], U[i], Y[i])

    def init_many(kp, X, U, Y, idx):
        for i in idx:
            init(kp, X[i], U[i], Y[i])

    return step_many, init_many


@jit
def static_lookup(alpha, mach, a_grid, m_grid, tcl, tcd, tcm, idx, y):
    """Static coefficients of the sections ``idx`` from ``[n_mach, n_alpha]`` tables (angles wrapped to +-pi),
    written into the output rows ``y`` (C_L, C_D, C_M, C_N, C_C; f and the diagnostics NaN)."""
    for k in range(idx.shape[0]):
        i = idx[k]
        a = alpha[i]
        if a >= math.pi or a < -math.pi:
            a = (a + math.pi) % (2.0 * math.pi) - math.pi
        im, wm = mach_weight(m_grid, mach[i])
        cl = interp2(a, a_grid, tcl, im, wm)
        cd = interp2(a, a_grid, tcd, im, wm)
        ca = math.cos(alpha[i])
        sa = math.sin(alpha[i])
        y[i, Y_CL] = cl
        y[i, Y_CD] = cd
        y[i, Y_CM] = interp2(a, a_grid, tcm, im, wm)
        y[i, Y_CN] = cl * ca + cd * sa
        y[i, Y_CC] = cl * sa - cd * ca
        for j in range(Y_F, y.shape[1]):
            y[i, j] = math.nan


def _kernel_stepper(model, airfoils, section_airfoil, section_chord, parameters, reference):
    """A :class:`dynstall.kernels.Stepper` over the sections, or None when the batch kernels are not usable."""
    try:
        from ..kernels import Sections
    except ImportError:  # pragma: no cover - kernels not installed
        return None
    try:
        sections = Sections(
            model,
            polar=[airfoils[k] for k in section_airfoil],
            chord=np.asarray(section_chord, dtype=float),
            parameters=dict(parameters) if parameters else None,
        )
        if tuple(sections.output_columns) != tuple(reference.output_columns):
            return None
        return sections.stepper(allow_large_step=True, parallel=False)
    except Exception:  # pragma: no cover - a model the batch kernels cannot pack: use the generated loops
        return None


class StaticTables:
    """The +-180 deg C_L, C_D, C_M tables of one polar family, for :func:`static_lookup`."""

    def __init__(self, family):
        self.family = family
        self.alpha = np.ascontiguousarray(family.alpha_grid, dtype=float)
        self.mach = np.ascontiguousarray(family.machs, dtype=float)
        self.cl = np.ascontiguousarray(family.table("cl"), dtype=float)
        self.cd = np.ascontiguousarray(family.table("cd"), dtype=float)
        self.cm = np.ascontiguousarray(family.table("cm"), dtype=float)

    def lookup(self, alpha, mach, idx, y):
        static_lookup(alpha, mach, self.alpha, self.mach, self.cl, self.cd, self.cm, idx, y)


class SectionBank:
    """States and outputs of all rotor sections for one model (or the static tables only).

    Parameters
    ----------
    airfoils : list of PolarFamily
        The blade's airfoils.
    station_airfoil : ndarray of int
        Airfoil index of each station.
    station_chord : ndarray
        Chord of each station [m].
    n_blades : int
    model : str or None
        Registry name of the dynamic stall model, or None for the static tables alone.
    parameters : dict, optional
        Overrides of the model parameters (the same for every airfoil; polar-derived ones are derived per airfoil).
    engine : {"numba", "python"}
    use_kernels : bool
        Step the sections with :class:`dynstall.kernels.Stepper` (batch stepping interface) instead of the
        generated loops.  Same equations and bit-identical outputs (tested); the states of the sections outside
        the model's domain differ (they are stepped with harmless rows and re-initialized when they come back).
        Faster on the 160 sections of the C9017 example (``docs/rotor.md``, "Speed"); it has no per-section
        restart, so the reverse-flow bypass re-initializes those sections itself.
    """

    def __init__(
        self,
        airfoils,
        station_airfoil,
        station_chord,
        n_blades,
        model=None,
        parameters=None,
        engine="numba",
        use_kernels=False,
    ):
        from ..registry import build_model

        self.n_blades = int(n_blades)
        self.n_stations = int(np.asarray(station_airfoil).size)
        n = self.n_blades * self.n_stations
        self.n = n
        self.tables = [StaticTables(f) for f in airfoils]
        st_af = np.tile(np.asarray(station_airfoil, dtype=np.int64), self.n_blades)
        st_c = np.tile(np.asarray(station_chord, dtype=float), self.n_blades)
        self.section_airfoil = st_af
        self.section_chord = st_c
        self.static_groups = [np.flatnonzero(st_af == k).astype(np.int64) for k in range(len(airfoils))]
        self.models = []
        self.model_name = None
        self.cls = None
        self.groups = []  # (kp, section indices)
        if model is not None:
            self.models = [
                build_model(model, fam, parameters=dict(parameters) if parameters else None) for fam in airfoils
            ]
            self.cls = type(self.models[0])
            self.model_name = self.cls.name
            if engine == "numba":
                self.step_many, self.init_many = batch_functions(self.cls)
            elif engine == "python":
                self.step_many, self.init_many = python_batch_functions(self.cls)
            else:
                raise SimulationError(f"engine must be 'numba' or 'python', got {engine!r}")
            for k, mdl in enumerate(self.models):
                for c in np.unique(st_c[st_af == k]):
                    idx = np.flatnonzero((st_af == k) & (st_c == c)).astype(np.int64)
                    self.groups.append((mdl.kp._replace(chord=float(c)), idx))
            self.X = np.zeros((n, self.cls.n_states))
            self.Y = np.zeros((n, len(self.models[0].output_columns)))
            self.stepper = None
            if engine == "numba" and use_kernels:
                self.stepper = _kernel_stepper(model, airfoils, st_af, st_c, parameters, self.models[0])
                if self.stepper is not None:
                    self.X = self.stepper.x
                    self.Y = self.stepper.y
        else:
            self.stepper = None
            self.X = np.zeros((n, 0))
            self.Y = np.zeros((n, 6))
        self.active = np.zeros(n, dtype=bool)

    @property
    def has_model(self) -> bool:
        return self.cls is not None

    def max_step_semichords(self) -> float:
        """The model's largest accepted step ``2 U dt / c`` (inf for the static tables)."""
        return min((m.max_step() for m in self.models), default=math.inf)

    def check_time_step(self, speed_max: np.ndarray, dt: float, allow_large_step: bool) -> None:
        """Refuse an azimuth step above the model's limit at the fastest section (the message names both)."""
        limit = self.max_step_semichords()
        if allow_large_step or not math.isfinite(limit):
            return
        ds = 2.0 * speed_max * dt / self.section_chord
        if np.max(ds) > limit:
            i = int(np.argmax(ds))
            raise SimulationError(
                f"azimuth step too large for {self.model_name}: {ds[i]:.3g} semichords of travel per step at the "
                f"fastest section (r/R index {i % self.n_stations}); the limit is {limit:.3g} semichords "
                f"({self.models[0].step_limit_reason()}). Use a smaller azimuth step (at most "
                f"{limit / ds[i] * dt:.3g} s per step), or allow_large_step = true"
            )

    def reset(self) -> None:
        """Forget the model states (all sections re-initialize at their next step)."""
        self.X[:] = 0.0
        self.active[:] = False
        self._kernel_started = False

    _kernel_started = False

    def _step_kernels(self, u: np.ndarray, use: np.ndarray) -> None:
        """Advance every section with the batch stepper of :mod:`dynstall.kernels`.

        Sections outside the model's domain are stepped with a harmless input (angle clipped to +-45 deg, speed
        at least 1 % of the row's largest) and their outputs discarded; they are re-initialized by
        :meth:`evaluate` when they come back, so their states never matter.
        """
        if self._rows is None:
            self._rows = np.empty_like(u)
        uu = self._rows
        _harmless_rows(u, use, uu)
        st = self.stepper
        kw = dict(speed=uu[:, U_SPEED], mach=uu[:, U_MACH], alpha_dot=uu[:, 1], q=uu[:, 2], q_dot=uu[:, 3])
        dt = float(uu[0, U_DT])
        if not self._kernel_started or dt <= 0.0:
            st.start(uu[:, 0], **kw)
            self._kernel_started = True
        else:
            st.step(dt, uu[:, 0], **kw)

    def evaluate(self, u: np.ndarray, use_model: np.ndarray):
        """Coefficients of every section for input rows ``u`` (``[n, 7]``).

        ``use_model`` flags the sections to run through the model; the others (and all, without a model) take
        the static tables.  Sections entering the model's domain are initialized at the steady state of their
        input.  Returns ``(cl, cd, cm, cn, cc, f, y)`` (``y`` the model output rows, diagnostics included; rows
        of static sections hold the static values and ``f`` NaN).
        """
        y = self.Y
        if self._index is None:
            self._index = np.empty((3, self.n), dtype=np.int64)
        ix = self._index
        if self.has_model:
            use = np.asarray(use_model, dtype=bool)
            n_start, n_cont, n_static = _partition(use, self.active, self.stepper is None, ix)
            i_start, i_cont, i_static = ix[0, :n_start], ix[1, :n_cont], ix[2, :n_static]
            single = len(self.groups) == 1
            if self.stepper is not None:
                self._step_kernels(u, use)
            for kp, idx in self.groups:
                js = i_start if single else np.intersect1d(i_start, idx, assume_unique=True)
                jc = i_cont if single else np.intersect1d(i_cont, idx, assume_unique=True)
                if js.size:
                    self.init_many(kp, self.X, u, y, js)
                if jc.size:
                    self.step_many(kp, self.X, u, y, jc)
        else:
            if self._all is None:
                self._all = np.arange(self.n, dtype=np.int64)
            i_static = self._all
        if i_static.size:
            alpha, mach = u[:, 0], u[:, U_MACH]
            if len(self.tables) == 1:
                self.tables[0].lookup(alpha, mach, i_static, y)
            else:
                for k, tab in enumerate(self.tables):
                    idx = i_static[self.section_airfoil[i_static] == k]
                    if idx.size:
                        tab.lookup(alpha, mach, idx, y)
        if self.has_model:
            bad = _first_nonfinite(y, Y_F)  # C_N, C_C, C_L, C_D, C_M
            if bad >= 0:
                self.raise_non_finite(bad, u)
        return y[:, Y_CL], y[:, Y_CD], y[:, Y_CM], y[:, Y_CN], y[:, Y_CC], y[:, Y_F], y

    def raise_non_finite(self, bad: int, u: np.ndarray) -> None:
        """Raise the error of a non-finite load of the model at section ``bad`` (input rows ``u``)."""
        raise SimulationError(
            f"{self.model_name} produced a non-finite load at section {bad} (alpha = "
            f"{math.degrees(u[bad, 0]):g} deg, speed = {u[bad, U_SPEED]:g} m/s, dt = {u[bad, U_DT]:g} s)"
        )

    _index = None
    _all = None
    _rows = None


@jit
def _partition(use, active, step_active, out):
    """Split the sections by their next step: rows of ``out`` receive the sections to initialize (``use`` and not
    ``active``), to step (``use`` and ``active``, only with ``step_active``) and to take from the static tables
    (not ``use``), each in increasing order; ``active`` becomes ``use``.  Returns the three counts."""
    n_start = n_cont = n_static = 0
    for i in range(use.shape[0]):
        if use[i]:
            if active[i]:
                if step_active:
                    out[1, n_cont] = i
                    n_cont += 1
            else:
                out[0, n_start] = i
                n_start += 1
        else:
            out[2, n_static] = i
            n_static += 1
        active[i] = use[i]
    return n_start, n_cont, n_static


@jit
def _harmless_rows(u, use, out):
    """Input rows of the batch stepper: ``u`` for the sections in the model's domain (``use``), and for the
    others a harmless row (angle clipped to +-45 deg, rates zero, speed at least 1 % of the largest, Mach scaled
    with it), whose outputs are discarded (:meth:`SectionBank._step_kernels`)."""
    n = u.shape[0]
    top = -math.inf
    for i in range(n):
        top = max(top, u[i, U_SPEED])
    floor = 0.01 * max(top, 1.0)
    for i in range(n):
        for j in range(u.shape[1]):
            out[i, j] = u[i, j]
        if not use[i]:
            out[i, 0] = min(max(u[i, 0], -0.785), 0.785)
            if u[i, U_SPEED] < floor:
                out[i, U_MACH] = u[i, U_MACH] * (floor / max(u[i, U_SPEED], 1e-9))
                out[i, U_SPEED] = floor
            out[i, 1] = 0.0
            out[i, 2] = 0.0
            out[i, 3] = 0.0


@jit
def _first_nonfinite(y, n_cols):
    """The first row of ``y`` with a non-finite value among its first ``n_cols`` columns (-1 when none)."""
    for i in range(y.shape[0]):
        for j in range(n_cols):
            if not math.isfinite(y[i, j]):
                return i
    return -1
