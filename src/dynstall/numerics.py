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


def jit_callee(fn):
    """As :func:`jit`, for a function called from compiled code only: compiled without the wrappers that let
    Python and C call its machine code (numba's ``no_cpython_wrapper`` and ``no_cfunc_wrapper``), most of the
    compiled code of a small function (0.2 billion instructions each at a first run, Zen 3 VM).  A call from
    Python runs the function as plain Python (:func:`interpreted`: the same numbers) instead of the machine
    code, which has no entry for it."""
    if NO_JIT:
        fn.py_func = fn
        return fn
    disp = _CalleeDispatcher(
        py_func=fn,
        locals={},
        targetoptions={"nopython": True, "nogil": True, "no_cpython_wrapper": True, "no_cfunc_wrapper": True},
    )
    disp.enable_caching()
    return disp


class _CalleeDispatcher(numba.core.registry.CPUDispatcher):
    """The dispatcher of :func:`jit_callee`: compiled callers call its machine code; Python calls its
    interpreted copy."""

    def __call__(self, *args, **kwargs):
        fn = self.__dict__.get("_interpreted")
        if fn is None:
            fn = self._interpreted = interpreted(self)
        return fn(*args, **kwargs)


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


def inlined(fn, **constants):
    """A copy of the compiled function ``fn`` that numba inlines into its compiled callers (``inline="always"``):
    its code is compiled as part of each caller, never on its own (so it has no disk cache of its own; the
    callers' cache keys must follow its source).  ``fn`` itself when it is inlined by numba already (and no
    ``constants`` are given) or nothing is compiled (``DYNSTALL_NO_JIT``).

    ``constants``: module globals of ``fn`` that the copy reads with other values.  numba reads a global as a
    compile-time constant and drops the branches a constant condition rules out before it inlines, so
    ``inlined(step, STARTS=False)`` is the step without its steady start (:data:`dynstall.models.base.STARTS`).
    """
    if NO_JIT or (not constants and getattr(fn, "targetoptions", {}).get("inline") == "always"):
        return fn
    py = fn.py_func
    if constants:
        missing = sorted(set(constants) - set(py.__globals__))
        if missing:
            raise TypeError(f"{py.__qualname__} has no module constant {', '.join(missing)} to replace")
        scope = {**py.__globals__, **constants}
        py = types.FunctionType(py.__code__, scope, py.__name__, py.__defaults__, py.__closure__)
    return numba.njit(nogil=True, inline="always")(py)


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


#: Operation orders of the one RK4 (:func:`_rk4_stages`).  ``RK4_TEXTBOOK``: stages ``x + (h/2) k``, ``x + h k`` with
#: ``k = F`` and the update ``x + (h/6)(k1 + 2 k2 + 2 k3 + k4)`` (Hairer, Nørsett & Wanner 1993, Sec. II.1).
#: ``RK4_OPENFAST``: OpenFAST UnsteadyAero's ``UA_RK4`` order, ``k = h F``, stages ``x + 0.5 k``, ``x + k``, the update
#: ``x + (k1 + 2 k2 + 2 k3 + k4)/6``.  The same method; the two orders round differently (by up to about 1e-12 in a
#: model's outputs), so each caller keeps the order its outputs were defined with.
RK4_TEXTBOOK, RK4_OPENFAST = False, True


