"""The vectorised floor of a Leishman-Beddoes batch step: its libm calls and divisions, SIMD across sections.

``floor.py`` times the step's libm calls one section at a time (scalar glibc).  This benchmark asks how fast the
same work could go if it were vectorised across sections (4 float64 lanes with AVX2) and spread over the cores,
which is what a batch target of 0.05 us per section-step would need: per section-step it evaluates

* 11 ``exp`` (the 11 deficiency recursions of ``lb_step``, one each),
* 6 sine/cosine evaluations (``sin``/``cos`` of alpha, of the pitch phase and of the Mach phase in the
  in-kernel generator, ``sin(pi f''^m)``, ``cos(pi tau/T_vl)``, and ``tan(alpha_e)`` as a sine/cosine pair),
* 28 divisions (21 in the step: ``c/V``, ``ds``, the four compressibility factors, the seven ``dt/T`` ratios, the
  two sigma factors, ``C_N'/C_N_alpha``, ``tau/T_vl``, the secondary-shedding time; 6 in the generator; the
  tangent's),
* 4 square roots (three ``sqrt(1 - M^2)``, one ``sqrt(f'')``),

and nothing else: no loads of parameters or tables, no branches, no state update beyond what keeps the
arguments changing.  ``pow`` (the chord-force drop) is left out.  So this is a *lower bound* for a branch-free,
structure-of-arrays step with these vectorised functions.  The functions (numba does not
vectorise ``math.exp``/``math.sin`` without Intel's SVML, absent on this machine) in
:mod:`dynstall.kernels.vmath`, used by the vectorised kernel too: ``exp`` by Cody-Waite reduction and a
degree-13 Taylor polynomial, ``sin``/``cos`` by a three-part reduction by pi/2 and fdlibm's kernel polynomials;
their accuracy against numpy is printed (relative error, a few 1e-16), so the floor does not
come from cutting accuracy.

    python benchmarks/simd_floor.py        # prints one JSON object

Two figures, with and without fused multiply-adds (see :func:`compiled`), on all cores (numba threads) and on
one: ``simd_floor_us_per_section_step_*`` (the whole list) and ``simd_exp_only_us_per_section_step_*`` (the 11
``exp`` alone); for scale, the scalar libm floor of ``floor.py`` and the Leishman-Beddoes batch kernel itself on the
benchmark case (``dynstall bench``) at the same N, in the same process, with its ratio to the floor.
"""

import json
import math
import os
import sys
import time
from pathlib import Path

import numba
import numpy as np
from numba import prange

sys.path.insert(0, str(Path(__file__).resolve().parent))
from floor import floor_loop  # noqa: E402

from dynstall.kernels.bench import bench  # noqa: E402
from dynstall.kernels.vmath import vexp, vsincos  # noqa: E402


@numba.njit
def _check_exp(a, out):
    for j in range(a.shape[0]):
        out[j] = vexp(a[j])


@numba.njit
def _check_sincos(a, s, c):
    for j in range(a.shape[0]):
        s[j], c[j] = vsincos(a[j])


@numba.njit(inline="always")
def _exps(v):
    """The 11 ``exp`` of a step (the deficiency decays), summed so that none is dropped."""
    a = 0.0
    a += vexp(-0.010 * v)
    a += vexp(-0.013 * v)
    a += vexp(-0.016 * v)
    a += vexp(-0.019 * v)
    a += vexp(-0.022 * v)
    a += vexp(-0.025 * v)
    a += vexp(-0.028 * v)
    a += vexp(-0.031 * v)
    a += vexp(-0.034 * v)
    a += vexp(-0.037 * v)
    a += vexp(-0.040 * v)
    return a


@numba.njit(inline="always")
def _others(v):
    """The step's sine/cosine evaluations, divisions and square roots, summed."""
    a = 0.0
    s0, c0 = vsincos(v + 0.0)
    s1, c1 = vsincos(v + 0.7)
    s2, c2 = vsincos(v + 1.4)
    s3, c3 = vsincos(v + 2.1)
    s4, c4 = vsincos(v + 2.8)
    s5, c5 = vsincos(v + 3.5)
    a += s0 + c0 + s1 + c1 + s2 + c2 + s3 + c3 + s4 + c4 + s5 + c5
    a += (v + 0.0) / (v + 1.5)
    a += (v + 1.0) / (v + 1.6)
    a += (v + 2.0) / (v + 1.7)
    a += (v + 3.0) / (v + 1.8)
    a += (v + 4.0) / (v + 1.9)
    a += (v + 5.0) / (v + 2.0)
    a += (v + 6.0) / (v + 2.1)
    a += (v + 7.0) / (v + 2.2)
    a += (v + 8.0) / (v + 2.3)
    a += (v + 9.0) / (v + 2.4)
    a += (v + 10.0) / (v + 2.5)
    a += (v + 11.0) / (v + 2.6)
    a += (v + 12.0) / (v + 2.7)
    a += (v + 13.0) / (v + 2.8)
    a += (v + 14.0) / (v + 2.9)
    a += (v + 15.0) / (v + 3.0)
    a += (v + 16.0) / (v + 3.1)
    a += (v + 17.0) / (v + 3.2)
    a += (v + 18.0) / (v + 3.3)
    a += (v + 19.0) / (v + 3.4)
    a += (v + 20.0) / (v + 3.5)
    a += (v + 21.0) / (v + 3.6)
    a += (v + 22.0) / (v + 3.7)
    a += (v + 23.0) / (v + 3.8)
    a += (v + 24.0) / (v + 3.9)
    a += (v + 25.0) / (v + 4.0)
    a += (v + 26.0) / (v + 4.1)
    a += (v + 27.0) / (v + 4.2)
    a += math.sqrt(v + 0.0)
    a += math.sqrt(v + 0.1)
    a += math.sqrt(v + 0.2)
    a += math.sqrt(v + 0.3)
    return a


