"""Rotor case files (TOML): geometry, airfoil tables per station, operating condition, inflow, trim, model, solver.

Tables and keys (lengths in metres, angles in degrees; paths relative to the case file, else a data file shipped
with dynstall, e.g. ``"sc1095_genhel.c81"``)::

    [rotor]
    name = "UH-60A-like"
    blades = 4
    radius_m = 8.178
    omega_rad_s = 27.0
    hinge_offset_m = 0.38            # flap hinge offset (or hinge_offset_r = e/R)
    flap_inertia_kg_m2 = 2050.8      # I_beta about the hinge
    flap_moment_kg_m = 385.66        # S_beta about the hinge
    flap_spring_n_m_rad = 0.0        # optional (equivalent hinge spring)
    precone_deg = 0.0                # optional (spring's undeflected angle)
    root_cutout = 0.19               # r/R where the aerodynamic blade starts
    stations = 50                    # radial stations (panel mid-points)
    station_spacing = "uniform"      # or "cosine"
    chord_m = 0.527                  # a number, or a [rotor.chord] table (r, m)
    tip_loss = "b-factor"            # "none", "b-factor" (tip_loss_factor) or "prandtl"
    tip_loss_factor = 0.97
    twist_deg_per_r = -8.0           # linear twist, or a [rotor.twist] table:
    [rotor.twist]
    r = [0.0, 0.5, 1.0]
    deg = [0.0, -4.0, -8.0]
    [rotor.torsion]                  # optional torsion degree of freedom (rigid pitch or first elastic mode)
    frequency_per_rev = 4.1
    inertia_kg_m2 = 2.0
    damping_ratio = 0.03
    root_ratio = 1.0                 # elastic twist at the root / at the tip (1: rigid pitch mode)

    [[airfoil]]                      # one or more radial zones [from_r, to_r)
    name = "SC1095"
    file = "sc1095_genhel.c81"       # C81 (a polar family over Mach), CSV, OpenFAST .dat or XFOIL
    max_mach = 0.85                  # optional, C81: highest Mach number of the family
    extrapolate_360 = false          # optional: extend a polar to +-180 deg (flat plate)
    from_r = 0.0
    to_r = 1.0

    [condition]
    advance_ratio = 0.236
    shaft_tilt_deg = -3.0            # positive aft
    density_kg_m3 = 0.718
    tip_mach = 0.665                 # or speed_of_sound_m_s
    climb_inflow = 0.0               # optional

    [inflow]
    model = "drees"                  # uniform, constant, pitt-peters, coleman, drees, payne, white-blake,
    kappa = 1.0                      #   pitt-peters-linear, howlett, rigid-wake, peters-he
    value = 0.0                      # constant model: lambda
    relaxation = 0.5
    wake_turns = 3.0                 # rigid-wake: wake length [revolutions]
    wake_step_deg = 10.0             #   azimuth grid and segment length (divides 360/blades)
    wake_trailers = 0                #   radial bins trailing filaments (0: every panel edge)
    wake_core_radius_chords = 0.5    #   vortex core radius [chords]
    harmonics = 4                    # peters-he: highest harmonic and radial power (4: 15 states)
    dynamic_harmonics = 0            #   blade-passage harmonics of the periodic dynamic solution (0: steady)

    [trim]
    mode = "thrust"                  # thrust, fixed-collective, prescribed
    ct_sigma = 0.13                  # thrust mode
    collective_deg = 10.0            # theta75: the value (fixed-collective, prescribed) or the first guess
    cyclic_cos_deg = 0.0             # theta1c: the value (prescribed) or the first guess
    cyclic_sin_deg = -6.0            # theta1s
    beta1c_deg = 0.0                 # flapping targets relative to the shaft
    beta1s_deg = 0.0
    pitch_harmonics_deg = [[2, -0.5, 0.0]]  # optional prescribed pitch [n >= 2, cos, sin] (not trimmed)
    method = "quasi-static"          # or "dynamic": Newton-Broyden on the periodic solution with the model
    # tolerance_ct_sigma, tolerance_flap_deg, max_iterations, max_delta_iterations, max_step_deg

    [model]
    name = "beddoes-leishman"        # registry name, or "static" (the tables alone)
    [model.parameters]               # optional overrides, checked against the model's names

    [solver]
    azimuth_step_deg = 1.0
    trim_azimuth_step_deg = 5.0      # quasi-static trim
    max_revolutions = 30
    # min_revolutions, flap_tolerance_rad, thrust_tolerance, kinematics, ds_alpha_limit_deg,
    # ds_min_speed_ratio, pitch_rate, allow_large_step, engine

Unknown tables or keys and wrong types are errors that name them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import CaseFileError, DynstallError, closest
from .geometry import Blade, Controls, FlightCondition, Rotor, Torsion
from .inflow import WAKE_MODELS, Inflow
from .solver import RotorSolver, SolverSettings
from .trim import TrimTarget, trim
from .wake import WakeSettings

NUM = (int, float)
SCHEMA = {
    "rotor": {
        "name": str,
        "blades": int,
        "radius_m": NUM,
        "omega_rad_s": NUM,
        "hinge_offset_m": NUM,
        "hinge_offset_r": NUM,
        "flap_inertia_kg_m2": NUM,
        "flap_moment_kg_m": NUM,
        "flap_spring_n_m_rad": NUM,
        "precone_deg": NUM,
        "root_cutout": NUM,
        "stations": int,
        "station_spacing": str,
        "chord_m": (int, float, dict),
        "chord": dict,
        "tip_loss": str,
        "tip_loss_factor": NUM,
        "twist_deg_per_r": NUM,
        "twist": dict,
        "torsion": dict,
    },
    "airfoil": {"name": str, "file": str, "max_mach": NUM, "extrapolate_360": bool, "from_r": NUM, "to_r": NUM},
    "condition": {
        "advance_ratio": NUM,
        "shaft_tilt_deg": NUM,
        "density_kg_m3": NUM,
        "tip_mach": NUM,
        "speed_of_sound_m_s": NUM,
        "climb_inflow": NUM,
    },
    "inflow": {
        "model": str,
        "kappa": NUM,
        "value": NUM,
        "relaxation": NUM,
        "wake_turns": NUM,
        "wake_step_deg": NUM,
        "wake_trailers": int,
        "wake_core_radius_chords": NUM,
        "harmonics": int,
        "dynamic_harmonics": int,
    },
    "trim": {
        "mode": str,
        "ct_sigma": NUM,
        "collective_deg": NUM,
        "cyclic_cos_deg": NUM,
        "cyclic_sin_deg": NUM,
        "beta1c_deg": NUM,
        "beta1s_deg": NUM,
        "tolerance_ct_sigma": NUM,
        "tolerance_flap_deg": NUM,
        "max_iterations": int,
        "max_delta_iterations": int,
        "max_step_deg": NUM,
        "pitch_harmonics_deg": list,
        "method": str,
    },
    "model": {"name": str, "parameters": dict},
    "solver": {
        "azimuth_step_deg": NUM,
        "trim_azimuth_step_deg": NUM,
        "max_revolutions": int,
        "min_revolutions": int,
        "flap_tolerance_rad": NUM,
        "thrust_tolerance": NUM,
        "kinematics": str,
        "ds_alpha_limit_deg": NUM,
        "ds_min_speed_ratio": NUM,
        "pitch_rate": str,
        "allow_large_step": bool,
        "engine": str,
        "section_loops": str,
    },
}
TABLE_KEYS = {"twist": {"r": list, "deg": list}, "chord": {"r": list, "m": list}}
TORSION_KEYS = {"frequency_per_rev": NUM, "inertia_kg_m2": NUM, "damping_ratio": NUM, "root_ratio": NUM}


def _type_name(t) -> str:
    if t is NUM:
        return "a number"
    names = {str: "a string", int: "an integer", bool: "true or false", float: "a number", dict: "a table"}
    if isinstance(t, tuple):
        return " or ".join(sorted({names.get(x, x.__name__) for x in t}))
    return names.get(t, t.__name__)


def _check(label, section, table, schema):
    if not isinstance(table, dict):
        raise CaseFileError(f"{label}: [{section}] must be a table, got {type(table).__name__}")
    for key, value in table.items():
        if key not in schema:
            raise CaseFileError(
                f"{label}: unknown key '{key}' in [{section}]{closest(key, list(schema))}; valid keys: "
                f"{', '.join(schema)}"
            )
        want = schema[key]
        wants = want if isinstance(want, tuple) else (want,)
        ok = isinstance(value, wants) and not (isinstance(value, bool) and bool not in wants)
        if not ok:
            raise CaseFileError(f"{label}: [{section}] {key} must be {_type_name(want)}, got {value!r}")


def _resolve(label, base: Path, name: str) -> Path:
    from ..cases import SHIPPED_PREFIX, data_path, shipped_data

    if name.startswith(SHIPPED_PREFIX):
        return data_path(name, base)
    cand = data_path(name, base)
    if cand.is_file():
        return cand

    try:
        return shipped_data(name)
    except CaseFileError:
        raise CaseFileError(
            f"{label}: airfoil file not found (looked for '{cand}' and for a shipped data file '{name}')"
        ) from None


def _table(label, name, tab, ycol) -> tuple[np.ndarray, np.ndarray]:
    _check(label, f"rotor.{name}", tab, TABLE_KEYS[name])
    if "r" not in tab or ycol not in tab:
        raise CaseFileError(f"{label}: [rotor.{name}] needs 'r' and '{ycol}' lists")
    r = np.asarray(tab["r"], dtype=float)
    y = np.asarray(tab[ycol], dtype=float)
    if r.shape != y.shape or r.size < 2 or np.any(np.diff(r) <= 0):
        raise CaseFileError(
            f"{label}: [rotor.{name}] r must be strictly increasing with at least 2 values and as many {ycol} values "
            f"(got {r.size} r, {y.size} {ycol})"
        )
    return r, y


@dataclass
class RotorCase:
    """A parsed rotor case: the objects to build solvers from, and :meth:`run`."""

    rotor: Rotor
    condition: FlightCondition
    inflow: Inflow
    target: TrimTarget
    initial: Controls
    model: str
    parameters: dict = field(default_factory=dict)
    settings: SolverSettings = field(default_factory=SolverSettings)
    trim_step_deg: float = 5.0
    path: Path | None = None
    raw: dict = field(default_factory=dict)

    def solvers(self, model: str | None = None):
        """``(quasi-static trim solver, final solver)`` for ``model`` (default: the case's).

        When the model's step limit (in semichords of travel) is exceeded at the case's azimuth step, the final
        solver uses the largest step that divides 360 deg and meets it, with a :class:`DynstallWarning` saying so.
        """
        import warnings

        from ..errors import DynstallWarning, SimulationError

        name = model or self.model
        params = self.parameters if name == self.model else {}
        qs_settings = SolverSettings(
            **{**self.settings.__dict__, "azimuth_step_deg": self.trim_step_deg, "allow_large_step": True}
        )
        qs = RotorSolver(self.rotor, self.condition, self.inflow, model=None, settings=qs_settings)
        mdl = None if name == "static" else name
        settings = self.settings
        for _ in range(12):
            try:
                final = RotorSolver(self.rotor, self.condition, self.inflow, mdl, params, settings)
                break
            except SimulationError as exc:
                if "azimuth step too large" not in str(exc) or settings.allow_large_step:
                    raise
                n = round(360.0 / settings.azimuth_step_deg)
                smaller = next(k for k in range(n + 1, 7201) if 360.0 % (360.0 / k) < 1e-9 and 7200 % k == 0)
                settings = SolverSettings(**{**settings.__dict__, "azimuth_step_deg": 360.0 / smaller})
        else:  # pragma: no cover - a limit that no step meets
            raise SimulationError(f"no azimuth step meets the step limit of {name}")
        if settings is not self.settings:
            warnings.warn(
                f"{name}: azimuth step reduced from {self.settings.azimuth_step_deg:g} to "
                f"{settings.azimuth_step_deg:g} deg to meet the model's step limit",
                DynstallWarning,
                stacklevel=2,
            )
        return qs, final

    def run(self, model: str | None = None, progress=None):
        """Trim (quasi-static, then with the model) and return the :class:`~dynstall.rotor.results.RotorResult`."""
        qs, final = self.solvers(model)
        res = trim(qs, self.target, self.initial, final_solver=final, progress=progress)
        res.metadata["case"] = str(self.path) if self.path else ""
        return res


def load_rotor_case(path: str | Path | None = None, text: str | None = None, base: Path | None = None) -> RotorCase:
    """Parse a rotor case file (or TOML ``text`` with paths relative to ``base``)."""
    from ..cases import read_toml_tables

    data, base, label = read_toml_tables(path, text, base, SCHEMA, kind="rotor case")
    for section in ("rotor", "airfoil", "condition", "trim"):
        if section not in data:
            hint = " ([[airfoil]])" if section == "airfoil" else ""
            raise CaseFileError(f"{label}: missing [{section}] table{hint}")
    for section, schema in SCHEMA.items():
        if section == "airfoil" or section not in data:
            continue
        _check(label, section, data[section], schema)
    airfoils = data["airfoil"]
    if isinstance(airfoils, dict):
        airfoils = [airfoils]
    for k, af in enumerate(airfoils):
        _check(label, f"airfoil {k + 1}", af, SCHEMA["airfoil"])
    try:
        return _build(label, base, data, airfoils, path)
    except CaseFileError:
        raise
    except DynstallError as exc:
        raise CaseFileError(f"{label}: {exc}") from None


def _need(label, table, section, key):
    if key not in table:
        raise CaseFileError(f"{label}: [{section}] needs '{key}'")
    return table[key]


def _build(label, base, data, airfoils, path) -> RotorCase:
    from ..io import read_polar
    from ..polar import PolarFamily
    from ..registry import get_model

    rt = data["rotor"]
    radius = float(_need(label, rt, "rotor", "radius_m"))
    root = float(rt.get("root_cutout", 0.0))
    n = int(rt.get("stations", 40))
    x, dx = Blade.stations(n, root, 1.0, rt.get("station_spacing", "uniform"))
    if "twist" in rt and "twist_deg_per_r" in rt:
        raise CaseFileError(f"{label}: give either [rotor.twist] or twist_deg_per_r, not both")
    if "twist" in rt:
        tr, tv = _table(label, "twist", rt["twist"], "deg")
        twist = np.interp(x, tr, tv)
    else:
        twist = float(rt.get("twist_deg_per_r", 0.0)) * x
    chord_spec = rt.get("chord", rt.get("chord_m"))
    if chord_spec is None:
        raise CaseFileError(f"{label}: [rotor] needs chord_m (a number) or a [rotor.chord] table")
    if isinstance(chord_spec, dict):
        cr, cv = _table(label, "chord", chord_spec, "m")
        chord = np.interp(x, cr, cv)
    else:
        chord = float(chord_spec)
    if "hinge_offset_m" in rt and "hinge_offset_r" in rt:
        raise CaseFileError(f"{label}: give either hinge_offset_m or hinge_offset_r, not both")
    e = float(rt.get("hinge_offset_r", float(rt.get("hinge_offset_m", 0.0)) / radius))
    # airfoil zones
    fams, names = [], []
    st_af = np.full(n, -1, dtype=np.int64)
    for k, af in enumerate(airfoils):
        f = _resolve(label, base, _need(label, af, f"airfoil {k + 1}", "file"))
        opts = {"max_mach": float(af["max_mach"])} if "max_mach" in af else {}
        pol = read_polar(f, **opts)
        if af.get("extrapolate_360"):
            pol = (
                PolarFamily([p.extrapolate_360() for p in pol.polars], machs=pol.machs, name=pol.name)
                if isinstance(pol, PolarFamily)
                else pol.extrapolate_360()
            )
        fams.append(pol)
        names.append(af.get("name", f.stem))
        lo, hi = float(af.get("from_r", 0.0)), float(af.get("to_r", 1.0))
        sel = (x >= lo) & ((x < hi) | (hi >= 1.0))
        st_af[sel & (st_af < 0)] = k
    if np.any(st_af < 0):
        missing = x[st_af < 0]
        raise CaseFileError(
            f"{label}: no [[airfoil]] zone covers the stations at r/R = {', '.join(f'{v:.3f}' for v in missing[:5])}"
        )
    torsion = None
    if "torsion" in rt:
        _check(label, "rotor.torsion", rt["torsion"], TORSION_KEYS)
        tt = rt["torsion"]
        torsion = Torsion(
            float(_need(label, tt, "rotor.torsion", "frequency_per_rev")),
            float(_need(label, tt, "rotor.torsion", "inertia_kg_m2")),
            float(tt.get("damping_ratio", 0.0)),
            float(tt.get("root_ratio", 1.0)),
        )
    blade = Blade(
        r=x,
        dr=dx,
        chord_m=chord,
        twist_deg=twist,
        airfoil=st_af,
        airfoils=fams,
        airfoil_names=names,
        hinge_offset=e,
        flap_inertia_kg_m2=float(_need(label, rt, "rotor", "flap_inertia_kg_m2")),
        flap_moment_kg_m=float(rt.get("flap_moment_kg_m", 0.0)),
        flap_spring_n_m_rad=float(rt.get("flap_spring_n_m_rad", 0.0)),
        precone_deg=float(rt.get("precone_deg", 0.0)),
        torsion=torsion,
    )
    rotor = Rotor(
        blade,
        int(_need(label, rt, "rotor", "blades")),
        radius,
        float(_need(label, rt, "rotor", "omega_rad_s")),
        tip_loss=rt.get("tip_loss", "none"),
        tip_loss_factor=float(rt.get("tip_loss_factor", 0.97)),
        name=rt.get("name", "rotor"),
    )
    cd = data["condition"]
    if "tip_mach" in cd and "speed_of_sound_m_s" in cd:
        raise CaseFileError(f"{label}: give either tip_mach or speed_of_sound_m_s in [condition], not both")
    a = rotor.tip_speed / float(cd["tip_mach"]) if "tip_mach" in cd else float(cd.get("speed_of_sound_m_s", 340.3))
    cond = FlightCondition(
        advance_ratio=float(_need(label, cd, "condition", "advance_ratio")),
        shaft_tilt_deg=float(cd.get("shaft_tilt_deg", 0.0)),
        density_kg_m3=float(cd.get("density_kg_m3", 1.225)),
        speed_of_sound_m_s=a,
        climb_inflow=float(cd.get("climb_inflow", 0.0)),
    )
    inf = data.get("inflow", {})
    wake_keys = {k: inf[k] for k in SCHEMA["inflow"] if k.startswith("wake_") and k in inf}
    model = inf.get("model", "drees")
    wake = None
    if wake_keys and model not in WAKE_MODELS:
        raise CaseFileError(
            f"{label}: [inflow] {', '.join(wake_keys)} apply to the wake models ({', '.join(WAKE_MODELS)}), "
            f"not to '{model}'"
        )
    if model in WAKE_MODELS:
        wake = WakeSettings(
            turns=float(inf.get("wake_turns", 3.0)),
            step_deg=float(inf.get("wake_step_deg", 10.0)),
            trailers=int(inf.get("wake_trailers", 0)),
            core_radius_chords=float(inf.get("wake_core_radius_chords", 0.5)),
        )
    inflow = Inflow(
        model=model,
        kappa=float(inf.get("kappa", 1.0)),
        value=float(inf.get("value", 0.0)),
        relaxation=float(inf.get("relaxation", 0.5)),
        wake=wake,
        harmonics=inf.get("harmonics"),
        dynamic_harmonics=inf.get("dynamic_harmonics"),
    )
    tr = data["trim"]
    tkw = {k: tr[k] for k in TrimTarget.__dataclass_fields__ if k in tr}
    target = TrimTarget(**tkw)
    harm = tr.get("pitch_harmonics_deg", [])
    if not all(isinstance(h, list) and len(h) == 3 and all(isinstance(v, NUM) for v in h) for h in harm):
        raise CaseFileError(f"{label}: [trim] pitch_harmonics_deg must be [[n, cos_deg, sin_deg], ...]; got {harm!r}")
    initial = Controls(
        float(tr.get("collective_deg", 8.0)),
        float(tr.get("cyclic_cos_deg", 0.0)),
        float(tr.get("cyclic_sin_deg", 0.0)),
        tuple(tuple(h) for h in harm),
    )
    if target.mode != "thrust" and "collective_deg" not in tr:
        raise CaseFileError(f"{label}: [trim] mode '{target.mode}' needs collective_deg")
    md = data.get("model", {})
    name = md.get("name", "static")
    params = dict(md.get("parameters", {}))
    if name not in ("static", "quasi-static"):
        cls = get_model(name)
        from ..models.base import check_names

        check_names(cls.Parameters, params)
        name = cls.name
    elif params:
        raise CaseFileError(f"{label}: [model.parameters] given for the static tables (no model parameters)")
    else:
        name = "static"
    sv = dict(data.get("solver", {}))
    trim_step = float(sv.pop("trim_azimuth_step_deg", 5.0))
    floats = ("_deg", "_rad", "tolerance")
    sv = {k: float(v) if isinstance(v, int) and k.endswith(floats) else v for k, v in sv.items()}
    settings = SolverSettings(**sv)
    if not math.isfinite(trim_step):
        raise CaseFileError(f"{label}: [solver] trim_azimuth_step_deg must be finite")
    return RotorCase(
        rotor=rotor,
        condition=cond,
        inflow=inflow,
        target=target,
        initial=initial,
        model=name,
        parameters=params,
        settings=settings,
        trim_step_deg=trim_step,
        path=Path(path) if path else None,
        raw=data,
    )
