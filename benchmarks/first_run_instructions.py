"""Instructions of a first run: a fresh process with empty caches that imports dynstall and makes one first call.

    python benchmarks/first_run_instructions.py [--workload simulate|typical|elastic ...] [--model NAME ...]
                                                [--before SRC] [--out FILE.json]

What a user waits for the first time a model runs is mostly numba compiling it, and CPU seconds on a shared VM
drift by tens of percent within minutes; the number of instructions executed does not (repeats agree to 0.1 %).
Each figure is the instruction count of one process, counted by valgrind's cachegrind (``--cache-sim=no``), with
empty ``NUMBA_CACHE_DIR`` and ``DYNSTALL_CACHE_DIR`` of its own, that imports dynstall and makes the first call of
a workload (the NACA 0012 polar shipped with the package):

* ``simulate``: :func:`dynstall.simulate` of a sinusoidal pitch, 10 +- 10 deg, k = 0.1, M = 0.3, 7 201 steps;
* ``typical``: :func:`dynstall.aeroelastic.simulate_section` of the staggered typical section
  (``TypicalSection(mean_deg=14.0, mach=0.3)``, 10 800 steps);
* ``elastic``: the same of ``ElasticSection(duration_s=5.0)``.

``--before SRC`` counts another source tree (``SRC/dynstall`` imported instead of the installed one, e.g.
``git archive`` of an older commit) in the same run, for a before/after comparison.  Needs ``valgrind``; a count
takes 2 to 10 minutes.  Prints a table (10^9 instructions) and one JSON line (also written to ``--out``) with the
machine (CPU model, family, vector flags) and the date.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from dynstall.kernels.bench import machine

_PROGRAM = """
import sys
from dynstall.cases import shipped_data
from dynstall.polar import Polar

polar = Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))
workload, model = sys.argv[1], sys.argv[2]
if workload == "simulate":
    from dynstall import SinusoidalPitch, simulate

    simulate(model, polar, SinusoidalPitch(mean_deg=10.0, amplitude_deg=10.0, reduced_frequency=0.1, mach=0.3,
                                           chord_m=0.1, cycles=4, steps_per_cycle=1800))
else:
    from dynstall.aeroelastic import ElasticSection, TypicalSection, simulate_section

    if workload == "typical":
        simulate_section(model, polar, TypicalSection(mean_deg=14.0, mach=0.3), coupling="staggered")
    else:
        simulate_section(model, polar, ElasticSection(duration_s=5.0))
"""

WORKLOADS = ("simulate", "typical", "elastic")


def count(workload: str, model: str, src: str | None) -> int:
    """Instructions of one fresh-cache process running ``workload`` of ``model`` (``src``: a source tree to import
    dynstall from, or None for the installed one)."""
    with tempfile.TemporaryDirectory(prefix="dynstall-first-run-") as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=f"{tmp}/numba", DYNSTALL_CACHE_DIR=f"{tmp}/dynstall")
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        if src is not None:
            env["PYTHONPATH"] = str(Path(src).resolve())
        cmd = ["valgrind", "--tool=cachegrind", "--cache-sim=no", f"--cachegrind-out-file={tmp}/cg.out",
               sys.executable, "-c", _PROGRAM, workload, model]  # fmt: skip
        done = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False)
        found = re.search(r"I\s+refs:\s+([\d,]+)", done.stderr)
        if done.returncode != 0 or found is None:
            raise SystemExit(f"{workload} {model} failed (exit {done.returncode}):\n{done.stderr[-2000:]}")
        return int(found.group(1).replace(",", ""))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--workload", nargs="+", choices=WORKLOADS, default=["elastic"])
    ap.add_argument("--model", nargs="+", default=["snel"])
    ap.add_argument("--before", help="another source tree (its folder holding dynstall/) counted in the same run")
    ap.add_argument("--out", type=Path)
    args = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        raise SystemExit("valgrind is not installed: it counts the instructions")
    rows = []
    for workload in args.workload:
        for model in args.model:
            row = {"workload": workload, "model": model, "now": count(workload, model, None)}
            if args.before:
                row["before"] = count(workload, model, args.before)
            rows.append(row)
            before = ""
            if args.before:
                before = f"  before {row['before'] / 1e9:7.2f}  ratio {row['now'] / row['before']:.3f}"
            print(f"{workload:9s} {model:18s} now {row['now'] / 1e9:7.2f}{before}  (10^9 instructions)", flush=True)
    record = {"benchmark": "first_run_instructions", "date": datetime.datetime.now().isoformat(timespec="seconds"),
              "machine": machine(), "python": sys.version.split()[0], "before": args.before, "rows": rows}  # fmt: skip
    line = json.dumps(record)
    print(line)
    if args.out:
        args.out.write_text(line + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