def _block(x, acc, steps, full):
    """``steps`` steps of the floor work on the sections ``x`` (in place).  The inner loop, over sections, is the
    one the compiler vectorises; ``full`` selects all the work or the ``exp`` only (a loop-invariant test that
    the compiler moves out of the loop)."""
    n = x.shape[0]
    for _ in range(steps):
        if full:
            for j in range(n):
                v = x[j]
                acc[j] += _exps(v) + _others(v)
                x[j] = v + 1e-9
        else:
            for j in range(n):
                v = x[j]
                acc[j] += _exps(v)
                x[j] = v + 1e-9


def compiled(contract):
    """The floor over blocks of sections on numba's threads, compiled with or without fused multiply-adds.

    numba's ``numpy`` error model is needed in both: with the default (Python) model every division carries a
    zero-divisor test that raises, and that branch keeps the loop from being vectorised.  Without contraction
    every operation rounds as written, which a vectorised kernel that must agree bit for bit with a scalar
    reference would need; with it, multiplies and adds fuse (faster polynomials, other rounding).
    """
    flags = dict(fastmath={"contract"} if contract else False, error_model="numpy")
    block = numba.njit(**flags)(_block)

    @numba.njit(parallel=True, **flags)
    def floor_par(x, acc, steps, size, full):
        nb = (x.shape[0] + size - 1) // size
        for b in prange(nb):
            lo = b * size
            hi = min(lo + size, x.shape[0])
            block(x[lo:hi], acc[lo:hi], steps, full)

    return floor_par


def _time(fn, *args, repeats=5):
    fn(*args)
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args)
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main(sections=1000, steps=2000, block=64):
    a = np.linspace(-700.0, 0.0, 100001)
    e = np.empty_like(a)
    _check_exp(a, e)
    b = np.linspace(-200.0, 200.0, 100001)
    s, c = np.empty_like(b), np.empty_like(b)
    _check_sincos(b, s, c)
    out = {
        "exp_max_rel_error": float(np.max(np.abs(e / np.exp(a) - 1.0))),
        "sin_max_abs_error": float(np.max(np.abs(s - np.sin(b)))),
        "cos_max_abs_error": float(np.max(np.abs(c - np.cos(b)))),
        "sections": sections,
        "steps": steps,
        "cpu_count": os.cpu_count(),
        "numba_threads": numba.get_num_threads(),
        "load_average_1min": round(os.getloadavg()[0], 2),
    }
    x = np.linspace(0.1, 1.0, sections)
    acc = np.zeros(sections)
    per = sections * steps / 1e6
    for contract in (True, False):
        fn = compiled(contract)
        tag = "fma" if contract else "no_fma"
        for threads in sorted({out["numba_threads"], 1}, reverse=True):
            numba.set_num_threads(threads)
            key = f"{tag}_{threads}_threads"
            out[f"simd_floor_us_per_section_step_{key}"] = _time(fn, x, acc, steps, block, True) / per
            out[f"simd_exp_only_us_per_section_step_{key}"] = _time(fn, x, acc, steps, block, False) / per
    numba.set_num_threads(out["numba_threads"])
    top = f"{out['numba_threads']}_threads"
    floor_loop(10)
    t0 = time.perf_counter()
    floor_loop(200_000)
    out["scalar_libm_floor_us_per_step_1_thread"] = (time.perf_counter() - t0) / 200_000 * 1e6
    out["finite"] = bool(np.isfinite(acc).all())
    lb = bench("beddoes-leishman", sections=sections, steps=10_000, repeats=3)  # the real kernel, same process
    out["lb_batch_us_per_section_step"] = lb["us_per_section_step"]
    out["lb_batch_over_simd_floor_fma"] = lb["us_per_section_step"] / out[f"simd_floor_us_per_section_step_fma_{top}"]
    print(json.dumps(out))


if __name__ == "__main__":
    main()
