"""What every dynamic stall model shares: parameters, the step interface and the input/output layout.

A model is a class with

* ``Parameters``: a frozen, keyword-only dataclass (subclass of :class:`Parameters`) whose fields
  carry units, documentation and valid ranges in their metadata; unknown names are errors;
* ``default_parameters(polar, mach)``: parameters derived from a static polar with the model's
  literature defaults; ``schedule_fields`` names those derived from the polar.  A model takes a
  :class:`~dynstall.polar.Polar` or a :class:`~dynstall.polar.PolarFamily` over Mach: its kernel tables are
  2-D ``[n_mach, n_alpha]`` (on ``family.alpha_grid``) and its polar-derived parameters are per-Mach arrays
  (from :meth:`Model.schedule`) over ``mach_grid``, looked up each step with ``numerics.mach_weight``,
  ``lerp`` and ``interp2`` (a single polar is a family of one);
* ``step(kp, x, u, y)``: a numba-compilable function that advances the state ``x`` by one time step to
  the input row ``u`` and writes the output row ``y``; it does no I/O and keeps no hidden state; ``kp`` is the
  packed (kernel) form of the parameters (see ``pack``);
* ``init(kp, x, u, y)``, optional: sets ``x`` to the steady state of ``u`` and writes ``y``.  A model that leaves
  it out gets the generated default (the state zeroed, then one ``step`` on ``u`` with ``dt = 0``);
* ``run_loop(kp, x, u, y)``, the compiled time loop over the rows of ``u``, is generated for every model
  (:func:`dynstall.kernels.codegen.harness_module`, :class:`GeneratedFunction`).

Continuous-time models (``kind = "continuous"``) also define

* ``rhs(kp, x, u, dx)``: the state derivative ``dx/dt`` [1/s] at state ``x`` and input row ``u`` (the
  ``dt`` column is ignored), numba-compilable, for ODE solvers and linearization;
* ``outputs(kp, x, u, y)``: the output row at state ``x`` and input ``u``;
* optionally, for discrete switches inside a continuous model: ``n_continuous`` (the leading entries of ``x`` that
  are integrated; the rest are flags and step memory), ``n_events`` and ``events(kp, x, u, g)`` (switching
  functions: a sign change of ``g[k]`` is a switch, located by the integrators) and ``switch(kp, x, u)`` (the
  discrete logic, applied in place at each switch); ``linear_states`` and ``state_names`` for
  :mod:`dynstall.linearize` (see ``models/leishman_crouse.py``);

and their ``step`` is a compiled fixed-step integration of that right-hand side over ``dt`` (each model
chooses a suitable scheme and documents it, e.g. exact exponential updates of linear lags or RK4 with
linearly interpolated inputs), followed by any discrete switching logic.  ``simulate(...,
integrator=...)`` runs them through :mod:`dynstall.integrate` instead (scipy ``solve_ivp`` methods or the
built-in RK4).

Input rows ``u`` (columns :data:`U_COLUMNS`) hold, per time sample: the quarter-chord angle of attack
[rad], its rate [rad/s], the non-dimensional pitch rate ``q = theta_dot c / U`` and its rate [1/s], the
speed [m/s], the Mach number and the time step from the previous sample [s], then the trailing-edge flap
deflection [rad], its rate [rad/s] and acceleration [rad/s^2] (zero without a flap; only models with
``flap_input = True`` read them, and a row may stop after the time step).  Output rows ``y``
start with :data:`Y_COLUMNS` and continue with the model's ``diagnostic_names``.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ..errors import ParameterError, SimulationError, closest
from ..kernels.codegen import GeneratedFunction, defined_function, plain_run_loop  # noqa: F401 (defined_function re-exported)
from ..numerics import interpreted, is_compiled, is_loaded

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

#: Input columns of the per-step rows.
U_ALPHA, U_ALPHA_DOT, U_Q, U_Q_DOT, U_SPEED, U_MACH, U_DT = range(7)
#: Optional trailing-edge flap columns: deflection beta [rad] (positive trailing edge down), its rate [rad/s] and
#: acceleration [rad/s^2].  Read only by models with flap terms (``Model.flap_input``); rows of the first seven
#: columns alone are a flap held at zero.
U_FLAP, U_FLAP_DOT, U_FLAP_DDOT = 7, 8, 9
U_COLUMNS = ("alpha", "alpha_dot", "q", "q_dot", "speed", "mach", "dt", "flap", "flap_dot", "flap_ddot")
#: Output columns shared by every model.
Y_CN, Y_CC, Y_CL, Y_CD, Y_CM, Y_F = range(6)
Y_COLUMNS = ("cn", "cc", "cl", "cd", "cm", "f")

#: ``Model.run(engine="auto")`` interprets runs of at most this many steps when the model's compiled loop is not
#: built yet.  Interpreted, the default case of ``dynstall run`` (4320 steps) takes 0.3 s with Leishman-Beddoes and
#: 1.1 s with HGM on the development machine, against 10-40 s to compile either model's loop.
AUTO_INTERPRETED_STEPS = 10_000

#: What loading a model's compiled loop from numba's disk cache costs a process that has not run compiled code yet
#: (numba's typing and lowering registries, then the kernel) [s].  Measured 0.27-0.51 s per model for the first
#: compiled run of a process on a 2-core AMD Zen 4 VM (2026-12-21), against 25-220 microseconds per interpreted
#: step; ``Model.run(engine="auto")`` interprets a short run while its interpreted steps take less than this.
AUTO_LOAD_SECONDS = 0.25

#: Seconds this process has spent in runs that ``engine="auto"`` interpreted instead of loading their compiled loop
#: (one number, in a list so that runs add to it), counted against :data:`AUTO_LOAD_SECONDS` as well: a process
#: that runs many short runs (a sweep, a script) loads the compiled loop once instead of interpreting every run.
_INTERPRETED_INSTEAD_OF_LOADING = [0.0]

#: Speed below which the non-dimensional rates are formed with this floor [m/s] (U -> 0 guard).
SPEED_FLOOR = 0.01

#: The steady start of a step: on an input row with ``dt <= 0`` a step returns the model's steady state (its
#: ``init``, or its update with every deficiency zero), which is how a run starts.  Steps guard that code with
#: this constant, ``if STARTS and dt <= 0.0:``, or ``... if STARTS and first else ...`` with ``first = dt <= 0.0``
#: where the start is spread through the step, so that a caller whose rows all have ``dt > 0`` can compile the
#: step without it: ``dynstall.numerics.inlined(step, STARTS=False)`` (numba reads the global as a constant and
#: drops the branches on it before it inlines; a variable assigned from it is not pruned).  The staggered coupled
#: loops do (:func:`dynstall.kernels.codegen.coupled_module`): their first sample is the steady state found before
#: the loop, so the start is never taken there; compiled for the loop, it made Leishman-Crouse's first coupled run
#: 14 % longer (``benchmarks/README.md``, "First run of the coupled sections").
STARTS = True


def reduced_pitch_rate(pitch_rate, chord, speed):
    """The input column ``q = pitch_rate c / U``, the non-dimensional pitch rate of the indicial formulation
    (Leishman & Beddoes 1989, JAHS 34(3)), the speed floored at :data:`SPEED_FLOOR` (arrays or floats: the sampled
    rows and the compiled input rows of :mod:`dynstall.kernels.inputs` use this one function)."""
    return pitch_rate * chord / np.maximum(speed, SPEED_FLOOR)


#: Spellings of one quantity across the models and in OpenFAST's AirfoilInfo files (``T_f0``, ``Cn1``, ...), the
#: dynstall spelling first.  For each model, the spellings that are not its own field name are accepted as aliases
#: of the one that is (in case files, ``--set``, ``fit --free``, parameter sets and :meth:`Parameters.replace`), so
#: ``tp`` sets the pressure lag of every model that has one and ``T_VL`` is ``tvl`` (``t_vl`` in OpenFAST's BL).
QUANTITY_SPELLINGS: tuple[tuple[str, ...], ...] = (
    ("tp", "tau_p", "t_p", "T_p"),
    ("tf", "tau_f", "t_f0", "T_f0"),
    ("tv", "t_v0", "T_V0"),
    ("tvl", "t_vl", "T_VL"),
    ("cn1", "Cn1"),
    ("cn2", "Cn2"),
    ("cn_alpha", "C_nalpha"),
    ("cl_alpha", "C_lalpha"),
    ("alpha0_deg", "alpha0"),
    ("alpha1_deg", "alpha1"),
    ("alpha2_deg", "alpha2"),
    ("cd0", "Cd0"),
    ("cm0", "Cm0"),
    ("eta", "eta_e"),
    ("st_sh", "St_sh"),
    ("s1_deg", "S1"),
    ("s2_deg", "S2"),
    ("s3_deg", "S3"),
    ("s4_deg", "S4"),
    ("alpha_upper_deg", "alphaUpper"),
    ("alpha_lower_deg", "alphaLower"),
    ("ua_cutout_deg", "UACutout"),
    ("ua_cutout_delta_deg", "UACutout_delta"),
    ("filt_cutoff", "filtCutOff"),
)
#: OpenFAST's names of the indicial coefficients, for models that have the indicial set (``b1`` among their fields).
INDICIAL_SPELLINGS: tuple[tuple[str, ...], ...] = (("a1", "A1"), ("a2", "A2"), ("a5", "A5"))


def parameter_aliases(cls) -> dict[str, str]:
    """Aliases of the parameters of ``cls`` (a :class:`Parameters` class): alias -> field name.

    Built from :data:`QUANTITY_SPELLINGS` (and :data:`INDICIAL_SPELLINGS` for models with indicial coefficients):
    a group whose spellings include exactly one field of ``cls`` makes the others aliases of that field.
    """
    names = set(cls.names())
    groups = QUANTITY_SPELLINGS + (INDICIAL_SPELLINGS if "b1" in names else ())
    out = {}
    for group in groups:
        own = [g for g in group if g in names]
        if len(own) == 1:
            out.update({g: own[0] for g in group if g != own[0]})
    return out


def resolve_names(cls, mapping: dict) -> dict:
    """``mapping`` with aliases (:func:`parameter_aliases`) replaced by the field names of ``cls``.

    Raises
    ------
    ParameterError
        For an unknown name (with the closest valid name or alias), or a parameter given twice (by its name and an
        alias, or by two aliases).
    """
    check_names(cls, mapping)
    aliases = parameter_aliases(cls)
    out: dict = {}
    given: dict = {}
    for key, value in mapping.items():
        name = aliases.get(key, key)
        if name in out:
            raise ParameterError(f"{cls.__name__}.{name} is given twice: as '{given[name]}' and as '{key}'")
        out[name] = value
        given[name] = key
    return out


def canonical_name(cls, name: str) -> str:
    """The field name of ``cls`` that ``name`` (a field name or an alias) stands for."""
    return next(iter(resolve_names(cls, {name: None})))


#: How a parameter enters the packed kernel tuple (``param(kernel=...)``, :func:`kernel_values`): ``"scalar"`` a
#: number, ``"per_mach"`` an array over the model's Mach schedule (:meth:`Model.schedule`), ``"enum"`` the code of
#: the chosen value (``kernel_values[value]``; for ``choices=(True, False)`` without ``kernel_values``: 1 or 0).
#: Values in degrees (unit ``"deg"``) are converted to radians.
KERNEL_KINDS = ("scalar", "per_mach", "enum")


def param(
    default: Any,
    unit: str = "-",
    doc: str = "",
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    choices: tuple | None = None,
    *,
    kernel: str | None = None,
    kernel_name: str | None = None,
    kernel_values: dict | None = None,
):
    """Declare a parameter field with its unit, documentation and valid range.

    ``kernel`` (one of :data:`KERNEL_KINDS`) declares how the field enters the model's packed kernel tuple, under
    ``kernel_name`` (default: the field's name); :func:`kernel_tuple` builds the tuple type and
    :func:`kernel_values` its values from these declarations, so that a parameter is spelled once.
    """
    if kernel is not None:
        if kernel not in KERNEL_KINDS:
            raise ValueError(f"kernel must be one of {KERNEL_KINDS}, got {kernel!r}")
        if kernel == "enum":
            if choices is None:
                raise ValueError("kernel='enum' needs choices")
            if kernel_values is None and set(choices) != {True, False}:
                raise ValueError("kernel='enum' with choices other than (True, False) needs kernel_values")
            if kernel_values is not None and set(kernel_values) != set(choices):
                raise ValueError(f"kernel_values must map every choice {list(choices)}, got {list(kernel_values)}")
    md = {"unit": unit, "doc": doc, "lo": lo, "hi": hi, "lo_open": lo_open, "choices": choices}
    md.update(kernel=kernel, kernel_name=kernel_name, kernel_values=kernel_values)
    return field(default=default, metadata=md)


def kernel_declarations(cls) -> list[tuple[str, str, str, dict | None, float]]:
    """``(kernel field, parameter field, kind, kernel_values, scale)`` of every field of ``cls`` (a
    :class:`Parameters` class) declared with ``param(kernel=...)``, in declaration order."""
    out = []
    for f in fields(cls):
        md = f.metadata
        if md.get("kernel"):
            scale = math.pi / 180.0 if md["unit"] == "deg" else 1.0
            out.append((md.get("kernel_name") or f.name, f.name, md["kernel"], md.get("kernel_values"), scale))
    return out


def kernel_tuple(name: str, cls, module: str, *, before=(), after=(), doc: str = ""):
    """A ``NamedTuple`` type: the ``before`` fields, the fields declared in ``cls`` (:func:`kernel_declarations`),
    the ``after`` fields (``(name, type)`` pairs: tables and values derived from several parameters).

    ``module`` is the defining module's name (the type is pickled by reference, as numba's disk cache needs).
    """
    from typing import NamedTuple

    declared = []
    for kname, _fname, kind, values, _scale in kernel_declarations(cls):
        if kind == "per_mach":
            declared.append((kname, np.ndarray))
        elif kind == "enum" and values is not None and any(isinstance(v, float) for v in values.values()):
            declared.append((kname, float))
        else:
            declared.append((kname, int if kind == "enum" else float))
    tup = NamedTuple(name, [*before, *declared, *after])
    tup.__module__ = module
    tup.__doc__ = doc or tup.__doc__
    return tup


def kernel_values(p, schedule=None) -> dict:
    """The kernel-tuple values declared by the fields of ``p`` (a :class:`Parameters` instance); ``schedule`` is
    the list of parameter objects over the Mach grid that ``"per_mach"`` fields read (:meth:`Model.schedule`)."""
    out = {}
    for kname, fname, kind, values, scale in kernel_declarations(type(p)):
        v = getattr(p, fname)
        if kind == "scalar":
            out[kname] = v * scale if scale != 1.0 else v
        elif kind == "per_mach":
            out[kname] = np.array([getattr(q, fname) * scale for q in schedule], dtype=float)
        elif values is not None:
            out[kname] = values[v]
        else:
            out[kname] = 1 if v else 0
    return out


@dataclass(frozen=True, kw_only=True)
class Parameters:
    """Base of the model parameter dataclasses: validates ranges and names on construction."""

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            md = f.metadata
            choices = md.get("choices")
            if choices is not None:
                if value not in choices:
                    raise ParameterError(
                        f"{type(self).__name__}.{f.name} must be one of {list(choices)}, got {value!r}"
                    )
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                continue
            if not math.isfinite(value):
                raise ParameterError(f"{type(self).__name__}.{f.name} must be finite, got {value}")
            lo, hi = md.get("lo"), md.get("hi")
            if lo is not None and (value < lo or (md.get("lo_open") and value == lo)):
                rel = ">" if md.get("lo_open") else ">="
                raise ParameterError(
                    f"{type(self).__name__}.{f.name} = {value:g} is out of range: expected {rel} {lo:g} [{md['unit']}]"
                )
            if hi is not None and value > hi:
                raise ParameterError(
                    f"{type(self).__name__}.{f.name} = {value:g} is out of range: expected <= {hi:g} [{md['unit']}]"
                )
        self.check()

    def check(self) -> None:
        """Cross-field checks (override in subclasses)."""

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Parameter names."""
        return tuple(f.name for f in fields(cls))

    @classmethod
    def describe(cls) -> list[dict]:
        """Name, default, unit, documentation, range, choices and aliases of every parameter."""
        aliases = parameter_aliases(cls)
        return [
            {
                "name": f.name,
                "default": f.default,
                "unit": f.metadata.get("unit", ""),
                "doc": f.metadata.get("doc", ""),
                "range": (f.metadata.get("lo"), f.metadata.get("hi")),
                "lo_open": bool(f.metadata.get("lo_open")),
                "choices": f.metadata.get("choices"),
                "aliases": [a for a, n in aliases.items() if n == f.name],
            }
            for f in fields(cls)
        ]

    def replace(self, **changes) -> Parameters:
        """A copy with ``changes`` applied (names or their aliases); unknown names raise :class:`ParameterError`."""
        changes = resolve_names(type(self), changes)
        converted = {k: _coerce(type(self), k, v) for k, v in changes.items()}
        return dataclasses.replace(self, **converted)

    def to_dict(self) -> dict:
        """The parameters as a plain dictionary."""
        return dataclasses.asdict(self)