def _rk4_stages(openfast_order: bool, rows_given: bool):
    """The one RK4 of the package, specialized to an operation order and a kind of stage input (the arguments
    are constants of the function returned, so numba drops the branches of the other cases before it inlines
    the function: :data:`rk4_row_stages` and :data:`rk4_ua_stages`).

    One step ``h`` of the classical fourth-order Runge–Kutta method for ``x' = F(x, f(t))``, in place (Kutta 1901,
    "Beitrag zur näherungsweisen Integration totaler Differentialgleichungen", *Z. Math. Phys.* 46; Hairer,
    Nørsett & Wanner 1993, *Solving Ordinary Differential Equations I*, Sec. II.1, Table 1.2, "the" Runge–Kutta
    method), with the input ``f`` at the start (``c = 0``), the middle (``c = 1/2``, stages 2 and 3) and the end
    (``c = 1``) of the step::

        k1 = F(x, f(0))    k2 = F(x + h k1 / 2, f(1/2))    k3 = F(x + h k2 / 2, f(1/2))    k4 = F(x + h k3, f(1))
        x <- x + (h / 6) (k1 + 2 k2 + 2 k3 + k4)

    The function returned is ``(rhs, stage_input, p, aux, x, x_off, w, t_off, k_off, n, n_adv, h)``.  Offsets into
    flat arrays, nothing allocated: the state is ``x[x_off : x_off + n]``, the stage state ``w[t_off : t_off + n]``
    and the four stage derivatives ``w[k_off + j n : k_off + (j + 1) n]``, ``j = 0..3`` (``w`` may be ``x``
    itself: the work slots of a model's state vector).  A stage calls ``rhs(p, xs, f, dx)``, which writes ``F``
    at the stage state ``xs`` and the input ``f`` into ``dx`` (views of ``w``; ``p``: its constants).  With
    ``rows_given`` the inputs are given rows, ``aux = (f0, fm, f1)`` at the start, the middle and the end of the
    step (``stage_input`` unused: ``None``); otherwise ``f = stage_input(aux, c)`` forms the input at fraction
    ``c`` of the step from the caller's ``aux``.  Only the first ``n_adv`` states are updated (the others are the
    caller's: stored inputs, discrete states).

    ``openfast_order`` (:data:`RK4_TEXTBOOK` or :data:`RK4_OPENFAST`):

    * ``RK4_OPENFAST``, OpenFAST UnsteadyAero's ``UA_RK4`` (``modules/aerodyn/src/UnsteadyAero.f90``): ``k = h F``
      stored, stages ``x + 0.5 k`` and ``x + k``, update ``x + (k1 + 2 k2 + 2 k3 + k4) / 6``.
    * ``RK4_TEXTBOOK``: ``k = F``, stages ``x + (h/2) k`` and ``x + h k``, update ``x + (h/6)(k1 + 2 k2 + 2 k3 +
      k4)``, as in :mod:`dynstall.integrate`'s Python twin.

    The four stages run as one loop, so that ``rhs`` (inlined into the loop, as the HGM right-hand side is) is
    compiled once.  ``rhs`` is called from this loop itself: a helper inlined into the loop that took ``p`` (a
    kernel tuple of some twenty arrays) would take a reference to each of its arrays at every stage, which made
    a Larsen step 20 % slower.  Inlined into its callers (:func:`jit_inline`): the offsets and ``n`` are then
    constants of the caller, folded by LLVM, and ``rhs`` and ``stage_input`` are the caller's own global
    functions, called (or inlined) directly; a compiled function passed on as an argument to a compiled call would
    keep its caller out of numba's disk cache (a "dynamic global").  The two cases are fixed when the function is
    made rather than by arguments because numba copies the whole function into every caller before it drops the
    branches a literal argument rules out: the specialized function inlines in about half the time.
    """

    def rk4_stages(rhs, stage_input, p, aux, x, x_off, w, t_off, k_off, n, n_adv, h):
        """One RK4 step in the operation order and with the stage input fixed by ``_rk4_stages`` (whose docstring
        gives the arguments)."""
        for i in range(n):
            w[t_off + i] = x[x_off + i]
        for j in range(4):
            ko = k_off + n * j
            if rows_given:
                f = aux[0] if j == 0 else (aux[2] if j == 3 else aux[1])
            else:
                f = stage_input(aux, 0.0 if j == 0 else (1.0 if j == 3 else 0.5))  # input time fraction of the stage
            rhs(p, w[t_off : t_off + n], f, w[ko : ko + n])
            if openfast_order:
                for i in range(n):
                    w[ko + i] *= h
                    if j < 2:
                        w[t_off + i] = x[x_off + i] + 0.5 * w[ko + i]
                    elif j == 2:
                        w[t_off + i] = x[x_off + i] + w[ko + i]
            elif j < 3:
                a = h if j == 2 else 0.5 * h
                for i in range(n):
                    w[t_off + i] = x[x_off + i] + a * w[ko + i]
        k2, k3, k4 = k_off + n, k_off + 2 * n, k_off + 3 * n
        if openfast_order:
            for i in range(n_adv):
                x[x_off + i] = x[x_off + i] + (w[k_off + i] + 2.0 * w[k2 + i] + 2.0 * w[k3 + i] + w[k4 + i]) / 6.0
        else:
            for i in range(n_adv):
                x[x_off + i] += (h / 6.0) * (w[k_off + i] + 2.0 * w[k2 + i] + 2.0 * w[k3 + i] + w[k4 + i])

    return rk4_stages


#: :func:`_rk4_stages` in the textbook order with given input rows ``aux = (f0, fm, f1)`` (``stage_input``:
#: ``None``): the step of the rotorcraft models (:func:`dynstall.models._rotorcraft.rk4_input_step`: Snel, IAG,
#: Larsen), the ONERA family's sub-steps and the section structures of :mod:`dynstall.aeroelastic` (the typical
#: and the elastic section), whose outputs are defined with it; :func:`rk4_step` on whole arrays.
rk4_row_stages = jit_inline(_rk4_stages(RK4_TEXTBOOK, rows_given=True))

#: :func:`_rk4_stages` in OpenFAST's ``UA_RK4`` order with a ``stage_input`` function: the HGM family
#: (:func:`dynstall.models.hgm.ua_cont_step`: ``hgm``, ``hgm-vortex``, ``oye``, ``ateflap``, and the RK4 start of its
#: ABM4), for parity with OpenFAST's outputs.
rk4_ua_stages = jit_inline(_rk4_stages(RK4_OPENFAST, rows_given=False))


@jit_inline
def rk4_step(deriv, p, x, h, f0, fm, f1, n_adv):
    """One step ``h`` of the classical RK4 for ``x' = F(x, f(t))``, in place, on whole arrays: :data:`rk4_row_stages`
    (textbook order), its stages in one work array of the step.

    ``deriv(p, x, f, dx)`` writes ``F`` into ``dx`` (``p``: its constants); the input ``f`` is ``f0`` at the start
    of the step, ``fm`` at its middle and ``f1`` at its end.  Only the first ``n_adv`` states are updated.  The
    package's own steps call :data:`rk4_row_stages` directly (one inlined function less to compile).
    """
    n = x.shape[0]
    w = np.empty(5 * n)  # the stage state, then k1 .. k4
    rk4_row_stages(deriv, None, p, (f0, fm, f1), x, 0, w, 0, n, n, n_adv, h)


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
