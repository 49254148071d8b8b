"""Boeing–Vertol dynamic stall model (Gormont 1973) with the Massé/Strickland/CACTUS modifications.

Gormont's method delays the static coefficients by a shift of the angle of attack that grows with the square
root of the non-dimensional pitch rate.  This is the variant of Sandia's CACTUS code (Murray & Barone 2011), as
OpenFAST reproduces it (UAMod 7); equations as collected in ``docs/theory/boeing_vertol.md`` (facts read from OpenFAST's
``BV_*`` routines; CACTUS ``BV_DynStall``):

* ``adotnorm = alpha_dot c/(2U)`` of the 3/4-chord angle ``alpha_34``
* ``delta = 0.06 - t/c``; lift: ``gamma_max,L = 1.4 - 6 delta``, ``M_s,L = 0.4 + 5 delta``, ``M_h,L = 0.9 + 2.5
  delta``, ``gamma_L = gamma_max,L [1 - (M - M_s,L)/(M_h,L - M_s,L)]``; drag: ``gamma_max,D = 1 - 2.5 delta``,
  ``M_s,D = 0.2``, ``M_h,D = 0.7 + 2.5 delta``, ``gamma_D`` alike, ``= gamma_max,D`` below ``M_s,D``
* ``dalpha = K1 min(gamma sqrt|adotnorm|, dalpha_max)``, ``K1 = 1`` (``|alpha - alpha0|`` growing) or 0.5,
  ``dalpha_max = 0.9 min(|alpha_1 - alpha0|, |alpha_2 - alpha0|)/max(K1)``
* ``alpha_L = alpha_34 - dalpha_L sign(adotnorm)``; ``C_L = C_l(alpha_L) (alpha_34 - alpha0)/(alpha_L - alpha0)``
  while the lift flag is active (the OpenFAST docs print the ratio without ``(alpha_34 - alpha0)``, a typo),
  else ``C_l(alpha_34)``; ``C_D = C_d(alpha_D)`` with the lagged drag angle faired over the transition band
  ``dalpha_max/2`` around the static stall angles ``alpha_1``, ``alpha_2``
* ``C_M = C_m(alpha) + cos(alpha_50) [C_l(alpha_34) - C_l(alpha_50)]/4`` (pitch-rate camber, flat-plate analogy,
  ``alpha_50`` the mid-chord angle); ``C_N``, ``C_C`` projected with ``alpha_50``

Choices (where the sources disagree):

* ``gamma_clamp = True`` (default): ``gamma_L`` is held at ``gamma_max,L`` below ``M_s,L`` — Gormont's intent (as
  recalled, not checked against Gormont 1973); CACTUS and OpenFAST extrapolate the line (``gamma_L(M=0) = 2.03`` for
  ``t/c = 0.12``), ``gamma_clamp = False``.  ``gamma_mach = "zero"``: OpenFAST evaluates the gammas at ``M = 0``.
* ``rate = "input"`` (default): ``alpha_dot`` of the 3/4-chord angle from the input rows
  (``alpha_dot + d34 q_dot``); ``rate = "openfast"``: OpenFAST's backward difference of ``alpha_34``, computed in
  the state update and therefore used one step late, kept when a jump exceeds 0.8 pi (vertical-axis turbines).
* CACTUS's added-mass increments are not included (OpenFAST leaves them out too).

:func:`dynstall.openfast_ua.model_configuration` gives the settings that reproduce OpenFAST's UAMod 7.

References
----------
R. E. Gormont, "A mathematical model of unsteady aerodynamics and radial flow for application to helicopter
rotors", USAAMRDL Technical Report 72-67, 1973.
R. E. Sheldahl and P. C. Klimas / J. Massé, Strickland et al.: the VAWT modifications as coded in CACTUS.
J. C. Murray and M. Barone, "The development of CACTUS, a wind and marine turbine performance simulation code",
AIAA 2011-147, 2011.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, PolarError
from ..numerics import jit, lerp, mach_weight
from ._openfast import KIN_LINEAR, KINEMATICS, alpha34, at, bracket, fix_inputs, get_tu, mpi2pi, raw_inputs
from .base import (
    SPEED_FLOOR,
    U_ALPHA_DOT,
    U_DT,
    U_MACH,
    U_Q_DOT,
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
K1POS, K1NEG = 1.0, 0.5  # CACTUS input.f90 defaults; OpenFAST K1pos, K1neg
RATE_INPUT, RATE_OPENFAST = 0, 1


def bv_gammas(thickness: float, mach: float = 0.0, clamp: bool = True) -> tuple[float, float]:
    """``(gamma_L, gamma_D)`` at Mach ``mach`` for thickness ratio ``thickness``."""
    return _gammas(thickness, mach, 1 if clamp else 0)


@jit
def _gammas(tc, mach, clamp):
    diff = 0.06 - tc
    smach_l = 0.4 + 5.0 * diff
    hmach_l = 0.9 + 2.5 * diff
    smach_d = 0.2
    hmach_d = 0.7 + 2.5 * diff
    gmax_l = 1.4 - 6.0 * diff
    gmax_d = 1.0 - 2.5 * diff
    gamma_l = gmax_l - (mach - smach_l) * gmax_l / (hmach_l - smach_l)
    gamma_d = gmax_d - (mach - smach_d) * gmax_d / (hmach_d - smach_d)
    if mach < smach_d:
        gamma_d = gmax_d
    if clamp == 1 and mach < smach_l:
        gamma_l = gmax_l  # held at its maximum below M_s,L (Gormont)
    if clamp == 1:  # a delay cannot turn into a lead: both laws held at zero beyond M_h (their end point)
        return max(gamma_l, 0.0), max(gamma_d, 0.0)
    return gamma_l, gamma_d


@dataclass(frozen=True, kw_only=True)
class BoeingVertolParameters(Parameters):
    """Parameters of the Boeing–Vertol model (airfoil quantities from the polar by default)."""

    alpha0_deg: float = param(0.0, "deg", "zero-lift angle", lo=-180.0, hi=180.0, kernel="per_mach",
                              kernel_name="alpha0")  # fmt: skip
    alpha1_deg: float = param(12.0, "deg", "static stall angle, positive side (f = 0.7 point)", lo=-180.0, hi=180.0,
                              kernel="per_mach", kernel_name="alpha1")  # fmt: skip
    alpha2_deg: float = param(-12.0, "deg", "static stall angle, negative side", lo=-180.0, hi=180.0,
                              kernel="per_mach", kernel_name="alpha2")  # fmt: skip
    thickness: float = param(0.12, "-", "thickness-to-chord ratio t/c (sets gamma_L, gamma_D)", lo=0.0, hi=1.0,
                             kernel="scalar")  # fmt: skip
    k1_pos: float = param(1.0, "-", "factor K1 when |alpha - alpha0| grows", lo=0.0, hi=5.0, kernel="scalar")
    k1_neg: float = param(0.5, "-", "factor K1 when |alpha - alpha0| decreases", lo=0.0, hi=5.0, kernel="scalar")
    gamma_clamp: bool = param(
        True,
        doc="hold gamma_L at gamma_max,L below M_s,L (False: CACTUS/OpenFAST extrapolation)",
        choices=(True, False),
        kernel="enum",
        kernel_name="clamp",
    )
    gamma_mach: str = param(
        "input",
        doc="Mach number of the gammas: 'input' (the row's) or 'zero' (OpenFAST)",
        choices=("input", "zero"),
        kernel="enum",
        kernel_name="mach_zero",
        kernel_values={"input": 0, "zero": 1},
    )
    rate: str = param(
        "input",
        doc="alpha_34 rate: 'input' (alpha_dot + d34 q_dot) or 'openfast' (lagged backward difference)",
        choices=("input", "openfast"),
        kernel="enum",
        kernel_values={"input": RATE_INPUT, "openfast": RATE_OPENFAST},
    )
    kinematics: str = param(
        "linear",
        doc="3/4-chord angle: 'linear', 'openfast' or 'openfast-driver'",
        choices=tuple(KINEMATICS),
        kernel="enum",
        kernel_name="kin",
        kernel_values=KINEMATICS,
    )
    d34: float = param(0.5, "chords", "distance from the aerodynamic centre to the 3/4-chord point", lo=0.25, hi=1.0,
                       kernel="scalar")  # fmt: skip
    openfast_limits: bool = param(False, doc="OpenFAST's T_u clip to [0.001, 50] s", choices=(True, False),
                                  kernel="enum", kernel_name="of_limits")  # fmt: skip
    use_cm: bool = param(
        True,
        doc="static moment column used (False: C_m from the camber term only)",
        choices=(True, False),
        kernel="enum",
    )

    def check(self) -> None:
        if not self.alpha2_deg < self.alpha0_deg < self.alpha1_deg:
            raise ParameterError(
                f"need alpha2_deg < alpha0_deg < alpha1_deg, got {self.alpha2_deg:g}, {self.alpha0_deg:g}, "
                f"{self.alpha1_deg:g}"
            )


#: The packed parameters: the Mach grid and the chord, the fields declared with the parameters (``param(kernel=...)``:
#: the stall angles per Mach in radians, the constants, the options as codes) and the static tables
#: ``[n_mach, n_alpha]`` on ``alpha_grid`` [rad].
BVKernel = kernel_tuple(
    "BVKernel",
    BoeingVertolParameters,
    __name__,
    before=(("mach_grid", np.ndarray), ("chord", float)),
    after=(("alpha_grid", np.ndarray), ("cl", np.ndarray), ("cd", np.ndarray), ("cm", np.ndarray)),
)


S_A34, S_ADOT, S_ADOT_M1, S_ACTIVE_L, S_ACTIVE_D, S_FIRST = range(6)
S_RAW0 = 6  # first input row (alpha, U, v_ac,x, v_ac,y, omega, Mach), for the deferred first update
W_RAW, W_FIX = 12, 18
N_STATES = 24
DIAGNOSTICS = ("alpha_34", "alpha_e_lift", "alpha_e_drag", "adotnorm", "active_lift", "active_drag", "alpha_50")
(Y_A34, Y_AEL, Y_AED, Y_ADN, Y_ACTL, Y_ACTD, Y_A50) = range(6, 13)


@jit
def _static(kp, a, im, wm):
    """Static ``(Cl, Cd, Cm)`` at ``a`` wrapped to (-pi, pi] (linear, as OpenFAST's InterpOrd = 1)."""
    lo, t = bracket(mpi2pi(a), kp.alpha_grid)
    return at(kp.cl, im, wm, lo, t), at(kp.cd, im, wm, lo, t), at(kp.cm, im, wm, lo, t)


@jit
def _trans_a(kp, im, wm):
    """Half the maximum lag: the transition band of the drag angle (``BV_TransA``)."""
    a0 = lerp(kp.alpha0, im, wm)
    dmax = 0.9 * min(abs(lerp(kp.alpha1, im, wm) - a0), abs(lerp(kp.alpha2, im, wm) - a0)) / max(kp.k1_pos, kp.k1_neg)
    return 0.5 * dmax


@jit
def _tu(kp, speed):
    if kp.of_limits == 1:
        return get_tu(speed, kp.chord)
    return kp.chord / (2.0 * max(speed, SPEED_FLOOR))


@jit
def _lagged_angles(kp, a34, adot, speed, mach, im, wm):
    """``(alpha_L, alpha_lag_D, adotnorm)`` (``BV_getAlphas``)."""
    adotnorm = adot * _tu(kp, speed)
    dmax = 2.0 * _trans_a(kp, im, wm)
    gl, gd = _gammas(kp.thickness, 0.0 if kp.mach_zero == 1 else mach, kp.clamp)
    dl = min(gl * math.sqrt(abs(adotnorm)), dmax)
    dd = min(gd * math.sqrt(abs(adotnorm)), dmax)
    if adotnorm * (a34 - lerp(kp.alpha0, im, wm)) < 0.0:
        dl *= kp.k1_neg
        dd *= kp.k1_neg
    else:
        dl *= kp.k1_pos
        dd *= kp.k1_pos
    sgn = math.copysign(1.0, adotnorm)
    return a34 - dl * sgn, a34 - dd * sgn, adotnorm


@jit
def _del_np(kp, adotnorm, a34, a_lag_d, active_d, im, wm):
    """Distances beyond the negative and positive stall angles (``BV_delNP``)."""
    a0 = lerp(kp.alpha0, im, wm)
    a1 = lerp(kp.alpha1, im, wm)
    a2 = lerp(kp.alpha2, im, wm)
    if adotnorm * (a34 - a0) < 0.0:
        if active_d:
            return a2 - a_lag_d, a_lag_d - a1
        return 0.0, 0.0
    return a2 - a34, a34 - a1


@jit
def _alpha_e_drag(kp, adotnorm, a34, a_lag_d, active_d, im, wm):
    """Effective drag angle, faired over the transition band (``BV_alphaE_D``)."""
    dn, dp = _del_np(kp, adotnorm, a34, a_lag_d, active_d, im, wm)
    ta = _trans_a(kp, im, wm)
    if dn > ta or dp > ta:
        return a_lag_d
    if 0.0 < dn < ta:
        return a34 + (a_lag_d - a34) * dn / ta
    if 0.0 < dp < ta:
        return a34 + (a_lag_d - a34) * dp / ta
    return a34


@jit
def _update_flags(kp, x, adotnorm, a34, a_lag_d, a_l, im, wm):
    """Switch the lift and drag delays on and off (``BV_UpdateActiveStates``)."""
    a0 = lerp(kp.alpha0, im, wm)
    a1 = lerp(kp.alpha1, im, wm)
    a2 = lerp(kp.alpha2, im, wm)
    active_l = x[S_ACTIVE_L] > 0.5
    if adotnorm * (a34 - a0) < 0.0:
        if active_l and (a2 < a_l < a1):
            active_l = False  # switched off only when the lagged angle is back inside the static range
    else:
        active_l = a34 <= a2 or a34 >= a1
    dn, dp = _del_np(kp, adotnorm, a34, a_lag_d, x[S_ACTIVE_D] > 0.5, im, wm)
    ta = _trans_a(kp, im, wm)
    active_d = dn > ta or dp > ta or (0.0 < dn < ta) or (0.0 < dp < ta)
    x[S_ACTIVE_L] = 1.0 if active_l else 0.0
    x[S_ACTIVE_D] = 1.0 if active_d else 0.0


@jit
def _rate(kp, u, fixed):
    """``alpha_34`` rate from the input row (``rate = "input"``): ``alpha_dot + d34 q_dot`` (linear kinematics)."""
    return u[U_ALPHA_DOT] + kp.d34 * u[U_Q_DOT]


@jit
def _update(kp, x, fixed, mach, dt, adot_input):
    """State update at the (fixed) input (``UA_UpdateDiscOtherState_BV``)."""
    im, wm = mach_weight(kp.mach_grid, mach)
    a34 = alpha34(kp.kin, kp.d34, kp.chord, fixed)
    if kp.rate == RATE_OPENFAST:
        a_prev = a34 if x[S_FIRST] > 0.5 else x[S_A34]
        adot = (a34 - a_prev) / dt
        if abs(adot * dt) > math.pi * 0.8:
            adot = x[S_ADOT]  # sudden jump (vertical-axis turbines): keep the previous rate
    else:
        adot = adot_input
    x[S_A34] = a34
    x[S_ADOT_M1] = x[S_ADOT]
    x[S_ADOT] = adot
    a_l, a_lag_d, adotnorm = _lagged_angles(kp, a34, adot, fixed[1], mach, im, wm)
    _update_flags(kp, x, adotnorm, a34, a_lag_d, a_l, im, wm)
    x[S_FIRST] = 0.0


@jit
def _outputs(kp, x, fixed, mach, adot, y):
    """Loads (``BV_CalcOutput``) at the (fixed) input with the stored flags and the rate ``adot``."""
    im, wm = mach_weight(kp.mach_grid, mach)
    a34 = alpha34(kp.kin, kp.d34, kp.chord, fixed)
    alpha0 = lerp(kp.alpha0, im, wm)
    a_l, a_lag_d, adotnorm = _lagged_angles(kp, a34, adot, fixed[1], mach, im, wm)
    a_d = _alpha_e_drag(kp, adotnorm, a34, a_lag_d, x[S_ACTIVE_D] > 0.5, im, wm)
    if x[S_ACTIVE_L] > 0.5:
        cl = _static(kp, a_l, im, wm)[0] / (a_l - alpha0) * (a34 - alpha0)  # linear expansion
    else:
        cl = _static(kp, a34, im, wm)[0]
    cd = _static(kp, a_d, im, wm)[1]
    cm25 = _static(kp, fixed[0], im, wm)[2] if kp.use_cm == 1 else 0.0
    if kp.kin == KIN_LINEAR:
        a50 = fixed[0] + fixed[4] * kp.chord / max(fixed[1], SPEED_FLOOR) * (kp.d34 - 0.25)
    else:
        a50 = math.atan2(fixed[2] + fixed[4] * (kp.d34 - 0.25) * kp.chord, fixed[3])  # Get_Alpha24
    cl50 = _static(kp, a50, im, wm)[0]
    cl75 = _static(kp, a34, im, wm)[0]
    cm = cm25 + math.cos(a50) * (cl75 - cl50) * 0.25  # pitch-rate camber by flat-plate analogy
    y[Y_CL] = cl
    y[Y_CD] = cd
    y[Y_CM] = cm
    y[Y_CN] = cl * math.cos(a50) + cd * math.sin(a50)
    y[Y_CC] = cl * math.sin(a50) - cd * math.cos(a50)
    y[Y_F] = math.nan
    y[Y_A34] = a34
    y[Y_AEL] = a_l
    y[Y_AED] = a_d
    y[Y_ADN] = adotnorm
    y[Y_ACTL] = x[S_ACTIVE_L]
    y[Y_ACTD] = x[S_ACTIVE_D]
    y[Y_A50] = a50


@jit
def bv_step(kp, x, u, y):
    """Outputs at the row ``u``, then the state update (OpenFAST's order: CalcOutput, UpdateStates)."""
    dt = u[U_DT]
    mach = u[U_MACH]
    if x[S_FIRST] > 0.5:
        # OpenFAST's first UpdateStates (at the first row); made here because it needs the time step
        fixed0 = x[W_FIX : W_FIX + 6]
        fix_inputs(x[S_RAW0 : S_RAW0 + 6], fixed0)
        _update(kp, x, fixed0, x[S_RAW0 + 5], dt, x[S_ADOT])
    raw = x[W_RAW : W_RAW + 6]
    raw_inputs(kp.kin, kp.chord, u, raw)
    fixed = x[W_FIX : W_FIX + 6]
    fix_inputs(raw, fixed)
    if kp.rate == RATE_OPENFAST:
        _outputs(kp, x, fixed, mach, x[S_ADOT], y)
        _update(kp, x, fixed, mach, dt, 0.0)
    else:
        adot = _rate(kp, u, fixed)
        _update(kp, x, fixed, mach, dt, adot)
        _outputs(kp, x, fixed, mach, adot, y)


@jit
def bv_init(kp, x, u, y):
    """Initial state (rate 0, delays off) and the outputs at the first row."""
    for i in range(x.shape[0]):
        x[i] = 0.0
    x[S_FIRST] = 1.0
    raw = x[S_RAW0 : S_RAW0 + 6]
    raw_inputs(kp.kin, kp.chord, u, raw)
    raw[5] = u[U_MACH]
    fixed = x[W_FIX : W_FIX + 6]
    fix_inputs(raw, fixed)
    if kp.rate == RATE_INPUT:
        adot = _rate(kp, u, fixed)
        x[S_ADOT] = adot
        _update(kp, x, fixed, u[U_MACH], 1.0, adot)
        _outputs(kp, x, fixed, u[U_MACH], adot, y)
    else:
        _outputs(kp, x, fixed, u[U_MACH], 0.0, y)


class BoeingVertol(Model):
    """Boeing–Vertol (Gormont) model with the CACTUS modifications (registry name ``boeing-vertol``).

    Steady state (``alpha_dot = 0``): the static polar at ``alpha_34 = alpha``, exactly (V22).
    """

    name = "boeing-vertol"
    title = "Boeing-Vertol (Gormont 1973) with CACTUS modifications (OpenFAST UAMod 7)"
    family = "Boeing-Vertol"
    references = (
        "R. E. Gormont, A mathematical model of unsteady aerodynamics and radial flow for application to "
        "helicopter rotors, USAAMRDL TR 72-67, 1973",
        "J. C. Murray and M. Barone, The development of CACTUS, a wind and marine turbine performance simulation "
        "code, AIAA 2011-147, 2011",
        "OpenFAST v5.0.0 UnsteadyAero (UAMod 7), NREL",
    )
    kind = "discrete"
    Parameters = BoeingVertolParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    init = staticmethod(bv_init)
    step = staticmethod(bv_step)
    schedule_fields = ("alpha0_deg", "alpha1_deg", "alpha2_deg")

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> BoeingVertolParameters:
        """Zero-lift angle and the static stall angles (``f = 0.7`` points) of ``polar`` (dynstall's rules)."""
        if polar is None:
            return cls.Parameters()
        a0 = polar.alpha0
        try:
            a1 = polar.alpha1
        except PolarError:
            a1 = math.nan
        try:
            a2 = polar.alpha2
        except PolarError:
            a2 = math.nan
        # unusual (noisy) polars: fall back on the angle of maximum lift, mirrored for the negative side
        if not a1 > a0:
            a1 = polar.alpha_cl_max if polar.alpha_cl_max > a0 else a0 + 10 * DEG
        if not a2 < a0:
            a2 = a0 - (a1 - a0)
        return cls.Parameters().replace(alpha0_deg=a0 / DEG, alpha1_deg=a1 / DEG, alpha2_deg=a2 / DEG)

    def max_step(self) -> float:
        return 1.0

    def step_limit_reason(self) -> str:
        return (
            "the delay follows the instantaneous pitch rate; with rate = 'openfast' the backward difference lags "
            "one step, which distorts the delay when a step covers more than a semichord"
        )

    def pack(self) -> BVKernel:
        p = self.parameters
        fam = self.family
        if fam is None:
            raise PolarError("boeing-vertol needs a static polar")
        return BVKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            **kernel_values(p, self.schedule()),  # every parameter declared with param(kernel=...)
            alpha_grid=np.ascontiguousarray(fam.alpha_grid, dtype=float),
            cl=fam.table("cl"),
            cd=fam.table("cd"),
            cm=fam.table("cm"),
        )


def bv_overrides(co) -> dict:
    """``boeing-vertol`` parameters that reproduce OpenFAST's UAMod 7 for the coefficients ``co``."""
    if co.rel_thickness is None or co.rel_thickness < 0:
        raise ParameterError(
            "OpenFAST's Boeing-Vertol model needs the airfoil file's RelThickness line (t/c); the file has none "
            "(OpenFAST stops with the same complaint)"
        )
    v = co.values
    return {
        "alpha0_deg": v["alpha0"] / DEG,
        "alpha1_deg": v["alpha1"] / DEG,
        "alpha2_deg": v["alpha2"] / DEG,
        "thickness": co.rel_thickness,
        "gamma_clamp": False,
        "gamma_mach": "zero",
        "rate": "openfast",
        "openfast_limits": True,
        "use_cm": bool(co.has_cm),
    }
