"""Branch-free ``exp``, ``log`` and ``sin``/``cos`` that the compiler can vectorise across sections.

numba compiles ``math.exp``/``math.sin`` to calls of the C library (one value per call); without Intel's SVML
(absent on the development machine) a loop that calls them cannot run on SIMD lanes.  The functions here are
plain arithmetic, bit manipulation and selects, so a loop over sections whose body uses them is vectorised by
LLVM (4 float64 lanes with AVX2).  Used by the structure-of-arrays Leishman-Beddoes kernel
(:mod:`dynstall.kernels.lb_simd`) and by ``benchmarks/simd_floor.py``.

Accuracy (tested in ``tests/test_vmath.py`` against numpy over the ranges the kernels use): relative error of
``vexp`` and ``vlog`` a few 1e-16, absolute error of ``vsincos`` a few 1e-16 for ``|x| < 1e6``.

* ``vexp``: Cody-Waite reduction by ln 2 (fdlibm's two-part constant), degree-13 Taylor polynomial, scaling by
  building the power of two in the exponent bits; 0 below -708 (exp underflows there), clamped at +708.
* ``vlog``: fdlibm's ``__ieee754_log`` reduction to ``[sqrt(2)/2, sqrt(2))`` and its polynomial in
  ``s = f / (2 + f)``; subnormal arguments are scaled by 2^54 first; ``vlog(0) = -inf``; arguments must be >= 0.
* ``vsincos``: reduction by pi/2 with fdlibm's three-part constant, fdlibm's kernel polynomials.
* ``xmul``: a product that is never fused into a multiply-add, for the places where a kernel compiled with
  fused multiply-adds must round exactly as the scalar reference does.

With ``DYNSTALL_NO_JIT=1`` they are the C library's functions.
"""

from __future__ import annotations

import math

from ..numerics import NO_JIT, jit_inline

_SHIFT = 6755399441055744.0  # 1.5 * 2^52: adding it rounds to an integer held in the low mantissa bits
_LOG2E = 1.4426950408889634
_LN2_HI = 6.93147180369123816490e-01  # fdlibm's split of ln 2
_LN2_LO = 1.90821492927058770002e-10
_TWO_OVER_PI = 0.6366197723675814
_PIO2_1 = 1.57079632673412561417e00  # fdlibm's three-part pi/2
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_3 = 2.02226624871116645580e-21
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
# fdlibm __ieee754_log polynomial
_LG1, _LG2, _LG3 = 6.666666666666735130e-01, 3.999999999940941908e-01, 2.857142874366239149e-01
_LG4, _LG5, _LG6 = 2.222219843214978396e-01, 1.818357216161805012e-01, 1.531383769920937332e-01
_LG7 = 1.479819860511658591e-01
_TWO54 = 1.8014398509481984e16
_MANT = (1 << 52) - 1
_SQRT2_MANT = 0x6A09E667F3BCD  # mantissa bits of sqrt(2)

if NO_JIT:  # pragma: no cover - debugging mode

    def vexp(x):
        return 0.0 if x < -708.0 else math.exp(min(x, 708.0))

    def vlog(x):
        return -math.inf if x <= 0.0 else math.log(x)

    def vsincos(x):
        return math.sin(x), math.cos(x)

    def xmul(a, b, zero):
        return a * b

else:
    from llvmlite import ir
    from numba import types
    from numba.extending import intrinsic

    @intrinsic
    def _as_int(typingctx, x):
        """The bits of a float64 as an int64."""

        def codegen(context, builder, signature, args):
            return builder.bitcast(args[0], ir.IntType(64))

        return types.int64(types.float64), codegen

    @intrinsic
    def _as_float(typingctx, x):
        """The float64 whose bits are the int64 ``x``."""

        def codegen(context, builder, signature, args):
            return builder.bitcast(args[0], ir.DoubleType())

        return types.float64(types.int64), codegen

    @jit_inline
    def xmul(a, b, zero):
        """``a * b`` rounded on its own: never fused with a following addition into a multiply-add, even inside a
        function compiled with ``fastmath={"contract"}`` (numba puts that flag on every operation of the function,
        including those of inlined callees).  ``zero`` must be the integer 0, passed in at run time: the product
        goes through an integer ``xor`` with it, which the compiler cannot remove, so no addition sees a product
        (``llvm.arithmetic.fence`` would do the same but keeps LLVM 22 from vectorising the loop)."""
        return _as_float(_as_int(a * b) ^ zero)

    @jit_inline
    def vexp(x):
        """``exp(x)``, branch-free (vectorisable); 0 below -708, ``exp(708)`` above 708."""
        xc = x if x > -708.0 else -708.0  # selects, not min/max: numba's min/max are calls LLVM cannot vectorise
        xc = xc if xc < 708.0 else 708.0
        t = xc * _LOG2E + _SHIFT
        k = t - _SHIFT
        r = (xc - k * _LN2_HI) - k * _LN2_LO
        p = 1.0 / 6227020800.0
        p = p * r + 1.0 / 479001600.0
        p = p * r + 1.0 / 39916800.0
        p = p * r + 1.0 / 3628800.0
        p = p * r + 1.0 / 362880.0
        p = p * r + 1.0 / 40320.0
        p = p * r + 1.0 / 5040.0
        p = p * r + 1.0 / 720.0
        p = p * r + 1.0 / 120.0
        p = p * r + 1.0 / 24.0
        p = p * r + 1.0 / 6.0
        p = p * r + 0.5
        p = p * r + 1.0
        p = p * r + 1.0
        v = p * _as_float((_as_int(t) + 1023) << 52)
        return 0.0 if x < -708.0 else v

    @jit_inline
    def vlog(x):
        """``log(x)`` for ``x >= 0``, branch-free (vectorisable); ``-inf`` at 0."""
        sub = x < 2.2250738585072014e-308
        xs = x * _TWO54 if sub else x
        bits = _as_int(xs)
        mant = bits & _MANT
        big = mant > _SQRT2_MANT  # mantissa above sqrt(2): halve it, one more in the exponent
        e = ((bits >> 52) & 0x7FF) - 1023 + (1 if big else 0) - (54 if sub else 0)
        m = _as_float(mant | ((1022 if big else 1023) << 52))  # in [sqrt(2)/2, sqrt(2))
        f = m - 1.0
        k = float(e)
        hfsq = 0.5 * f * f
        s = f / (2.0 + f)
        z = s * s
        w = z * z
        t1 = w * (_LG2 + w * (_LG4 + w * _LG6))
        t2 = z * (_LG1 + w * (_LG3 + w * (_LG5 + w * _LG7)))
        r = t2 + t1
        v = k * _LN2_HI - ((hfsq - (s * (hfsq + r) + k * _LN2_LO)) - f)
        return -math.inf if x <= 0.0 else v

    @jit_inline
    def vsincos(x):
        """``(sin x, cos x)``, branch-free (vectorisable) for ``|x| < 1e6``."""
        t = x * _TWO_OVER_PI + _SHIFT
        k = t - _SHIFT
        q = _as_int(t) & 3
        r = ((x - k * _PIO2_1) - k * _PIO2_2) - k * _PIO2_3
        z = r * r
        s = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
        c = 1.0 - 0.5 * z + z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))
        sn = s if (q & 1) == 0 else c
        cs = c if (q & 1) == 0 else s
        sn = sn if q < 2 else -sn
        cs = cs if (q == 0 or q == 3) else -cs
        return sn, cs
