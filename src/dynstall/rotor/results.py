"""Rotor results: disk maps, blade loads by azimuth, hub loads, and their CSV / netCDF / plot forms.

Disk maps are those of the reference blade (blade 0) over the last revolution, on the grid (azimuth, r/R).
``cnm2 = C_N M^2 = N/(rho/2 a^2 c)`` and ``cmm2 = C_M M^2 = M_1/4/(rho/2 a^2 c^2)`` (the flight-test definitions
of Biedron & Lee-Rausch); ``mean_removed`` variants subtract the azimuthal mean at each radius
(as in many published UH-60A moment plots).  Disk plots follow Nguyen & Johnson's convention: azimuth 0 over the tail at
the bottom, the advancing side (90 deg) on the right, the nose (180 deg) at the top.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

DEG = math.pi / 180.0

#: Map quantities written to ``maps.csv`` (degrees where the name says so).
MAP_COLUMNS = (
    "alpha_deg",
    "mach",
    "speed_m_s",
    "cn",
    "cc",
    "cl",
    "cd",
    "cm",
    "cnm2",
    "ccm2",
    "cmm2",
    "f",
    "theta_deg",
    "inflow",
    "u_t",
    "u_p",
    "ds_active",
    "reverse",
)


def first_harmonics(beta: np.ndarray, psi: np.ndarray) -> np.ndarray:
    """``[n_blades, 3]``: mean, cosine and sine coefficients of ``beta`` (``[n_psi, n_blades]``) sampled at the
    azimuths ``psi`` over one revolution."""
    c = np.cos(psi)
    s = np.sin(psi)
    return np.stack([beta.mean(axis=0), 2.0 * (beta * c).mean(axis=0), 2.0 * (beta * s).mean(axis=0)], axis=1)


@dataclass
class RotorResult:
    """One periodic rotor solution.

    Attributes
    ----------
    psi_deg : ndarray
        Azimuths of the reference blade over one revolution, 0 <= psi < 360 [deg].
    r : ndarray
        Station radii ``r/R``.
    maps : dict
        Disk maps ``[n_psi, n_stations]`` of the reference blade (see :data:`MAP_COLUMNS`, plus ``ds_<name>`` for the
        model's own outputs and diagnostics).
    blade : dict
        Per-azimuth quantities of the reference blade: ``beta_deg``, ``theta_el_deg``, ``flap_moment_n_m`` (aerodynamic
        moment about the hinge), ``pitch_moment_n_m`` (quarter-chord moment summed over the span), ``thrust_n``.
    hub : dict
        Per-azimuth hub loads (all blades): ``thrust_n``, ``torque_n_m``, ``h_force_n`` (aft), ``y_force_n``
        (toward the advancing side), ``power_w``.
    coefficients : dict
        Revolution means: ``ct``, ``ct_sigma``, ``cq``, ``cp``, ``ch``, ``cy``, ``cs`` and ``cc`` (thrust moments,
        see :mod:`dynstall.rotor.inflow`), ``cp_induced``, ``cp_profile``; and ``thrust_n``, ``torque_n_m``,
        ``power_w``.
    flapping : dict
        ``beta0_deg``, ``beta1c_deg``, ``beta1s_deg`` of every blade (arrays).
    controls : Controls
    inflow : InflowState
    history : list of dict
        Per-revolution convergence information (see :class:`~dynstall.rotor.solver.RotorSolver`).
    converged : bool
    metadata : dict
    trim : dict
        Filled by :func:`dynstall.rotor.trim.trim` (iterations, residuals, status).
    """

    psi_deg: np.ndarray
    r: np.ndarray
    maps: dict
    blade: dict
    hub: dict
    coefficients: dict
    flapping: dict
    controls: object
    inflow: object
    history: list
    converged: bool
    metadata: dict = field(default_factory=dict)
    trim: dict = field(default_factory=dict)

    # ---------------------------------------------------------------------------------------------- build
    @classmethod
    def from_record(cls, solver, controls, rec, psi, history, converged, inflow=None) -> RotorResult:
        """A result from the solver's record of the last revolution; ``inflow`` is the final inflow state (the
        solver hands it over: the result reads no private solver state)."""
        from .. import _version

        ns, nb = solver.ns, solver.nb
        rotor, cond = solver.rotor, solver.condition
        psi_deg = np.mod(psi / DEG, 360.0)
        order = np.argsort(psi_deg)
        psi_deg = psi_deg[order]

        def blade0(name):
            return rec[name][order, :ns]

        a2 = cond.speed_of_sound_m_s**2
        maps = {
            "alpha_deg": blade0("alpha") / DEG,
            "mach": blade0("mach"),
            "speed_m_s": blade0("speed"),
            "cn": blade0("cn"),
            "cc": blade0("cc"),
            "cl": blade0("cl"),
            "cd": blade0("cd"),
            "cm": blade0("cm"),
            "f": blade0("f"),
            "theta_deg": blade0("theta") / DEG,
            "inflow": blade0("inflow"),
            "u_t": blade0("u_t"),
            "u_p": blade0("u_p"),
            "ds_active": blade0("ds_active"),
            "reverse": blade0("reverse"),
        }
        m2 = blade0("speed") ** 2 / a2
        maps["cnm2"] = maps["cn"] * m2
        maps["ccm2"] = maps["cc"] * m2
        maps["cmm2"] = maps["cm"] * m2
        if "model_outputs" in rec and solver.bank is not None:
            cols = solver.bank.models[0].output_columns
            for j, name in enumerate(cols[6:], start=6):
                v = rec["model_outputs"][order, :ns, j]
                maps[f"ds_{name}"] = np.where(maps["ds_active"], v, np.nan)
        hub_rows = rec["hub"][order]
        omega = rotor.omega_rad_s
        hub = {
            "thrust_n": hub_rows[:, 0],
            "torque_n_m": hub_rows[:, 1],
            "h_force_n": hub_rows[:, 2],
            "y_force_n": hub_rows[:, 3],
            "power_w": hub_rows[:, 1] * omega,
        }
        blade = {
            "beta_deg": rec["beta"][order, 0] / DEG,
            "theta_el_deg": rec["theta_el"][order, 0] / DEG,
            "flap_moment_n_m": rec["m_beta"][order, 0],
            "pitch_moment_n_m": rec["m_theta"][order, 0],
            "thrust_n": rec["blade_thrust"][order, 0],
        }
        omr = rotor.tip_speed
        f_norm = cond.density_kg_m3 * rotor.disk_area * omr * omr
        mean = rec["hub"].mean(axis=0)
        sigma = rotor.solidity
        coeffs = {
            "ct": mean[0] / f_norm,
            "cq": mean[1] / (f_norm * rotor.radius_m),
            "ch": mean[2] / f_norm,
            "cy": mean[3] / f_norm,
            "cs": mean[4] / f_norm,
            "cc": mean[5] / f_norm,
            "cp_induced": mean[6] / (f_norm * omr),
            "cp_profile": mean[7] / (f_norm * omr),
            "thrust_n": mean[0],
            "torque_n_m": mean[1],
            "power_w": mean[1] * omega,
            "sigma": sigma,
        }
        coeffs["cp"] = coeffs["cq"]
        coeffs["ct_sigma"] = coeffs["ct"] / sigma
        coeffs["cq_sigma"] = coeffs["cq"] / sigma
        harm = first_harmonics(rec["beta"], psi[:, None] + solver.blade_offset[None, :])
        flapping = {
            "beta0_deg": harm[:, 0] / DEG,
            "beta1c_deg": harm[:, 1] / DEG,
            "beta1s_deg": harm[:, 2] / DEG,
        }
        meta = {
            "rotor": rotor.name,
            "model": solver.model_name,
            "model_parameters": solver.parameters,
            "inflow_model": solver.inflow.model,
            "advance_ratio": cond.advance_ratio,
            "shaft_tilt_deg": cond.shaft_tilt_deg,
            "density_kg_m3": cond.density_kg_m3,
            "speed_of_sound_m_s": cond.speed_of_sound_m_s,
            "tip_mach": omr / cond.speed_of_sound_m_s,
            "lock_number": rotor.lock_number(cond.density_kg_m3),
            "nu_beta": math.sqrt(rotor.nu_beta_squared),
            "n_blades": nb,
            "n_stations": ns,
            "azimuth_step_deg": solver.settings.azimuth_step_deg,
            "kinematics": solver.settings.kinematics,
            "aerodynamics": solver.settings.aerodynamics,
            "revolutions": len(history),
            "version": _version.__version__,
        }
        return cls(
            psi_deg=psi_deg,
            r=rotor.blade.r.copy(),
            maps=maps,
            blade=blade,
            hub=hub,
            coefficients=coeffs,
            flapping=flapping,
            controls=controls,
            inflow=inflow,
            history=list(history),
            converged=bool(converged),
            metadata=meta,
        )

    # ---------------------------------------------------------------------------------------------- access
    def map(self, name: str, mean_removed: bool = False) -> np.ndarray:
        """A disk map ``[n_psi, n_stations]``; ``mean_removed`` subtracts the azimuthal mean at each radius."""
        if name not in self.maps:
            from ..errors import unknown_name_message

            raise KeyError(unknown_name_message("map", name, list(self.maps)))
        v = np.asarray(self.maps[name], dtype=float)
        if mean_removed:
            v = v - np.nanmean(v, axis=0, keepdims=True)
        return v

    def at_radius(self, name: str, r: float, mean_removed: bool = False) -> np.ndarray:
        """A map interpolated linearly in radius at ``r/R`` (one value per azimuth)."""
        v = self.map(name, mean_removed)
        return np.array([np.interp(r, self.r, row) for row in v])

    def moment_stall_pulse(self, psi_range=(180.0, 360.0), r_min: float = 0.7, harmonics: int = 2):
        """The strongest nose-down pulse of ``C_M M^2``: ``(value, psi_deg, r)``.

        At each radius the harmonics up to ``harmonics``/rev are removed (what trim, flapping and the 1/rev Mach
        variation produce), leaving the sharp moment excursions of stall; the minimum over ``psi_range`` and
        ``r >= r_min`` is returned (negative = nose down).  A measure of moment-stall events on the disk maps.
        """
        sel = ((self.psi_deg >= psi_range[0]) & (self.psi_deg <= psi_range[1]))[:, None] & (self.r >= r_min)[None, :]
        v = np.where(sel, self._high_harmonic_cmm2(harmonics), np.inf)
        i, j = np.unravel_index(np.argmin(v), v.shape)
        return float(v[i, j]), float(self.psi_deg[i]), float(self.r[j])

    def _high_harmonic_cmm2(self, harmonics: int = 2) -> np.ndarray:
        """``C_M M^2`` less its harmonics up to ``harmonics``/rev at each radius (see :meth:`moment_stall_pulse`)."""
        cm = self.map("cmm2")
        ps = np.radians(self.psi_deg)[:, None]
        low = np.broadcast_to(cm.mean(axis=0, keepdims=True), cm.shape).copy()
        for k in range(1, harmonics + 1):
            low += 2 * np.mean(cm * np.cos(k * ps), axis=0) * np.cos(k * ps)
            low += 2 * np.mean(cm * np.sin(k * ps), axis=0) * np.sin(k * ps)
        return cm - low

    def stall_events(
        self,
        psi_range=(270.0, 400.0),
        r_min: float = 0.7,
        threshold: float = -0.004,
        harmonics: int = 2,
        min_separation_deg: float = 20.0,
    ) -> list[dict]:
        """Moment-stall events: nose-down pulses of the >``harmonics``/rev part of ``C_M M^2``, deepest first.

        An event is a local minimum in azimuth of that part at some radius ``r >= r_min``, deeper than
        ``threshold``, inside ``psi_range`` (degrees, may pass 360: 270-400 is the fourth quadrant and the first 40
        degrees of the next revolution, where Nguyen & Johnson 1998 see the stall cycle continue).  Minima closer
        than ``min_separation_deg`` in azimuth count once (the deepest, over all radii).  Each event:
        ``{"psi_deg", "r", "depth"}`` (``psi_deg`` as in ``psi_range``, i.e. possibly above 360).
        """
        v = self._high_harmonic_cmm2(harmonics)
        psi = self.psi_deg
        n = psi.size
        cand = []
        for j in np.flatnonzero(self.r >= r_min):
            col = v[:, j]
            for i in range(n):
                c = col[i]
                if c < threshold and c <= col[i - 1] and c <= col[(i + 1) % n]:
                    p = psi[i] + (360.0 if psi[i] < psi_range[0] else 0.0)
                    if psi_range[0] <= p <= psi_range[1]:
                        cand.append((float(c), float(p), float(self.r[j])))
        events = []
        for c, p, r in sorted(cand):  # deepest first; merge neighbours in azimuth
            if all(abs(p - e["psi_deg"]) >= min_separation_deg for e in events):
                events.append({"psi_deg": p, "r": r, "depth": c})
        return events

    def summary(self) -> dict:
        """Scalars: coefficients, flapping of blade 0, controls, inflow, convergence, metadata (JSON-ready).

        ``converged`` is true when the solution is periodic (``periodic``) and the trim met its targets (its
        ``status`` is ``converged`` or ``prescribed``); ``trim["missed"]`` names the targets it missed.
        """
        c = self.controls
        trim_ok = self.trim.get("converged", self.trim.get("status") in (None, "converged", "prescribed"))
        return {
            "metadata": self.metadata,
            "converged": bool(self.converged and trim_ok),
            "periodic": self.converged,
            "controls_deg": {
                "theta75": c.theta75_deg,
                "theta1c": c.theta1c_deg,
                "theta1s": c.theta1s_deg,
                "harmonics": [list(h) for h in c.harmonics],
            },
            "coefficients": {k: float(v) for k, v in self.coefficients.items()},
            "flapping_deg": {k: float(v[0]) for k, v in self.flapping.items()},
            "inflow": {
                "lambda_0": self.inflow.lambda_0,
                "lambda_c": self.inflow.lambda_c,
                "lambda_s": self.inflow.lambda_s,
            },
            "trim": _jsonable(self.trim),
            "last_revolution": _jsonable(self.history[-1]) if self.history else {},
        }

    # ---------------------------------------------------------------------------------------------- files
    def to_csv(self, directory: str | Path) -> list[Path]:
        """Write ``maps.csv`` (long form: psi_deg, r_R and :data:`MAP_COLUMNS`), ``blade.csv`` (per azimuth: blade-0
        and hub loads), ``history.csv`` (per revolution) and ``summary.json``."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        cols = [c for c in MAP_COLUMNS if c in self.maps]
        pp, rr = np.meshgrid(self.psi_deg, self.r, indexing="ij")
        data = [pp.ravel(), rr.ravel()] + [np.asarray(self.maps[c], dtype=float).ravel() for c in cols]
        out = [write_columns(d / "maps.csv", ["psi_deg", "r_R", *cols], data)]
        names = [*self.blade, *[f"hub_{k}" for k in self.hub]]
        vals = [self.psi_deg, *self.blade.values(), *self.hub.values()]
        out.append(write_columns(d / "blade.csv", ["psi_deg", *names], vals))
        if self.history:
            keys = list(self.history[0])
            rows = np.array([[h[k] for k in keys] for h in self.history], dtype=float)
            out.append(write_columns(d / "history.csv", keys, list(rows.T)))
        p = d / "summary.json"
        p.write_text(json.dumps(self.summary(), indent=2) + "\n")
        out.append(p)
        return out

    def _dataset(self) -> tuple[dict, dict, dict]:
        """``(data, coords, attrs)`` of :meth:`to_xarray` and :meth:`to_netcdf`: the variables as
        ``name: (dimensions, float array)``, the coordinates ``psi_deg``, ``r_R`` and the global attributes."""
        data = {k: (("psi_deg", "r_R"), np.asarray(v, dtype=float)) for k, v in self.maps.items()}
        for k, v in self.blade.items():
            data[f"blade_{k}"] = (("psi_deg",), np.asarray(v, dtype=float))
        for k, v in self.hub.items():
            data[f"hub_{k}"] = (("psi_deg",), np.asarray(v, dtype=float))
        attrs = {f"coef_{k}": float(v) for k, v in self.coefficients.items()}
        attrs.update(
            {k: (v if isinstance(v, (int, float, str)) else json.dumps(_jsonable(v))) for k, v in self.metadata.items()}
        )
        attrs["converged"] = int(self.converged)
        c = self.controls
        attrs.update(theta75_deg=c.theta75_deg, theta1c_deg=c.theta1c_deg, theta1s_deg=c.theta1s_deg)
        coords = {"psi_deg": np.asarray(self.psi_deg, dtype=float), "r_R": np.asarray(self.r, dtype=float)}
        return data, coords, attrs

    def to_xarray(self):
        """An ``xarray.Dataset`` with dimensions ``psi_deg`` and ``r_R`` (needs the ``netcdf`` extra)."""
        try:
            import xarray as xr
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("to_xarray() needs xarray: pip install 'dynstall[netcdf]'") from exc
        data, coords, attrs = self._dataset()
        return xr.Dataset(data, coords=coords, attrs=attrs)

    def to_netcdf(self, path: str | Path) -> Path:
        """Write the :meth:`to_xarray` dataset as netCDF-4 with ``h5netcdf`` (the ``netcdf`` extra).

        Written by ``h5netcdf`` directly, as ``xarray.Dataset.to_netcdf(engine="h5netcdf")`` writes it (the same
        dimensions, coordinate variables, ``_FillValue`` NaN and attributes; ``xarray.open_dataset`` reads back
        the same dataset, tested), without importing xarray and pandas (a second or more of a short run).
        """
        try:
            import h5netcdf
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("to_netcdf() needs h5netcdf: pip install 'dynstall[netcdf]'") from exc
        p = Path(path)
        data, coords, attrs = self._dataset()
        with h5netcdf.File(p, "w") as f:
            f.dimensions = {k: v.size for k, v in coords.items()}
            for k, v in {**{k: ((k,), v) for k, v in coords.items()}, **data}.items():
                f.create_variable(k, v[0], data=v[1], fillvalue=np.nan)
            f.attrs.update(attrs)
        return p

    # ---------------------------------------------------------------------------------------------- plots
    def plot_disk(self, name: str = "cnm2", mean_removed: bool = False, path=None, ax=None, title=None, **kw):
        """Polar disk plot of a map: azimuth 0 at the bottom (tail), 90 deg on the right (advancing), CCW."""
        from ..plotting import _pyplot, mathtext_safe

        own = ax is None
        plt = _pyplot(saved_only=own and path is not None)
        v = self.map(name, mean_removed)
        if own:
            fig = plt.figure(figsize=(5.2, 4.6))
            ax = fig.add_subplot(projection="polar")
        ax.set_theta_zero_location("S")
        ax.set_theta_direction(1)
        psi = np.append(self.psi_deg, self.psi_deg[0] + 360.0) * DEG
        vv = np.vstack([v, v[:1]])
        mesh = ax.pcolormesh(
            psi, self.r, vv.T, shading="gouraud", cmap=kw.pop("cmap", "RdBu_r" if "cm" in name else "viridis"), **kw
        )
        ax.set_ylim(0.0, 1.0)
        ax.set_yticks([0.25, 0.5, 0.75, 1.0])
        ax.set_yticklabels([])
        ax.set_xticks(np.arange(0, 360, 90) * DEG)
        ax.set_xticklabels(["0", "90", "180", "270"])
        label = name + (" (mean removed)" if mean_removed else "")
        ax.figure.colorbar(mesh, ax=ax, shrink=0.8, pad=0.12, label=label)  # pad: keeps the 90 deg label clear
        ax.set_title(title or mathtext_safe(f"{self.metadata.get('model', '')}: {label}"), fontsize=9)
        if path is not None:
            ax.figure.savefig(path, dpi=120, bbox_inches="tight")
            if own:
                plt.close(ax.figure)
        return ax


#: Values smaller than this fraction of their column's largest magnitude are written as 0 (round-off of zeros).
ZERO_FRACTION = 1e-9


def write_columns(path: Path, header: list[str], columns: list) -> Path:
    """Write equal-length columns as CSV with 7 significant digits; round-off of zero is written as ``0``.

    A value is round-off when its magnitude is below :data:`ZERO_FRACTION` times the largest magnitude of its
    column (``9.695e-10`` in a column of loads of order 1 is written as ``0``).
    """
    cols = []
    for col in columns:
        a = np.asarray(col, dtype=float)
        finite = np.abs(a[np.isfinite(a)])
        scale = float(finite.max()) if finite.size else 0.0
        a = np.where(np.abs(a) <= ZERO_FRACTION * scale, 0.0, a) + 0.0  # + 0.0: no "-0"
        cols.append(a)
    with Path(path).open("w") as fh:
        fh.write(",".join(header) + "\n")
        for row in zip(*cols, strict=True):
            fh.write(",".join(f"{v:.7g}" for v in row) + "\n")
    return Path(path)


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, np.integer, np.bool_)):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