def _coerce(cls, name: str, value):
    """Convert TOML/CLI values (ints for floats, lists for tuples) to the field's type."""
    default = next(f.default for f in fields(cls) if f.name == name)
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ParameterError(f"{cls.__name__}.{name} must be true or false, got {value!r}")
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"{cls.__name__}.{name} must be a number, got {value!r}")
        return float(value)
    if isinstance(default, str) and not isinstance(value, str):
        raise ParameterError(f"{cls.__name__}.{name} must be a string, got {value!r}")
    return value


def check_names(cls, mapping: dict) -> None:
    """Raise :class:`ParameterError` for keys of ``mapping`` that are neither parameters of ``cls`` nor aliases."""
    valid = cls.names()
    aliases = parameter_aliases(cls)
    for key in mapping:
        if key not in valid and key not in aliases:
            also = f" (aliases: {', '.join(f'{a}={n}' for a, n in aliases.items())})" if aliases else ""
            raise ParameterError(
                f"unknown parameter '{key}' for {cls.__name__}{closest(key, list(valid) + list(aliases))}; valid "
                f"names: {', '.join(valid)}{also}"
            )


@dataclass(frozen=True)
class ParameterSet:
    """A parameter set read from a TOML file: the values and their provenance."""

    model: str
    values: dict
    provenance: dict
    path: str = ""


