"""Small numerical primitives shared by the models, written so that numba can compile them.

Model step functions are written once, in the subset of Python that numba compiles, and run two
ways: interpreted (``engine="python"``, the readable reference, calling these primitives) and
compiled (``engine="numba"``).  Tests compare the two.  The primitives below are compiled in both
cases (they are called from interpreted code through numba's dispatcher).
"""

from __future__ import annotations

import ast
import dis
import inspect
import math
import os
import textwrap
import types

import numba
import numpy as np

#: Disable compilation (for debugging) with ``DYNSTALL_NO_JIT=1``.
NO_JIT = os.environ.get("DYNSTALL_NO_JIT", "") not in ("", "0")


def jit(fn):
    """Compile ``fn`` with numba (``nopython``, cached on disk), keeping the plain function as ``.py_func``."""
    if NO_JIT:
        fn.py_func = fn
        return fn
    return numba.njit(cache=True, nogil=True)(fn)


def jit_inline(fn):
    """As :func:`jit`, and inlined into its compiled callers (numba ``inline="always"``).

    For a model's step function and the helpers that take its kernel tuple: a compiled call passes the tuple
    (about twenty arrays and thirty scalars) by value and touches the reference count of every array it
    extracts, which cost about half the time of a Leishman-Beddoes step (``benchmarks/README.md``).  Inlined,
    the tuple's fields are plain values of the caller.  Called from Python the function works as usual.
    """
    if NO_JIT:
        fn.py_func = fn
        return fn
    return numba.njit(cache=True, nogil=True, inline="always")(fn)


def jit_llvm_inline(fn):
    """As :func:`jit_inline`, with the inlining done by LLVM (numba's ``forceinline``: compiled once, with LLVM's
    ``alwaysinline`` attribute) instead of by numba.

    numba's inliner types the callee again and copies its IR at every call site (each block with its own copy
    of the function's scope), so a large step inlined into a loop costs more to compile than the rest of the
    kernel.  For the Leishman-Beddoes step and its helpers, LLVM's inlining gives the same outputs to the last
    bit, a step as fast or faster, and half the compile time (``benchmarks/README.md``, "Inlined by LLVM").
    For the HGM family it is slower at run time (its right-hand side is called four times a step), so those keep
    :func:`jit_inline`.
    """
    if NO_JIT:
        fn.py_func = fn
        return fn
    return numba.njit(cache=True, nogil=True, forceinline=True)(fn)


def damped_fixed_point(update, x0: float, *, max_iter: int, tol: float = 1e-13) -> float | None:
    """The fixed point of ``x = update(x)`` by the damped iteration ``x <- (x + update(x))/2``, started at ``x0``:
    the first ``update(x)`` within ``tol`` of ``x``, or ``None`` after ``max_iter`` updates (the steady inflow
    models' mean inflow, :mod:`dynstall.rotor.inflow`, :mod:`dynstall.rotor.peters_he`)."""
    x = x0
    for _ in range(max_iter):
        new = update(x)
        if abs(new - x) < tol:
            return new
        x = 0.5 * (x + new)
    return None


@jit
def deficiency(d_prev: float, dx: float, decay: float) -> float:
    """Recursive deficiency (mid-point rule) ``D_n = D_{n-1} e^{-r} + dx e^{-r/2}``, ``r = decay``.

    Solves ``dD/ds = -D/T + dx/ds`` over one step with ``r = Δs/T``
    (Leishman & Beddoes 1989; Doosttalab et al., App. 6, Eq. 8, 9, 11, 25, 29, 34).  Local error O(r^2).
    """
    half = math.exp(-0.5 * decay)  # one exp: e^{-r} = (e^{-r/2})^2
    return (d_prev * half + dx) * half


@jit
def interp(x: float, xs: np.ndarray, ys: np.ndarray) -> float:
    """Linear interpolation of ``ys(xs)`` at ``x`` with end values held (``xs`` increasing)."""
    n = xs.shape[0]
    if x <= xs[0]:
        return ys[0]
    if x >= xs[n - 1]:
        return ys[n - 1]
    lo = 0
    hi = n - 1
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    t = (x - xs[lo]) / (xs[hi] - xs[lo])
    return ys[lo] + t * (ys[hi] - ys[lo])


