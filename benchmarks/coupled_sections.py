"""Wall and CPU time of the coupled sections of :mod:`dynstall.aeroelastic`: the staggered typical section and the
three-degree-of-freedom elastic section.

    python benchmarks/coupled_sections.py [--models beddoes-leishman,leishman-crouse,snel] [--repeats 7]
                                          [--out FILE.json]

Per model: the typical section of the tests (``TypicalSection(mean_deg=14, mach=0.3)``: 30 cycles of 360 steps,
10 800 steps, ``coupling="staggered"``) and an elastic section of 10 000 steps (``dt = 1 ms``), each through
:func:`dynstall.aeroelastic.simulate_section` as a user calls it (set-up, equilibrium and result included).  The
first call of the process (compilation or loading from numba's disk cache) is reported apart; then the runs are
interleaved (each repeat times every case once, so that a change of the machine's load hits all of them) and the
least of the repeats is reported (the median in the JSON record as well).  An older dynstall
(``PYTHONPATH=OLD_SRC``) runs the same script, for a before/after comparison on one machine.  Prints a table and
one JSON line (also written to ``--out``) with the machine (:func:`dynstall.kernels.bench.machine`) and the date.
"""

from __future__ import annotations

import argparse
import datetime
import json
import statistics
import time
import warnings
from pathlib import Path

from dynstall.aeroelastic import ElasticSection, TypicalSection, simulate_section
from dynstall.cases import shipped_data
from dynstall.kernels.bench import machine
from dynstall.polar import Polar


def _cases():
    typical = TypicalSection(mean_deg=14.0, mach=0.3)
    elastic = ElasticSection(duration_s=10.0, dt_s=0.001, chord_m=0.5, inflow_m_s=(5.0, 60.0),
                             init_pos=(0.0, 0.0, 0.02))  # fmt: skip
    return {"typical-staggered": (typical, {"coupling": "staggered"}), "elastic": (elastic, {})}


def _timed(fn) -> tuple[float, float]:
    w0, c0 = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - w0, time.process_time() - c0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default="beddoes-leishman,leishman-crouse,snel")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--out", default="")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")
    polar = Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))
    cases = _cases()
    runs = {}
    for model in [m for m in args.models.split(",") if m]:
        for name, (section, kw) in cases.items():
            key = f"{model}|{name}"
            first = _timed(lambda m=model, s=section, k=kw: simulate_section(m, polar, s, **k))
            runs[key] = {"first_wall_s": first[0], "first_cpu_s": first[1], "wall": [], "cpu": []}
    for _ in range(args.repeats):
        for key in runs:
            model, name = key.split("|")
            section, kw = cases[name]
            wall, cpu = _timed(lambda m=model, s=section, k=kw: simulate_section(m, polar, s, **k))
            runs[key]["wall"].append(wall)
            runs[key]["cpu"].append(cpu)
    print(f"{'model':18s} {'case':18s} {'first [s] wall/cpu':>20s} {'least [ms] wall/cpu':>22s}")
    for key, r in runs.items():
        model, name = key.split("|")
        r["least_wall_ms"], r["least_cpu_ms"] = 1e3 * min(r["wall"]), 1e3 * min(r["cpu"])
        r["median_wall_ms"] = 1e3 * statistics.median(r["wall"])
        print(f"{model:18s} {name:18s} {r['first_wall_s']:9.2f} {r['first_cpu_s']:9.2f}  "
              f"{r['least_wall_ms']:10.1f} {r['least_cpu_ms']:10.1f}")  # fmt: skip
    record = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
              "machine": machine(), "repeats": args.repeats, "runs": runs}  # fmt: skip
    line = json.dumps(record)
    if args.out:
        Path(args.out).write_text(line + "\n", encoding="utf-8")
    print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
