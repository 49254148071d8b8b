"""Ericsson & Reding quasi-steady time-lag model of unsteady airfoil stall, in time-domain form.

L. E. Ericsson and J. P. Reding, "Unsteady airfoil stall, review and extension" (J. Aircraft 8(8), 1971;
equation numbers ``ER (n)`` below are the paper's).  The model is incompressible and quasi-steady: all time
history is lumped into discrete past events.

1. **Vortex-wake lag** (below stall, ER (1)): ``C(t) = C(alpha_o) + C_alpha {theta(t) - eps [theta(t) -
   theta(t - Dt_w)]}``, ``Dt_w = c Dxi_w / U``, ``eps = 0.5``, ``Dxi_w = 3`` chords (fitted by Ericsson & Reding
   to the von Kármán–Sears theory).  For harmonic motion it gives ER (2) (:func:`wake_response`); ER (3) is their
   simplified fit (:func:`wake_response_fit`).
2. **Accelerated-flow stall delay** (ER (15)): ``Delta alpha_s = (c alpha_dot / U) Dxi_a``, an equivalent time lag
   ``Dt_a = Dxi_a c / U`` of the separated-flow characteristics, ``Dxi_a = 2`` chords ("representative", range 1 to
   9); the same delay for separation on the upstroke and reattachment on the downstroke ("complete antisymmetry"
   for turbulent trailing-edge stall); applied above static stall only, the switch faired out over 2 deg.
3. **Pitch-rate camber and apparent mass** (ER (4)-(6)).

Time-domain form (how the paper's graphical construction, its Fig. 8, is put into a recursion)
----------------------------------------------------------------------------------------------
At each step, with ``alpha`` the quarter-chord angle, ``q = theta_dot c / U`` and ``s`` the distance travelled in
chords (``ds = U dt / c``, so the lags follow the travelled distance when the speed varies):

* *delayed angle* of the separated-flow characteristics (``stall_lag = "rate"``, the default):
  ``alpha_d = alpha - w Dxi_a c alpha_dot / U`` (ER (15): the lag as the angle it is worth at the current pitch
  rate, which gives the steady values at the loop extremes where ``alpha_dot = 0``, as Ericsson & Reding require;
  ``stall_lag = "delay"`` uses ``alpha(s - Dxi_a)`` itself).  ``w`` fairs the lag in over ``fairing_deg`` centred
  on the static stall angle ``alpha_ss``, evaluated at the larger of ``alpha`` and the fully delayed angle, so that
  the lag starts at static stall on the upstroke and lasts down to ``alpha_ss - Delta alpha_s`` on the downstroke
  (ER text: "separated-flow camber effects are used down to the stall point alpha_s - Delta alpha_s");
* *instantaneous characteristics*: the static polar evaluated at the delayed angle, plus the attached-flow part
  of the angle difference weighted by the static separation point ``f = f_st(alpha_d)`` (``Polar.separation('cn')``):
  ``C_N,i = C_N,st(alpha_d) + f C_Nalpha (alpha_hat - alpha_d)`` with ``alpha_hat = alpha + (1/4 + C_Lsigma/C_Lalpha)
  q`` (ER (4c), (5b): ``alpha~ = theta + (1/2 - xi_o) q`` is the mid-chord angle ``alpha + q/4``; ER (4a) adds the
  pitch-rate camber ``sigma = q`` with slope ``C_Lsigma``; thin-airfoil theory gives ``C_Lsigma/C_Lalpha = 1/4``, so
  that ``alpha_hat`` is the 3/4-chord angle).  In attached flow (``f = 1``) this is the linear characteristic of the
  actual angle (the Re -> infinity upstroke curve continued past static stall, so lift overshoots by
  ``C_Nalpha Delta alpha_s``, ER Fig. 6a); in separated flow it is the static characteristic delayed by ``Dt_a``.
  ``C_C,i = C_C,st(alpha_d)``, ``C_M,i = C_M,st(alpha_d) + f C_msigma q`` (ER (4b) about the quarter chord, where
  the lift term vanishes; thin-airfoil ``C_msigma = -pi/8``);
* *wake lag* of ER (1) applied to each instantaneous characteristic:
  ``C(t) = C_i(t) - eps [C_i(t) - C_i(s - Dxi_w)]``, the past value from a ring buffer of the history in the state
  vector (stored every ``max lag / (N_HIST - 8)`` chords and interpolated linearly);
* *apparent mass* (ER (6), not lagged), written with the quarter-chord inputs so that any pitch axis and plunge are
  covered: ``C_N,am = (pi/2)(c/U)(alpha_dot + q_dot/4)`` (ER (6a), (6c), (6d)) and ``C_M,am = -(pi/8) c alpha_dot /
  U - (3 pi/64)(c/U) q_dot`` (ER (6e), (6f) about the quarter chord; derivation in docs/ericsson.md).
* ``C_L = C_N cos alpha + C_C sin alpha``, ``C_D = C_N sin alpha - C_C cos alpha + C_D0``.

What is left out: Ericsson & Reding use two static curves (the Re -> infinity curve on the upstroke and the Re -> 0
curve for reattachment); with one static polar both are the same curve (``reattach_offset_deg`` lowers the
reattachment stall angle if a user knows it).  The separated-flow camber effect "from static experimental data" is
not available from a single polar and is omitted.  Compressibility is not modelled (ER: incompressible).

At constant angle the model settles exactly onto the static polar (C_N, C_C, C_M by linear table interpolation;
C_L, C_D projected from them).  The steady initialisation fills the history, so a run starts without transient.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..numerics import interp2, jit, lerp, mach_weight
from .base import (
    SPEED_FLOOR,
    U_ALPHA,
    U_ALPHA_DOT,
    U_DT,
    U_MACH,
    U_Q,
    U_Q_DOT,
    U_SPEED,
    Y_CC,
    Y_CD,
    Y_CL,
    Y_CM,
    Y_CN,
    Y_F,
    Model,
    Parameters,
    kernel_tuple,
    kernel_values,
    param,
)

DEG = math.pi / 180.0
#: Entries of the history ring buffer (per channel).
N_HIST = 256
#: Codes of ``stall_lag`` in the kernel tuple (``lag_mode``).
LAG_RATE, LAG_DELAY = 0, 1


# ============================================================================ closed forms (ER (2), (3))
def wake_response(omega_bar, eps: float = 0.5, dxi_w: float = 3.0):
    """Amplitude ratio ``A/A_o`` and phase lag ``phi`` [rad] of the lumped wake lag for harmonic motion, ER (2).

    ``omega_bar = omega c / U`` (= 2 k); ``Delta phi = omega_bar Dxi_w`` (ER (2d)).
    """
    dphi = np.asarray(omega_bar, dtype=float) * dxi_w
    re = 1.0 - eps * (1.0 - np.cos(dphi))
    im = eps * np.sin(dphi)
    return np.hypot(re, im), np.arctan2(im, re)


def wake_response_fit(omega_bar):
    """Ericsson & Reding's simplified fit ER (3) of the wake lag: ``(A/A_o, phi [rad])``.

    As printed: ``A/A_o = 1`` and ``phi = 1.5 omega_bar`` below ``omega_bar = 0.16``;
    ``0.475 [1 + (10 omega_bar)^-1/2]`` and 14 deg above.  (The fit jumps at 0.16: 1.0 -> 0.8505 and 0.24 rad ->
    14 deg; tests/test_ericsson.py.)
    """
    w = np.asarray(omega_bar, dtype=float)
    high = w >= 0.16
    amp = np.where(high, 0.475 * (1.0 + 1.0 / np.sqrt(10.0 * np.where(high, w, 1.0))), 1.0)
    phi = np.where(high, 14.0 * DEG, 1.5 * w)
    return amp, phi


# ============================================================================ parameters
@dataclass(frozen=True, kw_only=True)
class EricssonParameters(Parameters):
    """Parameters of the Ericsson & Reding model (distances in chords of travel)."""

    eps: float = param(
        0.5, "-", "wake downwash factor eps_alpha, ER (1) (0.5 fits von Karman-Sears)", lo=0.0, hi=1.0, kernel="scalar"
    )
    dxi_w: float = param(
        3.0,
        "chords",
        "wake lag distance Dxi_w, ER (1) (3 fits von Karman-Sears)",
        lo=0.0,
        lo_open=True,
        hi=50.0,
        kernel="scalar",
    )
    dxi_a: float = param(
        2.0,
        "chords",
        "accelerated-flow equivalent time lag Dxi_a, ER (15) (2 representative; 1-9)",
        lo=0.0,
        hi=50.0,
        kernel="scalar",
    )
    sigma_ratio: float = param(
        0.25,
        "-",
        "pitch-rate camber slope C_Lsigma/C_Lalpha, ER (4a) (thin-airfoil theory 1/4)",
        lo=-1.0,
        hi=2.0,
        kernel="scalar",
    )
    cm_sigma: float = param(
        -math.pi / 8,
        "-",
        "pitch-rate camber moment slope C_msigma about c/4, ER (4b) (thin-airfoil theory -pi/8)",
        lo=-2.0,
        hi=2.0,
        kernel="scalar",
    )
    alpha_ss_deg: float = param(
        15.0,
        "deg",
        "static stall angle, positive side (default: angle of max static C_L)",
        lo=-30.0,
        hi=60.0,
        kernel="per_mach",
        kernel_name="alpha_ss",
    )
    alpha_ss_neg_deg: float = param(
        -15.0,
        "deg",
        "static stall angle, negative side (angle of min static C_L)",
        lo=-60.0,
        hi=30.0,
        kernel="per_mach",
        kernel_name="alpha_ss_neg",
    )
    reattach_offset_deg: float = param(
        0.0,
        "deg",
        "reattachment stall angle below alpha_ss (a second, Re -> 0 static curve; 0: one polar)",
        lo=0.0,
        hi=30.0,
        kernel="scalar",
        kernel_name="reattach",
    )
    fairing_deg: float = param(
        2.0,
        "deg",
        "angle over which the accelerated-flow lag is faired in (ER: 2 deg)",
        lo=0.0,
        lo_open=True,
        hi=20.0,
        kernel="scalar",
        kernel_name="fair",
    )
    stall_lag: str = param(
        "rate",
        doc="accelerated-flow lag as the angle it is worth at the current rate, alpha - Dxi_a c alpha_dot/U ('rate', "
        "steady at the loop extremes) or the delayed angle alpha(s - Dxi_a) ('delay')",
        choices=("rate", "delay"),
        kernel="enum",
        kernel_name="lag_mode",
        kernel_values={"rate": LAG_RATE, "delay": LAG_DELAY},
    )
    wake_lag: bool = param(
        True, doc="vortex-wake lag ER (1) on", choices=(True, False), kernel="enum", kernel_name="wake"
    )
    apparent_mass: bool = param(
        True, doc="apparent-mass terms ER (6) on", choices=(True, False), kernel="enum", kernel_name="am"
    )

    def check(self) -> None:
        if not self.alpha_ss_neg_deg < self.alpha_ss_deg:
            from ..errors import ParameterError

            raise ParameterError(
                f"need alpha_ss_neg_deg < alpha_ss_deg, got {self.alpha_ss_neg_deg:g} and {self.alpha_ss_deg:g}"
            )


#: The packed parameters: the static characteristics of the polar family per Mach number of ``mach_grid`` (tables
#: ``[n_mach, n_alpha]`` on ``alpha_grid`` [rad]; ``f_table`` the separation point of ``C_N``, ``cn_alpha`` and
#: ``alpha0`` its slope and zero-lift angle), the fields declared with the parameters (``param(kernel=...)``: the
#: lag constants, the stall angles per Mach and the angles in radians, the options as codes), the history sampling
#: distance ``hstore`` [chords] and whether the tables span the full circle.
EricssonKernel = kernel_tuple(
    "EricssonKernel",
    EricssonParameters,
    __name__,
    before=(
        ("mach_grid", np.ndarray),
        ("chord", float),
        ("alpha_grid", np.ndarray),
        ("cn_table", np.ndarray),
        ("cc_table", np.ndarray),
        ("cm_table", np.ndarray),
        ("f_table", np.ndarray),
        ("cn_alpha", np.ndarray),
        ("alpha0", np.ndarray),
        ("cd0", np.ndarray),
    ),
    after=(("hstore", float), ("full_circle", int)),
)


# ============================================================================ state layout
S_S, S_HEAD, S_SLAST, S_ALPHA_PREV, S_U_PREV = range(5)
B0 = 8  # first history entry
CH_S, CH_A, CH_N, CH_C, CH_M = range(5)
N_CH = 5
N_STATES = B0 + N_CH * N_HIST
(Y_ALPHA_D, Y_LAG_W, Y_CN_INST, Y_CN_WAKE, Y_CN_AM) = range(6, 11)
DIAGNOSTICS = ("alpha_d", "lag_weight", "cn_inst", "cn_wake", "cn_am")


@jit
def _hist(x, ch, k):
    return x[B0 + ch * N_HIST + k]


@jit
def _lagged(x, ch, s_target, s_now, v_now):
    """Value of history channel ``ch`` at travelled distance ``s_target`` (linear between stored samples; the
    current, not yet stored, sample closes the record; the oldest sample is held before the record starts)."""
    head = int(x[S_HEAD])
    s_head = _hist(x, CH_S, head)
    if s_target >= s_head:
        if s_now - s_head <= 1e-15:
            return v_now
        t = (s_target - s_head) / (s_now - s_head)
        return _hist(x, ch, head) + min(t, 1.0) * (v_now - _hist(x, ch, head))
    k = head
    for _ in range(N_HIST - 1):
        km = k - 1 if k > 0 else N_HIST - 1
        s_k = _hist(x, CH_S, km)
        if s_k <= s_target:
            s_k1 = _hist(x, CH_S, k)
            t = (s_target - s_k) / (s_k1 - s_k) if s_k1 > s_k else 1.0
            return _hist(x, ch, km) + t * (_hist(x, ch, k) - _hist(x, ch, km))
        k = km
    return _hist(x, ch, k)


@jit
def _store(x, s, a, cn, cc, cm, hstore, force):
    """Append a sample to the history when the distance since the last stored one reaches ``hstore``."""
    if not force and s - x[S_SLAST] < hstore:
        return
    head = (int(x[S_HEAD]) + 1) % N_HIST
    x[S_HEAD] = head
    x[B0 + CH_S * N_HIST + head] = s
    x[B0 + CH_A * N_HIST + head] = a
    x[B0 + CH_N * N_HIST + head] = cn
    x[B0 + CH_C * N_HIST + head] = cc
    x[B0 + CH_M * N_HIST + head] = cm
    x[S_SLAST] = s


@jit
def _smoothstep(z):
    if z <= 0.0:
        return 0.0
    if z >= 1.0:
        return 1.0
    return z * z * (3.0 - 2.0 * z)


@jit
def _lag_weight(kp, a, a_full, a_ss, a_ss_neg, alpha0, decreasing):
    """Fairing of the accelerated-flow lag: 0 below static stall, 1 above, over ``fair`` (ER text after (15)).

    Evaluated at the larger (in the stall direction) of the current and the fully delayed angle; on the way back
    the stall angle is lowered by ``reattach`` (a Re -> 0 reattachment curve, ER Discussion).
    """
    off = kp.reattach if decreasing else 0.0
    pos = max(a, a_full) - alpha0
    neg = min(a, a_full) - alpha0
    w_pos = _smoothstep((pos - (a_ss - off - alpha0) + 0.5 * kp.fair) / kp.fair)
    w_neg = _smoothstep(((a_ss_neg + off - alpha0) - neg + 0.5 * kp.fair) / kp.fair)
    return max(w_pos, w_neg)


@jit
def _static(kp, a, table, im, wm):
    if kp.full_circle == 1:
        a = (a + math.pi) % (2.0 * math.pi) - math.pi
    return interp2(a, kp.alpha_grid, table, im, wm)


@jit
def er_step(kp, x, u, y):
    """Advance the Ericsson & Reding model by one input row ``u`` (``dt = 0``: steady state); outputs into ``y``."""
    alpha = u[U_ALPHA]
    adot = u[U_ALPHA_DOT]
    q = u[U_Q]
    qdot = u[U_Q_DOT]
    speed = max(u[U_SPEED], SPEED_FLOOR)
    dt = u[U_DT]
    first = dt <= 0.0
    c_over_u = kp.chord / speed
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    cn_alpha = lerp(kp.cn_alpha, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    a_ss = lerp(kp.alpha_ss, im, wm)
    a_ss_neg = lerp(kp.alpha_ss_neg, im, wm)

    # travelled distance in chords (trapezoidal ds = U dt / c): the lags are distances, ER (1) Dt = c Dxi / U
    s = x[S_S] + (0.0 if first else 0.5 * (x[S_U_PREV] + speed) * dt / kp.chord)
    x[S_S] = s
    x[S_U_PREV] = speed

    # accelerated-flow delayed angle, ER (15): Delta alpha_s = (c alpha_dot / U) Dxi_a
    if kp.lag_mode == LAG_RATE or first:
        a_full = alpha - kp.dxi_a * c_over_u * adot
    else:
        a_full = _lagged(x, CH_A, s - kp.dxi_a, s, alpha)
    decreasing = (alpha - alpha0) * adot < 0.0  # |alpha - alpha0| decreasing: reattachment side of the loop
    w = _lag_weight(kp, alpha, a_full, a_ss, a_ss_neg, alpha0, decreasing) if kp.dxi_a > 0.0 else 0.0
    a_d = alpha - w * (alpha - a_full)

    # instantaneous characteristics: static polar at the delayed angle + attached part of the angle difference,
    # ER (4a)-(4c), (5b)-(5c); alpha_hat = alpha + (1/4 + C_Lsigma/C_Lalpha) q (3/4-chord angle for thin airfoils)
    f = _static(kp, a_d, kp.f_table, im, wm)
    alpha_hat = alpha + (0.25 + kp.sigma_ratio) * q
    cn_i = _static(kp, a_d, kp.cn_table, im, wm) + f * cn_alpha * (alpha_hat - a_d)
    cc_i = _static(kp, a_d, kp.cc_table, im, wm)
    cm_i = _static(kp, a_d, kp.cm_table, im, wm) + f * kp.cm_sigma * q  # ER (4b) about c/4

    # vortex-wake lag, ER (1): C = C_i - eps [C_i(t) - C_i(t - Dt_w)]
    if first:
        for k in range(N_HIST):
            x[B0 + CH_S * N_HIST + k] = s - (N_HIST - 1 - k) * kp.hstore
            x[B0 + CH_A * N_HIST + k] = alpha
            x[B0 + CH_N * N_HIST + k] = cn_i
            x[B0 + CH_C * N_HIST + k] = cc_i
            x[B0 + CH_M * N_HIST + k] = cm_i
        x[S_HEAD] = N_HIST - 1
        x[S_SLAST] = s
    cn = cn_i
    cc = cc_i
    cm = cm_i
    if kp.wake == 1:
        s_w = s - kp.dxi_w
        cn = cn_i - kp.eps * (cn_i - _lagged(x, CH_N, s_w, s, cn_i))
        cc = cc_i - kp.eps * (cc_i - _lagged(x, CH_C, s_w, s, cc_i))
        cm = cm_i - kp.eps * (cm_i - _lagged(x, CH_M, s_w, s, cm_i))
    cn_wake = cn - cn_i
    _store(x, s, alpha, cn_i, cc_i, cm_i, kp.hstore, False)

    # apparent mass, ER (6a), (6c)-(6f) with quarter-chord inputs (docs/ericsson.md)
    cn_am = 0.0
    if kp.am == 1:
        cn_am = 0.5 * math.pi * c_over_u * (adot + 0.25 * qdot)
        cm = cm - 0.125 * math.pi * c_over_u * adot - (3.0 * math.pi / 64.0) * c_over_u * qdot
    cn = cn + cn_am

    ca = math.cos(alpha)
    sa = math.sin(alpha)
    y[Y_CN] = cn
    y[Y_CC] = cc
    y[Y_CL] = cn * ca + cc * sa
    y[Y_CD] = cn * sa - cc * ca + lerp(kp.cd0, im, wm)
    y[Y_CM] = cm
    y[Y_F] = f
    y[Y_ALPHA_D] = a_d
    y[Y_LAG_W] = w
    y[Y_CN_INST] = cn_i
    y[Y_CN_WAKE] = cn_wake
    y[Y_CN_AM] = cn_am
    x[S_ALPHA_PREV] = alpha


def static_stall_angles(polar) -> tuple[float, float]:
    """Static stall angles [deg]: the angles of max and min static C_L within 30 deg of the zero-lift angle."""
    a = polar.alpha
    a0 = polar.alpha0
    pos = np.flatnonzero((a > a0) & (a <= a0 + 30 * DEG))
    neg = np.flatnonzero((a < a0) & (a >= a0 - 30 * DEG))
    hi = float(a[pos[np.argmax(polar.cl[pos])]]) if pos.size else a0 + 15 * DEG
    lo = float(a[neg[np.argmin(polar.cl[neg])]]) if neg.size else a0 - 15 * DEG
    return hi / DEG, lo / DEG


class Ericsson(Model):
    """Ericsson & Reding quasi-steady time-lag model (registry name ``ericsson``), time-domain form.

    At constant angle the loads are the static polar's (C_N, C_C, C_M interpolated linearly in the table, C_L and
    C_D projected from them, so those two differ from a linear interpolation of the tabulated C_L, C_D by less
    than 1e-4 between table points).
    """

    steady_tolerance = {"cn": 1e-9, "cm": 1e-9, "cl": 2e-4, "cd": 2e-4}

    name = "ericsson"
    title = "Ericsson & Reding quasi-steady time-lag model (wake lag, accelerated-flow stall delay)"
    family = "Ericsson"
    references = (
        "L. E. Ericsson and J. P. Reding, Unsteady airfoil stall, review and extension, J. Aircraft 8(8):609-616, 1971",
    )
    kind = "discrete"
    Parameters = EricssonParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("alpha_ss_deg", "alpha_ss_neg_deg")
    step = staticmethod(er_step)

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> EricssonParameters:
        """Static stall angles from the polar (:func:`static_stall_angles`); Ericsson & Reding's constants."""
        if polar is None:
            return cls.Parameters()
        hi, lo = static_stall_angles(polar)
        return cls.Parameters().replace(alpha_ss_deg=hi, alpha_ss_neg_deg=lo)

    def pack(self) -> EricssonKernel:
        from ..errors import PolarError

        p = self.parameters
        fam = self.family
        if fam is None:
            raise PolarError("the ericsson model needs a static polar (it evaluates the static characteristics)")
        seps = [pol.separation("cn") for pol in fam.polars]
        grid = np.ascontiguousarray(fam.alpha_grid, dtype=float)
        f_rows = [np.interp(grid, pol.alpha, sp.f) for pol, sp in zip(fam.polars, seps, strict=True)]
        lag_max = max(p.dxi_w, p.dxi_a if p.stall_lag == "delay" else 0.0)
        full = bool(grid[0] <= -math.pi + 0.02 and grid[-1] >= math.pi - 0.02)
        return EricssonKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            alpha_grid=grid,
            cn_table=np.ascontiguousarray(fam.table("cn"), dtype=float),
            cc_table=np.ascontiguousarray(fam.table("cc"), dtype=float),
            cm_table=np.ascontiguousarray(fam.table("cm"), dtype=float),
            f_table=np.ascontiguousarray(np.array(f_rows), dtype=float),
            cn_alpha=np.array([sp.slope for sp in seps], dtype=float),
            alpha0=np.array([sp.alpha0 for sp in seps], dtype=float),
            cd0=np.array([pol.cd0 for pol in fam.polars], dtype=float),
            **kernel_values(p, self.schedule()),  # every parameter declared with param(kernel=...)
            hstore=lag_max / (N_HIST - 8),
            full_circle=1 if full else 0,
        )

    def max_step(self) -> float:
        p = self.parameters
        lags = [v for v in (p.dxi_w, p.dxi_a) if v > 0]
        return min(lags)  # semichords: half the shortest lag distance in chords

    def step_limit_reason(self) -> str:
        return "half the shortest lag distance (Dxi_w, Dxi_a), so that the lagged values are resolved"
