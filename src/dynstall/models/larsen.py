"""Larsen, Nielsen & Krenk (2007) dynamic stall model for wind-turbine airfoils: lift from four lags.

The model (equation tags of ``docs/theory/larsen.md``) combines three effects on the lift of an airfoil whose
static lift curve is the "backbone":

* attached flow with the memory of the shed wake (7.2): the quasi-steady lift
  ``C_L^0 = C_lalpha (alpha_34 - alpha0)`` passed through R. T. Jones' two-lag approximation of Wagner's function
  (``A_1 = 0.165``, ``A_2 = 0.335``, ``b_1 = 0.0455``, ``b_2 = 0.3`` per semichord), written with two lag states
  ``y_i`` in lift units: ``y_i' = (2U/c) b_i (A_i C_L^0 - y_i)``, ``C_L^{0,d} = (1 - A_1 - A_2) C_L^0 + y_1 + y_2``;
* trailing-edge separation through the Kirchhoff flow (7.1, 7.3), with the separation point parametrised by an
  angle ``theta`` (``f = cos^2(theta/2)``, so ``((1 + sqrt f)/2)^2 = cos^4(theta/4)``): ``C_L^s = cos^4(theta_s/4)
  C_L^0`` defines the static ``theta_s(alpha)`` [Eq. 7 of the paper, as read by a second-hand source] and the
  dynamic ``theta`` lags it, ``theta' = (2U/c) omega_3 (theta_s(alpha_E) - theta)``;
* a leading-edge vortex (7.4): while the angle moves away from zero lift below the vortex-shedding angle
  ``alpha_v``, the lift lost to separation feeds a vortex-lift state that decays with ``omega_4``:
  ``C_L^v' = -(2U/c) omega_4 C_L^v + H d/dt[(1 - cos^4(theta/4)) C_L^{0,d}]``;
* the lift (7.5): ``C_L = cos^4(theta/4) C_L^{0,d} + r(alpha_E) + C_L^v``.

**Reconstructed** (the paper itself could not be read here; see the theory page): the structure above comes
from the paper's abstract and a second-hand, unfinished reading of it (DynamicStallModels.jl, read for facts);
the default rates ``omega_3 = 0.1`` and ``omega_4 = 0.075`` (per semichord) and the choice
``alpha_v`` = static stall angle come from that reading and are not confirmed.  **Ours:** ``theta_s`` extended to
``[0, 2 pi]`` so that ``cos^4(theta_s/4)`` covers every ratio ``C_L^s/C_L^0`` in ``[0, 1]`` (below the Kirchhoff
limit of 1/4 as well); the residual ``r = C_L^s - cos^4(theta_s/4) C_L^0`` (zero wherever that ratio is in
``[0, 1]`` outside the attached range) so that the steady state is the static polar at every angle; ``theta_s``
looked up at the effective angle ``alpha_E = alpha0 + C_L^{0,d}/C_lalpha`` of the lagged attached lift; the
vortex gate for both signs of the angle.  Drag and moment: Larsen et al. model the lift only, so ``C_D`` and
``C_M`` are the static tables at the quarter-chord angle.

Integration: fixed-step RK4 over ``[y_1, y_2, theta, C_L^v]`` with the inputs interpolated linearly over the step
(``theta`` kept in ``[0, 2 pi]``).  Steady initialisation.

References
----------
J. W. Larsen, S. R. K. Nielsen and S. Krenk, "Dynamic stall model for wind turbine airfoils", Journal of Fluids
and Structures 23(7), 959-982, 2007.
R. T. Jones, "The unsteady lift of a wing of finite aspect ratio", NACA Report 681, 1940 (the two-lag
approximation of Wagner's function).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, PolarError
from ..numerics import inlined, jit, lerp, mach_weight, wrap_pi
from ._rotorcraft import TABLE_FIELDS, project, rk4_input_step, table_at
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

DEG = math.pi / 180.0
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True, kw_only=True)
class LarsenParameters(Parameters):
    """Parameters of the Larsen–Nielsen–Krenk model (rates per semichord of travel, ``s = 2Ut/c``)."""

    cl_alpha: float = param(
        2.0 * math.pi, "1/rad", "attached-flow lift slope C_lalpha", lo=0.0, lo_open=True, kernel="per_mach"
    )
    alpha0_deg: float = param(0.0, "deg", "zero-lift angle", lo=-30.0, hi=30.0, kernel="per_mach", kernel_name="alpha0")
    a1: float = param(0.165, "-", "Wagner (Jones) amplitude A1", lo=0.0, hi=1.0, kernel="scalar")
    a2: float = param(0.335, "-", "Wagner (Jones) amplitude A2", lo=0.0, hi=1.0, kernel="scalar")
    b1: float = param(0.0455, "1/semichord", "Wagner (Jones) rate b1", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    b2: float = param(0.3, "1/semichord", "Wagner (Jones) rate b2", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    omega3: float = param(
        0.1,
        "1/semichord",
        "rate of the separation lag (unconfirmed default)",
        lo=0.0,
        lo_open=True,
        hi=10.0,
        kernel="scalar",
    )
    omega4: float = param(
        0.075,
        "1/semichord",
        "decay rate of the vortex lift (unconfirmed default)",
        lo=0.0,
        lo_open=True,
        hi=10.0,
        kernel="scalar",
    )
    alpha_v_deg: float = param(
        15.0,
        "deg",
        "vortex-shedding angle, positive side (polar: static stall angle)",
        lo=0.5,
        hi=60.0,
        kernel="per_mach",
        kernel_name="alpha_v",
    )
    alpha_v_neg_deg: float = param(
        -15.0,
        "deg",
        "vortex-shedding angle, negative side (polar: angle of min C_L)",
        lo=-60.0,
        hi=-0.5,
        kernel="per_mach",
        kernel_name="alpha_v_neg",
    )
    vortex: bool = param(True, doc="leading-edge vortex lift on", choices=(True, False), kernel="enum")

    def check(self) -> None:
        if self.a1 + self.a2 > 1.0 + 1e-12:
            raise ParameterError(f"a1 + a2 must not exceed 1, got {self.a1} + {self.a2} = {self.a1 + self.a2:g}")
        if not self.alpha_v_neg_deg < self.alpha0_deg < self.alpha_v_deg:
            raise ParameterError(
                "the vortex-shedding angles must bracket the zero-lift angle: expected alpha_v_neg_deg < alpha0_deg "
                f"< alpha_v_deg, got {self.alpha_v_neg_deg:g} < {self.alpha0_deg:g} < {self.alpha_v_deg:g}"
            )


#: The packed parameters: the Mach grid, chord, static tables and ``C_D0`` per Mach, the table of the separation
#: angle ``theta`` (``[n_mach, n_alpha]``), then the fields declared with the parameters (``param(kernel=...)``).
LarsenKernel = kernel_tuple(
    "LarsenKernel",
    LarsenParameters,
    __name__,
    before=(
        *TABLE_FIELDS,
        ("theta_tab", np.ndarray),
        ("cd0", np.ndarray),
    ),
)


(S_Y1, S_Y2, S_TH, S_CV) = range(4)
N_DYN = 4
S_U0 = 4
N_STATES = S_U0 + 7
DIAGNOSTICS = ("alpha_e", "theta", "theta_s", "cl_attached", "cl_vortex")
(Y_AE, Y_TH, Y_THS, Y_CLA, Y_CLV) = range(6, 11)


def separation_angle(cl, cl_att, attached) -> np.ndarray:
    """Static separation angle ``theta_s`` of the Kirchhoff flow from ``C_L^s = cos^4(theta_s/4) C_L^0``.

    ``theta_s = 4 arccos((C_L^s/C_L^0)^(1/4))`` with the ratio clipped to ``[0, 1]`` (``theta_s`` in
    ``[0, 2 pi]``; ``pi`` is Kirchhoff's fully separated flow, ratio 1/4); 0 where ``attached`` (a boolean mask)
    or where ``C_L^0`` vanishes.
    """
    cl = np.asarray(cl, dtype=float)
    cl_att = np.asarray(cl_att, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(np.abs(cl_att) > 1e-9, cl / cl_att, 1.0)
    ratio = np.clip(ratio, 0.0, 1.0)
    theta = 4.0 * np.arccos(ratio**0.25)
    theta[np.asarray(attached, dtype=bool) | (np.abs(cl_att) <= 1e-9)] = 0.0
    return theta


@jit
def _kirchhoff(theta):
    """``cos^4(theta/4)`` and its derivative ``-sin(theta/4) cos^3(theta/4)``."""
    c = math.cos(0.25 * theta)
    s = math.sin(0.25 * theta)
    return c * c * c * c, -s * c * c * c


@jit
def _attached(kp, x, u, im, wm):
    """``(C_L^0, C_L^{0,d}, alpha_E)`` at state ``x`` and input ``u``."""
    a0 = lerp(kp.alpha0, im, wm)
    cla = lerp(kp.cl_alpha, im, wm)
    a34 = u[U_ALPHA] + 0.5 * u[U_Q]
    cl0 = cla * wrap_pi(a34 - a0)
    cl0d = (1.0 - kp.a1 - kp.a2) * cl0 + x[S_Y1] + x[S_Y2]  # (7.2)
    return cl0, cl0d, a0 + cl0d / cla


@jit
def larsen_rhs(kp, x, u, dx):
    """Derivatives d/dt of ``[y_1, y_2, theta, C_L^v]`` (the input memory has zero derivative)."""
    for i in range(x.shape[0]):
        dx[i] = 0.0
    v = max(u[U_SPEED], SPEED_FLOOR)
    w = 2.0 * v / kp.chord  # semichords per second
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    cl0, cl0d, alpha_e = _attached(kp, x, u, im, wm)
    dx[S_Y1] = w * kp.b1 * (kp.a1 * cl0 - x[S_Y1])  # (7.2)
    dx[S_Y2] = w * kp.b2 * (kp.a2 * cl0 - x[S_Y2])
    theta_s = table_at(alpha_e, kp.alpha_grid, kp.theta_tab, im, wm)
    theta = x[S_TH]
    dx[S_TH] = w * kp.omega3 * (theta_s - theta)  # (7.3)
    dx[S_CV] = -w * kp.omega4 * x[S_CV]
    if kp.vortex == 0:
        return
    a0 = lerp(kp.alpha0, im, wm)
    rel = wrap_pi(u[U_ALPHA] - a0)
    adot = u[U_ALPHA_DOT]
    if rel >= 0.0:
        below = rel < lerp(kp.alpha_v, im, wm) - a0
    else:
        below = rel > lerp(kp.alpha_v_neg, im, wm) - a0
    if below and adot * rel > 0.0:  # H(alpha_v - alpha) H(alpha_dot), both signs of the angle
        cla = lerp(kp.cl_alpha, im, wm)
        cl0_rate = cla * (adot + 0.5 * u[U_Q_DOT])
        cl0d_rate = (1.0 - kp.a1 - kp.a2) * cl0_rate + dx[S_Y1] + dx[S_Y2]
        g, dg = _kirchhoff(theta)
        dx[S_CV] += (1.0 - g) * cl0d_rate - dg * dx[S_TH] * cl0d  # (7.4): rate of the lift lost to separation


@jit
def larsen_outputs(kp, x, u, y):
    """``C_L`` (7.5); static drag and moment at the quarter-chord angle."""
    alpha = u[U_ALPHA]
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    g_tab = kp.alpha_grid
    a0 = lerp(kp.alpha0, im, wm)
    cla = lerp(kp.cl_alpha, im, wm)
    _, cl0d, alpha_e = _attached(kp, x, u, im, wm)
    theta = x[S_TH]
    g, _ = _kirchhoff(theta)
    theta_s = table_at(alpha_e, g_tab, kp.theta_tab, im, wm)
    gs, _ = _kirchhoff(theta_s)
    resid = table_at(alpha_e, g_tab, kp.cl_tab, im, wm) - gs * cla * wrap_pi(alpha_e - a0)
    cl = g * cl0d + resid + x[S_CV]  # (7.5)
    cd = table_at(alpha, g_tab, kp.cd_tab, im, wm)
    project(cl, cd, lerp(kp.cd0, im, wm), alpha, y, Y_CN, Y_CC, Y_CL, Y_CD)
    y[Y_CM] = table_at(alpha, g_tab, kp.cm_tab, im, wm)
    half = 0.5 * min(theta, math.pi)
    y[Y_F] = math.cos(half) ** 2  # separation point f = cos^2(theta/2)
    y[Y_AE] = alpha_e
    y[Y_TH] = theta
    y[Y_THS] = theta_s
    y[Y_CLA] = cl0d
    y[Y_CLV] = x[S_CV]


@jit
def larsen_init(kp, x, u, y):
    """Steady state at ``u``: ``y_i = A_i C_L^0``, ``theta = theta_s(alpha_34)``, no vortex lift."""
    for i in range(x.shape[0]):
        x[i] = 0.0
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    cl0, _, _ = _attached(kp, x, u, im, wm)
    x[S_Y1] = kp.a1 * cl0
    x[S_Y2] = kp.a2 * cl0
    _, _, alpha_e = _attached(kp, x, u, im, wm)
    x[S_TH] = table_at(alpha_e, kp.alpha_grid, kp.theta_tab, im, wm)
    for i in range(7):
        x[S_U0 + i] = u[i]
    larsen_outputs(kp, x, u, y)


#: The steady start, inlined into the step (docs/dev/architecture.md, "Compile time").
_larsen_init_inlined = inlined(larsen_init)


@jit
def larsen_step(kp, x, u, y):
    """One RK4 step from the stored previous input row to ``u`` (inputs linear over the step)."""
    dt = u[U_DT]
    if STARTS and dt <= 0.0:  # the steady start (see dynstall.models.base.STARTS)
        _larsen_init_inlined(kp, x, u, y)
        return
    rk4_input_step(larsen_rhs, kp, x, u, S_U0, N_DYN)
    x[S_TH] = min(max(x[S_TH], 0.0), TWO_PI)
    for i in range(7):
        x[S_U0 + i] = u[i]
    larsen_outputs(kp, x, u, y)


class Larsen(Model):
    """Larsen, Nielsen & Krenk (2007) lift model (registry name ``larsen``), labelled reconstruction.

    States: the two Wagner (Jones) lags ``y_1, y_2``, the separation angle ``theta`` and the vortex lift
    ``C_L^v``, plus the previous input row.  At constant angle ``theta -> theta_s``, ``C_L^v -> 0`` and the loads
    settle on the static polar exactly (``C_L`` through the residual of the module docstring, ``C_D``, ``C_M``
    static).  In attached flow (``theta = 0``) the lift is Jones' indicial response to ``C_lalpha alpha_34``.
    """

    name = "larsen"
    title = "Larsen-Nielsen-Krenk (2007) wind-turbine lift model: Wagner lags, separation angle lag, vortex lift"
    family = "Larsen-Nielsen-Krenk"
    provenance = "reconstruction"
    references = (
        "J. W. Larsen, S. R. K. Nielsen and S. Krenk, Dynamic stall model for wind turbine airfoils, Journal of "
        "Fluids and Structures 23(7):959-982, 2007 (reconstructed: docs/theory/larsen.md)",
        "R. T. Jones, The unsteady lift of a wing of finite aspect ratio, NACA Report 681, 1940",
    )
    kind = "continuous"
    Parameters = LarsenParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("cl_alpha", "alpha0_deg", "alpha_v_deg", "alpha_v_neg_deg")
    init = staticmethod(larsen_init)
    step = staticmethod(larsen_step)
    rhs = staticmethod(larsen_rhs)
    outputs = staticmethod(larsen_outputs)
    n_continuous = N_DYN  # the rest is the input memory of the fixed-step integrator
    #: a wind-turbine lift model for the pre- and post-stall range; finite beyond (reverse flow is the static table)
    alpha_limit_deg = 45.0

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> LarsenParameters:
        """Lift slope, zero-lift angle and the static stall angles (max and min ``C_L`` within +-30 deg)."""
        if polar is None:
            return cls.Parameters()
        sel = np.flatnonzero(np.abs(polar.alpha) <= 30 * DEG)
        a_min = float(polar.alpha[sel][np.argmin(polar.cl[sel])])
        a0 = polar.alpha0_cl / DEG
        hi = max(polar.alpha_cl_max / DEG, a0 + 1.0)
        lo = min(a_min / DEG, a0 - 1.0)
        return cls.Parameters().replace(
            cl_alpha=polar.cl_alpha,
            alpha0_deg=a0,
            alpha_v_deg=min(max(hi, 0.5), 60.0),
            alpha_v_neg_deg=max(min(lo, -0.5), -60.0),
        )

    def _theta_table(self, polar, q) -> np.ndarray:
        a = polar.alpha
        lo, hi = polar.attached_range
        cl_att = q.cl_alpha * (a - q.alpha0_deg * DEG)
        return separation_angle(polar.cl, cl_att, (a >= lo) & (a <= hi))

    def pack(self) -> LarsenKernel:
        p = self.parameters
        fam = self.family
        if fam is None:
            raise PolarError(f"{self.name} needs a static polar")
        sched = self.schedule()
        grid = np.ascontiguousarray(fam.alpha_grid, dtype=float)
        pairs = zip(fam.polars, sched, strict=True)
        theta = [np.interp(grid, pol.alpha, self._theta_table(pol, q)) for pol, q in pairs]
        return LarsenKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            alpha_grid=grid,
            cl_tab=np.ascontiguousarray(fam.table("cl")),
            cd_tab=np.ascontiguousarray(fam.table("cd")),
            cm_tab=np.ascontiguousarray(fam.table("cm")),
            theta_tab=np.ascontiguousarray(np.array(theta)),
            cd0=np.array([pol.cd0 for pol in fam.polars], dtype=float),
            **kernel_values(p, sched),  # every parameter declared with param(kernel=...)
        )

    def max_step(self) -> float:
        p = self.parameters
        return 0.5 / max(p.b1, p.b2, p.omega3, p.omega4)

    def step_limit_reason(self) -> str:
        return "half the shortest time constant (in semichords), for the fixed-step RK4 integration"
