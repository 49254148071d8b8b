"""IAG dynamic stall model (Bangga, Lutz & Arnold 2020; state-space form of Bangga et al. 2023), reconstructed.

The IAG model (University of Stuttgart, Institute of Aerodynamics and Gas Dynamics) is a Beddoes–Leishman type
model for wind-turbine airfoils that stays robust at the large angles of a parked or idling rotor
(``docs/theory/iag.md``).  Its first-order terms in the state-space form of Bangga et al. (2023), the form that
Bladed and QBlade implement, have five states — two attached-flow lags, the pressure lag, the separation lag
and the vortex lift — and Bangga et al. (2020) add a second-order (Snel-type) term for the higher harmonics of
vortex shedding.  What the published descriptions state, and this module implements:

* attached flow: two lags of the three-quarter-chord angle, ``x_i' = -(b_i beta^2/T_u) x_i + (b_i beta^2 A_i/T_u)
  alpha_34`` (``T_u = c/(2U)``, ``beta^2 = 1 - M^2``), ``alpha_E = (1 - A_1 - A_2) alpha_34 + x_1 + x_2``;
  defaults ``A_1 = 0.3``, ``A_2 = 0.7``, ``b_1 = 0.7``, ``b_2 = 0.53`` (Bladed's documented IAG constants);
* a circulatory normal force with the zero-lift angle (camber) and a **sinusoidal** attached curve for high
  angles: ``C_N^C = C_Nalpha sin(alpha_E - alpha0)``; an optional impulsive part ``C_N^I``;
  ``C_N^P = C_N^C + C_N^I``;
* the unsteady viscous normal force by the Kirchhoff relation on the lagged separation point, and a vortex-lift
  state with the decay ``T_v`` and travel time ``T_vl`` (defaults ``T_p = 1.7``, ``T_v = 6``, ``T_vl = 6``);
* the second-order term (2020): a nonlinear oscillator on the normal force with Snel's constants (the
  transcription of :func:`dynstall.models.snel.snel_oscillator`, shared, not repeated).

**Reconstructed** (the equations of the papers could not be read here, only their text; the theory page lists
each item): the pressure lag acting on the angle (``alpha_f = x_3``, ``x_3' = (alpha_E - x_3)/T_p``), the separation
lag ``x_4' = (f_st(alpha_f) - x_4)/T_f`` with ``T_f = 3`` (the Beddoes–Leishman value), ``f_st`` from the static
``C_N`` with the sinusoidal attached curve, the impulsive part as the thin-airfoil apparent-mass term
``pi T_u theta_dot``, the vortex feed (the rate of the Kirchhoff lift loss while the vortex clock, started by
the lagged ``C_N' = C_Nalpha sin(x_3 - alpha0)`` beyond ``C_N1``/``C_N2``, is below ``T_vl``), the vortex moment
``-x_cp C_N^v`` with ``x_cp = 0.2 (1 - cos(pi tau_v/T_vl))`` (Leishman & Beddoes 1989), the chord force and moment
(static ``C_C`` and ``C_M`` at ``alpha_E``, as OpenFAST's UAMod 5 takes ``C_C``), and the forcing of the
second-order term.  **Ours:** the residual ``C_N^s(alpha_E) - ((1 + sqrt f_st)/2)^2 C_N^C`` that makes the
steady state the static polar where the Kirchhoff form cannot reach it (deep stall, reverse flow) and the
``"driven"`` second-order mode.

Integration: fixed-step RK4 of the seven continuous states (inputs linear over the step); the vortex clock and its
onset test are discrete, updated after each step, so the model is registered as discrete.  Steady
initialisation.

References
----------
G. Bangga, T. Lutz and M. Arnold, "An improved second-order dynamic stall model for wind turbine airfoils", Wind
Energy Science 5, 1037-1058, 2020.
G. Bangga, S. Parkinson and W. Collier, "Development and validation of the IAG dynamic stall model in state-space
representation for wind turbine airfoils", Energies 16(10), 3994, 2023.
J. G. Leishman and T. S. Beddoes, "A semi-empirical model for dynamic stall", Journal of the American Helicopter
Society 34(3), 3-17, 1989.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, PolarError
from ..numerics import inlined, jit, lerp, mach_weight, wrap_pi
from ..polar import kirchhoff_f
from ._rotorcraft import rk4_input_step, table_at, table_slope_at
from .base import (
    SPEED_FLOOR,
    STARTS,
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
from .snel import snel_oscillator

DEG = math.pi / 180.0
MODE_OFF, MODE_DRIVEN, MODE_SELF = 0, 1, 2
#: Floor of the separation point in the rate of the Kirchhoff factor (its derivative is singular at f = 0).
F_FLOOR = 1e-4


@dataclass(frozen=True, kw_only=True)
class IAGParameters(Parameters):
    """Parameters of the IAG model (time constants in semichords, ``T = tau c/(2U)``)."""

    cn_alpha: float = param(
        2.0 * math.pi,
        "1/rad",
        "normal-force slope C_Nalpha of the attached range",
        lo=0.0,
        lo_open=True,
        kernel="per_mach",
    )
    alpha0_deg: float = param(
        0.0, "deg", "zero-lift angle (zero of the C_N line)", lo=-30.0, hi=30.0, kernel="per_mach", kernel_name="alpha0"
    )
    cn1: float = param(
        1.3, "-", "critical lagged C_N' for vortex onset, positive side", lo=0.0, lo_open=True, kernel="per_mach"
    )
    cn2: float = param(-1.0, "-", "critical lagged C_N', negative side", hi=0.0, kernel="per_mach")
    a1: float = param(0.3, "-", "attached-flow constant A1", lo=0.0, hi=1.0, kernel="scalar")
    a2: float = param(0.7, "-", "attached-flow constant A2", lo=0.0, hi=1.0, kernel="scalar")
    b1: float = param(0.7, "-", "attached-flow constant b1", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    b2: float = param(0.53, "-", "attached-flow constant b2", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    tau_p: float = param(1.7, "semichords", "pressure lag T_p", lo=0.0, lo_open=True, kernel="scalar")
    tau_f: float = param(3.0, "semichords", "separation lag T_f", lo=0.0, lo_open=True, kernel="scalar")
    tau_v: float = param(6.0, "semichords", "vortex-lift decay T_v", lo=0.0, lo_open=True, kernel="scalar")
    tau_vl: float = param(6.0, "semichords", "vortex travel time T_vl", lo=0.0, lo_open=True, kernel="scalar")
    impulsive: bool = param(
        True, doc="impulsive (apparent-mass) normal force and moment", choices=(True, False), kernel="enum"
    )
    second_order: str = param(
        "off",
        doc="second-order term: 'off' (the first-order state-space model), 'driven' (forced by the departure from "
        "the static normal force, returns to the static polar) or 'self-excited' (the transcription as is)",
        choices=("off", "driven", "self-excited"),
        kernel="enum",
        kernel_name="mode",
        kernel_values={"off": MODE_OFF, "driven": MODE_DRIVEN, "self-excited": MODE_SELF},
    )
    k_s: float = param(
        0.2, "-", "Strouhal-type constant k_s of the second-order term", lo=1e-3, hi=5.0, kernel="scalar"
    )
    alpha_crit_deg: float = param(
        13.0,
        "deg",
        "critical angle of the second-order damping branch",
        lo=0.5,
        hi=40.0,
        kernel="per_mach",
        kernel_name="alpha_crit",
    )

    def check(self) -> None:
        if self.a1 + self.a2 > 1.0 + 1e-12:
            raise ParameterError(f"a1 + a2 must not exceed 1, got {self.a1} + {self.a2} = {self.a1 + self.a2:g}")


#: The packed parameters: the Mach grid, chord, the static ``C_N, C_C, C_M`` tables, the separation point of the
#: sine law (``[n_mach, n_alpha]``) and ``C_D0`` per Mach, then the fields declared with the parameters
#: (``param(kernel=...)``).
IAGKernel = kernel_tuple(
    "IAGKernel",
    IAGParameters,
    __name__,
    before=(
        ("mach_grid", np.ndarray),
        ("chord", float),
        ("alpha_grid", np.ndarray),
        ("cn_tab", np.ndarray),
        ("cc_tab", np.ndarray),
        ("cm_tab", np.ndarray),
        ("f_tab", np.ndarray),
        ("cd0", np.ndarray),
    ),
)


# continuous states, then the discrete vortex clock, the vortex centre of pressure and the input memory
(S_X1, S_X2, S_AF, S_F, S_CV, S_Z, S_ZP) = range(7)
N_DYN = 7
S_TAU, S_XCP = 7, 8  # vortex clock [semichords] (-1: no vortex), centre of pressure of the vortex lift [chords]
S_U0 = 9
N_STATES = S_U0 + 7
DIAGNOSTICS = ("alpha_e", "alpha_f", "f_st", "cn_vortex", "tau_v", "cn_second_order")
(Y_AE, Y_AF, Y_FST, Y_CNV, Y_TAU, Y_Z) = range(6, 12)


@jit
def _kirchhoff(f):
    """``((1 + sqrt f)/2)^2`` and its derivative in ``f`` (with ``f`` floored at :data:`F_FLOOR`)."""
    sf = math.sqrt(max(f, F_FLOOR))
    return 0.25 * (1.0 + sf) ** 2, 0.25 * (1.0 + sf) / sf


@jit
def _angles(kp, x, u):
    """``(alpha_34, alpha_E)``: the lag states taken on the branch of ``alpha_34`` (through +-180 deg)."""
    a34 = wrap_pi(u[U_ALPHA] + 0.5 * u[U_Q])
    ae = a34
    if kp.a1 > 0.0:
        ae -= kp.a1 * wrap_pi(a34 - x[S_X1] / kp.a1)
    if kp.a2 > 0.0:
        ae -= kp.a2 * wrap_pi(a34 - x[S_X2] / kp.a2)
    return a34, wrap_pi(ae)


@jit
def iag_rhs(kp, x, u, dx):
    """Derivatives d/dt of the continuous states ``[x1, x2, alpha_f, f, C_N^v, z, z']`` (the rest zero)."""
    for i in range(x.shape[0]):
        dx[i] = 0.0
    v = max(u[U_SPEED], SPEED_FLOOR)
    w = 2.0 * v / kp.chord  # 1/T_u
    beta2 = max(1.0 - u[U_MACH] * u[U_MACH], 0.01)
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    a34, ae = _angles(kp, x, u)
    if kp.a1 > 0.0:
        dx[S_X1] = w * kp.b1 * beta2 * kp.a1 * wrap_pi(a34 - x[S_X1] / kp.a1)
    if kp.a2 > 0.0:
        dx[S_X2] = w * kp.b2 * beta2 * kp.a2 * wrap_pi(a34 - x[S_X2] / kp.a2)
    dx[S_AF] = w * wrap_pi(ae - x[S_AF]) / kp.tau_p  # pressure lag on the angle
    f_st = min(max(table_at(x[S_AF], kp.alpha_grid, kp.f_tab, im, wm), 0.0), 1.0)
    f = min(max(x[S_F], 0.0), 1.0)
    dx[S_F] = w * (f_st - f) / kp.tau_f  # separation lag
    dx[S_CV] = -w * x[S_CV] / kp.tau_v
    cna = lerp(kp.cn_alpha, im, wm)
    a0 = lerp(kp.alpha0, im, wm)
    if 0.0 <= x[S_TAU] <= kp.tau_vl:  # vortex fed by the rate of the Kirchhoff loss of circulatory normal force
        ae_rate = (1.0 - kp.a1 - kp.a2) * (u[U_ALPHA_DOT] + 0.5 * u[U_Q_DOT]) + dx[S_X1] + dx[S_X2]
        k, dk = _kirchhoff(f)
        dx[S_CV] += cna * (math.cos(ae - a0) * ae_rate * (1.0 - k) - math.sin(ae - a0) * dk * dx[S_F])
    if kp.mode == MODE_OFF:
        return
    # second-order term in the reduced time s = 2Ut/c (Snel's oscillator, Bangga et al. 2020)
    alpha = u[U_ALPHA]
    adot = u[U_ALPHA_DOT]
    g = kp.alpha_grid
    d_static = cna * math.sin(alpha - a0) - table_at(alpha, g, kp.cn_tab, im, wm)
    d_rate = (cna * math.cos(alpha - a0) - table_slope_at(alpha, g, kp.cn_tab, im, wm)) * adot / w
    rel = wrap_pi(alpha - a0)
    if adot * rel > 0.0:
        branch = 0
    elif abs(rel) >= lerp(kp.alpha_crit, im, wm) - a0:
        branch = 1
    else:
        branch = 2
    a_nd = adot / w
    driven = kp.mode == MODE_DRIVEN  # the second-order term of Bangga et al. (2020), forced as the module says
    dc = table_at(ae, g, kp.cn_tab, im, wm) - _separated(kp, x, ae, f, im, wm) if driven else d_static
    acc = snel_oscillator(x[S_Z], x[S_ZP], dc, d_rate, a_nd, branch, kp.k_s, driven)
    dx[S_Z] = w * x[S_ZP]
    dx[S_ZP] = w * acc


@jit
def _separated(kp, x, ae, f, im, wm):
    """Circulatory normal force of the separated flow, with the residual that makes it static at ``f = f_st``."""
    cna = lerp(kp.cn_alpha, im, wm)
    a0 = lerp(kp.alpha0, im, wm)
    cnc = cna * math.sin(ae - a0)
    k, _ = _kirchhoff(f)
    ks, _ = _kirchhoff(min(max(table_at(ae, kp.alpha_grid, kp.f_tab, im, wm), 0.0), 1.0))
    resid = table_at(ae, kp.alpha_grid, kp.cn_tab, im, wm) - ks * cnc
    return k * cnc + resid


@jit
def iag_outputs(kp, x, u, y):
    """Loads at state ``x``: ``C_N = C_N^f + C_N^I + C_N^v + z``; ``C_C``, ``C_M`` static at ``alpha_E`` plus the
    impulsive and vortex moments."""
    alpha = u[U_ALPHA]
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    _, ae = _angles(kp, x, u)
    f = min(max(x[S_F], 0.0), 1.0)
    cni = 0.0
    cmi = 0.0
    if kp.impulsive == 1:
        tu_omega = 0.5 * u[U_Q]  # T_u theta_dot = (c/2U) (q U/c)
        cni = math.pi * tu_omega
        cmi = -0.5 * math.pi * tu_omega
    z = x[S_Z] if kp.mode != MODE_OFF else 0.0
    cn = _separated(kp, x, ae, f, im, wm) + cni + x[S_CV] + z
    g = kp.alpha_grid
    cc = table_at(ae, g, kp.cc_tab, im, wm)
    cm = table_at(ae, g, kp.cm_tab, im, wm) + cmi - x[S_XCP] * x[S_CV]
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    y[Y_CN] = cn
    y[Y_CC] = cc
    y[Y_CL] = cn * ca + cc * sa
    y[Y_CD] = cn * sa - cc * ca + lerp(kp.cd0, im, wm)
    y[Y_CM] = cm
    y[Y_F] = f
    y[Y_AE] = ae
    y[Y_AF] = x[S_AF]
    y[Y_FST] = table_at(x[S_AF], g, kp.f_tab, im, wm)
    y[Y_CNV] = x[S_CV]
    y[Y_TAU] = x[S_TAU]
    y[Y_Z] = z


@jit
def _vortex_clock(kp, x, u, ds):
    """Discrete vortex logic after a step: onset when the lagged ``C_N'`` passes ``C_N1`` (``C_N2``), clock in
    semichords, reset when it falls back; the vortex centre of pressure follows the clock (Leishman & Beddoes
    1989)."""
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    cnp = lerp(kp.cn_alpha, im, wm) * math.sin(x[S_AF] - lerp(kp.alpha0, im, wm))
    beyond = cnp > lerp(kp.cn1, im, wm) or cnp < lerp(kp.cn2, im, wm)
    if beyond:
        x[S_TAU] = 0.0 if x[S_TAU] < 0.0 else x[S_TAU] + ds
        x[S_XCP] = 0.2 * (1.0 - math.cos(math.pi * min(x[S_TAU] / kp.tau_vl, 1.0)))
    else:
        x[S_TAU] = -1.0  # the centre of pressure of the decaying vortex lift is held


@jit
def iag_init(kp, x, u, y):
    """Steady state at ``u``: lags on ``alpha_34``, ``f = f_st``, no vortex, no second-order increment."""
    for i in range(x.shape[0]):
        x[i] = 0.0
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    a34 = wrap_pi(u[U_ALPHA] + 0.5 * u[U_Q])
    x[S_X1] = kp.a1 * a34
    x[S_X2] = kp.a2 * a34
    x[S_AF] = a34
    x[S_F] = min(max(table_at(a34, kp.alpha_grid, kp.f_tab, im, wm), 0.0), 1.0)
    x[S_TAU] = -1.0
    for i in range(7):
        x[S_U0 + i] = u[i]
    iag_outputs(kp, x, u, y)


#: The steady start, inlined into the step (docs/dev/architecture.md, "Compile time").
_iag_init_inlined = inlined(iag_init)


@jit
def iag_step(kp, x, u, y):
    """One RK4 step from the stored previous input row to ``u``, then the vortex clock."""
    dt = u[U_DT]
    if STARTS and dt <= 0.0:  # the steady start (see dynstall.models.base.STARTS)
        _iag_init_inlined(kp, x, u, y)
        return
    rk4_input_step(iag_rhs, kp, x, u, S_U0, N_DYN)
    if kp.a1 > 0.0:
        x[S_X1] = kp.a1 * wrap_pi(x[S_X1] / kp.a1)
    if kp.a2 > 0.0:
        x[S_X2] = kp.a2 * wrap_pi(x[S_X2] / kp.a2)
    x[S_AF] = wrap_pi(x[S_AF])
    x[S_F] = min(max(x[S_F], 0.0), 1.0)
    ds = (x[S_U0 + U_SPEED] + u[U_SPEED]) * dt / kp.chord  # mean speed over the step (the row stored before it)
    _vortex_clock(kp, x, u, ds)
    for i in range(7):
        x[S_U0 + i] = u[i]
    iag_outputs(kp, x, u, y)


def sine_separation(polar, cn_alpha: float, alpha0: float) -> np.ndarray:
    """Static separation point of the IAG model: Kirchhoff inversion of the static ``C_N`` against the sinusoidal
    attached curve ``C_Nalpha sin(alpha - alpha0)`` (:func:`dynstall.polar.kirchhoff_f`), 1 in the attached range."""
    a = polar.alpha
    f = kirchhoff_f(polar.cn, cn_alpha * np.sin(a - alpha0))
    lo, hi = polar.attached_range
    f[(a >= lo) & (a <= hi)] = 1.0
    return f


class IAG(Model):
    """IAG model of Bangga et al. (registry name ``iag``), labelled reconstruction.

    At constant angle the states settle (``alpha_E = alpha_f = alpha_34``, ``f = f_st``, no vortex) and the loads on
    the static polar exactly (``C_N`` through the residual, ``C_C`` and ``C_M`` static at ``alpha_E``) with the
    second-order term ``"off"`` or ``"driven"``.  The sinusoidal attached curve keeps the loads bounded and periodic
    over the full circle (standstill and idling angles).
    """

    name = "iag"
    title = "IAG model (Bangga et al. 2020/2023): BL-type state space with sinusoidal attached normal force (reconstr.)"
    family = "IAG / Beddoes-Leishman"
    provenance = "reconstruction"
    references = (
        "reconstruction after G. Bangga, T. Lutz and M. Arnold, An improved second-order dynamic stall model for wind "
        "turbine airfoils, Wind Energy Science 5:1037-1058, 2020 (docs/theory/iag.md)",
        "G. Bangga, S. Parkinson and W. Collier, Development and validation of the IAG dynamic stall model in "
        "state-space representation for wind turbine airfoils, Energies 16(10):3994, 2023",
        "J. G. Leishman and T. S. Beddoes, A semi-empirical model for dynamic stall, JAHS 34(3), 1989",
    )
    kind = "discrete"
    Parameters = IAGParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("cn_alpha", "alpha0_deg", "cn1", "cn2", "alpha_crit_deg")
    init = staticmethod(iag_init)
    step = staticmethod(iag_step)
    #: meant for the whole circle (parked and idling rotors): the attached curve is sinusoidal
    alpha_limit_deg = 180.0

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> IAGParameters:
        """``C_Nalpha``, ``alpha0``, ``C_N1``, ``C_N2`` (at the ``f = 0.7`` breaks) and the stall angle of the polar."""
        if polar is None:
            return cls.Parameters()
        crit = min(max(polar.alpha_cl_max / DEG, 0.5), 40.0)
        return cls.Parameters().replace(
            cn_alpha=polar.cn_alpha,
            alpha0_deg=polar.alpha0 / DEG,
            cn1=max(polar.cn1, 1e-3),
            cn2=min(polar.cn2, 0.0),
            alpha_crit_deg=crit,
        )

    def pack(self) -> IAGKernel:
        fam = self.family
        if fam is None:
            raise PolarError(f"{self.name} needs a static polar")
        sched = self.schedule()
        grid = np.ascontiguousarray(fam.alpha_grid, dtype=float)
        pairs = zip(fam.polars, sched, strict=True)
        f = [np.interp(grid, pol.alpha, sine_separation(pol, q.cn_alpha, q.alpha0_deg * DEG)) for pol, q in pairs]
        return IAGKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            alpha_grid=grid,
            cn_tab=np.ascontiguousarray(fam.table("cn")),
            cc_tab=np.ascontiguousarray(fam.table("cc")),
            cm_tab=np.ascontiguousarray(fam.table("cm")),
            f_tab=np.ascontiguousarray(np.array(f)),
            cd0=np.array([pol.cd0 for pol in fam.polars], dtype=float),
            **kernel_values(self.parameters, sched),  # every parameter declared with param(kernel=...)
        )

    def max_step(self) -> float:
        p = self.parameters
        lags = [1.0 / p.b1, 1.0 / p.b2, p.tau_p, p.tau_f, p.tau_v]
        limit = 0.5 * min(lags)
        if p.second_order != "off":
            limit = min(limit, 0.5)
        return limit

    def step_limit_reason(self) -> str:
        return "half the shortest time constant (in semichords), for the fixed-step RK4 integration"
