"""Classical ONERA dynamic stall model (Tran & Petot 1981 form) for lift, drag and pitching moment.

The model adds to an attached-flow part (a one-pole approximation of Theodorsen's function plus apparent-mass
terms, with Mach laws for its coefficients) a second-order "stall" part per load, driven by the deficit between
the linear extension of the static polar and the static polar itself.  Equation numbers ``(1.n)`` refer to
``docs/theory/onera.md`` (which transcribes the coefficient set of the NTUA hGAST code, LOCAL_AERO_PARAM and
ONERALDM, read line by line; the literature provenance of the numbers is Petot & Dat 1982 / Tran & Petot
1981 as recalled, to be checked against those papers).

Form used (dimensional time, valid for a time-varying speed ``W``; the "Gamma form" (1.1)-(1.6)): with
``b = c/2``, ``T = b/W``, ``W0 = W sin(alpha)``, ``W1 = b theta_dot``,

* attached lift (1.1): ``dGamma1/dt = -(lambda/T) Gamma1 + (lambda/T) [W C_Llin(alpha) + sigma W1]
  + alpha_L a0 dW0/dt + alpha_L sigma dW1/dt``.  It is integrated in the variable
  ``X = Gamma1 - alpha_L a0 W0 - alpha_L sigma W1``, whose equation has no input derivatives
  (``dX/dt = (lambda/T)(W C_Llin + sigma W1 - Gamma1)``), so no speed rate is needed;
* stall part of each load ``X in {L, D, M}`` (1.2)-(1.3): ``d2Gamma2X/dt2 + (a_X/T) dGamma2X/dt + (r_X/T^2)
  Gamma2X = -(r_X/T^2) W DeltaC_X - (e_X/T) dW0/dt`` with ``a_X = a0_X + a2_X DeltaC_L^2``,
  ``r_X = (r0_X + r2_X DeltaC_L^2)^2``, ``e_X = e2_X DeltaC_L^2`` (all three laws use the *lift* deficit, as in
  hGAST);
* outputs (1.4)-(1.6): ``C_L = (Gamma1 + Gamma2L)/W + s_L b dW0/dt/W^2 + k_vL b dW1/dt/W^2``,
  ``C_D = C_Dlin + Gamma2D/W``, ``C_M = C_Mlin + Gamma2M/W + sigma'_M b dW0/dt/W^2 + sigma_M W1/W
  + s_M b dW1/dt/W^2``.

In ``dW0/dt = dW/dt sin(alpha) + W alpha_dot cos(alpha)`` and ``dW1/dt = b theta_ddot`` the model inputs carry
the angle-of-attack and pitch rates but not the speed rate, so the ``dW/dt`` parts of these two apparent-mass
and forcing terms are left out (the speed variation still enters through ``T``, the Gamma scaling of every
state and the Mach laws).  ``theta_ddot`` is formed from ``q_dot`` (``q = theta_dot c/U``).

Corrections applied here (``docs/theory/onera.md``): the apparent-mass lift term on
``alpha'`` is ``s_L = pi`` (not ``pi/2``) and a separate ``k_vL = pi/2`` multiplies ``theta''``; the stall
forcing is the Tran–Petot ``e alpha'`` (rate of the normal velocity); the Peters (1985) form ``e DeltaC'`` is
offered as ``forcing = "dDeltaC"``; the coefficients depend on ``DeltaC_L^2``.

Coefficients (``beta = sqrt(1 - M^2)``, ``M`` clamped at ``mach_clamp``, default 0.6,
because the fitted laws change sign near M = 0.7): ``s_L = pi + 5 pi (beta^0.57 - 1)``, ``k_vL = pi/2 + 1.96 pi
(beta - 1)``, ``lambda = 0.17 - 0.13 M``, ``alpha_L = 0.53 + 0.25 (beta - 1)``, ``sigma = 2 pi/beta``;
``P1 = -(3 pi/16)(-1.26 - 1.53 atan(15 (M - 0.7)))``, ``P2 = -(pi/2)(1 + 1.4 M^2)``, ``s_M = P1``,
``sigma'_M = P2/2``, ``sigma_M = P2 - P1``; stalled lift ``a0, a2, r0, r2, e2 = 0.30, 0.20, 0.18, 0.18, -1.50``,
drag ``0.25, 0, 0.22, 0.20, -1.15``, moment ``0.25, 0.05, 0.22, 0.20, +1.425``.

The same kernel runs the two labelled reconstructions of :mod:`dynstall.models.onera_edlin` (after Petot 1989)
and :mod:`dynstall.models.onera_bh` (after Truong 1993), which share the attached part.

Integration: fixed-step classical RK4 with the inputs interpolated linearly over the step (the previous input
row is kept in the state), then the discrete logic (the BH regime switch and amplitude limit).  The BH model's
first-order lags of the delayed separation (``T_p``, ``T_f``, which a fit may make short) are advanced first by
the mid-point deficiency recursion (Leishman & Beddoes 1989: stable, second-order accurate) and held over the
RK4 stages; and a step longer than the RK4 stability limit of the stall (or BH vortex) equations, from a bound on
their eigenvalues (:meth:`Onera._rate_max`), is cut into sub-steps.  ``rhs`` and
``outputs`` are the continuous-time form for :mod:`dynstall.integrate`.

References
----------
K. Q. Tran and D. Petot, "Semi-empirical model for the dynamic stall of airfoils in view of the application to
the calculation of responses of a helicopter blade in forward flight", Vertica 5(1), 35-53, 1981.
D. Petot and R. Dat, "Unsteady aerodynamic loads on an oscillating airfoil with unsteady stall", 2nd Workshop
on Dynamics and Aeroelasticity Modeling of Rotorcraft Systems, 1987 (ONERA TP 1987-7).
NTUA hGAST aeroelastic code, ``source/raft.f90`` (ONERALDM, LOCAL_AERO_PARAM), read for the coefficient set
(``docs/theory/onera.md``, CODE:hGAST).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..numerics import blend_weight, deficiency, inlined, jit, jit_inline, lerp, mach_weight, rk4_row_stages, wrap_pi
from ._rotorcraft import (
    cm_slope,
    lerp_row,
    project,
    static_tables,
    table_at,
    table_slope_at,
)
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

# ----------------------------------------------------------------------------- state layout
#: X (transformed attached circulation, m/s); Gamma2 and its rate for L, D, M (m/s, m/s^2); the delayed angle
#: (EDlin alpha_d / BH pressure-lagged alpha_f, rad); BH f''; BH regime flag; previous input row (7 entries).
(S_X1, S_GL, S_HL, S_GD, S_HD, S_GM, S_HM, S_AD, S_FPP) = range(9)
N_DYN = 9
S_REG = 9
S_U0 = 10
N_STATES = S_U0 + 7
(Y_CGAMMA, Y_C2L, Y_C2D, Y_C2M, Y_ALPHA_D, Y_REGIME) = range(6, 12)
DIAGNOSTICS = ("c_gamma", "c2_l", "c2_d", "c2_m", "alpha_d", "regime")
VARIANT_CLASSICAL, VARIANT_EDLIN, VARIANT_BH = 0, 1, 2
#: Codes of the stall forcing (``forcing``) in the kernel tuple.
FORCING = {"alpha_rate": 0, "dDeltaC": 1}
#: Clamp of DeltaC_L^2 in the coefficient laws (``|DeltaC_L| = 3`` is met only far beyond stall with clin = linear;
#: beyond it the laws would make the system too stiff to integrate with fixed steps).
DC2_MAX = 9.0


@dataclass(frozen=True, kw_only=True)
class OneraAttachedParameters(Parameters):
    """Polar-derived quantities and options shared by the ONERA-family models."""

    cl_alpha: float = param(
        2.0 * math.pi,
        "1/rad",
        "lift slope a0 of the linear extension C_Llin",
        lo=0.0,
        lo_open=True,
        kernel="per_mach",
        kernel_name="a0",
    )
    alpha0_deg: float = param(0.0, "deg", "zero-lift angle", lo=-30.0, hi=30.0, kernel="per_mach", kernel_name="alpha0")
    cd_lin: float = param(
        0.008,
        "-",
        "drag of the linear (attached) part C_Dlin = minimum table drag",
        lo=-0.1,
        hi=1.0,
        kernel="per_mach",
    )
    cm0: float = param(0.0, "-", "moment at zero lift C_M0", lo=-1.0, hi=1.0, kernel="per_mach")
    cm_alpha: float = param(
        0.0, "1/rad", "moment slope of the linear extension C_Mlin", lo=-5.0, hi=5.0, kernel="per_mach"
    )
    clin: str = param(
        "half_sin2",
        doc="linear extension of the lift: 'half_sin2' (a0/2 sin 2(alpha - alpha0), hGAST, bounded over the full "
        "circle) or 'linear' (a0 (alpha - alpha0))",
        choices=("half_sin2", "linear"),
        kernel="enum",
        kernel_name="clin_mode",
        kernel_values={"half_sin2": 0, "linear": 1},
    )
    mach_clamp: float = param(
        0.6,
        "-",
        "Mach number above which the attached-flow Mach laws are held (they change sign near 0.7)",
        lo=0.0,
        hi=0.8,
        kernel="scalar",
    )
    static_from_deg: float = param(
        60.0,
        "deg",
        "|alpha - alpha0| from which the loads blend into the static polar (deep stall, reverse flow)",
        lo=0.0,
        lo_open=True,
        hi=180.0,
        kernel="scalar",
        kernel_name="static_from",
    )
    static_beyond_deg: float = param(
        90.0,
        "deg",
        "|alpha - alpha0| beyond which the loads are the static polar's",
        lo=0.0,
        lo_open=True,
        hi=180.0,
        kernel="scalar",
        kernel_name="static_beyond",
    )

    def check(self) -> None:
        if not self.static_from_deg < self.static_beyond_deg:
            from ..errors import ParameterError

            raise ParameterError(
                f"static_from_deg must be below static_beyond_deg, got {self.static_from_deg:g} and "
                f"{self.static_beyond_deg:g}"
            )

    small_angle: bool = param(
        False,
        doc="normal velocity W0 = W alpha instead of W sin(alpha) (the reduced-time small-angle form of "
        "``docs/theory/onera.md``, as in its reference computation)",
        choices=(True, False),
        kernel="enum",
    )


@dataclass(frozen=True, kw_only=True)
class OneraParameters(OneraAttachedParameters):
    """Parameters of the classical ONERA model (defaults: hGAST coefficient set, ``docs/theory/onera.md``).

    The stalled-lift set of Aeroelasticity.jl (``a0 0.3, a2 0.2, r0 0.2, r2 0.2, e2 -2.86``) is shipped as the
    parameter set ``onera_aejl_lift``.
    """

    forcing: str = param(
        "alpha_rate",
        doc="stall forcing: 'alpha_rate' (Tran-Petot e alpha') or 'dDeltaC' (Peters 1985 e DeltaC')",
        choices=("alpha_rate", "dDeltaC"),
        kernel="enum",
        kernel_values=FORCING,
    )
    la0: float = param(0.30, "-", "lift stall damping a0 (a = a0 + a2 DeltaC_L^2)", lo=0.0)
    la2: float = param(0.20, "-", "lift stall damping a2", lo=0.0)
    lr0: float = param(0.18, "-", "lift stall frequency r0 (r = (r0 + r2 DeltaC_L^2)^2)", lo=0.0, lo_open=True)
    lr2: float = param(0.18, "-", "lift stall frequency r2", lo=0.0)
    le2: float = param(-1.50, "-", "lift stall forcing e2 (e = e2 DeltaC_L^2)", lo=-20.0, hi=20.0)
    da0: float = param(0.25, "-", "drag stall damping a0", lo=0.0)
    da2: float = param(0.0, "-", "drag stall damping a2", lo=0.0)
    dr0: float = param(0.22, "-", "drag stall frequency r0", lo=0.0, lo_open=True)
    dr2: float = param(0.20, "-", "drag stall frequency r2", lo=0.0)
    de2: float = param(-1.15, "-", "drag stall forcing e2", lo=-20.0, hi=20.0)
    ma0: float = param(0.25, "-", "moment stall damping a0", lo=0.0)
    ma2: float = param(0.05, "-", "moment stall damping a2", lo=0.0)
    mr0: float = param(0.22, "-", "moment stall frequency r0", lo=0.0, lo_open=True)
    mr2: float = param(0.20, "-", "moment stall frequency r2", lo=0.0)
    me2: float = param(1.425, "-", "moment stall forcing e2", lo=-20.0, hi=20.0)


#: Packed parameters of the ONERA-family kernel (radians, SI; per-Mach arrays over ``mach_grid``), one type for
#: the three variants (one compilation): the Mach grid, chord, variant code and static tables, the fields declared
#: with the shared parameters (:class:`OneraAttachedParameters`, ``param(kernel=...)``: the linear-extension
#: quantities per Mach, the options as codes, the angles in radians), then the variant fields (the variant's
#: declared parameters and its rows L, D, M; :func:`variant_placeholders` for those a variant has not) and the
#: eigenvalue bound ``rate_max`` (:meth:`Onera._rate_max`).
OneraKernel = kernel_tuple(
    "OneraKernel",
    OneraAttachedParameters,
    __name__,
    before=(
        ("mach_grid", np.ndarray),
        ("chord", float),
        ("variant", int),
        ("alpha_grid", np.ndarray),
        ("cl_tab", np.ndarray),
        ("cd_tab", np.ndarray),
        ("cm_tab", np.ndarray),
        ("f_tab", np.ndarray),
    ),
    after=(
        ("forcing", int),
        # stall laws (classical) or constants (EDlin: a, r, e in the *0 slots, *2 slots zero): rows L, D, M
        ("sa0", np.ndarray),
        ("sa2", np.ndarray),
        ("sr0", np.ndarray),
        ("sr2", np.ndarray),
        ("se2", np.ndarray),
        # EDlin / BH lags (semichords)
        ("td", float),
        ("tf", float),
        # BH oscillators: rows L, D, M
        ("omega", np.ndarray),
        ("mu", np.ndarray),
        ("zamp", np.ndarray),
        ("beta", np.ndarray),
        ("zeta", np.ndarray),
        ("efor", np.ndarray),
        ("f_on", float),
        ("f_off", float),
        ("df_off", float),
        ("z_clip", float),
        ("rate_max", float),
    ),
)


@jit
def attached_laws(mach, clamp):
    """ONERA attached-flow coefficients at Mach ``mach`` (held above ``clamp``), ``docs/theory/onera.md``.

    Returns ``(lambda, alpha_L, s_L, k_vL, sigma_L, s_M, sigma'_M, sigma_M)``.
    """
    m = min(max(mach, 0.0), clamp)
    beta = math.sqrt(1.0 - m * m)
    s_l = math.pi + 5.0 * math.pi * (beta**0.57 - 1.0)  # lift, attached
    kv_l = 0.5 * math.pi + 1.96 * math.pi * (beta - 1.0)
    lam = 0.17 - 0.13 * m
    alpha_l = 0.53 + 0.25 * (beta - 1.0)
    sigma_l = 2.0 * math.pi / beta
    p1 = -(3.0 * math.pi / 16.0) * (-1.26 - 1.53 * math.atan(15.0 * (m - 0.7)))  # moment, attached
    p2 = -(0.5 * math.pi) * (1.0 + 1.4 * m * m)
    return lam, alpha_l, s_l, kv_l, sigma_l, p1, 0.5 * p2, p2 - p1


@jit
def _c_lin(kp, a, a0, alpha0, im, wm):
    """Linear extensions (C_Llin, C_Dlin, C_Mlin) at angle ``a`` (``docs/theory/onera.md``)."""
    if kp.clin_mode == 0:
        cl = 0.5 * a0 * math.sin(2.0 * (a - alpha0))  # hGAST l.2542
    else:
        cl = a0 * (a - alpha0)
    return cl, lerp(kp.cd_lin, im, wm), lerp(kp.cm0, im, wm) + lerp(kp.cm_alpha, im, wm) * (a - alpha0)


@jit
def _deficits(kp, a, a0, alpha0, im, wm):
    """Deficits DeltaC_X = C_Xlin(a) - C_Xst(a) for X = L, D, M (``docs/theory/onera.md``)."""
    cl, cd, cm = _c_lin(kp, a, a0, alpha0, im, wm)
    g = kp.alpha_grid
    return (
        cl - table_at(a, g, kp.cl_tab, im, wm),
        cd - table_at(a, g, kp.cd_tab, im, wm),
        cm - table_at(a, g, kp.cm_tab, im, wm),
    )


@jit
def _deficit_slopes(kp, a, a0, alpha0, im, wm):
    """d DeltaC_X / d alpha (for the Peters forcing e DeltaC')."""
    g = kp.alpha_grid
    if kp.clin_mode == 0:
        dl = a0 * math.cos(2.0 * (a - alpha0))
    else:
        dl = a0
    return (
        dl - table_slope_at(a, g, kp.cl_tab, im, wm),
        -table_slope_at(a, g, kp.cd_tab, im, wm),
        lerp(kp.cm_alpha, im, wm) - table_slope_at(a, g, kp.cm_tab, im, wm),
    )


@jit
def _sin_cos(kp, alpha):
    """``(sin alpha, cos alpha)``, or ``(alpha, 1)`` in the small-angle form."""
    if kp.small_angle == 1:
        return alpha, 1.0
    return math.sin(alpha), math.cos(alpha)


@jit
def _gamma1(kp, x, alpha, q, w, a0, alpha_l, sigma_l):
    """Attached circulation Gamma1 = X + alpha_L a0 W0 + alpha_L sigma W1 (inverse of the change of variable)."""
    return x[S_X1] + alpha_l * a0 * w * _sin_cos(kp, alpha)[0] + alpha_l * sigma_l * 0.5 * q * w


@jit
def onera_rhs(kp, x, u, dx):
    """State derivatives d x/dt [per s] of the ONERA-family model at input row ``u``."""
    _rhs(kp, x, u, dx, False)


@jit_inline
def _step_rhs(kp, x, u, dx):
    """The right-hand side the step integrates: :func:`onera_rhs`, without the BH lags for the BH variant (the step
    updates them exactly, :func:`_bh_lags`).  Inlined into the step's RK4: a library of its own, linked into the
    step, took 0.64 s of CPU time in a profile of the first coupled run (Zen 4 VM)."""
    _rhs(kp, x, u, dx, kp.variant == VARIANT_BH)


@jit
def _rhs(kp, x, u, dx, split):
    """:func:`onera_rhs`; with ``split`` the BH lags (``alpha_f``, ``f''``) are left out (the step updates them
    exactly beforehand, :func:`_bh_lags`) and their derivatives are zero."""
    alpha = u[U_ALPHA]
    adot = u[U_ALPHA_DOT]
    q = u[U_Q]
    w = max(u[U_SPEED], SPEED_FLOOR)
    mach = u[U_MACH]
    b = 0.5 * kp.chord
    inv_t = w / b  # 1/T
    im, wm = mach_weight(kp.mach_grid, mach)
    a0 = lerp(kp.a0, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    lam, alpha_l, s_l, kv_l, sigma_l, s_m, sigma_mp, sigma_m = attached_laws(mach, kp.mach_clamp)
    for i in range(x.shape[0]):
        dx[i] = 0.0
    # attached lift, Eq. (1.1) in the variable X (no input derivatives)
    w1 = 0.5 * q * w  # W1 = b theta_dot = q W / 2
    cl_lin, _, _ = _c_lin(kp, alpha, a0, alpha0, im, wm)
    g1 = _gamma1(kp, x, alpha, q, w, a0, alpha_l, sigma_l)
    dx[S_X1] = lam * inv_t * (w * cl_lin + sigma_l * w1 - g1)
    w0_rate = w * adot * _sin_cos(kp, alpha)[1]  # dW0/dt without its dW/dt part (see module docstring)

    if kp.variant == VARIANT_CLASSICAL:
        dcl, dcd, dcm = _deficits(kp, alpha, a0, alpha0, im, wm)
        dc2 = min(dcl * dcl, DC2_MAX)
        if kp.forcing == 1:
            sl, sd, sm = _deficit_slopes(kp, alpha, a0, alpha0, im, wm)
            rates = (w * sl * adot, w * sd * adot, w * sm * adot)  # W dDeltaC/dt (Peters 1985)
        else:
            rates = (w0_rate, w0_rate, w0_rate)  # dW0/dt (Tran-Petot), Eq. (1.2)
        defs = (dcl, dcd, dcm)
        for j in range(3):
            ia = S_GL + 2 * j
            a_x = kp.sa0[j] + kp.sa2[j] * dc2  # Eq. (1.3)
            r_root = kp.sr0[j] + kp.sr2[j] * dc2
            r_x = r_root * r_root
            e_x = kp.se2[j] * dc2
            dx[ia] = x[ia + 1]
            dx[ia + 1] = (  # Eq. (1.2)
                -a_x * inv_t * x[ia + 1] - r_x * inv_t * inv_t * (x[ia] + w * defs[j]) - e_x * inv_t * rates[j]
            )
    elif kp.variant == VARIANT_EDLIN:
        ad = x[S_AD]
        dad = inv_t * wrap_pi(alpha - ad) / kp.td  # Eq. (2.1) of docs/theory/onera_edlin.md, T_d in semichords
        dx[S_AD] = dad
        dcl, dcd, dcm = _deficits(kp, ad, a0, alpha0, im, wm)
        defs = (dcl, dcd, dcm)
        if kp.forcing == 1:
            sl, sd, sm = _deficit_slopes(kp, ad, a0, alpha0, im, wm)
            rates = (sl * dad, sd * dad, sm * dad)  # d DeltaC_X(alpha_d)/dt
        else:
            rates = (dad, dad, dad)  # d alpha_d/dt, Eq. (2.2) as written
        for j in range(3):
            ia = S_GL + 2 * j
            dx[ia] = x[ia + 1]
            dx[ia + 1] = (  # Eq. (2.2): constant a, r, e (linear), driven at the delayed angle
                -kp.sa0[j] * inv_t * x[ia + 1]
                - kp.sr0[j] * inv_t * inv_t * (x[ia] + w * defs[j])
                - kp.se2[j] * inv_t * w * rates[j]
            )
    else:
        if not split:
            af = x[S_AD]
            dx[S_AD] = inv_t * wrap_pi(alpha - af) / kp.td  # pressure lag (T_p) of the angle, onera_bh Eq. (3.1)
            fp = table_at(af, kp.alpha_grid, kp.f_tab, im, wm)
            dx[S_FPP] = inv_t * (fp - x[S_FPP]) / kp.tf  # boundary-layer lag T_f
        drive = (1.0 - min(max(x[S_FPP], 0.0), 1.0)) * w0_rate  # forcing only where the flow is separated
        separating = x[S_REG] > 0.5
        for j in range(3):
            ia = S_GL + 2 * j
            om = kp.omega[j] * inv_t
            dx[ia] = x[ia + 1]
            if separating:  # Van der Pol-Duffing, Eq. (3.2a) of docs/theory/onera_bh.md
                zr = x[ia] / (w * kp.zamp[j])
                dx[ia + 1] = (
                    kp.mu[j] * om * (1.0 - zr * zr) * x[ia + 1]
                    - om * om * x[ia] * (1.0 + kp.beta[j] * zr * zr)
                    + kp.efor[j] * inv_t * drive
                )
            else:  # damped oscillator, Eq. (3.2b) of docs/theory/onera_bh.md
                dx[ia + 1] = -2.0 * kp.zeta[j] * om * x[ia + 1] - om * om * x[ia] + kp.efor[j] * inv_t * drive


@jit
def onera_outputs(kp, x, u, y):
    """Loads (1.4)-(1.6) (BH assembly: ``docs/theory/onera_bh.md`` Eq. 3.1) at state ``x`` and input row ``u``."""
    alpha = u[U_ALPHA]
    adot = u[U_ALPHA_DOT]
    q = u[U_Q]
    qdot = u[U_Q_DOT]
    w = max(u[U_SPEED], SPEED_FLOOR)
    mach = u[U_MACH]
    b = 0.5 * kp.chord
    im, wm = mach_weight(kp.mach_grid, mach)
    a0 = lerp(kp.a0, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    lam, alpha_l, s_l, kv_l, sigma_l, s_m, sigma_mp, sigma_m = attached_laws(mach, kp.mach_clamp)
    c_gamma = _gamma1(kp, x, alpha, q, w, a0, alpha_l, sigma_l) / w
    ap = adot * b / w * _sin_cos(kp, alpha)[1]  # b dW0/dt / W^2 (reduced alpha' cos alpha)
    thp = 0.5 * q  # theta' = W1/W
    thpp = qdot * kp.chord / (4.0 * w)  # theta'' = b dW1/dt / W^2
    cl_lin, cd_lin, cm_lin = _c_lin(kp, alpha, a0, alpha0, im, wm)
    cl = c_gamma + s_l * ap + kv_l * thpp  # Eq. (1.4)
    cd = cd_lin  # Eq. (1.5), sigma_D = 0
    cm = cm_lin + sigma_mp * ap + sigma_m * thp + s_m * thpp  # Eq. (1.6), d_M = 0
    c2l = x[S_GL] / w
    c2d = x[S_GD] / w
    c2m = x[S_GM] / w
    if kp.variant == VARIANT_BH:
        dcl, dcd, dcm = _deficits(kp, x[S_AD], a0, alpha0, im, wm)  # static deficit at the delayed angle
        cl += c2l - dcl
        cd += c2d - dcd
        cm += c2m - dcm
        fout = x[S_FPP]
    else:
        cl += c2l
        cd += c2d
        cm += c2m
        a_f = x[S_AD] if kp.variant == VARIANT_EDLIN else alpha
        fout = table_at(a_f, kp.alpha_grid, kp.f_tab, im, wm)
    # far from attached flow (deep stall, reverse flow) the static polar: the linear extensions C_Xlin are not
    # periodic in alpha, so through +-180 deg they (and the stall systems they drive) would jump
    w = blend_weight(abs(wrap_pi(alpha - alpha0)), kp.static_from, kp.static_beyond)
    if w < 1.0:
        a = wrap_pi(alpha)
        app_l = s_l * ap + kv_l * thpp  # apparent-mass terms kept
        app_m = sigma_mp * ap + sigma_m * thp + s_m * thpp
        cl = w * (cl - app_l) + (1.0 - w) * table_at(a, kp.alpha_grid, kp.cl_tab, im, wm) + app_l
        cd = w * cd + (1.0 - w) * table_at(a, kp.alpha_grid, kp.cd_tab, im, wm)
        cm = w * (cm - app_m) + (1.0 - w) * table_at(a, kp.alpha_grid, kp.cm_tab, im, wm) + app_m
    project(cl, cd, cd_lin, alpha, y, Y_CN, Y_CC, Y_CL, Y_CD)
    y[Y_CM] = cm
    y[Y_F] = fout
    y[Y_CGAMMA] = c_gamma
    y[Y_C2L] = c2l
    y[Y_C2D] = c2d
    y[Y_C2M] = c2m
    y[Y_ALPHA_D] = x[S_AD]
    y[Y_REGIME] = x[S_REG]


@jit
def onera_init(kp, x, u, y):
    """Steady state at input row ``u`` (C_gamma = C_Llin, C_2X = -DeltaC_X, delayed angles equal to alpha)."""
    for i in range(x.shape[0]):
        x[i] = 0.0
    alpha = u[U_ALPHA]
    q = u[U_Q]
    w = max(u[U_SPEED], SPEED_FLOOR)
    mach = u[U_MACH]
    im, wm = mach_weight(kp.mach_grid, mach)
    a0 = lerp(kp.a0, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    lam, alpha_l, s_l, kv_l, sigma_l, s_m, sigma_mp, sigma_m = attached_laws(mach, kp.mach_clamp)
    cl_lin, _, _ = _c_lin(kp, alpha, a0, alpha0, im, wm)
    w1 = 0.5 * q * w
    x[S_X1] = w * cl_lin + sigma_l * w1 - alpha_l * a0 * w * _sin_cos(kp, alpha)[0] - alpha_l * sigma_l * w1
    x[S_AD] = alpha
    if kp.variant == VARIANT_BH:
        x[S_FPP] = table_at(alpha, kp.alpha_grid, kp.f_tab, im, wm)
    else:
        dcl, dcd, dcm = _deficits(kp, alpha, a0, alpha0, im, wm)
        x[S_GL] = -w * dcl
        x[S_GD] = -w * dcd
        x[S_GM] = -w * dcm
    for i in range(7):
        x[S_U0 + i] = u[i]
    onera_outputs(kp, x, u, y)


@jit
def _bh_discrete(kp, x, u):
    """BH regime switch (hysteretic, two thresholds) and amplitude limit after a step.

    Separating (Hopf on) when ``f'' < f_on`` and ``f''`` decreasing (``f' < f''``); back to reattaching when
    ``f'' > f_off`` or ``f'' - f'`` falls below ``-df_off`` (``f''`` increasing).  ``|z_X| = |Gamma2X/W|`` is
    limited to ``z_clip Z_X``; at the limit the outward rate is removed.
    """
    w = max(u[U_SPEED], SPEED_FLOOR)
    mach = u[U_MACH]
    im, wm = mach_weight(kp.mach_grid, mach)
    fp = table_at(x[S_AD], kp.alpha_grid, kp.f_tab, im, wm)
    fpp = x[S_FPP]
    if x[S_REG] > 0.5:
        if fpp > kp.f_off or fp - fpp > kp.df_off:
            x[S_REG] = 0.0
    elif fpp < kp.f_on and fp < fpp:
        x[S_REG] = 1.0
    for j in range(3):
        ia = S_GL + 2 * j
        lim = kp.z_clip * kp.zamp[j] * w
        if x[ia] > lim:
            x[ia] = lim
            if x[ia + 1] > 0.0:
                x[ia + 1] = 0.0
        elif x[ia] < -lim:
            x[ia] = -lim
            if x[ia + 1] < 0.0:
                x[ia + 1] = 0.0


@jit
def _bh_lags(kp, x, u0, u):
    """Exact update of the BH lags over the step for inputs linear over it (Leishman & Beddoes 1989 deficiency).

    ``T_p alpha_f' + alpha_f = alpha`` and ``T_f f''_rate + f'' = f'(alpha_f)``; stable for any step.
    """
    ds = (max(u0[U_SPEED], SPEED_FLOOR) + max(u[U_SPEED], SPEED_FLOOR)) * u[U_DT] / kp.chord
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    g = kp.alpha_grid
    fp_old = table_at(x[S_AD], g, kp.f_tab, im, wm)
    d_a = deficiency(wrap_pi(u0[U_ALPHA] - x[S_AD]), wrap_pi(u[U_ALPHA] - u0[U_ALPHA]), ds / kp.td)
    x[S_AD] = wrap_pi(u[U_ALPHA] - d_a)
    fp_new = table_at(x[S_AD], g, kp.f_tab, im, wm)
    d_f = deficiency(fp_old - x[S_FPP], fp_new - fp_old, ds / kp.tf)
    x[S_FPP] = fp_new - d_f


#: The steady start, inlined into the step (docs/dev/architecture.md, "Compile time").
_onera_init_inlined = inlined(onera_init)


@jit
def onera_step(kp, x, u, y):
    """One RK4 step from the stored previous input row to ``u`` (inputs linear over the step), then outputs."""
    dt = u[U_DT]
    if STARTS and dt <= 0.0:  # the steady start (see dynstall.models.base.STARTS)
        _onera_init_inlined(kp, x, u, y)
        return
    u0 = x[S_U0 : S_U0 + 7].copy()
    u0[U_ALPHA] = u[U_ALPHA] - wrap_pi(u[U_ALPHA] - u0[U_ALPHA])  # interpolate across +-180 deg the short way
    um = np.empty(7)
    ua = np.empty(7)
    ub = np.empty(7)
    split = kp.variant == VARIANT_BH
    if split:
        _bh_lags(kp, x, u0, u)
    # sub-steps so that the RK4 stays inside its stability region whatever the step (|lambda| h <= 2); the inputs
    # at a sub-step's start, middle and end interpolated from the step's ends
    ds = (max(u0[U_SPEED], SPEED_FLOOR) + max(u[U_SPEED], SPEED_FLOOR)) * dt / kp.chord
    n_sub = max(1, int(math.ceil(ds * kp.rate_max / 2.0)))
    h = dt / n_sub
    n = x.shape[0]
    w = np.empty(5 * n)  # the RK4's stage state, then k1 .. k4
    for k in range(n_sub):
        lerp_row(u0, u, k / n_sub, ua)
        lerp_row(u0, u, (k + 0.5) / n_sub, um)
        lerp_row(u0, u, (k + 1.0) / n_sub, ub)
        rk4_row_stages(_step_rhs, None, kp, (ua, um, ub), x, 0, w, 0, n, n, N_DYN, h)
    x[S_AD] = wrap_pi(x[S_AD])
    if split:
        _bh_discrete(kp, x, u)
    for i in range(7):
        x[S_U0 + i] = u[i]
    onera_outputs(kp, x, u, y)


@jit
def onera_switch(kp, x, u):
    """Discrete logic for :mod:`dynstall.integrate` (applied after every sample interval): the BH regime switch
    and amplitude limit; nothing for the classical and EDlin variants."""
    if kp.variant == VARIANT_BH:
        _bh_discrete(kp, x, u)


def variant_placeholders(**values) -> dict:
    """The variant fields of the kernel tuple with neutral values (no stall-law rows, EDlin/BH lags and
    oscillators), updated with ``values``."""
    z = np.zeros(3)
    out = dict(
        sa0=z,
        sa2=z,
        sr0=np.ones(3),
        sr2=z,
        se2=z,
        td=1.0,
        tf=1.0,
        omega=z,
        mu=z,
        zamp=np.ones(3),
        beta=z,
        zeta=z,
        efor=z,
        f_on=0.0,
        f_off=1.0,
        df_off=1.0,
        z_clip=1.0,
        forcing=0,
    )
    out.update(values)
    return out


class Onera(Model):
    """Classical ONERA model, Tran & Petot (1981) form, lift, drag and moment (registry name ``onera``).

    States (see the module docstring for the equations): ``X`` (attached circulation, Eq. 1.1 in transformed
    form), ``Gamma2L, Gamma2D, Gamma2M`` and their rates (Eq. 1.2), plus the previous input row used by the
    fixed-step integrator (its derivative is zero in :meth:`rhs`).  At constant angle the model reproduces the
    static C_L, C_D and C_M exactly (``C_gamma = C_Llin``, ``C_2X = -DeltaC_X``).
    """

    name = "onera"
    title = "ONERA, Tran & Petot (1981) form: lift, drag and moment with Mach laws (hGAST coefficient set)"
    family = "ONERA"
    references = (
        "K. Q. Tran and D. Petot, Semi-empirical model for the dynamic stall of airfoils in view of the application "
        "to the calculation of responses of a helicopter blade in forward flight, Vertica 5(1):35-53, 1981",
        "D. Petot and R. Dat, Unsteady aerodynamic loads on an oscillating airfoil with unsteady stall, ONERA TP "
        "1987-7, 1987",
        "coefficient set and Mach laws as coded in NTUA hGAST source/raft.f90 (``docs/theory/onera.md``)",
    )
    kind = "continuous"
    provenance = "faithful"
    Parameters = OneraParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("cl_alpha", "alpha0_deg", "cd_lin", "cm0", "cm_alpha")
    variant = VARIANT_CLASSICAL
    init = staticmethod(onera_init)
    step = staticmethod(onera_step)
    rhs = staticmethod(onera_rhs)
    outputs = staticmethod(onera_outputs)
    #: integrated states (the rest: BH regime flag and the input memory of the fixed-step integrator)
    n_continuous = N_DYN
    switch = staticmethod(onera_switch)

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None):
        """The linear-extension quantities from ``polar`` (lift slope, zero-lift angle, minimum drag, moment line)."""
        if polar is None:
            return cls.Parameters()
        return cls.Parameters().replace(
            cl_alpha=polar.cl_alpha,
            alpha0_deg=polar.alpha0_cl / DEG,
            cd_lin=polar.cd0,
            cm0=float(polar.interp("cm", polar.alpha0_cl)),
            cm_alpha=cm_slope(polar),
        )

    def _variant_fields(self) -> dict:
        """Variant fields of the kernel tuple that ``pack`` combines by hand from several parameters: the rows L, D, M
        of the stall laws (a0, a2, r0, r2, e2)."""
        p = self.parameters
        return dict(
            sa0=np.array([p.la0, p.da0, p.ma0]),
            sa2=np.array([p.la2, p.da2, p.ma2]),
            sr0=np.array([p.lr0, p.dr0, p.mr0]),
            sr2=np.array([p.lr2, p.dr2, p.mr2]),
            se2=np.array([p.le2, p.de2, p.me2]),
        )

    def pack(self) -> OneraKernel:
        if self.family is None:
            from ..errors import PolarError

            raise PolarError(f"{self.name} needs a static polar (its loads are built on the static tables)")
        tabs = static_tables(self.family)
        # every parameter declared with param(kernel=...), then the variant's rows; neutral values for the rest
        fields = variant_placeholders(**kernel_values(self.parameters, self.schedule()), **self._variant_fields())
        return OneraKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            variant=self.variant,
            alpha_grid=tabs["alpha_grid"],
            cl_tab=tabs["cl"],
            cd_tab=tabs["cd"],
            cm_tab=tabs["cm"],
            f_tab=tabs["f_st"],
            **fields,
            rate_max=self._rate_max(fields),
        )

    def _rate_max(self, fields: dict) -> float:
        """Bound on the largest eigenvalue modulus of the state equations, per semichord of travel.

        For ``z'' + a z' + r z``: ``|lambda| <= a + sqrt(r)``; classical laws at ``DeltaC_L^2 = DC2_MAX``; EDlin with
        its constants and ``1/T_d``; BH: the Van der Pol damping at the amplitude limit, ``mu w (z_clip^2 - 1)``,
        the reattaching ``2 zeta w``, and the Duffing stiffness at the limit, ``w sqrt(1 + 3 beta z_clip^2)``.  The
        step is cut into sub-steps of at most ``2/rate_max`` semichords.
        """
        lam = 0.17  # attached lag lambda (its largest value, M = 0)
        sa0, sa2, sr0, sr2 = fields["sa0"], fields["sa2"], fields["sr0"], fields["sr2"]
        if self.variant == VARIANT_CLASSICAL:
            a = sa0 + sa2 * DC2_MAX
            root = sr0 + sr2 * DC2_MAX
            return float(max(lam, np.max(a + root)))
        if self.variant == VARIANT_EDLIN:
            return float(max(lam, np.max(sa0 + np.sqrt(sr0)), 1.0 / fields["td"]))
        w, mu, beta, zeta, zc = fields["omega"], fields["mu"], fields["beta"], fields["zeta"], fields["z_clip"]
        damping = np.maximum(mu * w * (zc * zc - 1.0), 2.0 * zeta * w)
        stiffness = w * np.sqrt(1.0 + 3.0 * beta * zc * zc)
        return float(max(lam, np.max(damping + stiffness)))

    def max_step(self) -> float:
        return 0.5

    def step_limit_reason(self) -> str:
        return "accuracy and stability of the fixed-step RK4 integration of the stall oscillators"