@jit
def interp_wrap(x: float, xs: np.ndarray, ys: np.ndarray) -> float:
    """As :func:`interp`, with ``x`` wrapped to [-pi, pi) when the table spans the full circle."""
    n = xs.shape[0]
    if xs[0] <= -math.pi + 0.02 and xs[n - 1] >= math.pi - 0.02:
        x = (x + math.pi) % (2.0 * math.pi) - math.pi
    return interp(x, xs, ys)


@jit
def wrap_pi(x: float) -> float:
    """An angle difference wrapped to [-pi, pi) (for increments across +-180 deg).

    An ``x`` already in [-pi, pi) (every step but a crossing) is returned as it is: exact, and without the
    floating-point modulo, which numba compiles to a library call (about 3 % of a Leishman-Beddoes step).
    """
    if -math.pi <= x < math.pi:
        return x
    return (x + math.pi) % (2.0 * math.pi) - math.pi


@jit
def blend_weight(d: float, d_from: float, d_beyond: float) -> float:
    """1 up to ``d_from``, 0 beyond ``d_beyond``, a cosine blend between (the weight of a model's own loads against
    the static polar far from attached flow)."""
    if d <= d_from:
        return 1.0
    if d >= d_beyond:
        return 0.0
    return 0.5 * (1.0 + math.cos(math.pi * (d - d_from) / (d_beyond - d_from)))


@jit
def clip(x: float, lo: float, hi: float) -> float:
    """``min(max(x, lo), hi)``."""
    return lo if x < lo else (hi if x > hi else x)


@jit
def mach_weight(grid: np.ndarray, mach: float):
    """Index ``i`` and weight ``w`` for linear interpolation in Mach: ``(1 - w) v[i] + w v[i + 1]``.

    Held at the ends (no extrapolation); a grid of one point gives ``(0, 0.0)``.
    """
    n = grid.shape[0]
    if n == 1 or mach <= grid[0]:
        return 0, 0.0
    if mach >= grid[n - 1]:
        return n - 2, 1.0
    i = 0
    while grid[i + 1] < mach:
        i += 1
    return i, (mach - grid[i]) / (grid[i + 1] - grid[i])


@jit
def rk4_stage(x, k, h, out, n):
    """``out[:n] = x[:n] + h k[:n]``: the state of a stage of the classical Runge–Kutta method (:func:`rk4_step`)."""
    for i in range(n):
        out[i] = x[i] + h * k[i]


