"""Gangwani-type synthesized airfoil data model — a labelled reconstruction built on Bielawa's method.

Gangwani's method (NASA CR-3672, 1983; Vertica 8(2), 1984) is not publicly specified; what is known (from a URANS study
of the OA209 airfoil at varying Mach number that uses it): the attached flow comes from Beddoes' indicial response
functions; "dependent on the resulting effective angle of attack the model adapts its formulation to account for the
different flow phases" (attached, trailing-edge separation, leading-edge separation with vortex shedding, reattachment);
the coefficients are "obtained by the evaluation of the underlying steady airfoil polar at a shifted angle", then
"corrected by a series of empirical terms", fitted per case by least squares.  That is the structure of Bielawa's
synthesized data (same laboratory, UTRC).  This module implements the reconstruction of ``docs/theory/gangwani.md``:

1. attached flow: the Beddoes/LB indicial front end (circulatory lag of ``alpha_3/4`` giving ``alpha_E``,
   impulsive normal force ``C_N^I`` and the attached unsteady moment), :func:`dynstall.models._rotorcraft.
   beddoes_attached`;
2. a flow phase from ``alpha_E`` and its rate: attached (``|alpha_E| <= alpha_ss``), trailing-edge separation
   (beyond ``alpha_ss`` on the upstroke), dynamic stall (beyond ``alpha_ds = alpha_ss + k_ds sqrt|A|`` on the
   upstroke, latched to the top of the stroke) and reattachment (downstroke, until ``|alpha_E| < alpha_ss -
   Delta alpha_re``; a new upstroke beyond ``alpha_ss`` re-enters separation, so repeated stall events are
   possible);
3. per phase, Bielawa's increments (:func:`dynstall.models.bielawa.bielawa_increments`, evaluated with
   ``alpha_E``) scaled by a phase factor on the angle shifts (``ka_*``) and one on the load increments
   (``kc_*``); the factors are lagged over ``t_phase`` semichords so that a phase change does not make the loads
   jump;
4. loads as Bielawa's with ``alpha_E`` in place of ``alpha``, plus ``C_N^I`` in the normal-force increment
   and the attached unsteady moment.

With every factor 1 (the default, "Bielawa's coefficients for every phase" as prescribed) the model is
Bielawa's method behind a Beddoes attached front end; the factors are what a per-case least-squares fit adjusts
(the parameter set ``gangwani_naca0012_fit`` is such a fit).  At constant angle ``alpha_E = alpha``, every
increment vanishes and the static tables are returned exactly.

References
----------
S. T. Gangwani, "Synthesized airfoil data method for prediction of dynamic stall and unsteady airloads", NASA
CR-3672, 1983; Vertica 8(2), 1984 (not read: the model here is a reconstruction).
R. L. Bielawa, "Synthesized unsteady airfoil data with applications to stall flutter calculations", AHS 31st
Forum, 1975.
T. S. Beddoes, "Practical computation of unsteady lift", Vertica 8(1), 1984 (indicial attached flow).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..numerics import jit, lerp, wrap_pi
from ._rotorcraft import (
    N_ATTACHED,
    STATIC_TABLE_FIELDS,
    IndicialParameters,
    beddoes_attached,
    project,
    static_table_values,
    step_inputs,
    table_at,
)
from .base import (
    STARTS,
    U_ALPHA,
    U_ALPHA_DOT,
    U_MACH,
    U_Q,
    U_Q_DOT,
    Y_CC,
    Y_CD,
    Y_CL,
    Y_CM,
    Y_CN,
    Y_F,
    Model,
    kernel_tuple,
    kernel_values,
    param,
)
from .bielawa import (
    MACH_CAP,
    SynthesizedParameters,
    bielawa_increments,
    polar_quantities,
    rate_terms,
    stall_angle,
)

DEG = math.pi / 180.0
PH_ATT, PH_SEP, PH_DS, PH_RE = 0, 1, 2, 3


@dataclass(frozen=True, kw_only=True)
class GangwaniParameters(SynthesizedParameters, IndicialParameters):
    """Parameters of the Gangwani-type reconstruction (every phase factor 1: Bielawa's coefficients).

    The indicial constants of the Beddoes front end, Bielawa's parameters
    (:class:`~dynstall.models.bielawa.SynthesizedParameters`), then the phase logic and the per-phase factors.
    """

    k_ds_deg: float = param(30.0, "deg", "dynamic stall angle alpha_ds = alpha_ss + k_ds sqrt(|A|)", lo=0.0, hi=200.0,
                            kernel="scalar", kernel_name="k_ds")  # fmt: skip
    dalpha_re_deg: float = param(2.0, "deg", "reattachment below alpha_ss - dalpha_re", lo=0.0, hi=20.0,
                                 kernel="scalar", kernel_name="dalpha_re")  # fmt: skip
    t_phase: float = param(1.0, "semichords", "lag of the phase factors", lo=0.01, hi=50.0, kernel="scalar")
    ka_att: float = param(1.0, "-", "angle-shift factor, attached phase", lo=-5.0, hi=5.0)
    kc_att: float = param(1.0, "-", "load-increment factor, attached phase", lo=-5.0, hi=5.0)
    ka_sep: float = param(1.0, "-", "angle-shift factor, trailing-edge separation phase", lo=-5.0, hi=5.0)
    kc_sep: float = param(1.0, "-", "load-increment factor, trailing-edge separation phase", lo=-5.0, hi=5.0)
    ka_ds: float = param(1.0, "-", "angle-shift factor, dynamic stall phase", lo=-5.0, hi=5.0)
    kc_ds: float = param(1.0, "-", "load-increment factor, dynamic stall phase", lo=-5.0, hi=5.0)
    ka_re: float = param(1.0, "-", "angle-shift factor, reattachment phase", lo=-5.0, hi=5.0)
    kc_re: float = param(1.0, "-", "load-increment factor, reattachment phase", lo=-5.0, hi=5.0)


#: The packed parameters: the static tables (:data:`~dynstall.models._rotorcraft.STATIC_TABLE_FIELDS`), the fields
#: declared with the parameters (``param(kernel=...)``), then the zero-lift angle of each polar and the phase
#: factors by phase (``PH_ATT`` to ``PH_RE``).
GangwaniKernel = kernel_tuple(
    "GangwaniKernel",
    GangwaniParameters,
    __name__,
    before=STATIC_TABLE_FIELDS,
    after=(("alpha0", np.ndarray), ("ka", np.ndarray), ("kc", np.ndarray)),
)


S_ADOT = N_ATTACHED
S_ADDOT = N_ATTACHED + 1
S_PHASE = N_ATTACHED + 2
S_KA = N_ATTACHED + 3  # lagged phase factors
S_KC = N_ATTACHED + 4
N_STATES = N_ATTACHED + 5
(Y_ALPHA_E, Y_PHASE, Y_DAN, Y_DCN, Y_DAM, Y_DCM, Y_CNI) = range(6, 13)
DIAGNOSTICS = ("alpha_e", "phase", "dalpha_n", "dcn", "dalpha_m", "dcm", "cn_impulsive")


@jit
def next_phase(kp, phase, x_abs, rising, a_rate, a_ss):
    """Flow phase after this step (see the module docstring, item 2)."""
    a_ds = a_ss + kp.k_ds * math.sqrt(abs(a_rate))
    if phase == PH_ATT:
        if rising and x_abs > a_ss:
            return PH_DS if x_abs > a_ds else PH_SEP
        return PH_ATT
    if phase == PH_SEP:
        if not rising:
            return PH_RE
        return PH_DS if x_abs > a_ds else PH_SEP
    if phase == PH_DS:
        return PH_DS if rising else PH_RE
    if x_abs < a_ss - kp.dalpha_re:
        return PH_ATT
    if rising and x_abs > a_ss:
        return PH_SEP
    return PH_RE


@jit
def gangwani_step(kp, x, u, y):
    """One step: Beddoes front end, phase, lagged phase factors, Bielawa increments at alpha_E, loads."""
    alpha = u[U_ALPHA]
    adot = u[U_ALPHA_DOT]
    mach = min(u[U_MACH], MACH_CAP)
    v, dt, c_over_v, ds, im, wm = step_inputs(u, kp.chord, kp.mach_grid, mach)
    first = dt <= 0.0  # the steady start, tested as `STARTS and first` (dynstall.models.base.STARTS)
    cl_alpha = lerp(kp.cl_alpha, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    alpha_e, cni, cm_att = beddoes_attached(
        kp, x, 0, alpha, adot, u[U_Q], u[U_Q_DOT], mach, ds, c_over_v, first, cl_alpha
    )
    a_rate, b_acc = rate_terms(x, S_ADOT, S_ADDOT, adot, dt, kp.chord, v)  # Bielawa's A and B
    # flow phase from alpha_E (symmetric in sign about alpha0)
    rel = wrap_pi(alpha_e - alpha0)
    rising = a_rate * rel > 0.0
    a_ss = lerp(kp.alpha_ss, im, wm) - alpha0 if rel >= 0.0 else lerp(kp.alpha_ss, im, wm) + alpha0
    phase = PH_ATT if STARTS and first else int(x[S_PHASE])
    phase = next_phase(kp, phase, abs(rel), rising, a_rate, a_ss)
    x[S_PHASE] = phase
    # lagged phase factors: first-order lag over t_phase toward the (piecewise constant) factor of the phase
    ka_t = kp.ka[phase]
    kc_t = kp.kc[phase]
    if STARTS and first:
        x[S_KA] = ka_t
        x[S_KC] = kc_t
    else:
        e = math.exp(-ds / kp.t_phase)
        x[S_KA] = ka_t + (x[S_KA] - ka_t) * e
        x[S_KC] = kc_t + (x[S_KC] - kc_t) * e
    ka = x[S_KA]
    kc = x[S_KC]
    # Bielawa increments evaluated with alpha_E, scaled per phase
    a_s = stall_angle(kp, mach, im, wm)
    dan, dcn, dam, dcm = bielawa_increments(alpha_e, a_rate, b_acc, a_s, kp.abs_b, kp.symmetric)
    dan *= ka
    dam *= ka
    dcn *= kc
    dcm *= kc
    g = kp.alpha_grid
    a_n = alpha_e - dan
    c1 = 0.9457 / math.sqrt(1.0 - mach * mach)
    dcn_tot = cl_alpha * dan + c1 * dcn + cni  # Bielawa's assembly with C_N^I (item 4)
    cl = table_at(a_n, g, kp.cl_tab, im, wm) + dcn_tot * math.cos(alpha)
    cd = table_at(a_n, g, kp.cd_tab, im, wm) + dcn_tot * math.sin(alpha)
    cm = table_at(alpha_e - dam, g, kp.cm_tab, im, wm) + lerp(kp.cm_alpha, im, wm) * dam + c1 * dcm + cm_att
    project(cl, cd, lerp(kp.cd0, im, wm), alpha, y, Y_CN, Y_CC, Y_CL, Y_CD)
    y[Y_CM] = cm
    y[Y_F] = table_at(a_n, g, kp.f_tab, im, wm)
    y[Y_ALPHA_E] = alpha_e
    y[Y_PHASE] = phase
    y[Y_DAN] = dan
    y[Y_DCN] = dcn
    y[Y_DAM] = dam
    y[Y_DCM] = dcm
    y[Y_CNI] = cni


class Gangwani(Model):
    """Gangwani-type synthesized data model, labelled reconstruction (registry name ``gangwani``).

    Bielawa's synthesized increments (per-phase scaled) behind a Beddoes indicial attached front end, after
    Gangwani (1983/84).  States: the Beddoes attached-flow deficiencies, the previous ``alpha_dot``, the flow phase
    and the lagged phase factors.  Steady state: the static tables exactly.
    """

    name = "gangwani"
    title = "Gangwani-type synthesized data (after Gangwani 1984): Bielawa increments, Beddoes front end (recon.)"
    family = "synthesized data"
    provenance = "reconstruction"
    references = (
        "reconstruction after S. T. Gangwani, Synthesized airfoil data method for prediction of dynamic stall and "
        "unsteady airloads, NASA CR-3672, 1983 / Vertica 8(2), 1984 (``docs/theory/gangwani.md``)",
        "R. L. Bielawa, Synthesized unsteady airfoil data with applications to stall flutter calculations, AHS 31st "
        "Forum, 1975",
        "T. S. Beddoes, Practical computation of unsteady lift, Vertica 8(1), 1984",
    )
    kind = "discrete"
    Parameters = GangwaniParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("cl_alpha", "cm_alpha", "alpha_ss_deg")
    step = staticmethod(gangwani_step)

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None):
        if polar is None:
            return cls.Parameters()
        return cls.Parameters().replace(**polar_quantities(polar))

    def pack(self) -> GangwaniKernel:
        p = self.parameters
        return GangwaniKernel(
            **static_table_values(self, "it reads the static tables at shifted angles"),
            **kernel_values(p, self.schedule()),  # every parameter declared with param(kernel=...)
            alpha0=np.array([pol.alpha0_cl for pol in self.family.polars], dtype=float),
            ka=np.array([p.ka_att, p.ka_sep, p.ka_ds, p.ka_re]),
            kc=np.array([p.kc_att, p.kc_sep, p.kc_ds, p.kc_re]),
        )

    def max_step(self) -> float:
        return 2.0

    def step_limit_reason(self) -> str:
        return "accuracy of the indicial deficiency recursions (Leishman & Beddoes 1989)"
