"""Snel (ECN 1997) two-part dynamic stall model for lift — first order reconstructed, second order second-hand.

The dynamic lift is the static lift plus a first-order increment (the lagged stall deficit) and a second-order
increment (a nonlinear oscillator for vortex shedding), ``docs/theory/snel.md``:

* first order (a labelled reconstruction): ``D = C_l,pot(alpha) - C_l,st(alpha)`` with the potential lift
  ``C_l,pot = C_lalpha sin(alpha - alpha0)`` (the flat-plate form: linear near zero lift, bounded and periodic
  over the full circle); ``T_1 D_lag' + D_lag = D`` (reduced time ``s = 2Ut/c``, ``T_1`` in
  semichords); ``Delta C_1 = D - D_lag``.  It recovers the potential lift in attached flow and the static lift in
  steady stall, and delays stall on the upstroke;
* second order (constants **unverified**: transcribed from a second-hand script of Bangga et al. 2020,
  Eqs. 73-76): ``z'' + K21 z' + K20 z = F2`` with ``F2 = 0.5 k_s (-0.15 DeltaC + 0.05 dDeltaC/dtau)``,
  ``K20 = 20 k_s^2 (1 + 3 z^2)(1 + 3 a_dot^2)``, ``a_dot = c alpha_dot/(2U)``,
  ``K21 = 150 k_s (-0.01 (DeltaC - 0.5) + 2 z^2)`` while pitching away from zero lift,
  ``30 k_s (-0.01 (DeltaC - 0.5) + 14 z^2)`` when pitching toward it beyond ``alpha_crit``, ``0.2 k_s`` otherwise;
* ``C_l = C_l,st + Delta C_1 + z``.

**The self-excitation.**  As transcribed, the damping ``K21`` is negative whenever ``DeltaC > 0.5 + 200 z^2``
(``+ 1400 z^2`` on the second branch): beyond stall the oscillator is self-excited even at constant angle (a
limit cycle of half-amplitude 0.039, 0.093, 0.132 at ``DeltaC = 0.6, 1.0, 1.5`` with ``k_s = 0.2``, period about 7
time units), and the forcing ``-0.15 DeltaC`` gives it a static offset.  Such a model does not return
to the static polar.  This module makes the choice explicit with ``second_order``:

* ``"driven"`` (default): the oscillator as transcribed, but (i) forced by the *unsteady* part of the deficit,
  ``Delta C_1 = D - D_lag`` and its rate ``dD/dtau`` in place of ``DeltaC`` and ``dDeltaC/dtau``, and (ii) with
  ``K21`` floored at the transcription's own positive value ``0.2 k_s``, so it cannot self-excite; it is then a
  damped second-order response to the motion, vanishing at constant angle (the static polar is recovered
  exactly) — our handling, not Snel's;
* ``"self-excited"``: exactly the transcription (stall-induced vibration studies; does not settle in stall);
* ``"off"``: the first-order part only.

The time base of the oscillator is exposed (``time_base = "semichord"``, ``s = 2Ut/c``, the script's reading;
``"chord"`` for ``Ut/c``), because the paper's is not confirmed.  Snel's model is a lift model: drag
and pitching moment are the static tables at the instantaneous angle.

Integration: fixed-step RK4 over ``[D_lag, z, z']`` with the inputs interpolated linearly over the step.

References
----------
H. Snel, "Heuristic modelling of dynamic stall characteristics", European Wind Energy Conference, Dublin, 1997.
G. Bangga, T. Lutz and M. Arnold, "An improved second-order dynamic stall model for wind turbine airfoils",
Wind Energy Science 5, 1037-1058, 2020 (Eqs. 73-76, second-hand transcription).
J. W. Holierhoek, J. G. Schepers et al., "Comparing different dynamic stall models", Wind Energy 16, 2013.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..numerics import inlined, jit, lerp, mach_weight, wrap_pi
from ._rotorcraft import STATIC_TABLE_FIELDS, project, rk4_input_step, static_table_values, table_at, table_slope_at
from .base import (
    SPEED_FLOOR,
    STARTS,
    U_ALPHA,
    U_ALPHA_DOT,
    U_DT,
    U_MACH,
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
MODE_OFF, MODE_DRIVEN, MODE_SELF = 0, 1, 2


@dataclass(frozen=True, kw_only=True)
class SnelParameters(Parameters):
    """Parameters of the Snel model (defaults: T_1 = 4 semichords, k_s = 0.2, ``docs/theory/snel.md``)."""

    cl_alpha: float = param(
        2.0 * math.pi, "1/rad", "potential-lift slope C_lalpha", lo=0.0, lo_open=True, kernel="per_mach"
    )
    alpha0_deg: float = param(0.0, "deg", "zero-lift angle", lo=-30.0, hi=30.0, kernel="per_mach", kernel_name="alpha0")
    alpha_crit_deg: float = param(
        13.0,
        "deg",
        "critical angle of the second K21 branch (static stall angle)",
        lo=0.5,
        hi=40.0,
        kernel="per_mach",
        kernel_name="alpha_crit",
    )
    t1: float = param(4.0, "semichords", "first-order lag T_1 of the stall deficit", lo=0.01, hi=100.0, kernel="scalar")
    second_order: str = param(
        "driven",
        doc="second-order part: 'driven' (no self-excitation, returns to the static polar), 'self-excited' "
        "(transcription as is) or 'off'",
        choices=("driven", "self-excited", "off"),
        kernel="enum",
        kernel_name="mode",
        kernel_values={"driven": MODE_DRIVEN, "self-excited": MODE_SELF, "off": MODE_OFF},
    )
    k_s: float = param(
        0.2,
        "-",
        "Strouhal-type parameter k_s of the oscillator (unverified constant)",
        lo=1e-3,
        hi=5.0,
        kernel="scalar",
    )
    time_base: str = param(
        "semichord",
        doc="oscillator time unit: 'semichord' (s = 2Ut/c) or 'chord' (Ut/c)",
        choices=("semichord", "chord"),
        kernel="enum",
        kernel_name="kappa",
        kernel_values={"semichord": 1.0, "chord": 0.5},
    )


#: The packed parameters: the static tables (:data:`~dynstall.models._rotorcraft.STATIC_TABLE_FIELDS`) and the
#: fields declared with the parameters (``param(kernel=...)``: per-Mach slope and angles in radians, the lag, the
#: oscillator's mode code and ``kappa``, the time unit of the oscillator in semichords).
SnelKernel = kernel_tuple("SnelKernel", SnelParameters, __name__, before=STATIC_TABLE_FIELDS)


(S_DLAG, S_Z, S_ZP) = range(3)
N_DYN = 3
S_U0 = 3
N_STATES = S_U0 + 7
(Y_D, Y_DC1, Y_Z) = range(6, 9)
DIAGNOSTICS = ("deficit", "dcl_first_order", "dcl_second_order")


@jit
def snel_oscillator(z, zp, dc, ddc, a_nd, branch, ks, floor_damping):
    """``z''`` of the second-order part: ``F2 - K21 z' - K20 z`` (Snel 1997 as transcribed by Bangga et al. 2020,
    Eqs. 73-76; the constants are unverified, see the module docstring).

    ``branch`` 0: pitching away from zero lift; 1: toward it beyond ``alpha_crit``; 2: otherwise.
    ``floor_damping`` floors ``K21`` at ``0.2 k_s`` (no self-excitation): a run-time flag, so that the function is
    compiled once (numba compiles a function called with the constant ``True`` and with ``False`` twice, once for
    each literal).
    """
    f2 = 0.5 * ks * (-0.15 * dc + 0.05 * ddc)
    k20 = 20.0 * ks * ks * (1.0 + 3.0 * z * z) * (1.0 + 3.0 * a_nd * a_nd)
    if branch == 0:
        k21 = 150.0 * ks * (-0.01 * (dc - 0.5) + 2.0 * z * z)
    elif branch == 1:
        k21 = 30.0 * ks * (-0.01 * (dc - 0.5) + 14.0 * z * z)
    else:
        k21 = 0.2 * ks
    if floor_damping and k21 < 0.2 * ks:
        k21 = 0.2 * ks
    return f2 - k21 * zp - k20 * z


@jit
def _deficit(kp, alpha, im, wm):
    """Stall deficit ``D = C_l,pot - C_l,st`` and its slope ``dD/d alpha`` at ``alpha``."""
    a0 = lerp(kp.alpha0, im, wm)
    cla = lerp(kp.cl_alpha, im, wm)
    g = kp.alpha_grid
    d = cla * math.sin(alpha - a0) - table_at(alpha, g, kp.cl_tab, im, wm)
    dd = cla * math.cos(alpha - a0) - table_slope_at(alpha, g, kp.cl_tab, im, wm)
    return d, dd


@jit
def snel_rhs(kp, x, u, dx):
    """Derivatives d/dt of ``[D_lag, z, z']`` (the input memory has zero derivative)."""
    alpha = u[U_ALPHA]
    adot = u[U_ALPHA_DOT]
    v = max(u[U_SPEED], SPEED_FLOOR)
    for i in range(x.shape[0]):
        dx[i] = 0.0
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    d, dd = _deficit(kp, alpha, im, wm)
    ds_dt = 2.0 * v / kp.chord  # semichords per second
    dx[S_DLAG] = ds_dt * (d - x[S_DLAG]) / kp.t1  # first-order lag
    if kp.mode == MODE_OFF:
        return
    dtau_dt = kp.kappa * ds_dt  # oscillator time unit
    d_rate = dd * adot / dtau_dt  # dD/dtau
    a_nd = 0.5 * kp.chord * adot / v
    a0 = lerp(kp.alpha0, im, wm)
    rel = wrap_pi(alpha - a0)
    if adot * rel > 0.0:
        branch = 0
    elif abs(rel) >= lerp(kp.alpha_crit, im, wm) - a0:
        branch = 1
    else:
        branch = 2
    driven = kp.mode == MODE_DRIVEN  # forced by Delta C_1 = D - D_lag (ours) or by D (the transcription)
    acc = snel_oscillator(x[S_Z], x[S_ZP], d - x[S_DLAG] if driven else d, d_rate, a_nd, branch, kp.k_s, driven)
    dx[S_Z] = dtau_dt * x[S_ZP]
    dx[S_ZP] = dtau_dt * acc


@jit
def snel_outputs(kp, x, u, y):
    """``C_l = C_l,st + (D - D_lag) + z``; drag and moment from the static tables."""
    alpha = u[U_ALPHA]
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    g = kp.alpha_grid
    d, _ = _deficit(kp, alpha, im, wm)
    dc1 = d - x[S_DLAG]
    z = x[S_Z] if kp.mode != MODE_OFF else 0.0
    cl = table_at(alpha, g, kp.cl_tab, im, wm) + dc1 + z
    cd = table_at(alpha, g, kp.cd_tab, im, wm)
    project(cl, cd, lerp(kp.cd0, im, wm), alpha, y, Y_CN, Y_CC, Y_CL, Y_CD)
    y[Y_CM] = table_at(alpha, g, kp.cm_tab, im, wm)
    y[Y_F] = table_at(alpha, g, kp.f_tab, im, wm)
    y[Y_D] = d
    y[Y_DC1] = dc1
    y[Y_Z] = z


@jit
def snel_init(kp, x, u, y):
    """Steady state at ``u``: ``D_lag = D``, oscillator at rest."""
    for i in range(x.shape[0]):
        x[i] = 0.0
    im, wm = mach_weight(kp.mach_grid, u[U_MACH])
    x[S_DLAG], _ = _deficit(kp, u[U_ALPHA], im, wm)
    for i in range(7):
        x[S_U0 + i] = u[i]
    snel_outputs(kp, x, u, y)


#: The steady start, inlined into the step (docs/dev/architecture.md, "Compile time").
_snel_init_inlined = inlined(snel_init)


@jit
def snel_step(kp, x, u, y):
    """One RK4 step from the stored previous input row to ``u`` (inputs linear over the step)."""
    dt = u[U_DT]
    if STARTS and dt <= 0.0:  # the steady start (see dynstall.models.base.STARTS)
        _snel_init_inlined(kp, x, u, y)
        return
    rk4_input_step(snel_rhs, kp, x, u, S_U0, N_DYN)
    for i in range(7):
        x[S_U0 + i] = u[i]
    snel_outputs(kp, x, u, y)


class Snel(Model):
    """Snel (ECN 1997) first- and second-order lift model (registry name ``snel``), labelled reconstruction.

    The first-order part is reconstructed from descriptions and the second-order constants are a second-hand
    transcription (``docs/theory/snel.md``); the self-excitation of the transcribed oscillator is handled by the
    ``second_order`` switch (module docstring).  States: ``D_lag``, ``z``, ``z'`` and the previous input row.
    Steady state (default ``"driven"``): the static C_L, C_D and C_M exactly.
    """

    name = "snel"
    title = "Snel (ECN 1997) first-order lag + second-order shedding oscillator for lift (reconstruction)"
    family = "Snel"
    provenance = "reconstruction"
    references = (
        "reconstruction after H. Snel, Heuristic modelling of dynamic stall characteristics, EWEC 1997 "
        "(``docs/theory/snel.md``)",
        "second-order constants transcribed second-hand from G. Bangga, T. Lutz and M. Arnold, Wind Energy "
        "Science 5:1037-1058, 2020, Eqs. 73-76 (unverified)",
    )
    kind = "continuous"
    Parameters = SnelParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("cl_alpha", "alpha0_deg", "alpha_crit_deg")
    init = staticmethod(snel_init)
    step = staticmethod(snel_step)
    rhs = staticmethod(snel_rhs)
    outputs = staticmethod(snel_outputs)
    n_continuous = N_DYN  # the rest is the input memory of the fixed-step integrator

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None):
        if polar is None:
            return cls.Parameters()
        return cls.Parameters().replace(
            cl_alpha=polar.cl_alpha, alpha0_deg=polar.alpha0_cl / DEG, alpha_crit_deg=polar.alpha_cl_max / DEG
        )

    def pack(self) -> SnelKernel:
        return SnelKernel(
            **static_table_values(self),
            **kernel_values(self.parameters, self.schedule()),  # every parameter declared with param(kernel=...)
        )

    def max_step(self) -> float:
        return min(0.5, 0.25 * self.parameters.t1)

    def step_limit_reason(self) -> str:
        return "accuracy and stability of the fixed-step RK4 integration of the oscillator (period ~7 time units)"
