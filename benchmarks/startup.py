"""Start-up and first-run times of the command line: what a user waits for before any model runs.

    python benchmarks/startup.py [--only NAMES] [--repeats 5] [--before SRC] [--out FILE.json]

Each figure is the wall time of a fresh process (``python -m dynstall.cli ...``, so that ``--before`` applies):

* ``import numpy`` (the yardstick), ``import dynstall``, ``dynstall --version``, ``dynstall --help``;
* ``run first``: ``dynstall run`` of the embedded default case (NACA 0012, frame 10022, 4320 steps, with its plot)
  with empty ``NUMBA_CACHE_DIR`` and ``DYNSTALL_CACHE_DIR`` (a fresh install: nothing compiled), then ``run`` and
  ``run --no-plot`` again with those caches (warm: filled by a previous ``dynstall run``, which for this short run
  interprets and compiles nothing), and ``run (loop built)`` / ``run --no-plot (loop built)``, the same after a
  ``dynstall run --engine numba`` has built the compiled loop (the state after any long run);
* ``bench first`` / ``bench``: ``dynstall bench --sections 1000 --steps 1000 --repeats 1``, fresh and warm;
* ``driver first`` / ``driver``: ``dynstall run --openfast-driver`` on OpenFAST's r-test case with UAMod 2
  (``$DYNSTALL_SHARED`` or ``../shared``; left out when absent), fresh and warm;
* ``rotor``: ``dynstall rotor examples/rotor_uh60a_c9017.toml --model beddoes-leishman --no-plot``, warm.

Every process may write and read Python's byte-code cache (``PYTHONDONTWRITEBYTECODE`` is removed from its
environment), as the processes of an installed package do; without it every import compiles the source again
(about 0.7 s more per process here).  Warm figures are the least and the median of ``--repeats`` runs (the least:
the figure closest to the code's own cost on a shared machine), with the CPU time of each run (user and system,
all its threads); first runs are run once each (every one with its own empty caches).  ``--before SRC``
times another source tree (``SRC/dynstall`` imported instead of the installed one, e.g. ``git archive`` of an
older commit) in the same run, interleaved, for a before/after comparison on one machine.  Prints a table and
one JSON line (also written to ``--out``) with the machine (CPU model, family, vector flags, load) and the date.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from dynstall.kernels.bench import machine

ROOT = Path(__file__).resolve().parents[1]
CLI = [sys.executable, "-m", "dynstall.cli"]


def _shared() -> Path:
    return Path(os.environ.get("DYNSTALL_SHARED") or ROOT.parent / "shared")


def _driver() -> Path | None:
    p = _shared() / "reference/openfast_ua/generated/caseA_r-test_UA2_config/A_UAMod2.dvr"
    return p if p.is_file() else None


def commands(out: Path) -> dict[str, tuple]:
    """``name: (command, fresh caches[, untimed warm-up command])`` of every figure (the warm-up of a warm figure is
    the command itself unless given)."""
    built = [*CLI, "run", "--engine", "numba", "--out", str(out / "built")]
    cmds = {
        "import numpy": ([sys.executable, "-c", "import numpy"], False),
        "import dynstall": ([sys.executable, "-c", "import dynstall"], False),
        "--version": ([*CLI, "--version"], False),
        "--help": ([*CLI, "--help"], False),
        "run first": ([*CLI, "run", "--out", str(out / "run")], True),
        "run": ([*CLI, "run", "--out", str(out / "run")], False),
        "run --no-plot": ([*CLI, "run", "--no-plot", "--out", str(out / "run")], False),
        "run (loop built)": ([*CLI, "run", "--out", str(out / "run")], False, built),
        "run --no-plot (loop built)": ([*CLI, "run", "--no-plot", "--out", str(out / "run")], False, built),
        "bench first": ([*CLI, "bench", "--sections", "1000", "--steps", "1000", "--repeats", "1"], True),
        "bench": ([*CLI, "bench", "--sections", "1000", "--steps", "1000", "--repeats", "1"], False),
        "rotor": (
            [
                *CLI,
                "rotor",
                str(ROOT / "examples/rotor_uh60a_c9017.toml"),
                "--model",
                "beddoes-leishman",
                "--no-plot",
                "--out",
                str(out / "rotor"),
            ],
            False,
        ),  # fmt: skip
    }
    dvr = _driver()
    if dvr is not None:
        cmds["driver first"] = ([*CLI, "run", "--openfast-driver", str(dvr), "--out", str(out / "dvr")], True)
        cmds["driver"] = ([*CLI, "run", "--openfast-driver", str(dvr), "--out", str(out / "dvr")], False)
    return cmds


def _time(cmd: list[str], env: dict) -> tuple[float, float]:
    """Wall time and CPU time (user + system, the process and its threads) of one run of ``cmd``."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    return dt, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default=None, help="Comma-separated figure names (default: all).")
    ap.add_argument("--repeats", type=int, default=5, help="Runs of each warm figure.")
    ap.add_argument("--before", default=None, help="Source folder (holding dynstall/) of the code to compare with.")
    ap.add_argument("--out", default=None, help="Write the JSON record to this file.")
    opts = ap.parse_args(argv)
    record: dict = {"date": datetime.datetime.now().isoformat(timespec="seconds"), "machine": machine()}
    trees = {"now": None} | ({"before": str(Path(opts.before).resolve())} if opts.before else {})
    with tempfile.TemporaryDirectory(prefix="dynstall-startup-") as tmp:
        tmp = Path(tmp)
        cmds = commands(tmp)
        names = [n.strip() for n in opts.only.split(",")] if opts.only else list(cmds)
        unknown = [n for n in names if n not in cmds]
        if unknown:
            ap.error(f"unknown figures {unknown}; expected some of {list(cmds)}")
        results: dict = {label: {} for label in trees}
        for name in names:
            cmd, fresh, *warmup = cmds[name]
            warm = {}
            for label in trees:  # the warm caches of each tree and figure, filled by the first (untimed) run
                d = tmp / f"cache-{label}-{len(results[label])}"
                warm[label] = {"NUMBA_CACHE_DIR": str(d / "numba"), "DYNSTALL_CACHE_DIR": str(d / "dynstall")}
            runs = 1 if fresh else opts.repeats
            times: dict = {label: [] for label in trees}
            cpu: dict = {label: [] for label in trees}
            for k in range(runs + (0 if fresh else 1)):  # warm figures: one untimed run first fills the caches
                for label, src in trees.items():
                    env = dict(os.environ)
                    # as an installed package runs: its byte-code cached (pip writes the .pyc files at install)
                    env.pop("PYTHONDONTWRITEBYTECODE", None)
                    if src is not None:
                        env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
                    if fresh:
                        d = Path(tempfile.mkdtemp(prefix="fresh-", dir=tmp))
                        env |= {"NUMBA_CACHE_DIR": str(d / "numba"), "DYNSTALL_CACHE_DIR": str(d / "dynstall")}
                    else:
                        env |= warm[label]
                    dt, dc = _time(warmup[0] if warmup and not fresh and k == 0 else cmd, env)
                    if fresh or k > 0:
                        times[label].append(dt)
                        cpu[label].append(dc)
            for label in trees:
                v, c = times[label], cpu[label]
                results[label][name] = {
                    "least_s": min(v), "median_s": statistics.median(v), "runs": v, "least_cpu_s": min(c),
                    "median_cpu_s": statistics.median(c), "cpu_runs": c,
                }  # fmt: skip
            row = " | ".join(
                f"{label} {results[label][name]['least_s']:.2f} (median {results[label][name]['median_s']:.2f}, "
                f"CPU {results[label][name]['least_cpu_s']:.2f})"
                for label in trees
            )
            print(f"| {name} | {row} |", flush=True)
    record["results"] = results
    record["before_source"] = opts.before
    record["machine"]["load_average_1min_end"] = machine()["load_average_1min"]
    print(json.dumps(record))
    if opts.out:
        Path(opts.out).write_text(json.dumps(record, indent=2) + "\n")
    return record


if __name__ == "__main__":
    main()
