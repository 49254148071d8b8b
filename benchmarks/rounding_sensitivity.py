"""How much a Leishman-Beddoes run depends on the last bit of its inputs (what an exact comparison can ask for).

A kernel that computes the same equations with other rounding (vectorised ``exp``/``sin``, fused multiply-adds)
is compared with the readable step to 1e-10.  That comparison is only meaningful if rounding-level differences
stay at rounding level, i.e. if no switch of the model (stall onset, the time-constant rules, which test signs
of rates that cross zero at every turning point) amplifies them.  This script perturbs every input of the
benchmark case (alpha, its rate, q, its rate, speed, Mach) by one unit in the last place, with random signs, and
reports the largest change of the outputs over ten cycles, for four phases of the motion.

    python benchmarks/rounding_sensitivity.py      # prints one JSON object
"""

import json

import numpy as np

from dynstall.cases import shipped_data
from dynstall.kernels.bench import CASE
from dynstall.motion import HarmonicMotion
from dynstall.polar import Polar
from dynstall.simulate import build_model, inputs_from_kinematics


def main():
    polar = Polar.from_csv(shipped_data("naca0012_m03_static_polar.csv"))
    model = build_model("beddoes-leishman", polar, mach=CASE["mach_mean"])
    rng = np.random.default_rng(1)
    out = {"columns": ["cn", "cc", "cl", "cd", "cm"], "cases": []}
    for phase in (0.0, 37.0, 90.0, 200.0):
        motion = HarmonicMotion(**CASE, alpha_phase_deg=phase, cycles=10, steps_per_cycle=1000)
        u = inputs_from_kinematics(motion.sample())
        y0 = model.run(u, CASE["chord_m"]).y
        u1 = u.copy()
        for c in range(6):  # alpha, alpha_dot, q, q_dot, speed, Mach
            toward = np.where(rng.random(len(u)) < 0.5, np.inf, -np.inf)
            u1[:, c] = np.nextafter(u[:, c], toward)
        y1 = model.run(u1, CASE["chord_m"]).y
        d = np.abs(y1 - y0)[:, :5]
        out["cases"].append(
            {
                "alpha_phase_deg": phase,
                "max_abs_change": [float(v) for v in d.max(axis=0)],
                "steps_changed_over_1e-10": int((d.max(axis=1) > 1e-10).sum()),
                "exact_zero_rates": int((u[1:, 1] == 0.0).sum()),
            }
        )
    out["max_abs_change_all"] = max(max(c["max_abs_change"]) for c in out["cases"])
    print(json.dumps(out))


if __name__ == "__main__":
    main()