def read_parameter_set(path: str | Path) -> ParameterSet:
    """Read a parameter-set TOML file (``[provenance]`` and ``[parameters]`` tables, ``model`` key).

    Unknown top-level keys are errors.
    """
    from ..errors import CaseFileError

    p = Path(path)
    if not p.is_file():
        raise CaseFileError(f"parameter set file not found (looked for '{p}')")
    try:
        data = tomllib.loads(p.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise CaseFileError(f"{p}: invalid TOML: {exc}") from None
    allowed = {"model", "provenance", "parameters"}
    for key in data:
        if key not in allowed:
            raise CaseFileError(f"{p}: unknown key '{key}'{closest(key, sorted(allowed))}; expected {sorted(allowed)}")
    if "model" not in data or "parameters" not in data:
        raise CaseFileError(f"{p}: a parameter set needs 'model' and a [parameters] table")
    return ParameterSet(
        model=data["model"], values=dict(data["parameters"]), provenance=dict(data.get("provenance", {})), path=str(p)
    )


@dataclass
class ModelRun:
    """Raw output of :meth:`Model.run`: output rows and their column names.

    ``interrupted`` is True when the run was stopped (Ctrl-C) and ``y`` holds only the finished rows; ``engine`` is
    the engine that ran (``"numba"`` or ``"python"``; with ``engine="auto"`` the one chosen, or ``"python+numba"``
    for a run that started interpreted and went on compiled); ``reason`` why ``engine="auto"`` interpreted the
    whole run: ``"building"`` (the compiled loop is not built yet) or ``"loading"`` (built, but the run took less
    time interpreted than loading it would have).
    """

    y: np.ndarray
    columns: tuple[str, ...]
    interrupted: bool = False
    engine: str = "numba"
    reason: str = ""


class Model:
    """Base class of the models (see the module docstring for the interface)."""

    name: ClassVar[str] = ""
    title: ClassVar[str] = ""
    family: ClassVar[str] = ""
    references: ClassVar[tuple[str, ...]] = ()
    #: "faithful" (implemented from the cited equations) or "reconstruction" (labelled reconstruction).
    provenance: ClassVar[str] = "faithful"
    #: Airfoils whose measured loops the default parameters were fitted on (the cross-validation across airfoils
    #: marks the model's scores on them in-sample, :mod:`dynstall.validation.crossval`).
    fitted_on: ClassVar[tuple[str, ...]] = ()
    #: "discrete" (recursion per time step) or "continuous" (right-hand side).
    kind: ClassVar[str] = "discrete"
    Parameters: ClassVar[type[Parameters]] = Parameters
    n_states: ClassVar[int] = 0
    diagnostic_names: ClassVar[tuple[str, ...]] = ()
    #: True for models with trailing-edge flap terms (they read the flap columns of the input rows); the others
    #: refuse a non-zero flap deflection (:func:`dynstall.simulate.simulate`).
    flap_input: ClassVar[bool] = False

    @classmethod
    def row_width(cls) -> int:
        """Columns of the model's input rows: all of :data:`U_COLUMNS` with flap terms (``flap_input``), else the
        first seven."""
        return len(U_COLUMNS) if cls.flap_input else 7

    #: Parameter fields derived from the polar: for a polar family they are re-derived from each polar and
    #: scheduled over Mach (see :meth:`schedule`), unless the user set them explicitly.
    schedule_fields: ClassVar[tuple[str, ...]] = ()

    def __init__(self, polar, parameters: Parameters | None = None, mach: float | None = None):
        from ..polar import PolarFamily

        #: the polar family (a single polar is a family of one), or None for parameter-only models
        self.family = None if polar is None else PolarFamily.of(polar)
        #: the reference polar: the family member nearest ``mach``
        self.polar = None if self.family is None else self.family.nearest(mach)
        self.mach = mach
        if parameters is None:
            parameters = self.default_parameters(self.polar, mach=mach)
        if not isinstance(parameters, self.Parameters):
            raise ParameterError(f"{self.name} expects {self.Parameters.__name__}, got {type(parameters).__name__}")
        self.parameters = parameters
        self._kp = None
        self._schedule = None

    def schedule(self) -> list[Parameters]:
        """Parameters at each Mach number of the polar family (one entry for a single polar).

        The fields in :attr:`schedule_fields` are derived from each polar of the family with
        :meth:`default_parameters`; a field whose value differs from the default derived from the reference
        polar was set explicitly (override or parameter set) and is kept at that value at every Mach.
        """
        if self._schedule is None:
            fam = self.family
            if fam is None or len(fam) == 1:
                self._schedule = [self.parameters]
            else:
                ref = self.default_parameters(self.polar, mach=self.mach)
                explicit = {f for f in self.schedule_fields if getattr(self.parameters, f) != getattr(ref, f)}
                out = []
                for p, m in zip(fam.polars, self._schedule_points(), strict=True):
                    d = self.default_parameters(p, mach=float(m))
                    keep = {f: getattr(d, f) for f in self.schedule_fields if f not in explicit}
                    out.append(self.parameters.replace(**keep))
                self._schedule = out
        return self._schedule

    @property
    def mach_grid(self) -> np.ndarray:
        """Mach numbers of the schedule (``[0]`` without a polar family)."""
        if self.family is None:
            return np.array([0.0])
        return np.ascontiguousarray(self._schedule_points(), dtype=float)

    def _schedule_points(self) -> np.ndarray:
        """The values the family's polars are scheduled on: their Mach numbers (a flap model: its flap angles)."""
        return self.family.machs

    # -- construction -------------------------------------------------------------------------
    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> Parameters:
        """Parameters derived from ``polar`` with the model's default time constants."""
        return cls.Parameters()

    @classmethod
    def configure(
        cls,
        polar,
        *,
        overrides: dict | None = None,
        parameter_set: ParameterSet | None = None,
        mach: float | None = None,
    ) -> Model:
        """Build a model: defaults from the polar, then a parameter set, then explicit overrides."""
        from ..polar import PolarFamily

        ref = None if polar is None else PolarFamily.of(polar).nearest(mach)
        params = cls.default_parameters(ref, mach=mach)
        if parameter_set is not None:
            if parameter_set.model != cls.name:
                raise ParameterError(
                    f"parameter set {parameter_set.path or ''} is for model '{parameter_set.model}', not '{cls.name}'"
                )
            params = params.replace(**parameter_set.values)
        if overrides:
            params = params.replace(**overrides)
        return cls(polar, params, mach=mach)

    # -- kernel interface ---------------------------------------------------------------------
    @property
    def kp(self):
        """The packed kernel parameters (computed once)."""
        if self._kp is None:
            self._kp = _read_only(self.pack())
        return self._kp

    def pack(self):
        """Return the kernel parameter tuple (radians, SI)."""
        raise NotImplementedError

    #: ``init(kp, x, u, y)``: a model whose steady state is one step from the zero state on the row with
    #: ``dt = 0`` leaves it out and gets that one, generated (:func:`dynstall.kernels.codegen.harness_module`).
    init = GeneratedFunction("init")

    @staticmethod
    def step(kp, x, u, y):  # pragma: no cover - interface
        raise NotImplementedError

    step.__func__.interface_only = True  # what GeneratedFunction generates nothing around

    #: ``run_loop(kp, x, u, y)``: the compiled time loop (``step`` over every row of ``u``), generated.
    run_loop = GeneratedFunction("run_loop")

    #: Largest absolute angle of attack [deg] the model is meant for: beyond it (reverse flow, deep post-stall) its
    #: outputs stay finite but are not claimed to be physical (the rotor keeps such sections out of the model).
    alpha_limit_deg: ClassVar[float] = 180.0

    #: Continuous models: ``rhs(kp, x, u, dx)`` and ``outputs(kp, x, u, y)`` (None for discrete models).
    rhs = None
    outputs = None

    @property
    def output_columns(self) -> tuple[str, ...]:
        return Y_COLUMNS + self.diagnostic_names

    def max_step(self) -> float:
        """Largest accepted time step, in semichords of travel ``2 U dt / c``."""
        return math.inf

    def check_time_step(self, u: np.ndarray, chord: float) -> None:
        """Refuse time steps above :meth:`max_step` (the message names the limit)."""
        limit = self.max_step()
        if not math.isfinite(limit):
            return
        ds = 2.0 * u[1:, U_SPEED] * u[1:, U_DT] / chord
        if ds.size and np.max(ds) > limit:
            i = int(np.argmax(ds))
            raise SimulationError(
                f"time step too large for {self.name}: {ds[i]:.3g} semichords of travel at step {i + 1}; "
                f"the limit is {limit:.3g} semichords ({self.step_limit_reason()}). Use more steps per cycle, "
                "or pass allow_large_step=True to override"
            )

    def step_limit_reason(self) -> str:
        return "accuracy of the time constants"

    #: Steps per compiled chunk: between chunks progress is reported and an interrupt (Ctrl-C) is honoured.
    CHUNK = 65536

    def run(self, u: np.ndarray, chord: float, engine: str = "numba", progress=None) -> ModelRun:
        """Run the model over input rows ``u`` (shape ``[n, 7]``) for a section of ``chord`` [m].

        ``engine="numba"`` runs the compiled loop; ``"python"`` interprets the same step function
        (the readable reference).  ``"auto"`` chooses by what the user waits for, with the same numbers either
        way (:func:`dynstall.numerics.interpreted`: the same operations in the same order):

        * a run of more than :data:`AUTO_INTERPRETED_STEPS` steps, or one whose compiled loop this process has
          already loaded, runs compiled;
        * a shorter run whose compiled loop is not built yet (not in numba's disk cache: a fresh install, or the
          model's code changed) runs interpreted, nothing compiled;
        * a shorter run whose compiled loop is on disk but not loaded starts interpreted, and goes on compiled
          from the first chunk after which the run's interpreted time (projected from the steps done so far),
          added to the time this process has already spent interpreting such runs, would exceed loading the
          compiled loop (:data:`AUTO_LOAD_SECONDS`): a single short run stays interpreted, a process that runs
          many loads the compiled loop once.

        ``ModelRun.engine`` says which ran (``"python+numba"`` for a run that went on compiled).
        ``progress`` is an optional callable ``progress(done, total)``.
        A keyboard interrupt stops the run between chunks and returns the finished rows
        (``interrupted=True``), so a long run never loses its finished work.
        """
        u = np.ascontiguousarray(u, dtype=float)
        n = u.shape[0]
        y = np.zeros((n, len(self.output_columns)))
        x = np.zeros(self.n_states)
        kp = self.kp._replace(chord=float(chord))
        cls = type(self)
        reason = ""
        if engine == "auto":
            engine, reason = self._auto_engine(kp, x, u, y)
        if engine == "numba":
            init, loop = cls.init, cls.run_loop
        elif engine in ("python", "interpreted"):
            if engine == "python":  # the readable step; the numerical helpers it calls are compiled
                init = getattr(cls.init, "py_func", cls.init)
                step = getattr(cls.step, "py_func", cls.step)
            else:
                init, step = interpreted(cls.init), interpreted(cls.step)
            loop = plain_run_loop(step)
        else:
            raise ValueError(f"engine must be 'numba', 'python' or 'auto', got {engine!r}")
        ran = "numba" if engine == "numba" else "python"
        switch = reason == "loading"  # interpreted while that is quicker than loading the compiled loop
        chunk = self.CHUNK if engine == "numba" else 1000
        started = time.perf_counter()
        init(kp, x, u[0], y[0])
        done = 1
        try:
            while done < n:
                stop = min(n, done + chunk)
                loop(kp, x, u[done:stop], y[done:stop])
                done = stop
                if progress is not None:
                    progress(stop, n)
                if switch and done < n:
                    projected = (time.perf_counter() - started) * n / done  # the whole run interpreted
                    if _INTERPRETED_INSTEAD_OF_LOADING[0] + projected > AUTO_LOAD_SECONDS:
                        loop, chunk, ran, switch, reason = cls.run_loop, self.CHUNK, "python+numba", False, ""
        except KeyboardInterrupt:
            return ModelRun(y=y[:done], columns=self.output_columns, interrupted=True, engine=ran, reason=reason)
        finally:
            if switch:  # interpreted to the end instead of loading the compiled loop
                _INTERPRETED_INSTEAD_OF_LOADING[0] += time.perf_counter() - started
        return ModelRun(y=y, columns=self.output_columns, engine=ran, reason=reason)

    def _auto_engine(self, kp, x, u, y) -> tuple[str, str]:
        """``(engine, reason)`` for ``engine="auto"`` (see :meth:`run`): ``("numba", "")``, or ``("interpreted",
        "building")`` for a short run whose compiled loop is not built, or ``("interpreted", "loading")`` for one
        whose compiled loop is built but not loaded in this process."""
        cls = type(self)
        if u.shape[0] > AUTO_INTERPRETED_STEPS:
            return "numba", ""
        args = ((kp, x, u[0], y[0]), (kp, x, u[1:], y[1:]))
        if is_loaded(cls.init, args[0]) and is_loaded(cls.run_loop, args[1]):
            return "numba", ""
        ready = is_compiled(cls.init, args[0]) and is_compiled(cls.run_loop, args[1])
        if not ready:
            return "interpreted", "building"
        if _INTERPRETED_INSTEAD_OF_LOADING[0] >= AUTO_LOAD_SECONDS:  # this process has interpreted enough
            return "numba", ""
        return "interpreted", "loading"

    @classmethod
    def info(cls) -> dict:
        """Registry entry: name, title, family, kind, provenance and references."""
        return {
            "name": cls.name,
            "title": cls.title,
            "family": cls.family,
            "kind": cls.kind,
            "provenance": cls.provenance,
            "fitted_on": list(cls.fitted_on),
            "references": list(cls.references),
        }


def _read_only(kp):
    """``kp`` with its arrays as read-only views (the data shared, no copy).

    numba types a read-only array apart from a writeable one, so a helper called with a table of the polar (read-only,
    :class:`dynstall.polar.Polar`) and with an array computed by ``pack`` was compiled twice (``interp``, ``interp2``,
    ``table_at`` in the first run of Leishman-Beddoes, Leishman-Crouse, IAG, Larsen; ``at`` in HGM's).  Read-only,
    every array of the kernel tuple has one type, and a step cannot write into its parameters.
    """

    def ro(v):
        if isinstance(v, np.ndarray) and v.flags.writeable:
            v = v.view()
            v.setflags(write=False)
        return v

    return type(kp)(*(ro(v) for v in kp))
