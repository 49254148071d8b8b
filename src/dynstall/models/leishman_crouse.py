"""Leishman–Crouse (1989) state-space dynamic stall model: 12 first-order states (registry ``leishman-crouse``).

The model of Leishman & Crouse (AIAA 89-1319, 1989) written, as the paper does, as first-order state
equations that any ODE solver can integrate together with a structure, and that can be linearized:

* eight attached-flow states in the diagonal canonical form of Leishman & Nguyen (1990), compressible, from
  angle of attack and pitch rate, for normal force and quarter-chord pitching moment (LC89 Eqs. 5-13, the
  matrices of Leishman & Nguyen 1990 — :func:`attached_matrices` returns A, B, C, D at any Mach number);
* ``x9``: the lagged potential normal force ``C'_N`` (time constant ``T_p``, LC89 Eqs. 17-18), whose crossing of
  ``C_N1`` is the onset of leading-edge separation;
* ``x10``: the unsteady trailing-edge separation point ``f''`` (``T_f``, Eqs. 24-25), from the static ``f`` at the
  effective angle ``alpha_f = C'_N / C_Nalpha`` (Eq. 24);
* ``x11``: the vortex lift ``C^v_N`` (``T_v``, Eqs. 30-32), fed by the rate of the Kirchhoff excess circulation
  ``C_v = C^C_N (1 - K_N)`` while the vortex clock ``tau_v`` (started at the ``C_N1`` onset) is below ``T_vl``;
  vortex centre of pressure Eq. 33;
* ``x12``: the separation point of the pitching moment ``f_M`` (lag ``T_f/2`` of the quasi-steady ``f'``, the
  "final state" of the paper's model modifications, Eq. 34),

with the outputs of the paper: ``C_N = C^f_N + C^v_N`` (Eq. 35), ``C^f_N`` the Kirchhoff normal force (Eq. 26),
the chord force (Eq. 29), the moment from the centre-of-pressure fit (Eqs. 22, 28) plus the vortex, impulsive and
pitch-rate moments, and ``C_L``, ``C_D`` resolved through the geometric angle (Eq. 16).  Speed and Mach enter the
matrices at each instant.

State coordinates
-----------------
The eight attached states are integrated in *normalised* coordinates ``xi_i = -a_ii x_i`` (``x_i``: the LN90
states of :func:`attached_matrices`).  For constant speed and Mach this is a diagonal similarity transformation
(same eigenvalues, same transfer function; ``attached_matrices(..., form="normalized")`` gives the transformed
B and C).  Each ``xi_i`` is then a first-order lag of its input (``alpha_3/4`` for the circulatory states,
``alpha`` or ``q`` for the others), which fixes what stays continuous when speed or Mach change: the effective
angle ``alpha_E`` (Eq. 14) is carried through a speed change rather than the time integral ``x_i``, which in the
raw LN90 coordinates would make ``C^C_N = c11(V) x1`` jump in proportion to the speed (a spurious effect with the
sign opposite to Isaacs/Greenberg theory), and the states stay finite as the speed goes to zero.  This is the
behaviour of the discrete Leishman–Beddoes recursions in semichord time, so the two models are the same linear
system in attached flow (tests/test_leishman_crouse.py checks their convergence as dt -> 0).

Choices where the sources disagree, with the alternative as a parameter:

* **0.75 factor** on ``K_alpha``, ``K_q`` (Leishman & Nguyen 1990 conclusion; LB89): ``k_factor = 0.75`` (1 gives
  the raw LN90 formulas).
* ``K_q = 1/[(1 - M) + 2 pi beta M^2 (A1 b1 + A2 b2)]`` (Pancini's and BYU's state-space codes, OpenFAST;
  Pla Olea's BLcode ``0.5 (1 - M)`` is a typo).
* **K_qM** in the ``x8`` time constant ``K_qM T_I`` (Leishman & Nguyen 1990): ``kqm_form = "ln90"``;
  OpenFAST (Damiani & Hayman 2019 Eqn 1.29) squares it (``"squared"``).
* **c27** (circulatory pitch-rate moment): ``-(C_Nalpha/16) b5 beta^2 (2V/c)`` with the model's normal-force slope,
  steady value ``-(C_Nalpha/16) q`` (the beta factor is not applied twice); ``cmq_slope = "2pi"`` gives
  ``pi/8`` (incompressible slope).  ``b5 = 0.5`` (LN90).
* Sign of the impulsive pitch-rate normal force: **plus** (LN90 D matrix, piston theory).
* Indicial constants with ``A1 + A2 < 1`` (e.g. Jones') add the direct term ``C_Nalpha (1 - A1 - A2) alpha_3/4`` to
  D so that the circulatory step response is ``1 - A1 e^{-b1 beta^2 s} - A2 e^{-b2 beta^2 s}``; it is zero for the
  Beddoes constants (LN90's D is recovered).
* **Vortex feed** until ``tau_v = T_vl``: the paper's text says twice that accumulation ends when the vortex reaches
  the trailing edge "after ... T_vl" (and the centre of pressure peaks there), while its Eq. 32 reads "2 T_vl" in
  the scan; ``vortex_feed = "2tvl"`` gives the printed equation.  The feed enters as ``dC_v/dt`` (Eqs. 30-31), not
  ``C_v / T_v``.
* **Vortex centre of pressure** amplitude 0.25 (LC89 Eq. 33; ``x_cp_bar``, 0.20 in LB89).
* **Moment separation point**: ``f_M = max(f'', x12)`` (as in Pla Olea's BLcode): ``x12`` (lag ``T_f/2``) leads
  during reattachment, ``f''`` while separating, which is the paper's "different effective separation point ...
  during reattachment";
  ``moment_separation = "lift"`` uses ``f''`` (drops ``x12``, as the discrete LB89 model does).
* **Moment reference normal force** in Eq. 28: the Kirchhoff-reduced ``C_Nalpha K_N (alpha_E - alpha0)``, which
  reproduces the static moment that the Eq. 22 fit was made on; ``moment_reference = "circulatory"`` gives
  the text's ``C^C_N``.
* **Chord force** ``eta C_Nalpha (alpha_E - alpha0) alpha_E sqrt(f'')`` (Eq. 29, small-angle form, which is
  ``eta C_Nalpha alpha_E^2 sqrt(f'')`` for a symmetric airfoil); ``chord_force = "tan"`` gives the
  ``tan(alpha_E)`` form of the discrete model.  The deep-stall "modification to the chord force" the paper takes
  from the discrete model is its ``D_f`` drop (``chord_force_drop``).
* **Time-constant changes** "updated during each pass" (paper, "Modifications to the Model", by reference to the
  1986 discrete model): the same rules as :mod:`dynstall.models.beddoes_leishman` (``time_constants``, shared code
  ``tc_rules``), here with the trailing-edge separation flag taken as ``f''`` decreasing (``f' < f''``).
* The vortex clock runs in semichords; it starts when ``x9`` crosses ``C_N1`` (or ``C_N2``) and, once started,
  runs until the vortex has passed the trailing edge (``T_vl``) after the separation ends; secondary shedding
  restarts it after ``T_vl + 2 (1 - f'')/St_sh`` (paper: "secondary vortex shedding ... based on an effective
  Strouhal number").

Discrete switches.  The vortex onset and its clock, the feed cut-off and the time-constant changes are
piecewise-constant flags kept after the 13 continuous states (12 model states and the clock).  :func:`lc_switch`
sets them from the current state and input; :func:`lc_events` gives the functions whose zeros are the switching
instants, so :mod:`dynstall.integrate` can locate them with adaptive solvers (scipy ``solve_ivp`` events) and
restart there.  Between switches :func:`lc_rhs` is smooth.

Compiled step (``engine="numba"``/``"python"``, the default ``simulate`` path).  Each state is a first-order lag,
so one step advances it by the exact exponential solution for an input linear in time over the step
(``y1 = c1 + (y0 - c0) e^{-r} - (c1 - c0)(1 - e^{-r})/r``, ``r = dt/T`` with the mean of the rates at both ends):
exact for the linear attached states at constant speed, second order in general, unconditionally stable for the
stiff impulsive states (``a33 ... a88 ~ -a/c``).  The cascade is advanced in order (attached -> ``x9`` ->
``x10, x12`` -> ``x11``) so each lag sees its input at both ends of the step.  The switches are then applied at the
end of the step (first-order timing, as in the discrete model); :mod:`dynstall.integrate` offers RK4 with event
location and the scipy solvers.

References
----------
J. G. Leishman and G. L. Crouse, "State-space model for unsteady airfoil behavior and dynamic stall",
AIAA 89-1319, 1989.
J. G. Leishman and K. Q. Nguyen, "State-space representation of unsteady airfoil behavior", AIAA Journal 28(5),
836-844, 1990.
J. G. Leishman, "Validation of approximate indicial aerodynamic functions for two-dimensional subsonic flow",
Journal of Aircraft 25(10), 914-922, 1988.
J. G. Leishman and T. S. Beddoes, "A semi-empirical model for dynamic stall", Journal of the American Helicopter
Society 34(3), 3-17, 1989.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import NamedTuple

import numpy as np

from ..attached import k_alpha, k_alpha_m, k_q, k_q_m
from ..numerics import clip, inlined, interp2, jit, lerp, mach_weight, wrap_pi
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
    kernel_declarations,
    kernel_values,
    param,
)
from .beddoes_leishman import (
    TC_FIXED,
    TC_LB89,
    TC_OPENFAST,
    BeddoesLeishman,
    BeddoesLeishmanParameters,
    LBKernel,
)
from .beddoes_leishman import f_static as _lb_f_static
from .beddoes_leishman import static_blend as _lb_static_blend
from .beddoes_leishman import tc_rules as _lb_tc_rules

#: The discrete model's stages that take the kernel tuple, inlined here by numba (copies, the same code): compiled
#: on their own for this model's kernel tuple (its 73 fields passed as arguments) they took about 1.4 s of CPU time
#: in a profile of the first coupled run (Zen 4 VM); the discrete model has LLVM inline them into its step.
f_static = inlined(_lb_f_static)
static_blend = inlined(_lb_static_blend)
tc_rules = inlined(_lb_tc_rules)

DEG = math.pi / 180.0
#: Mach number floor: the speed floor at the standard speed of sound (keeps T_I = c M / V finite as U -> 0).
MACH_FLOOR = SPEED_FLOOR / 340.3
#: Floor of sqrt(f'') in dK_N/df'' = (1 + 1/sqrt f'')/4 (the vortex feed of the right-hand side, f'' -> 0).
SQRT_F_FLOOR = 1e-4
#: Offsets that keep event functions away from identically-zero values (no chattering at rest).
EVENT_EPS = 1e-12


@dataclass(frozen=True, kw_only=True)
class LeishmanCrouseParameters(BeddoesLeishmanParameters):
    """Parameters of the Leishman–Crouse (1989) state-space model.

    The airfoil quantities, time constants and indicial constants are those of the Leishman–Beddoes model
    (same names, same defaults, same polar-derived values); the fields below are the state-space model's own
    choices (see the module docstring).
    """

    x_cp_bar: float = param(
        0.25, "-", "vortex centre-of-pressure amplitude (LC89 Eq. 33: 0.25; LB89 0.20)", lo=0.0, hi=1.0, kernel="scalar"
    )
    moment_separation: str = param(
        "max",
        doc="separation point of the moment: 'max' (max(f'', x12), x12 lagged with T_f/2, LC89 Eq. 34) or "
        "'lift' (f'' as for the normal force)",
        choices=("max", "lift"),
        kernel="enum",
        kernel_name="moment_max",
        kernel_values={"max": 1, "lift": 0},
    )
    cmq_slope: str = param(
        "cn_alpha",
        doc="slope in the circulatory pitch-rate moment c27: 'cn_alpha' (-(C_Nalpha/16) q) or '2pi' (-(pi/8) q)",
        choices=("cn_alpha", "2pi"),
        kernel="enum",
        kernel_name="cmq_2pi",
        kernel_values={"cn_alpha": 0, "2pi": 1},
    )
    chord_force: str = param(
        "small-angle",
        doc="potential chord force: 'small-angle' (C_Nalpha (alpha_E - alpha0) alpha_E, LC89 Eq. 29) or 'tan' "
        "(C_Nalpha (alpha_E - alpha0) tan alpha_E, as the discrete model)",
        choices=("small-angle", "tan"),
        kernel="enum",
        kernel_name="cc_small_angle",
        kernel_values={"small-angle": 1, "tan": 0},
    )

    #: Options of the discrete model that this state-space model implements, with the values it implements.
    SUPPORTED_OPTIONS = {
        "vortex_clock": ("lb89",),
        "onset": ("cn_prime",),
        "vortex_source": ("circulatory",),
        "vortex_feed": ("tvl", "2tvl"),
        "chord_force_model": ("lb89",),
        "vortex_chord_force": (False,),
        "normal_force": ("kirchhoff",),
        "cm_mode": ("fit", "table"),
        "moment_reference": ("kirchhoff", "circulatory"),
        "delta_alpha1_deg": (0.0,),
        "k_ct": (0.0,),
        "vortex_clip": (False,),
        "tp_low_mach": (0.0,),
        "tf_low_mach": (0.0,),
        "profile": ("lb89", "lb89-openfast-sigma"),
    }

    def check(self) -> None:
        super().check()
        from ..errors import ParameterError

        for name, allowed in self.SUPPORTED_OPTIONS.items():
            value = getattr(self, name)
            if value not in allowed:
                raise ParameterError(
                    f"leishman-crouse does not implement {name}={value!r} (it implements {list(allowed)}); "
                    "use beddoes-leishman for it"
                )


#: The kernel fields declared by the state-space model's own parameters (``param(kernel=...)``: its switches, as
#: codes), not by those it shares with the Leishman–Beddoes model: ``(kernel field, parameter field)``.
OWN_KERNEL_FIELDS = tuple(
    (kname, fname)
    for kname, fname, *_ in kernel_declarations(LeishmanCrouseParameters)
    if fname not in {f.name for f in fields(BeddoesLeishmanParameters)}
)

#: Kernel tuple: the Leishman–Beddoes kernel fields (polar tables and parameters, built by the same code) plus
#: the state-space model's switches (:data:`OWN_KERNEL_FIELDS`).
LCKernel = NamedTuple(
    "LCKernel", [*LBKernel.__annotations__.items(), *((kname, int) for kname, _ in OWN_KERNEL_FIELDS)]
)

# ----------------------------------------------------------------------------- state layout
# continuous states: 8 attached (normalised LN90 states), x9..x12 of LC89, the vortex clock
(S_XI1, S_XI2, S_XI3, S_XI4, S_XI5, S_XI6, S_XI7, S_XI8, S_X9, S_X10, S_X11, S_X12, S_TAU) = range(13)
N_CONTINUOUS = 13
# discrete flags (set by lc_switch) and the memory of the compiled step (previous sample)
(S_LESF, S_ACTIVE, S_FEED, S_FF, S_FV, S_CPV, S_UA, S_UQ, S_UV, S_UM, S_CNP, S_FP, S_CV) = range(13, 26)
N_STATES = 26
STATE_NAMES = ("xi1", "xi2", "xi3", "xi4", "xi5", "xi6", "xi7", "xi8", "x9", "x10", "x11", "x12", "tau_v")
# diagnostic output columns (after the common six); names shared with beddoes-leishman where they agree
(Y_ALPHA_E, Y_CN_PRIME, Y_F_PRIME, Y_CNV, Y_CMV, Y_TAU, Y_CNP, Y_CNI, Y_FM, Y_LESF) = range(6, 16)
DIAGNOSTICS = (
    "alpha_e",
    "cn_prime",
    "f_prime",
    "cn_v",
    "cm_v",
    "tau_v",
    "cn_potential",
    "cn_impulsive",
    "f_m",
    "lesf",
)
N_EVENTS = 9


# ----------------------------------------------------------------------------- attached flow
@jit
def _flow(kp, u):
    """(speed, Mach, 2V/c [1/s], T_I = c/a [s]) with the U -> 0 floors."""
    speed = max(u[U_SPEED], SPEED_FLOOR)
    mach = max(u[U_MACH], MACH_FLOOR)
    return speed, mach, 2.0 * speed / kp.chord, kp.chord * mach / speed


@jit
def attached_rates(kp, mach, w, ti):
    """The eight eigenvalues ``-a_ii`` [1/s] of the attached system (Leishman & Nguyen 1990).

    ``w = 2V/c``, ``ti = T_I = c/a``.  Circulatory: ``w beta^2 b1``, ``w beta^2 b2`` (LC89 Eqs. 7-8, exponents of
    Beddoes' indicial function scaled by beta^2) and ``w beta^2 b5``; impulsive: ``1/(K T_I)`` with ``K_alpha``,
    ``K_q``, ``b3 K_alphaM``, ``b4 K_alphaM``, ``K_qM`` (LC89 Eq. 11, T_alpha = K_alpha T_I).
    """
    beta2 = 1.0 - mach * mach
    ka = k_alpha(mach, kp.a1, kp.b1, kp.a2, kp.b2, kp.k_factor)
    kq = k_q(mach, kp.a1, kp.b1, kp.a2, kp.b2, kp.k_factor)
    kam = k_alpha_m(mach, kp.a3, kp.b3, kp.a4, kp.b4)
    kqm = k_q_m(mach, kp.a5, kp.b5)
    if kp.kqm_sq == 1:
        kqm = kqm * kqm  # OpenFAST's discrete form (Damiani & Hayman 2019 Eqn 1.29)
    return (
        w * beta2 * kp.b1,  # -a11
        w * beta2 * kp.b2,  # -a22
        1.0 / (ka * ti),  # -a33
        1.0 / (kq * ti),  # -a44
        1.0 / (kp.b3 * kam * ti),  # -a55
        1.0 / (kp.b4 * kam * ti),  # -a66
        w * beta2 * kp.b5,  # -a77
        1.0 / (kqm * ti),  # -a88
    )


@jit
def attached_loads(kp, x, alpha, q, mach, cn_alpha, alpha0):
    """Attached-flow outputs ``y = C x + D u`` in normalised coordinates (Leishman & Nguyen 1990).

    Returns ``(alpha_E, C^C_N, C^I_N, C_M attached)`` where the moment holds the impulsive and pitch-rate terms
    (the circulatory ``K0 C^C_N`` term belongs to the centre-of-pressure moment, Eq. 28).
    """
    a34 = alpha + 0.5 * q  # LC89 Eq. 9: angle at the 3/4 chord drives the circulatory states
    direct = 1.0 - kp.a1 - kp.a2
    alpha_e = direct * a34 + kp.a1 * x[S_XI1] + kp.a2 * x[S_XI2]  # LC89 Eq. 14 (c11, c12)
    if abs(alpha_e - alpha0) > math.pi:  # a motion that has turned through +-180 deg: the same physical angle
        alpha_e = alpha0 + wrap_pi(alpha_e - alpha0)
    cnc = cn_alpha * (alpha_e - alpha0)  # LC89 Eq. 10
    cni = (4.0 / mach) * (alpha - x[S_XI3]) + (q - x[S_XI4]) / mach  # LC89 Eqs. 11-12; LN90 c13, c14, D(1,:)
    cmi = -(kp.a3 * (alpha - x[S_XI5]) + kp.a4 * (alpha - x[S_XI6])) / mach  # LN90 c25, c26, D(2,1)
    cmi = cmi - (7.0 / (12.0 * mach)) * (q - x[S_XI8])  # LN90 c28, D(2,2)
    slope = 2.0 * math.pi if kp.cmq_2pi == 1 else cn_alpha
    cmq = -(slope / 16.0) * ((1.0 - kp.a5) * q + kp.a5 * x[S_XI7])  # LN90 c27
    return alpha_e, cnc, cni, cmi + cmq


@jit
def _polar_point(kp, u):
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    return im, wm, lerp(kp.cn_alpha, im, wm), lerp(kp.alpha0, im, wm)


@jit
def _kirchhoff(f):
    """``(f'' clipped, sqrt f'', K_N = ((1 + sqrt f'')/2)^2)`` (LC89 Eq. 20)."""
    fpp = clip(f, 0.0, 1.0)
    sq = math.sqrt(fpp)
    return fpp, sq, 0.25 * (1.0 + sq) * (1.0 + sq)


# ----------------------------------------------------------------------------- right-hand side and outputs
@jit
def lc_rhs(kp, x, u, dx):
    """State derivative [1/s] of the 13 continuous states at ``x`` and the input row ``u`` (flags held)."""
    speed, mach, w, ti = _flow(kp, u)
    im, wm, cn_alpha, alpha0 = _polar_point(kp, u)
    alpha = u[U_ALPHA]
    q = u[U_Q]
    a34 = alpha + 0.5 * q
    l1, l2, l3, l4, l5, l6, l7, l8 = attached_rates(kp, mach, w, ti)
    # --- attached states, x_dot = A x + B u in normalised form (LC89 Eq. 13; LN90): each a lag of its input
    dx[S_XI1] = l1 * (a34 - x[S_XI1])
    dx[S_XI2] = l2 * (a34 - x[S_XI2])
    dx[S_XI3] = l3 * (alpha - x[S_XI3])  # LC89 Eq. 11
    dx[S_XI4] = l4 * (q - x[S_XI4])
    dx[S_XI5] = l5 * (alpha - x[S_XI5])
    dx[S_XI6] = l6 * (alpha - x[S_XI6])
    dx[S_XI7] = l7 * (q - x[S_XI7])
    dx[S_XI8] = l8 * (q - x[S_XI8])
    alpha_e, cnc, cni, _ = attached_loads(kp, x, alpha, q, mach, cn_alpha, alpha0)
    # --- x9: lagged potential normal force (LC89 Eqs. 17-18), T_p' = T_p c/(2V)
    dx[S_X9] = w / kp.tp * (cnc + cni - x[S_X9])
    # --- x10, x12: separation points (LC89 Eqs. 24-25 and 34) from f' at alpha_f = C'_N / C_Nalpha
    fp = f_static(kp, x[S_X9] / cn_alpha + alpha0, im, wm)
    rf = w / (kp.tf * x[S_FF])
    dx[S_X10] = rf * (fp - x[S_X10])
    dx[S_X12] = 2.0 * rf * (fp - x[S_X12])  # time constant T_f/2
    # --- x11: vortex lift (LC89 Eqs. 30-32): decay with T_v', fed by dC_v/dt while the vortex accumulates
    dx[S_X11] = -w / (kp.tv * x[S_FV]) * x[S_X11]
    if x[S_FEED] > 0.5:
        fpp, sq, kn = _kirchhoff(x[S_X10])
        dae = kp.a1 * dx[S_XI1] + kp.a2 * dx[S_XI2] + (1.0 - kp.a1 - kp.a2) * (u[U_ALPHA_DOT] + 0.5 * u[U_Q_DOT])
        dkn = 0.25 * (1.0 + 1.0 / max(sq, SQRT_F_FLOOR)) * dx[S_X10]  # dK_N/dt
        dx[S_X11] += cn_alpha * dae * (1.0 - kn) - cnc * dkn  # d/dt [C^C_N (1 - K_N)], Eq. 32
    # --- vortex clock [semichords]: d tau_v/dt = 2V/c while it runs
    dx[S_TAU] = w if x[S_ACTIVE] > 0.5 else 0.0
    for i in range(N_CONTINUOUS, x.shape[0]):
        dx[i] = 0.0


@jit
def _vortex_cp(kp, x):
    """Vortex centre of pressure aft of the quarter chord, LC89 Eq. 33 (held after the clock resets)."""
    if x[S_ACTIVE] > 0.5:
        return kp.x_cp_bar * (1.0 - math.cos(math.pi * min(max(x[S_TAU], 0.0) / kp.tvl, 1.0)))
    return x[S_CPV]


@jit
def lc_outputs(kp, x, u, y):
    """Output row (C_N, C_C, C_L, C_D, C_M, f'' and the diagnostics) at state ``x`` and input ``u``."""
    mach = max(u[U_MACH], MACH_FLOOR)
    im, wm, cn_alpha, alpha0 = _polar_point(kp, u)
    alpha = u[U_ALPHA]
    alpha_e, cnc, cni, cm_att = attached_loads(kp, x, alpha, u[U_Q], mach, cn_alpha, alpha0)
    fpp, sqf, kn = _kirchhoff(x[S_X10])
    cn_red = cn_alpha * kn * (alpha_e - alpha0)
    cnf = cn_red + cni  # LC89 Eq. 26
    cnv = x[S_X11]
    cmv = -_vortex_cp(kp, x) * cnv  # moment of the vortex lift, LC89 Eq. 33
    # --- pitching moment, LC89 Eqs. 22, 28 with the moment separation point f_M
    fm = max(fpp, clip(x[S_X12], 0.0, 1.0)) if kp.moment_max == 1 else fpp
    if kp.cm_mode == 0:
        xcp = (
            lerp(kp.k0, im, wm) + lerp(kp.k1, im, wm) * (1.0 - fm) + lerp(kp.k2, im, wm) * math.sin(math.pi * fm**kp.m)
        )
    else:
        xcp = interp2(fm, kp.xcp_f, kp.xcp_value, im, wm)
    cn_ref = cn_red if kp.moment_ref == 0 else cnc
    cm = xcp * cn_ref + lerp(kp.cm0, im, wm) + cmv + cm_att
    # --- chord force, LC89 Eq. 29, with the deep-stall drop of the discrete model
    ae_c = clip(alpha_e, -1.047, 1.047)  # kept bounded beyond +-60 deg, as the discrete model (not meant for it)
    if kp.cc_small_angle == 1:
        ccp = cn_alpha * (alpha_e - alpha0) * ae_c
    else:
        ccp = cn_alpha * (alpha_e - alpha0) * math.tan(ae_c)
    cc = kp.eta * ccp * sqf
    cn1 = lerp(kp.cn1, im, wm)
    cn2 = lerp(kp.cn2, im, wm)
    if kp.cc_drop == 1:
        cnp9 = x[S_X9]
        phi = kp.df * (cnp9 - cn1) if cnp9 > cn1 else (kp.df * (cn2 - cnp9) if cnp9 < cn2 else 0.0)
        if phi > 0.0:
            cc = cc * fpp**phi
    cn = cnf + cnv  # LC89 Eq. 35
    cn, cc, cm = static_blend(kp, alpha, alpha0, cn, cc, cm, cni, cm_att, im, wm)  # far from attached flow
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    y[Y_CN] = cn
    y[Y_CC] = cc
    y[Y_CL] = cn * ca + cc * sa
    y[Y_CD] = cn * sa - cc * ca + lerp(kp.cd0, im, wm)  # LC89 Eq. 16 plus C_D0
    y[Y_CM] = cm
    y[Y_F] = fpp
    y[Y_ALPHA_E] = alpha_e
    y[Y_CN_PRIME] = x[S_X9]
    y[Y_F_PRIME] = f_static(kp, x[S_X9] / cn_alpha + alpha0, im, wm)
    y[Y_CNV] = cnv
    y[Y_CMV] = cmv
    y[Y_TAU] = x[S_TAU] if x[S_ACTIVE] > 0.5 else 0.0
    y[Y_CNP] = cnc + cni
    y[Y_CNI] = cni
    y[Y_FM] = fm
    y[Y_LESF] = x[S_LESF]


# ----------------------------------------------------------------------------- discrete switches
@jit
def lc_events(kp, x, u, g):
    """Switching functions: a sign change of ``g[k]`` is a switch of the discrete logic (see :func:`lc_switch`).

    0, 1: ``x9 - C_N1``, ``x9 - C_N2`` (leading-edge separation onset/end); 2, 3: ``tau_v - T_vl``,
    ``tau_v - 2 T_vl``; 4: ``tau_v - T_vl - T_st`` (secondary shedding); 5: ``alpha_dot (alpha - alpha0)``
    (``|alpha|`` increasing); 6: ``f'' - f'`` (trailing-edge separation progressing); 7: ``f'' - 0.7``; 8:
    ``q_dot (alpha_3/4 - alpha0)``.  Functions that cannot switch anything with the current options are constant.
    """
    im, wm, cn_alpha, alpha0 = _polar_point(kp, u)
    for k in range(N_EVENTS):
        g[k] = 1.0
    if kp.vortex == 1:
        g[0] = x[S_X9] - lerp(kp.cn1, im, wm)
        g[1] = x[S_X9] - lerp(kp.cn2, im, wm)
        if x[S_ACTIVE] > 0.5:
            tau = x[S_TAU]
            g[2] = tau - kp.tvl
            g[3] = tau - 2.0 * kp.tvl
            if kp.secondary == 1:
                g[4] = tau - kp.tvl - 2.0 * (1.0 - clip(x[S_X10], 0.0, 1.0)) / kp.st_sh
    if kp.tc_mode != TC_FIXED:
        g[5] = u[U_ALPHA_DOT] * (u[U_ALPHA] - alpha0) + EVENT_EPS
    if kp.tc_mode == TC_OPENFAST:
        fp = f_static(kp, x[S_X9] / cn_alpha + alpha0, im, wm)
        g[6] = x[S_X10] - fp - EVENT_EPS
        g[7] = x[S_X10] - 0.7
        g[8] = u[U_Q_DOT] * (u[U_ALPHA] + 0.5 * u[U_Q] - alpha0) + EVENT_EPS


@jit
def lc_switch(kp, x, u):
    """Discrete logic at the current state and input: vortex onset, clock resets, feed and time-constant flags.

    Leading-edge separation when ``x9 > C_N1`` or ``x9 < C_N2`` (LC89: "when C'_N(t) exceeds C_N1"); the clock
    starts at the onset, restarts after ``T_vl + T_st`` while the separation persists (secondary vortex), and
    stops (reset to 0) once the vortex has passed the trailing edge (``tau_v > T_vl``) without separation.  The
    vortex feeds while ``tau_v <= T_vl`` (or ``2 T_vl``).  The flags are the signs of :func:`lc_events`.
    """
    g = np.empty(N_EVENTS)
    lc_events(kp, x, u, g)
    lesf = kp.vortex == 1 and (g[0] > 0.0 or g[1] < 0.0)
    active = x[S_ACTIVE] > 0.5
    tau = x[S_TAU]
    if lesf:
        if not active:
            tau = 0.0
            active = True
        elif kp.secondary == 1 and g[4] >= 0.0:
            x[S_CPV] = _vortex_cp(kp, x)
            tau = 0.0  # a new vortex starts accumulating
    elif active and tau > kp.tvl:
        x[S_CPV] = _vortex_cp(kp, x)
        tau = 0.0
        active = False
    x[S_TAU] = tau
    x[S_ACTIVE] = 1.0 if active else 0.0
    x[S_LESF] = 1.0 if lesf else 0.0
    increasing = g[5] >= 0.0
    away = g[5] > 0.0
    feeding = active and tau <= kp.feed_limit * kp.tvl
    if kp.tc_mode == TC_LB89:
        feeding = feeding and increasing
    x[S_FEED] = 1.0 if feeding else 0.0
    tesf = g[6] > 0.0
    tau_rules = (tau if tau > 0.0 else 1e-12) if active else 0.0  # a running clock is past 0 at once
    ff, fv = tc_rules(kp, tau_rules, lesf, increasing, away, tesf, clip(x[S_X10], 0.0, 1.0), g[8] < 0.0)
    x[S_FF] = ff
    x[S_FV] = fv


# ----------------------------------------------------------------------------- init and compiled step
@jit
def _remember(kp, x, u):
    """Store the sample the next compiled step starts from (inputs and the inputs of the nonlinear lags)."""
    mach = max(u[U_MACH], MACH_FLOOR)
    im, wm, cn_alpha, alpha0 = _polar_point(kp, u)
    alpha_e, cnc, cni, _ = attached_loads(kp, x, u[U_ALPHA], u[U_Q], mach, cn_alpha, alpha0)
    x[S_UA] = u[U_ALPHA]
    x[S_UQ] = u[U_Q]
    x[S_UV] = u[U_SPEED]
    x[S_UM] = u[U_MACH]
    x[S_CNP] = cnc + cni
    x[S_FP] = f_static(kp, x[S_X9] / cn_alpha + alpha0, im, wm)
    x[S_CV] = cnc * (1.0 - _kirchhoff(x[S_X10])[2])


@jit
def lc_init(kp, x, u, y):
    """Steady state of the input row ``u`` (``x_i = -B_i u0 / a_ii``), flags, memory and outputs."""
    for i in range(x.shape[0]):
        x[i] = 0.0
    alpha = u[U_ALPHA]
    q = u[U_Q]
    a34 = alpha + 0.5 * q
    x[S_XI1] = a34
    x[S_XI2] = a34
    x[S_XI3] = alpha
    x[S_XI4] = q
    x[S_XI5] = alpha
    x[S_XI6] = alpha
    x[S_XI7] = q
    x[S_XI8] = q
    im, wm, cn_alpha, alpha0 = _polar_point(kp, u)
    x[S_X9] = cn_alpha * (a34 - alpha0)  # steady potential C_N: impulsive terms vanish
    fp = f_static(kp, a34, im, wm)
    x[S_X10] = fp
    x[S_X12] = fp
    x[S_FF] = 1.0
    x[S_FV] = 1.0
    lc_switch(kp, x, u)
    _remember(kp, x, u)
    lc_outputs(kp, x, u, y)


@jit
def phi1(r):
    """``(1 - e^{-r}) / r`` (1 at r = 0)."""
    if r < 1e-9:
        return 1.0 - 0.5 * r
    return -math.expm1(-r) / r


@jit
def lag_update(y0, c0, c1, r):
    """Exact step of ``dy/dt = (c - y)/T`` for ``c`` linear from ``c0`` to ``c1``; ``r = dt/T``."""
    return c1 + (y0 - c0) * math.exp(-r) - (c1 - c0) * phi1(r)


@jit
def lc_step(kp, x, u, y):
    """Advance from the stored previous sample to the input row ``u`` (exponential updates, module docstring)."""
    dt = u[U_DT]
    if STARTS and dt <= 0.0:  # the steady start (see dynstall.models.base.STARTS)
        lc_init(kp, x, u, y)  # linked, not inlined: see docs/dev/architecture.md, "Compile time"
        return
    # previous sample (memory) and the current one
    u0 = np.empty(7)
    u0[U_ALPHA] = x[S_UA]
    u0[U_Q] = x[S_UQ]
    u0[U_SPEED] = x[S_UV]
    u0[U_MACH] = x[S_UM]
    u0[U_ALPHA_DOT] = 0.0
    u0[U_Q_DOT] = 0.0
    u0[U_DT] = 0.0
    shift = wrap_pi(u[U_ALPHA] - x[S_UA]) - (u[U_ALPHA] - x[S_UA])  # angle wrap across +-180 deg (V28)
    if shift != 0.0:
        for i in (S_XI1, S_XI2, S_XI3, S_XI5, S_XI6):
            x[i] -= shift
        u0[U_ALPHA] -= shift
    _, mach0, w0, ti0 = _flow(kp, u0)
    _, mach1, w1, ti1 = _flow(kp, u)
    ra = attached_rates(kp, mach0, w0, ti0)
    rb = attached_rates(kp, mach1, w1, ti1)
    a_0 = u0[U_ALPHA]
    q_0 = u0[U_Q]
    a_1 = u[U_ALPHA]
    q_1 = u[U_Q]
    inp0 = (a_0 + 0.5 * q_0, a_0 + 0.5 * q_0, a_0, q_0, a_0, a_0, q_0, q_0)
    inp1 = (a_1 + 0.5 * q_1, a_1 + 0.5 * q_1, a_1, q_1, a_1, a_1, q_1, q_1)
    for i in range(8):
        x[S_XI1 + i] = lag_update(x[S_XI1 + i], inp0[i], inp1[i], 0.5 * (ra[i] + rb[i]) * dt)
    ds = 0.5 * (w0 + w1) * dt  # semichords travelled
    # x9: its input, the potential C_N, at the end of the step
    im, wm, cn_alpha, alpha0 = _polar_point(kp, u)
    alpha_e, cnc, cni, _ = attached_loads(kp, x, a_1, q_1, max(u[U_MACH], MACH_FLOOR), cn_alpha, alpha0)
    cnp = cnc + cni
    x[S_X9] = lag_update(x[S_X9], x[S_CNP], cnp, ds / kp.tp)
    fp = f_static(kp, x[S_X9] / cn_alpha + alpha0, im, wm)
    rf = ds / (kp.tf * x[S_FF])
    x[S_X10] = lag_update(x[S_X10], x[S_FP], fp, rf)
    x[S_X12] = lag_update(x[S_X12], x[S_FP], fp, 2.0 * rf)
    # x11: d x11/ds = -x11/T_v + dC_v/ds (feeding) with C_v linear over the step
    cv = cnc * (1.0 - _kirchhoff(x[S_X10])[2])
    rv = ds / (kp.tv * x[S_FV])
    feed = (cv - x[S_CV]) if x[S_FEED] > 0.5 else 0.0
    x[S_X11] = x[S_X11] * math.exp(-rv) + feed * phi1(rv)
    if x[S_ACTIVE] > 0.5:
        x[S_TAU] += ds
    lc_switch(kp, x, u)
    _remember(kp, x, u)
    lc_outputs(kp, x, u, y)


@jit
def max_rate(kp, u):
    """Largest attached-state rate ``-a_ii`` [1/s] over the input rows (stiffness of the right-hand side)."""
    out = 0.0
    for n in range(u.shape[0]):
        _, mach, w, ti = _flow(kp, u[n])
        r = attached_rates(kp, mach, w, ti)
        for v in r:
            out = max(out, v)
    return out


# ----------------------------------------------------------------------------- LN90 matrices
def attached_matrices(
    mach: float,
    speed: float,
    chord: float = 1.0,
    cn_alpha: float | None = None,
    k0: float = 0.0,
    parameters: LeishmanCrouseParameters | None = None,
    form: str = "ln90",
):
    """The attached-flow state-space matrices of Leishman & Nguyen (1990) at one flight condition.

    ``x_dot = A x + B u``, ``y = C x + D u`` with inputs ``u = (alpha, q)`` [rad, -] (``q = alpha_dot c / V``, pitch
    about the quarter chord) and outputs ``y = (C_N, C_M)`` (quarter-chord moment, nose-up positive),
    Leishman & Nguyen (1990) (LC89 Eq. 13).

    Parameters
    ----------
    mach : float
        Mach number, in [0, 1).
    speed : float
        Speed [m/s] (> 0).
    chord : float
        Chord [m].
    cn_alpha : float, optional
        Normal-force slope [1/rad]; default ``2 pi / beta`` (linearized compressible flow).
    k0 : float
        Aerodynamic-centre offset ``K0 = 1/4 - x_ac`` (c21, c22).
    parameters : LeishmanCrouseParameters, optional
        Indicial constants, ``k_factor``, ``kqm_form``, ``cmq_slope`` (defaults of the model).
    form : {"ln90", "normalized"}
        ``"ln90"``: the paper's coordinates (``B`` rows ``(1, 1/2)``, ``(1, 0)``, ``(0, 1)``); ``"normalized"``:
        the model's coordinates ``xi = S x``, ``S = diag(-a_ii)`` (``B -> S B``, ``C -> C S^-1``).

    Returns
    -------
    A, B, C, D : ndarray
        Shapes (8, 8), (8, 2), (2, 8), (2, 2).  The constant terms (``-C_Nalpha alpha0``, ``C_M0``) are not part of
        the linear system.
    """
    from ..errors import ParameterError

    if not (0.0 <= mach < 1.0):
        raise ParameterError(f"mach must be in [0, 1), got {mach}")
    if not (speed > 0.0 and chord > 0.0):
        raise ParameterError(f"speed and chord must be positive, got speed={speed} m/s, chord={chord} m")
    if form not in ("ln90", "normalized"):
        raise ParameterError(f"form must be 'ln90' or 'normalized', got {form!r}")
    p = parameters if parameters is not None else LeishmanCrouseParameters()
    beta = math.sqrt(1.0 - mach * mach)
    slope = 2.0 * math.pi / beta if cn_alpha is None else float(cn_alpha)
    kp = _kernel_from_parameters(p, chord)
    m = max(mach, MACH_FLOOR)
    w = 2.0 * speed / chord
    rates = np.array(attached_rates(kp, m, w, chord * m / speed))
    a = -rates
    A = np.diag(a)
    B = np.array([[1.0, 0.5], [1.0, 0.5], [1.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 1.0]])
    C = np.zeros((2, 8))
    C[0, 0] = slope * p.a1 * rates[0]  # c11 = C_Nalpha (2V/c) beta^2 A1 b1
    C[0, 1] = slope * p.a2 * rates[1]  # c12
    C[0, 2] = (4.0 / m) * a[2]  # c13
    C[0, 3] = (1.0 / m) * a[3]  # c14
    C[1, 0] = k0 * C[0, 0]  # c21
    C[1, 1] = k0 * C[0, 1]  # c22
    C[1, 4] = -(p.a3 / m) * a[4]  # c25
    C[1, 5] = -(p.a4 / m) * a[5]  # c26
    cmq = 2.0 * math.pi if p.cmq_slope == "2pi" else slope
    C[1, 6] = -(cmq / 16.0) * p.a5 * rates[6]  # c27
    C[1, 7] = -(7.0 / (12.0 * m)) * a[7]  # c28
    direct = 1.0 - p.a1 - p.a2
    D = np.array(
        [
            [4.0 / m + slope * direct, 1.0 / m + 0.5 * slope * direct],
            [-(p.a3 + p.a4) / m + k0 * slope * direct, -7.0 / (12.0 * m) + 0.5 * k0 * slope * direct],
        ]
    )
    D[1, 1] -= (cmq / 16.0) * (1.0 - p.a5)
    if form == "normalized":
        B = rates[:, None] * B
        C = C / rates[None, :]
    return A, B, C, D


def _kernel_from_parameters(p: LeishmanCrouseParameters, chord: float) -> LCKernel:
    """A kernel tuple without a polar (for the matrices): only the constants are meaningful."""
    model = LeishmanCrouse(None, p.replace(f_mode="exponential", cm_mode="fit"))
    return model.kp._replace(chord=float(chord))


class LeishmanCrouse(Model):
    """Leishman–Crouse (1989) state-space dynamic stall model (registry name ``leishman-crouse``).

    Continuous-time: :attr:`rhs`, :attr:`outputs`, :attr:`events` and :attr:`switch` describe the hybrid system
    for :mod:`dynstall.integrate`; :attr:`step` is its compiled fixed-step integration (module docstring).
    States: ``xi1..xi8`` (normalised attached states), ``x9 = C'_N``, ``x10 = f''``, ``x11 = C^v_N``, ``x12 = f_M``,
    ``tau_v``; then the switch flags and the memory of the compiled step.

    At constant angle of attack the model settles exactly onto the normal force of its ``f`` curve (the static
    C_N where ``0 < f < 1``) and onto the centre-of-pressure fit of the moment, like the discrete model; C_L and C_D
    use the model's own chord force (Eq. 29), not the static drag, so they are not in :attr:`steady_tolerance`.
    """

    name = "leishman-crouse"
    title = "Leishman-Crouse (1989) state-space model: 8 attached states (Leishman-Nguyen 1990) + 4 nonlinear"
    family = "Beddoes-Leishman"
    references = (
        "J. G. Leishman and G. L. Crouse, State-space model for unsteady airfoil behavior and dynamic stall, "
        "AIAA 89-1319, 1989",
        "J. G. Leishman and K. Q. Nguyen, State-space representation of unsteady airfoil behavior, AIAA Journal "
        "28(5):836-844, 1990",
        "J. G. Leishman, Validation of approximate indicial aerodynamic functions for two-dimensional subsonic "
        "flow, J. Aircraft 25(10), 1988",
    )
    kind = "continuous"
    provenance = "faithful"
    Parameters = LeishmanCrouseParameters
    n_states = N_STATES
    #: leading entries of the state vector that are integrated (the rest are switch flags and step memory)
    n_continuous = N_CONTINUOUS
    #: states a linearization keeps (the vortex clock is a logic variable)
    linear_states = tuple(range(12))
    state_names = STATE_NAMES
    n_events = N_EVENTS
    diagnostic_names = DIAGNOSTICS
    schedule_fields = BeddoesLeishman.schedule_fields
    steady_tolerance = {"cn": 0.01, "cm": 0.015}
    #: Kirchhoff/indicial formulation linear in alpha_E - alpha0: meant for abs(alpha) <= 45 deg (see beddoes-leishman)
    alpha_limit_deg = 45.0
    init = staticmethod(lc_init)
    step = staticmethod(lc_step)
    rhs = staticmethod(lc_rhs)
    outputs = staticmethod(lc_outputs)
    events = staticmethod(lc_events)
    switch = staticmethod(lc_switch)

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> LeishmanCrouseParameters:
        """Airfoil quantities derived from ``polar`` by the rules of the Leishman–Beddoes model (same values)."""
        if polar is None:
            return cls.Parameters()
        lb = BeddoesLeishman.default_parameters(polar, mach=mach)
        derived = {f: getattr(lb, f) for f in (*BeddoesLeishman.schedule_fields, "m", "f_mode")}
        return cls.Parameters().replace(**derived)

    def _lb_parameters(self) -> BeddoesLeishmanParameters:
        p = self.parameters
        return BeddoesLeishmanParameters(**{f.name: getattr(p, f.name) for f in fields(BeddoesLeishmanParameters)})

    def pack(self) -> LCKernel:
        """Kernel tuple: the polar tables and per-Mach parameters are packed by the Leishman–Beddoes code."""
        lb = BeddoesLeishman(self.family, self._lb_parameters(), mach=self.mach)
        lb._schedule = [
            BeddoesLeishmanParameters(**{f.name: getattr(s, f.name) for f in fields(BeddoesLeishmanParameters)})
            for s in self.schedule()
        ]
        own = kernel_values(self.parameters, self.schedule())  # the switches declared with param(kernel=...)
        return LCKernel(**lb.pack()._asdict(), **{kname: own[kname] for kname, _ in OWN_KERNEL_FIELDS})

    def matrices(self, mach: float, speed: float, chord: float = 1.0, form: str = "ln90"):
        """:func:`attached_matrices` with this model's slope, ``K0`` and constants (polar at ``mach``)."""
        im, wm = mach_weight(self.mach_grid, mach)
        kp = self.kp
        return attached_matrices(
            mach,
            speed,
            chord,
            cn_alpha=float(lerp(kp.cn_alpha, im, wm)),
            k0=float(lerp(kp.k0, im, wm)),
            parameters=self.parameters,
            form=form,
        )

    @staticmethod
    def attached_at(x: np.ndarray) -> bool:
        """True at a state with attached flow (``f'' = 1``, no leading-edge separation, no vortex lift)."""
        return bool(x[S_X10] == 1.0 and x[S_LESF] == 0.0 and x[S_X11] == 0.0)

    def max_step(self) -> float:
        p = self.parameters
        return min(p.tp, 0.5 * p.tf, p.tv)

    def step_limit_reason(self) -> str:
        return (
            "the smallest of T_p, T_f/2 (the moment separation lag x12) and T_v: beyond it the exponential updates "
            "with inputs linear over the step lose accuracy"
        )

    def stiffness(self, u: np.ndarray, chord: float) -> float:
        """Largest rate ``|a_ii|`` [1/s] of the attached system over the input rows (for explicit integrators)."""
        return float(max_rate(self.kp._replace(chord=float(chord)), np.ascontiguousarray(u, dtype=float)))