@jit
def rk4_combine(x, k1, k2, k3, k4, h, n):
    """``x[:n] += (h / 6) (k1 + 2 k2 + 2 k3 + k4)``: the update of the classical Runge–Kutta method
    (:func:`rk4_step`)."""
    for i in range(n):
        x[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@jit_inline
def rk4_step(deriv, p, x, h, f0, fm, f1, n_adv):
    """One step ``h`` of the classical fourth-order Runge–Kutta method for ``x' = F(x, f(t))``, in place.

    ``deriv(p, x, f, dx)`` writes ``F`` into ``dx`` (``p``: its constants); the input ``f`` is ``f0`` at the start
    of the step, ``fm`` at its middle and ``f1`` at its end.  Stages (Kutta 1901; Hairer, Nørsett & Wanner 1993,
    *Solving Ordinary Differential Equations I*, Sec. II.1, Table 1.2, "the" Runge–Kutta method)::

        k1 = F(x, f0)    k2 = F(x + h k1 / 2, fm)    k3 = F(x + h k2 / 2, fm)    k4 = F(x + h k3, f1)
        x <- x + (h / 6) (k1 + 2 k2 + 2 k3 + k4)

    Only the first ``n_adv`` states are updated (the others are the caller's: stored inputs, discrete states).
    The one compiled RK4 of the package: the rotorcraft models' steps (:mod:`dynstall.models._rotorcraft`,
    :mod:`dynstall.models.onera`) and the structures of :mod:`dynstall.aeroelastic` take their steps with it.
    Inlined into its callers (:func:`jit_inline`): ``deriv`` is then the caller's own global function, called
    directly; a compiled function passed on as an argument to a compiled call would keep its caller out of numba's
    disk cache (a "dynamic global"), to be compiled again in every process.
    """
    n = x.shape[0]
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    tmp = np.empty(n)
    deriv(p, x, f0, k1)
    rk4_stage(x, k1, 0.5 * h, tmp, n)
    deriv(p, tmp, fm, k2)
    rk4_stage(x, k2, 0.5 * h, tmp, n)
    deriv(p, tmp, fm, k3)
    rk4_stage(x, k3, h, tmp, n)
    deriv(p, tmp, f1, k4)
    rk4_combine(x, k1, k2, k3, k4, h, n_adv)


@jit
def lerp(values: np.ndarray, i: int, w: float) -> float:
    """Value of a per-Mach array at the weight from :func:`mach_weight`."""
    if w == 0.0:
        return values[i]
    return (1.0 - w) * values[i] + w * values[i + 1]


@jit
def interp2(x: float, xs: np.ndarray, table: np.ndarray, i: int, w: float) -> float:
    """Linear interpolation of a ``[n_mach, n_x]`` table at ``x`` and the Mach weight ``(i, w)``."""
    lo = interp(x, xs, table[i])
    if w == 0.0:
        return lo
    return (1.0 - w) * lo + w * interp(x, xs, table[i + 1])


def interpreted(fn):
    """``fn`` as plain Python, the compiled functions it calls included: nothing of it is compiled when it runs.

    A compiled function's ``py_func`` still calls its compiled callees through numba's dispatcher, which compiles
    them on first use; here every compiled function reached through the globals of ``fn`` (and of its callees)
    is replaced by such a copy.  For runs too short to be worth compiling (see :meth:`dynstall.models.base.Model.run`,
    ``engine="auto"``): the same operations in the same order as the compiled code (compiled without ``fastmath``),
    on the same IEEE 754 doubles.  The one operation that Python and numba evaluate differently, a power with an
    integer exponent (numba multiplies, ``x ** 2 = x * x``; Python calls ``pow``, which may differ in the last
    bit), is rewritten to numba's multiplications (:func:`numba_power`).
    """
    return _interpreted(fn, {})


def numba_power(base, exponent):
    """``base ** exponent`` as numba computes it: for an integer exponent, by repeated squaring (numba's
    ``int_power``: ``r = 1; while e: if e & 1: r *= x; e >>= 1; x *= x``, inverted for a negative exponent), else
    ``pow``."""
    if not isinstance(exponent, (int, np.integer)) or isinstance(exponent, bool):
        return base**exponent
    e = int(exponent)
    if abs(e) > 0x10000:
        return math.pow(base, float(e))
    invert, e = e < 0, abs(e)
    r = 1 if isinstance(base, (int, np.integer)) and not invert else 1.0
    x = base
    while e != 0:
        if e & 1:
            r *= x
        e >>= 1
        x *= x
    return 1.0 / r if invert else r


class _PowerToNumba(ast.NodeTransformer):
    """``a ** b`` and ``a **= b`` as ``numba_power(a, b)`` (see :func:`interpreted`)."""

    def visit_BinOp(self, node):
        self.generic_visit(node)
        if isinstance(node.op, ast.Pow):
            call = ast.Call(ast.Name(_POWER, ast.Load()), [node.left, node.right], [])
            return ast.copy_location(call, node)
        return node

    def visit_AugAssign(self, node):
        self.generic_visit(node)
        if isinstance(node.op, ast.Pow) and isinstance(node.target, ast.Name):
            value = ast.Call(ast.Name(_POWER, ast.Load()), [ast.Name(node.target.id, ast.Load()), node.value], [])
            return ast.copy_location(ast.Assign([node.target], value), node)
        return node


_POWER = "_dynstall_numba_power"


#: Opcodes and ``BINARY_OP`` arguments of ``**`` and ``**=`` (``BINARY_OP`` from Python 3.11, the two opcodes before).
_POWER_OPCODES = {dis.opmap[n] for n in ("BINARY_POWER", "INPLACE_POWER") if n in dis.opmap}
_BINARY_OP = dis.opmap.get("BINARY_OP")
_POWER_ARGS = {i for i, (_, sym) in enumerate(getattr(dis, "_nb_ops", ())) if sym in ("**", "**=")}


def _has_power(code: types.CodeType) -> bool:
    """Whether ``code`` (or a code object nested in it) evaluates ``**`` or ``**=`` (read from its bytecode)."""
    raw = code.co_code
    for k in range(0, len(raw), 2):
        op = raw[k]
        if op in _POWER_OPCODES or (op == _BINARY_OP and raw[k + 1] in _POWER_ARGS):
            return True
    return any(_has_power(c) for c in code.co_consts if isinstance(c, types.CodeType))


def _plain_copy(py, scope: dict):
    """``py`` bound to ``scope``: its own code object when it has no power, else rebuilt from its source with the
    powers as numba computes them (its own code object too when the source cannot be read: the powers then as
    Python computes them).  Reusing the code object skips reading and compiling the source, most of the cost of
    :func:`interpreted`."""
    if py.__closure__ is None and _has_power(py.__code__):
        try:
            lines, first = inspect.getsourcelines(py)
            tree = ast.parse(textwrap.dedent("".join(lines)))
            fdef = tree.body[0]
            if isinstance(fdef, ast.FunctionDef) and fdef.name == py.__name__:
                fdef.decorator_list = []
                tree = ast.fix_missing_locations(_PowerToNumba().visit(tree))
                ast.increment_lineno(tree, first - 1)
                scope[_POWER] = numba_power
                exec(compile(tree, py.__code__.co_filename, "exec", dont_inherit=True), scope)  # noqa: S102
                copy = scope.pop(py.__name__)
                copy.__defaults__, copy.__kwdefaults__ = py.__defaults__, py.__kwdefaults__
                return copy
        except (OSError, TypeError, SyntaxError, IndexError):
            pass
    return types.FunctionType(py.__code__, scope, py.__name__, py.__defaults__, py.__closure__)


def _interpreted(fn, done: dict):
    py = getattr(fn, "py_func", None)
    if py is None or not hasattr(py, "__code__"):
        return fn
    if id(fn) in done:
        return done[id(fn)]
    scope = dict(py.__globals__)
    names: set[str] = set()
    codes = [py.__code__]
    while codes:
        code = codes.pop()
        names.update(code.co_names)
        codes.extend(c for c in code.co_consts if isinstance(c, types.CodeType))
    own = scope.get(py.__name__)
    copy = _plain_copy(py, scope)
    if own is not None:
        scope[py.__name__] = own  # (exec defined the copy under the function's own name)
    done[id(fn)] = copy
    for name in names:
        obj = scope.get(name)
        if obj is not None and hasattr(obj, "py_func"):
            scope[name] = _interpreted(obj, done)
    return copy


def is_loaded(fn, args) -> bool:
    """Whether this process holds the compiled version of ``fn`` for ``args`` (a call neither compiles nor loads
    from the disk cache); True when nothing is compiled (``DYNSTALL_NO_JIT``) or ``fn`` is not compiled."""
    if NO_JIT or not hasattr(fn, "py_func"):
        return True
    try:
        return tuple(fn.typeof_pyval(a) for a in args) in fn.overloads
    except Exception:  # numba internals of another version
        return True


def is_compiled(fn, args) -> bool:
    """Whether calling the compiled function ``fn`` with ``args`` runs without compiling: this process has that
    version already, or numba's disk cache has it (for this machine, numba and the function's current source).

    True when nothing is compiled (``DYNSTALL_NO_JIT``) and when numba's cache cannot be inspected (another numba
    layout): the caller then compiles as it would have.
    """
    if is_loaded(fn, args):
        return True
    try:
        sig = tuple(fn.typeof_pyval(a) for a in args)
        cache = fn._cache
        if not getattr(cache, "_enabled", False):
            return False
        key = cache._index_key(sig, fn.targetctx.codegen())
        return key in cache._cache_file._load_index()
    except Exception:  # numba internals of another version
        return True
