"""Outputs of every registered model through every harness, saved to compare refactorings bit for bit.

    python tools/harness_outputs.py save FILE.npz [--models a,b] [--quick]
    python tools/harness_outputs.py rotor FILE.npz [--models a,b]
    python tools/harness_outputs.py sections FILE.npz [--models a,b]
    python tools/harness_outputs.py compare OLD.npz NEW.npz

``save`` runs every model of :mod:`dynstall.registry` on three motions (a harmonic pitch into stall, a pitch
ramp, a pitch with the speed and Mach number varying) through ``simulate`` (compiled and interpreted engines),
the batch kernels (:class:`dynstall.kernels.Sections`: harmonic motions generated in the kernel and input arrays)
and the :class:`dynstall.kernels.Stepper`; ``ateflap`` also with a flap schedule on a flap family; every model
that takes one also on a polar family over Mach (the SC1095 C81 tables).  ``rotor`` saves the maps of a short
rotor run per model (the rotor's section bank: its indexed-subset loops).  ``sections`` saves the coupled
sections of :mod:`dynstall.aeroelastic` per model: the staggered typical section (both engines) and the monolithic
one where the model has a right-hand side, the elastic section with a constant free stream and with an inflow
table (both engines).  ``compare`` checks every array of the
two files with ``np.array_equal(..., equal_nan=True)`` and prints the count.  A development tool: not shipped.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
import warnings

import numpy as np

DEG = math.pi / 180.0


def _motions():
    from dynstall import SinusoidalPitch
    from dynstall.motion import Kinematics, Ramp

    harmonic = SinusoidalPitch(
        mean_deg=12.0, amplitude_deg=10.0, reduced_frequency=0.1, mach=0.3, chord_m=0.61, cycles=2, steps_per_cycle=240
    )
    ramp = Ramp(alpha_start_deg=0.0, alpha_end_deg=30.0, reduced_rate=0.02, mach=0.3, chord_m=0.61, steps=400)
    t = np.linspace(0.0, 0.4, 401)
    speed = 80.0 + 30.0 * np.sin(2 * np.pi * 2.5 * t)
    alpha = np.radians(10.0 + 8.0 * np.sin(2 * np.pi * 5.0 * t))
    variable = Kinematics(
        t=t,
        alpha=alpha,
        alpha_dot=np.gradient(alpha, t),
        pitch_rate=np.gradient(alpha, t),
        speed=speed,
        mach=speed / 340.3,
        chord=0.61,
    )
    return {"harmonic": harmonic, "ramp": ramp, "variable": variable}


def _put(out: dict, key: str, arr) -> None:
    out[key] = np.array(arr, dtype=float, copy=True)


def _simulate(out, name, polar, motions, prefix, engines=("numba", "python")):
    from dynstall import simulate

    for mname, motion in motions.items():
        for engine in engines:
            res = simulate(name, polar, motion, engine=engine, allow_large_step=True)
            key = f"{name}|{prefix}|simulate-{engine}|{mname}"
            for c in ("cn", "cc", "cl", "cd", "cm", "f"):
                _put(out, f"{key}|{c}", getattr(res, c))
            for s, v in res.states.items():
                _put(out, f"{key}|state:{s}", v)


def _batch(out, name, polar, motions):
    from dynstall.kernels import Sections

    sec = Sections(name, polar, chord=[0.5, 0.61])
    cols = tuple(sec.output_columns)
    res = sec.run_motions(motions["harmonic"], outputs=cols, kernel="generic", allow_large_step=True)
    for c in cols:
        _put(out, f"{name}|batch-motions|{c}", res.columns[c])
    if name == "beddoes-leishman":  # the vectorised kernel as well
        res = sec.run_motions(motions["harmonic"], outputs=("cn", "cc", "cl", "cd", "cm"), kernel="simd")
        for c in ("cn", "cc", "cl", "cd", "cm"):
            _put(out, f"{name}|batch-simd|{c}", res.columns[c])
    for mname in ("ramp", "variable"):
        m = motions[mname]
        kin = m.sample() if hasattr(m, "sample") else m
        dt = float(kin.t[1] - kin.t[0])
        res = sec.run_arrays(
            kin.alpha, dt=dt, speed=kin.speed, mach=kin.mach, outputs=cols, allow_large_step=True, parallel=False
        )
        for c in cols:
            _put(out, f"{name}|batch-arrays-{mname}|{c}", res.columns[c])
    # the stepper over the harmonic motion's samples
    kin = motions["harmonic"].sample()
    st = sec.stepper(allow_large_step=True, parallel=False)
    st.start(kin.alpha[0], speed=kin.speed[0], mach=kin.mach[0])
    rows = [np.array(st.y, copy=True)]
    for k in range(1, kin.n):
        st.step(float(kin.t[k] - kin.t[k - 1]), kin.alpha[k], speed=kin.speed[k], mach=kin.mach[k])
        rows.append(np.array(st.y, copy=True))
    _put(out, f"{name}|stepper|y", np.stack(rows))
    _put(out, f"{name}|stepper|x", st.x)


def _flap(out, motions):
    from dynstall import simulate
    from dynstall.cases import shipped_data
    from dynstall.flap import FlappedMotion, SinusoidalFlap
    from dynstall.models.ateflap import theodorsen_flap_functions
    from dynstall.polar import FlapFamily, Polar

    p = Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))
    t = theodorsen_flap_functions(0.1)
    polars = []
    for b in (-10.0, 0.0, 10.0):
        shift = t["T10"] / np.pi * b * DEG
        cl = np.interp(p.alpha + shift, p.alpha, p.cl)
        cm = p.cm - 0.5 * (t["T4"] + t["T10"]) * b * DEG
        polars.append(Polar(p.alpha_deg, cl, p.cd, cm, name=f"naca0012 flap {b:g}"))
    fam = FlapFamily(polars, (-10.0, 0.0, 10.0), name="naca0012 flapped")
    m = FlappedMotion(motions["harmonic"], SinusoidalFlap(amplitude_deg=6.0, phase_deg=30.0))
    for engine in ("numba", "python"):
        res = simulate("ateflap", fam, m, engine=engine)
        for c in ("cn", "cc", "cl", "cd", "cm", "f"):
            _put(out, f"ateflap|flap|simulate-{engine}|{c}", getattr(res, c))
        for s, v in res.states.items():
            _put(out, f"ateflap|flap|simulate-{engine}|state:{s}", v)
    # the stepper with a flap schedule
    from dynstall.kernels import Sections

    kin = m.sample()
    st = Sections("ateflap", fam, chord=0.61).stepper(allow_large_step=True, parallel=False)
    st.start(kin.alpha[0], speed=kin.speed[0], mach=kin.mach[0], flap=kin.flap[0])
    rows = [np.array(st.y, copy=True)]
    for k in range(1, kin.n):
        st.step(float(kin.t[k] - kin.t[k - 1]), kin.alpha[k], speed=kin.speed[k], mach=kin.mach[k], flap=kin.flap[k])
        rows.append(np.array(st.y, copy=True))
    _put(out, "ateflap|flap|stepper|y", np.stack(rows))


def save(path: str, models: list[str] | None, quick: bool) -> None:
    from dynstall.cases import shipped_data
    from dynstall.io.c81 import read_c81_family
    from dynstall.polar import Polar
    from dynstall.registry import model_names

    warnings.simplefilter("ignore")
    polar = Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))
    family = read_c81_family(shipped_data("sc1095_genhel.c81"), max_mach=0.85)
    motions = _motions()
    out: dict[str, np.ndarray] = {}
    skipped = []
    for name in models or model_names():
        t0 = time.perf_counter()
        _simulate(out, name, polar, motions, "polar")
        if not quick:
            _batch(out, name, polar, motions)
            try:
                _simulate(out, name, family, {"variable": motions["variable"]}, "family", engines=("numba",))
            except Exception as exc:  # a model that takes no polar family
                skipped.append(f"{name} family: {type(exc).__name__}: {exc}")
        if name == "ateflap":
            _flap(out, motions)
        print(f"{name}: {time.perf_counter() - t0:.1f} s", flush=True)
    np.savez(path, **out)
    print(f"saved {len(out)} arrays to {path}")
    for s in skipped:
        print("skipped:", s)


def save_rotor(path: str, models: list[str]) -> None:
    """A short rotor run per model (6 stations, 2 blades, 4 deg azimuth step, one revolution): every map."""
    from dynstall.cases import shipped_data
    from dynstall.io import read_polar
    from dynstall.rotor import Blade, Controls, FlightCondition, Inflow, Rotor, RotorSolver, SolverSettings

    warnings.simplefilter("ignore")
    family = read_polar(shipped_data("sc1095_genhel.c81"), max_mach=0.85)
    x, dx = Blade.stations(6, 0.2)
    blade = Blade(
        r=x, dr=dx, chord_m=0.5, twist_deg=-10 * x, airfoil=0, airfoils=[family], hinge_offset=0.05,
        flap_inertia_kg_m2=2000.0, flap_moment_kg_m=380.0,
    )  # fmt: skip
    rotor = Rotor(blade, 2, 8.0, 27.0, tip_loss="b-factor")
    settings = SolverSettings(azimuth_step_deg=4.0, max_revolutions=1, min_revolutions=1, allow_large_step=True)
    cond = FlightCondition(advance_ratio=0.35, shaft_tilt_deg=-6.0, density_kg_m3=1.0)
    out: dict[str, np.ndarray] = {}
    for name in models:
        t0 = time.perf_counter()
        res = RotorSolver(rotor, cond, Inflow("uniform"), model=name, settings=settings).solve(Controls(8, 0, -8))
        for k, v in res.maps.items():
            _put(out, f"rotor|{name}|map:{k}", v)
        for k, v in res.blade.items():
            _put(out, f"rotor|{name}|blade:{k}", v)
        print(f"rotor {name}: {time.perf_counter() - t0:.1f} s", flush=True)
    np.savez(path, **out)
    print(f"saved {len(out)} arrays to {path}")


def save_sections(path: str, models: list[str]) -> None:
    """The coupled sections per model (see the module docstring): every output, state and the angle."""
    from dynstall.aeroelastic import ElasticSection, TypicalSection, simulate_section
    from dynstall.cases import shipped_data
    from dynstall.errors import SimulationError
    from dynstall.polar import Polar

    warnings.simplefilter("ignore")
    polar = Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))
    typical = TypicalSection(mean_deg=14.0, mach=0.3, cycles=6, steps_per_cycle=360)
    short = TypicalSection(mean_deg=14.0, mach=0.3, cycles=2, steps_per_cycle=360)
    elastic = ElasticSection(
        mass_matrix=((50.0, 0, 0), (0, 50.0, 0), (0, 0, 2.0)), stiffness_matrix=((2000.0, 0, 0), (0, 8000.0, 0),
        (0, 0, 900.0)), damping_matrix=((5.0, 0, 0), (0, 5.0, 0), (0, 0, 0.5)), inflow_m_s=(8.0, 60.0),
        twist_deg=10.0, init_pos=(0.01, 0.0, 0.02), duration_s=1.0, dt_s=0.001, chord_m=0.5,
    )  # fmt: skip
    table = ElasticSection(inflow_table=((0.0, 0.0, 40.0), (0.3, 5.0, 60.0), (1.0, 0.0, 50.0)), twist_deg=12.0,
                           init_pos=(0.0, 0.0, 0.03), duration_s=0.5, dt_s=0.002, chord_m=0.5)  # fmt: skip
    out: dict[str, np.ndarray] = {}

    def put(key, res):
        for c in ("cn", "cc", "cl", "cd", "cm", "f", "alpha"):
            _put(out, f"{key}|{c}", getattr(res, c))
        for k, v in res.states.items():
            _put(out, f"{key}|state:{k}", v)

    for name in models:
        t0 = time.perf_counter()
        put(f"typical|{name}|staggered-numba", simulate_section(name, polar, typical, coupling="staggered"))
        put(f"typical|{name}|staggered-python", simulate_section(name, polar, short, coupling="staggered",
                                                                 engine="python"))  # fmt: skip
        try:
            put(f"typical|{name}|monolithic", simulate_section(name, polar, short, coupling="monolithic"))
        except SimulationError:  # a discrete model, or a step too large for RK4
            pass
        put(f"elastic|{name}|numba", simulate_section(name, polar, elastic))
        put(f"elastic|{name}|table-numba", simulate_section(name, polar, table))
        put(f"elastic|{name}|table-python", simulate_section(name, polar, table, engine="python"))
        print(f"sections {name}: {time.perf_counter() - t0:.1f} s", flush=True)
    np.savez(path, **out)
    print(f"saved {len(out)} arrays to {path}")


def compare(a: str, b: str) -> int:
    old, new = np.load(a), np.load(b)
    ka, kb = set(old.files), set(new.files)
    bad = sorted(k for k in ka & kb if not np.array_equal(old[k], new[k], equal_nan=True))
    for k in sorted(ka ^ kb):
        print("only in one file:", k)
    for k in bad:
        print("DIFFERENT:", k, float(np.nanmax(np.abs(old[k] - new[k]))) if old[k].shape == new[k].shape else "")
    print(f"compared {len(ka & kb)} arrays: {len(bad)} different, {len(ka ^ kb)} in one file only")
    return 1 if bad or ka ^ kb else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("save")
    s.add_argument("path")
    s.add_argument("--models", default="")
    s.add_argument("--quick", action="store_true", help="simulate only (no batch kernels, stepper or family)")
    r = sub.add_parser("rotor")
    r.add_argument("path")
    r.add_argument("--models", default="beddoes-leishman,oye,snel,sheng")
    sc = sub.add_parser("sections")
    sc.add_argument("path")
    sc.add_argument("--models", default="beddoes-leishman,leishman-crouse,oye,snel,iag,larsen,onera")
    c = sub.add_parser("compare")
    c.add_argument("old")
    c.add_argument("new")
    args = ap.parse_args(argv)
    if args.cmd == "save":
        save(args.path, [m for m in args.models.split(",") if m] or None, args.quick)
        return 0
    if args.cmd == "rotor":
        save_rotor(args.path, [m for m in args.models.split(",") if m])
        return 0
    if args.cmd == "sections":
        save_sections(args.path, [m for m in args.models.split(",") if m])
        return 0
    return compare(args.old, args.new)


if __name__ == "__main__":
    sys.exit(main())
