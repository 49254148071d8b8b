"""The transcendental floor of a Leishman-Beddoes step: a compiled loop doing only the step's libm calls.

Per step ``dynstall.models.beddoes_leishman.lb_step`` (with ``f_mode="table"``, the default from a polar) calls
``exp`` 11 times (11 deficiency recursions, Eq. 0.1, one ``exp`` each), ``pow`` twice, ``sin``/``cos`` four times,
``tan`` once and ``sqrt`` four times (the compressibility factors); the harmonic input generator of the batch
kernel adds three ``sin``/``cos``. This loop makes the same calls on changing arguments (so that nothing is
hoisted) and nothing else: its time per step is a lower bound for a kernel that keeps the model's equations as
written.

    python benchmarks/floor.py          # prints one JSON object
"""

import json
import math
import time

import numba
import numpy as np


@numba.njit(cache=True)
def floor_loop(n):
    acc = 0.0
    x = 0.1
    for i in range(n):
        r = 1e-3 * (1 + (i & 7))
        for _ in range(11):
            acc += math.exp(-r * x)
            x += 1e-9
        acc += (0.5 + 1e-9 * i) ** (1.5 + x) + (0.3 + 1e-9 * i) ** 2.1
        acc += math.sin(x) + math.cos(x) + math.sin(2 * x) + math.cos(3 * x) + math.tan(0.5 * x)
        acc += math.sqrt(1 - 0.09 * x) + math.sqrt(1 - 0.1 * x) + math.sqrt(1 - 0.11 * x) + math.sqrt(1 - 0.12 * x)
        acc += math.sin(x + 1.0) + math.cos(x + 1.0) + math.sin(x + 2.0)
    return acc


def main(n=1_000_000):
    floor_loop(10)
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        floor_loop(n)
        times.append(time.perf_counter() - t0)
    print(json.dumps({"floor_us_per_step": float(np.median(times)) / n * 1e6, "steps": n}))


if __name__ == "__main__":
    main()
