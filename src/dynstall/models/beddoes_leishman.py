"""Leishman–Beddoes (1989) discrete-time indicial dynamic stall model.

The complete model: compressible attached flow (circulatory and impulsive loads from angle of attack
and pitch rate, normal force and pitching moment), the leading-edge pressure lag ``T_p``, the
trailing-edge separation point from the static ``f`` curve (table look-up or the exponential fit)
with the boundary-layer lag ``T_f``, the leading-edge vortex (accumulation, ``C_N1`` onset,
convection over ``T_vl``, decay ``T_v``, centre of pressure, secondary shedding), the chord force with
``eta`` and the post-stall drop ``D_f``, the pitching moment from the centre-of-pressure fit plus the
vortex term, the time-constant changes during stall and reattachment, a switch that turns the
leading-edge-vortex module off, and speed and Mach number that may change every step.

Equation numbers: ``LC89 Eq. n`` are those of Leishman & Crouse (1989); ``App. 6 Eq. n`` those of Appendix 6 of
Doosttalab et al. (thick wind-turbine airfoils), which states that it implements the original model; ``D&H Eqn n``
those of Damiani & Hayman (2019), the UnsteadyAero manual that OpenFAST's source cites.  The theory page
(docs/theory/beddoes_leishman.md) writes every equation out.

Sources disagree in several places; the **profiles** (:data:`PROFILES`, parameter ``profile``) set the options of
one source together: ``lb89`` (LB89 / LC89 as published), ``lb89-openfast-sigma`` (the default: LB89 with OpenFAST
UAMod 3's sigma rules for the time constants), ``openfast-uamod3`` (OpenFAST's sigma rules, vortex clock,
secondary-shedding reset, vortex feed and chord-force exponent on the LB89 attached flow) and ``thick-airfoil``
(App. 6).  Choices made where the sources disagree, with the alternative offered as a parameter:

* Beddoes indicial constants A1 = 0.3, A2 = 0.7, b1 = 0.14, b2 = 0.53, and the 0.75 factor on
  ``K_alpha``, ``K_q`` (LB89, Leishman & Nguyen 1990) — ``k_factor``.
* Impulsive pitch-rate normal force with a **plus** sign (piston theory; OpenFAST writes a minus, D&H Eqn 1.19a).
* Impulsive angle-of-attack moment in the two-exponential form of Leishman (1988) (App. 6 Eqs. 16-19),
  ``K_qM`` not squared (Leishman & Nguyen 1990; ``kqm_form = "squared"`` is D&H Eqn 1.29), ``b5 = 0.5``.
* Circulatory pitch-rate moment ``-(C_Nalpha/16)(q - K'''_q)`` (App. 6 Eq. 13; OpenFAST multiplies it by c/U).
* Moment reference normal force: the Kirchhoff-reduced ``C_Nalpha K_N (alpha_E - alpha0)``, which
  reproduces the static moment — ``moment_reference = "circulatory"`` gives LC89's ``C^C_N``.
* Vortex feed until ``tau_v = T_vl`` (LB89 text; ``vortex_feed = "2tvl"`` for LC89 Eq. 32 as printed),
  vortex centre of pressure amplitude ``x_cp_bar = 0.20`` (LB89; 0.25 in LC89 Eq. 33), clock in semichords.
* Time-constant changes: the exact LB89 table (its reference 11) is not public; the default is its documented
  descendant, the OpenFAST UAMod 3 sigma rules, with the LB89 rules as encoded in turbinesFoam and fixed time
  constants as options — ``time_constants``.
* Vortex lift symmetric in sign (OpenFAST clips it at zero); ``vortex_clip`` keeps it on the side of the
  circulatory lift.

Besides the Kirchhoff closures of the papers, the static-table closures of OpenFAST (D&H Eqns 1.32b, 1.38-1.45:
``chord_force_model = "table"``, ``cm_mode = "alpha-lag" | "xcp-lag"``, ``normal_force = "blend"``) reproduce the
static drag and moment at constant angle, which the Kirchhoff chord force and the centre-of-pressure fit do not on
thick sections.

The rates ``alpha_dot`` and ``q_dot`` enter as inputs (analytic for prescribed motions, central
differences for tabulated ones) so that the deficiency recursions are second-order accurate.

References
----------
J. G. Leishman and T. S. Beddoes, "A semi-empirical model for dynamic stall", Journal of the American
Helicopter Society 34(3), 3-17, 1989.
J. G. Leishman and G. L. Crouse, "State-space model for unsteady airfoil behavior and dynamic stall",
AIAA 89-1319, 1989.
J. G. Leishman, "Validation of approximate indicial aerodynamic functions for two-dimensional subsonic
flow", Journal of Aircraft 25(10), 914-922, 1988.
R. Damiani and G. Hayman, "The Unsteady Aerodynamics Module for FAST 8", NREL/TP-5000-66347, 2019.
M. Doosttalab, C. Simão Ferreira, D. Ragni, W. Yu and C. Rautmann, "Evaluating dynamic stall models for thick
wind turbine airfoils", Appendix 6 (discrete Beddoes-Leishman formulation).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..attached import indicial_attached
from ..errors import DynstallWarning, PolarError
from ..numerics import blend_weight, clip, deficiency, interp2, jit_llvm_inline, lerp, mach_weight, wrap_pi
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
#: Mach numbers between which ``tp_low_mach``/``tf_low_mach`` blend into ``tp``/``tf`` (LB89 gives its NACA 0012
#: time constants from M = 0.3 up; below M 0.1 the low-speed values hold).
LOW_MACH, HIGH_MACH = 0.1, 0.3
# kernel codes of the options (param(kernel_values=...))
TC_FIXED, TC_LB89, TC_OPENFAST = 0, 1, 2
CLOCK_LB89, CLOCK_OPENFAST, CLOCK_THICK = 0, 1, 2
CC_LB89, CC_OPENFAST, CC_THICK, CC_TABLE = 0, 1, 2, 3
CM_FIT, CM_TABLE, CM_ALPHA_LAG, CM_XCP_LAG = 0, 1, 2, 3
FEED_OPENFAST = 3.0  # feed_limit code of vortex_feed = "openfast"


@dataclass(frozen=True, kw_only=True)
class BeddoesLeishmanParameters(Parameters):
    """Parameters of the Leishman–Beddoes (1989) model.

    Defaults are the NACA 0012, M = 0.3 set of Leishman & Beddoes (1989) / Leishman & Crouse (1989)
    Table 1 (the M = 0.3 column of the NACA 0012 table); :meth:`BeddoesLeishman.default_parameters`
    replaces the airfoil quantities by values derived from a static polar.
    """

    # airfoil quantities
    cn_alpha: float = param(
        0.113 / DEG, "1/rad", "normal-force slope C_Nalpha", lo=0.0, lo_open=True, kernel="per_mach"
    )
    alpha0_deg: float = param(
        0.17, "deg", "zero-lift angle", lo=-30.0, hi=30.0, kernel="per_mach", kernel_name="alpha0"
    )
    cd0: float = param(0.005, "-", "drag at zero lift C_D0", lo=-0.1, hi=1.0, kernel="per_mach")
    cm0: float = param(-0.0037, "-", "moment at zero lift C_M0", lo=-1.0, hi=1.0, kernel="per_mach")
    alpha1_deg: float = param(
        15.25,
        "deg",
        "f = 0.7 break angle, positive side (exponential f fit, LC89 Eq. 21)",
        lo=-30.0,
        hi=60.0,
        kernel="per_mach",
        kernel_name="alpha1",
    )
    s1_deg: float = param(
        3.0,
        "deg",
        "exponential f fit constant below alpha1",
        lo=0.0,
        lo_open=True,
        hi=30.0,
        kernel="per_mach",
        kernel_name="s1",
    )
    s2_deg: float = param(
        2.3,
        "deg",
        "exponential f fit constant above alpha1",
        lo=0.0,
        lo_open=True,
        hi=30.0,
        kernel="per_mach",
        kernel_name="s2",
    )
    alpha2_deg: float = param(
        -14.91, "deg", "f = 0.7 break angle, negative side", lo=-60.0, hi=30.0, kernel="per_mach", kernel_name="alpha2"
    )
    s3_deg: float = param(
        3.0,
        "deg",
        "exponential f fit constant above alpha2 (negative side)",
        lo=0.0,
        lo_open=True,
        hi=30.0,
        kernel="per_mach",
        kernel_name="s3",
    )
    s4_deg: float = param(
        2.3,
        "deg",
        "exponential f fit constant below alpha2 (negative side)",
        lo=0.0,
        lo_open=True,
        hi=30.0,
        kernel="per_mach",
        kernel_name="s4",
    )
    k0: float = param(
        0.0025, "-", "centre-of-pressure fit K0 = 1/4 - x_ac (LC89 Eq. 22)", lo=-0.5, hi=0.5, kernel="per_mach"
    )
    k1: float = param(-0.135, "-", "centre-of-pressure fit K1", lo=-2.0, hi=2.0, kernel="per_mach")
    k2: float = param(0.04, "-", "centre-of-pressure fit K2", lo=-2.0, hi=2.0, kernel="per_mach")
    m: float = param(2.0, "-", "centre-of-pressure fit exponent m", lo=0.1, hi=10.0, kernel="scalar")
    cn1: float = param(
        1.45, "-", "critical C'_N for leading-edge separation, positive side", lo=0.0, lo_open=True, kernel="per_mach"
    )
    cn2: float = param(
        -1.45, "-", "critical C'_N for leading-edge separation, negative side", hi=0.0, kernel="per_mach"
    )
    eta: float = param(0.965, "-", "chord-force recovery factor", lo=0.0, hi=1.0, kernel="scalar")
    df: float = param(8.0, "-", "post-stall chord-force drop constant D_f", lo=0.0, hi=100.0, kernel="scalar")
    # time constants, in semichords of travel
    tp: float = param(
        1.7, "semichords", "leading-edge pressure lag T_p", lo=0.0, lo_open=True, hi=100.0, kernel="scalar"
    )
    tf: float = param(
        3.0, "semichords", "boundary-layer (separation point) lag T_f", lo=0.0, lo_open=True, hi=100.0, kernel="scalar"
    )
    tv: float = param(6.0, "semichords", "vortex-lift decay T_v", lo=0.0, lo_open=True, hi=100.0, kernel="scalar")
    tvl: float = param(
        7.0, "semichords", "vortex travel time over the chord T_vl", lo=0.0, lo_open=True, hi=100.0, kernel="scalar"
    )
    st_sh: float = param(
        0.19, "-", "Strouhal number of secondary vortex shedding", lo=0.0, lo_open=True, hi=2.0, kernel="scalar"
    )
    x_cp_bar: float = param(
        0.20, "-", "vortex centre-of-pressure amplitude (LB89 0.20; LC89 0.25)", lo=0.0, hi=1.0, kernel="scalar"
    )
    # indicial constants (Beddoes / Leishman 1988)
    a1: float = param(0.3, "-", "circulatory indicial amplitude A1", lo=0.0, hi=1.0, kernel="scalar")
    a2: float = param(0.7, "-", "circulatory indicial amplitude A2", lo=0.0, hi=1.0, kernel="scalar")
    b1: float = param(0.14, "-", "circulatory indicial exponent b1", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    b2: float = param(0.53, "-", "circulatory indicial exponent b2", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    a3: float = param(1.5, "-", "impulsive moment amplitude A3", lo=-10.0, hi=10.0, kernel="scalar")
    a4: float = param(-0.5, "-", "impulsive moment amplitude A4", lo=-10.0, hi=10.0, kernel="scalar")
    b3: float = param(0.25, "-", "impulsive moment exponent b3", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    b4: float = param(0.1, "-", "impulsive moment exponent b4", lo=0.0, lo_open=True, hi=10.0, kernel="scalar")
    a5: float = param(1.0, "-", "pitch-rate moment amplitude A5", lo=0.0, hi=10.0, kernel="scalar")
    b5: float = param(
        0.5,
        "-",
        "pitch-rate moment exponent b5 (0.5 LB/LN90; 5.0 OpenFAST)",
        lo=0.0,
        lo_open=True,
        hi=10.0,
        kernel="scalar",
    )
    k_factor: float = param(
        0.75,
        "-",
        "factor on K_alpha and K_q (0.75 LB89/LN90; 1 for the raw formulas)",
        lo=0.0,
        lo_open=True,
        hi=2.0,
        kernel="scalar",
    )
    # options
    f_mode: str = param(
        "exponential",
        doc="separation point: 'table' (static f look-up) or 'exponential' (LC89 Eq. 21 fit)",
        choices=("table", "exponential"),
        kernel="enum",
        kernel_values={"table": 0, "exponential": 1},
    )
    cm_mode: str = param(
        "fit",
        doc="separated-flow moment: 'fit' (LC89 Eq. 22), 'table' (tabulated centre of pressure against f, "
        "Doosttalab et al., App. 6, Eqs. 32-33), 'alpha-lag' (static C_M at the lagged angle alpha_f - D_alphaf, "
        "Damiani & Hayman 2019 Eqns 1.43-1.44) or 'xcp-lag' (static centre of pressure at alpha_f, lagged with "
        "T_f, Damiani & Hayman 2019 Eqn 1.45)",
        choices=("fit", "table", "alpha-lag", "xcp-lag"),
        kernel="enum",
        kernel_values={"fit": CM_FIT, "table": CM_TABLE, "alpha-lag": CM_ALPHA_LAG, "xcp-lag": CM_XCP_LAG},
    )
    vortex: bool = param(
        True,
        doc="leading-edge vortex module on (False: the thick-airfoil setting of Doosttalab et al.)",
        choices=(True, False),
        kernel="enum",
    )
    time_constants: str = param(
        "openfast",
        doc="time-constant changes in stall/reattachment: 'openfast' "
        "(sigma rules of OpenFAST UAMod 3, Damiani & Hayman 2019 Eqns 1.37, 1.48), 'lb89' (LB89 rules as "
        "encoded in turbinesFoam) or 'fixed'",
        choices=("openfast", "lb89", "fixed"),
        kernel="enum",
        kernel_name="tc_mode",
        kernel_values={"fixed": TC_FIXED, "lb89": TC_LB89, "openfast": TC_OPENFAST},
    )
    secondary_vortex: bool = param(
        True,
        doc="secondary vortex shedding (Strouhal st_sh)",
        choices=(True, False),
        kernel="enum",
        kernel_name="secondary",
    )
    vortex_feed: str = param(
        "tvl",
        doc="vortex lift accumulates until tau_v = T_vl ('tvl', LB89), 2 T_vl ('2tvl', LC89 Eq. 32 as printed) or, "
        "'openfast', always except while tau_v > T_vl with |alpha - alpha0| growing, and counts only while "
        "tau_v > 0 (Damiani & Hayman 2019 Eqns 1.47, 1.52, 1.53)",
        choices=("tvl", "2tvl", "openfast"),
        kernel="enum",
        kernel_name="feed_limit",
        kernel_values={"tvl": 1.0, "2tvl": 2.0, "openfast": FEED_OPENFAST},
    )
    chord_force_drop: bool = param(
        True,
        doc="post-stall chord-force drop f''^phi (the exponent phi is set by chord_force_model)",
        choices=(True, False),
        kernel="enum",
        kernel_name="cc_drop",
    )
    moment_reference: str = param(
        "kirchhoff",
        doc="normal force in the centre-of-pressure moment: "
        "'kirchhoff' (reduced, reproduces the static C_M), 'circulatory' (C^C_N, LC89) or 'separated' "
        "(C^f_N with its impulsive part, Doosttalab et al., App. 6, Eq. 32)",
        choices=("kirchhoff", "circulatory", "separated"),
        kernel="enum",
        kernel_name="moment_ref",
        kernel_values={"kirchhoff": 0, "circulatory": 1, "separated": 2},
    )
    vortex_clock: str = param(
        "lb89",
        doc="vortex clock tau_v: 'lb89' (runs while C'_N > C_N1, then until T_vl; reset below C_N1), 'openfast' "
        "(runs once started, reset only at T_vl + T_sh while separating; Damiani & Hayman 2019 Eqns 1.51, 1.54) "
        "or 'thick-airfoil' (0.45 ds while C^f_N > C_N1, reset when C^f_N < C_N1 and alpha_E increases; "
        "Doosttalab et al., App. 6, Eq. 36)",
        choices=("lb89", "openfast", "thick-airfoil"),
        kernel="enum",
        kernel_name="clock",
        kernel_values={"lb89": CLOCK_LB89, "openfast": CLOCK_OPENFAST, "thick-airfoil": CLOCK_THICK},
    )
    onset: str = param(
        "cn_prime",
        doc="leading-edge separation criterion: 'cn_prime' (C'_N > C_N1, LB89) or 'cn_f' (C^f_N > C_N1, "
        "Doosttalab et al., App. 6, Eq. 36)",
        choices=("cn_prime", "cn_f"),
        kernel="enum",
        kernel_values={"cn_prime": 0, "cn_f": 1},
    )
    vortex_source: str = param(
        "circulatory",
        doc="normal force whose Kirchhoff excess feeds the vortex: 'circulatory' (C^C_N, LC89 Eq. 32) or "
        "'potential' (C^P_N, Doosttalab et al., App. 6, Eq. 35)",
        choices=("circulatory", "potential"),
        kernel="enum",
        kernel_name="cv_source",
        kernel_values={"circulatory": 0, "potential": 1},
    )
    chord_force_model: str = param(
        "lb89",
        doc="chord force: 'lb89' (Kirchhoff, drop exponent D_f (C'_N - C_N1)), 'openfast' (exponent "
        "D_f (C'_N - C_N1) + f'' - f, Damiani & Hayman 2019 Eqn 1.56b), 'thick-airfoil' (K_CT + exponent "
        "D_f (C'_N - C_N1) + f'' - f', Doosttalab et al., App. 6, Eq. 38) or 'table' (the static chord force "
        "relative to the potential one, read at alpha_f and lagged with T_f, after Damiani & Hayman 2019 "
        "Eqns 1.32b, 1.40)",
        choices=("lb89", "openfast", "thick-airfoil", "table"),
        kernel="enum",
        kernel_name="cc_mode",
        kernel_values={"lb89": CC_LB89, "openfast": CC_OPENFAST, "thick-airfoil": CC_THICK, "table": CC_TABLE},
    )
    k_ct: float = param(
        0.0,
        "-",
        "chord-force offset K_CT after leading-edge separation (thick-airfoil)",
        lo=-1.0,
        hi=1.0,
        kernel="scalar",
    )
    vortex_chord_force: bool = param(
        False,
        doc="vortex contribution C^v_N alpha_E (1 - tau_v/T_vl) to the chord force (Damiani & Hayman 2019 Eqn 1.55)",
        choices=(True, False),
        kernel="enum",
        kernel_name="vortex_cc",
    )
    normal_force: str = param(
        "kirchhoff",
        doc="separated normal force: 'kirchhoff' (C_Nalpha K_N (alpha_E - alpha0), LC89 Eq. 26) or 'blend' "
        "(f'' C_Nalpha (alpha_E - alpha0) + (1 - f'') C_N,fs(alpha_E), Damiani & Hayman 2019 Eqn 1.38)",
        choices=("kirchhoff", "blend"),
        kernel="enum",
        kernel_name="nf_mode",
        kernel_values={"kirchhoff": 0, "blend": 1},
    )
    tm_factor: float = param(
        0.1,
        "-",
        "lag of the moment angle in cm_mode='alpha-lag', as a fraction of T_f (0.1 in Damiani & Hayman 2019 Eqn 1.43)",
        lo=0.0,
        lo_open=True,
        hi=10.0,
        kernel="scalar",
    )
    tp_low_mach: float = param(
        0.0,
        "semichords",
        f"T_p at and below Mach {LOW_MACH} (linear in Mach up to tp at {HIGH_MACH} and above; 0: tp at every Mach)",
        lo=0.0,
        hi=100.0,
        kernel="scalar",
        kernel_name="tp_lo",
    )
    tf_low_mach: float = param(
        0.0,
        "semichords",
        f"T_f at and below Mach {LOW_MACH} (linear in Mach up to tf at {HIGH_MACH} and above; 0: tf at every Mach)",
        lo=0.0,
        hi=100.0,
        kernel="scalar",
        kernel_name="tf_lo",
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
    vortex_clip: bool = param(
        False,
        doc="keep the vortex lift on the side of the circulatory lift (OpenFAST clips it at zero, Damiani & Hayman "
        "2019 Eqn 1.47; here symmetric in sign): without it a vortex fed while the flow reattaches can turn negative",
        choices=(True, False),
        kernel="enum",
    )
    kqm_form: str = param(
        "ln90",
        doc="impulsive pitch-rate moment constant: 'ln90' (K_qM, Leishman & Nguyen 1990) or 'squared' (K_qM^2, "
        "Damiani & Hayman 2019 Eqn 1.29)",
        choices=("ln90", "squared"),
        kernel="enum",
        kernel_name="kqm_sq",
        kernel_values={"ln90": 0, "squared": 1},
    )
    delta_alpha1_deg: float = param(
        0.0,
        "deg",
        "reattachment offset: on the downstroke f' is read at alpha_f + delta_alpha1 (1 - f'')^(1/4) (0: off)",
        lo=0.0,
        hi=10.0,
        kernel="scalar",
        kernel_name="dalpha1",
    )
    profile: str = param(
        "lb89-openfast-sigma",
        doc="named set of options, each following one source (see PROFILES); set first, other names override it",
        choices=("lb89", "lb89-openfast-sigma", "openfast-uamod3", "thick-airfoil"),
    )

    def replace(self, **changes) -> BeddoesLeishmanParameters:
        """A copy with ``changes``; a ``profile`` in ``changes`` sets its options first (see :data:`PROFILES`)."""
        if "profile" in changes:
            name = changes["profile"]
            if name not in PROFILES:
                from ..errors import ParameterError

                raise ParameterError(f"{type(self).__name__}.profile must be one of {list(PROFILES)}, got {name!r}")
            base = super().replace(profile=name, **PROFILES[name])
            rest = {k: v for k, v in changes.items() if k != "profile"}
            return base.replace(**rest) if rest else base
        return super().replace(**changes)

    def check(self) -> None:
        if self.a1 + self.a2 > 1.0 + 1e-12:
            from ..errors import ParameterError

            raise ParameterError(f"a1 + a2 must not exceed 1 (got {self.a1} + {self.a2})")
        if not self.alpha2_deg < self.alpha0_deg < self.alpha1_deg:
            from ..errors import ParameterError

            raise ParameterError(
                f"need alpha2_deg < alpha0_deg < alpha1_deg, got {self.alpha2_deg:g}, {self.alpha0_deg:g}, "
                f"{self.alpha1_deg:g}"
            )
        if not self.static_from_deg < self.static_beyond_deg:
            from ..errors import ParameterError

            raise ParameterError(
                f"static_from_deg must be below static_beyond_deg, got {self.static_from_deg:g} and "
                f"{self.static_beyond_deg:g}"
            )


#: Packed (radian, numeric) parameters for the compiled step, generated from the parameter declarations
#: (``param(kernel=...)`` in :class:`BeddoesLeishmanParameters`) between the Mach grid and chord and the tables.
LBKernel = kernel_tuple(
    "LBKernel",
    BeddoesLeishmanParameters,
    __name__,
    before=(("mach_grid", np.ndarray), ("chord", float)),
    after=tuple(
        (name, np.ndarray)
        for name in (
            "f_alpha",
            "f_value",
            "xcp_f",
            "xcp_value",
            "cnfs_value",
            "fc_value",
            "cm_value",
            "xcpa_value",
            "cn_value",
            "cc_value",
        )
    ),  # fmt: skip
    doc="""Packed (radian, numeric) parameters for the compiled step.

    Polar-derived quantities are arrays over ``mach_grid`` (one entry for a single polar); ``f_value`` is a
    ``[n_mach, n_alpha]`` table on ``f_alpha`` and ``xcp_value`` a ``[n_mach, n_f]`` table on ``xcp_f``; the
    other fields are declared with the parameters (``param(kernel=...)``).
    """,
)


# ----------------------------------------------------------------------------- state layout
(
    S_X1,
    S_X2,
    S_DA,
    S_DQ,
    S_KQ3,
    S_DM3,
    S_DM4,
    S_DMQ,
    S_DP,
    S_DF,
    S_FP,
    S_CNV,
    S_CV,
    S_TAU,
    S_CNP,
    S_A34,
    S_ADOT,
    S_Q,
    S_QDOT,
    S_FPP,
    S_CPV,
    S_LESF,
    S_SIGN,
    S_DC,
    S_PC,
    S_DM,
    S_PM,
    S_AE,
) = range(28)
N_STATES = 28
#: The attached-flow deficiencies in the order of :data:`dynstall.attached.ATTACHED_SLOTS`.
ATTACHED = (S_X1, S_X2, S_DA, S_DQ, S_DM3, S_DM4, S_DMQ, S_KQ3)
# diagnostic output columns (after the common six)
(Y_ALPHA_E, Y_CN_PRIME, Y_F_PRIME, Y_CNV, Y_CMV, Y_TAU, Y_CNP, Y_CNI) = range(6, 14)
DIAGNOSTICS = ("alpha_e", "cn_prime", "f_prime", "cn_v", "cm_v", "tau_v", "cn_potential", "cn_impulsive")

#: Named option sets of the Leishman-Beddoes family; each follows one source (docs/theory/beddoes_leishman.md).
#: ``lb89``: Leishman & Beddoes (1989) / Leishman & Crouse (1989) as published, with the LB89 time-constant rules
#: as encoded in turbinesFoam; ``lb89-openfast-sigma``: the same equations with OpenFAST UAMod 3's sigma rules for
#: the time constants (dynstall 0.1's default); ``openfast-uamod3``: OpenFAST's sigma rules, vortex clock,
#: secondary-shedding reset, vortex-lift feed and chord-force exponent (Damiani & Hayman 2019 Eqns 1.47-1.56) on the
#: LB89 attached flow; ``thick-airfoil``: Appendix 6 of Doosttalab et al. (0.45 ds clock on C^f_N, C^P_N feeding
#: the vortex, Eq. 38 chord force, tabulated centre of pressure, fixed time constants).
_LB89 = dict(
    time_constants="lb89",
    vortex_clock="lb89",
    onset="cn_prime",
    vortex_feed="tvl",
    vortex_source="circulatory",
    chord_force_model="lb89",
    vortex_chord_force=False,
    normal_force="kirchhoff",
    cm_mode="fit",
    moment_reference="kirchhoff",
    kqm_form="ln90",
    tvl=7.0,
    df=8.0,
)
PROFILES: dict[str, dict] = {
    "lb89": _LB89,
    "lb89-openfast-sigma": {**_LB89, "time_constants": "openfast"},
    "openfast-uamod3": {
        **_LB89,
        "time_constants": "openfast",
        "vortex_clock": "openfast",
        "vortex_feed": "openfast",
        "chord_force_model": "openfast",
        "kqm_form": "squared",
        "tvl": 11.0,
        "df": 2.0,
        "eta": 1.0,
    },
    "thick-airfoil": {
        **_LB89,
        "time_constants": "fixed",
        "vortex_clock": "thick-airfoil",
        "onset": "cn_f",
        "vortex_source": "potential",
        "chord_force_model": "thick-airfoil",
        "cm_mode": "table",
        "moment_reference": "separated",
    },
}


@jit_llvm_inline
def f_static(kp, a, im, wm):
    """Static separation point at angle ``a`` [rad]: table look-up or LC89 Eq. (21).

    ``(im, wm)`` is the Mach interpolation weight of :func:`dynstall.numerics.mach_weight`.
    """
    if kp.f_mode == 0:
        return interp2(a, kp.f_alpha, kp.f_value, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    x = a - alpha0
    if x >= 0.0:
        a1 = lerp(kp.alpha1, im, wm) - alpha0
        if x <= a1:
            return 1.0 - 0.3 * math.exp((x - a1) / lerp(kp.s1, im, wm))  # LC89 Eq. (21), attached branch
        return 0.04 + 0.66 * math.exp((a1 - x) / lerp(kp.s2, im, wm))  # LC89 Eq. (21), separated branch
    a2 = alpha0 - lerp(kp.alpha2, im, wm)
    x = -x
    if x <= a2:
        return 1.0 - 0.3 * math.exp((x - a2) / lerp(kp.s3, im, wm))
    return 0.04 + 0.66 * math.exp((a2 - x) / lerp(kp.s4, im, wm))


@jit_llvm_inline
def static_blend(kp, alpha, alpha0, cn, cc, cm, cn_imp, cm_att, im, wm):
    """Far from attached flow (``|alpha - alpha0|`` beyond ``static_from``, deep stall and reverse flow) the loads
    blend into the static polar's, the impulsive and attached-flow moment terms kept: the Kirchhoff forms are linear
    in ``alpha_E - alpha0`` and, wrapped to +-180 deg, would jump by ``2 pi C_Nalpha / 4`` there (the model is meant
    for ``|alpha| <= 45`` deg, as OpenFAST's UA cut-out).  Bit for bit the model's own loads below ``static_from``."""
    w = blend_weight(abs(wrap_pi(alpha - alpha0)), kp.static_from, kp.static_beyond)
    if w >= 1.0:
        return cn, cc, cm
    a = wrap_pi(alpha)
    cn_s = interp2(a, kp.f_alpha, kp.cn_value, im, wm)
    cc_s = interp2(a, kp.f_alpha, kp.cc_value, im, wm)
    cm_s = interp2(a, kp.f_alpha, kp.cm_value, im, wm)
    cn = w * (cn - cn_imp) + (1.0 - w) * cn_s + cn_imp
    cc = w * cc + (1.0 - w) * cc_s
    cm = w * (cm - cm_att) + (1.0 - w) * cm_s + cm_att
    return cn, cc, cm


@jit_llvm_inline
def mach_blend(low, high, mach):
    """``low`` at and below :data:`LOW_MACH`, ``high`` at and above :data:`HIGH_MACH`, linear in Mach between."""
    w = (mach - LOW_MACH) / (HIGH_MACH - LOW_MACH)
    w = 0.0 if w < 0.0 else (1.0 if w > 1.0 else w)
    return (1.0 - w) * low + w * high  # exact at both ends


@jit_llvm_inline
def lb_step(kp, x, u, y):
    """Advance the Leishman–Beddoes state ``x`` by one step to the input row ``u``; outputs into ``y``.

    A row with ``dt = 0`` evaluates the steady state of ``u`` (all deficiencies zero).
    """
    alpha = u[U_ALPHA]
    adot = u[U_ALPHA_DOT]
    q = u[U_Q]
    qdot = u[U_Q_DOT]
    speed = max(u[U_SPEED], SPEED_FLOOR)
    mach = u[U_MACH]
    dt = u[U_DT]
    first = dt <= 0.0
    c_over_v = kp.chord / speed
    ds = 2.0 * dt / c_over_v  # distance travelled in semichords, ds = 2 V dt / c
    # polar-derived parameters at this Mach number (linear in Mach over the polar family)
    im, wm = mach_weight(kp.mach_grid, mach)
    cn_alpha = lerp(kp.cn_alpha, im, wm)
    alpha0 = lerp(kp.alpha0, im, wm)
    cn1 = lerp(kp.cn1, im, wm)
    cn2 = lerp(kp.cn2, im, wm)

    # --- attached flow: circulatory lag of alpha_3/4 (App. 6 Eqs. 4-9), impulsive normal force (App. 6 Eqs. 10-11)
    # and attached pitching moment (Leishman 1988; App. 6 Eqs. 13-22), attached.indicial_attached
    a34, alpha_e, cni, cmc_q, cmi_a, cmi_q = indicial_attached(
        kp, x, ATTACHED, x[S_A34], x[S_ADOT], x[S_Q], x[S_QDOT], alpha, adot, q, qdot, mach, ds, c_over_v, first,
        cn_alpha, kp.kqm_sq == 1,
    )  # fmt: skip
    if abs(alpha_e - alpha0) > math.pi:  # a motion that has turned through +-180 deg: the same physical angle
        alpha_e = alpha0 + wrap_pi(alpha_e - alpha0)
    cnc = cn_alpha * (alpha_e - alpha0)
    cnp = cnc + cni  # App. 6 Eq. (1), potential (attached) normal force

    # --- leading-edge pressure lag: LC89 Eqs. (17)-(18); App. 6 Eqs. (24)-(25)
    dcnp = 0.0 if first else cnp - x[S_CNP]
    lesf_prev = x[S_LESF] > 0.5
    kafactor = adot * (alpha - alpha0)  # > 0: |alpha - alpha0| growing (OpenFAST's Kafactor)
    increasing = kafactor >= 0.0  # |alpha - alpha0| not decreasing
    away = kafactor > 0.0
    ff, fv = tc_factors(kp, x, lesf_prev, increasing, away, first, alpha0)
    tp = kp.tp if kp.tp_lo <= 0.0 else mach_blend(kp.tp_lo, kp.tp, mach)
    tf = kp.tf if kp.tf_lo <= 0.0 else mach_blend(kp.tf_lo, kp.tf, mach)
    x[S_DP] = deficiency(x[S_DP], dcnp, ds / tp)
    cn_prime = cnp - x[S_DP]

    # --- trailing-edge separation: LC89 Eqs. (24)-(25); App. 6 Eqs. (26)-(29)
    alpha_f = cn_prime / cn_alpha + alpha0
    a_look = alpha_f
    if kp.dalpha1 > 0.0 and not increasing and not first:
        # reattachment offset of the break angle on the downstroke, alpha1 - delta_alpha1 (1 - f'')^(1/4)
        shift = kp.dalpha1 * math.sqrt(math.sqrt(1.0 - x[S_FPP]))
        a_look = alpha_f + shift if alpha_f >= alpha0 else alpha_f - shift
    fp = f_static(kp, a_look, im, wm)
    dfp = 0.0 if first else fp - x[S_FP]
    x[S_DF] = deficiency(x[S_DF], dfp, ds / (tf * ff))
    fpp = clip(fp - x[S_DF], 0.0, 1.0)
    sqf = math.sqrt(fpp)
    kn = 0.25 * (1.0 + sqf) * (1.0 + sqf)
    if kp.nf_mode == 0:
        cnf = cn_alpha * kn * (alpha_e - alpha0) + cni  # LC89 Eq. (26); App. 6 Eq. (30)
    else:  # blend with the fully separated C_N (Damiani & Hayman 2019 Eqn 1.38)
        cn_fs = interp2(alpha_e, kp.f_alpha, kp.cnfs_value, im, wm)
        cnf = cn_alpha * (alpha_e - alpha0) * fpp + cn_fs * (1.0 - fpp) + cni
    # leading-edge separation: C'_N (LB89) or C^f_N (App. 6 Eq. 36) beyond C_N1 / C_N2
    crit = cn_prime if kp.onset == 0 else cnf
    lesf = kp.vortex == 1 and (crit > cn1 or crit < cn2)

    # --- vortex clock (semichords); secondary shedding (D&H Eqn 1.54)
    tau = x[S_TAU]
    t_sh = 2.0 * (1.0 - fpp) / kp.st_sh  # secondary-shedding period (Damiani & Hayman 2019 Eqn 1.54)
    if first:
        tau = 0.0
    elif kp.clock == CLOCK_LB89:
        if lesf:
            tau = tau + ds
            if kp.secondary == 1 and tau >= kp.tvl + t_sh:
                tau = 0.0  # a new vortex starts accumulating
        elif 0.0 < tau <= kp.tvl:
            tau = tau + ds  # the shed vortex keeps convecting over the chord
        else:
            tau = 0.0
    elif kp.clock == CLOCK_OPENFAST:
        if tau > 0.0 or lesf:
            tau = tau + ds  # Damiani & Hayman 2019 Eqn 1.51: runs once started
        if tau >= kp.tvl + t_sh and fpp < x[S_FPP]:
            tau = 0.0  # the only reset: T_vl + T_sh passed while separating (TESF), Eqn 1.54
    else:  # App. 6 Eq. (36): 0.45 ds while C^f_N > C_N1; reset below it when alpha_E increases; else held
        if lesf:
            tau = tau + 0.45 * ds
        elif alpha_e > x[S_AE]:
            tau = 0.0
    x[S_TAU] = tau

    # --- vortex lift: LC89 Eq. (32); App. 6 Eqs. (34)-(35)
    cv = (cnc if kp.cv_source == 0 else cnp) * (1.0 - kn)
    dcv = 0.0 if first else cv - x[S_CV]
    if kp.feed_limit == FEED_OPENFAST:
        feeding = not (tau > kp.tvl and away)  # Damiani & Hayman 2019 Eqns 1.47, 1.52
    else:
        feeding = 0.0 < tau <= kp.feed_limit * kp.tvl
        if kp.tc_mode == TC_LB89:
            feeding = feeding and increasing
    tv_eff = kp.tv * fv
    if feeding:
        x[S_CNV] = deficiency(x[S_CNV], dcv, ds / tv_eff)
    else:
        x[S_CNV] = x[S_CNV] * math.exp(-ds / tv_eff)
    if kp.vortex_clip == 1 and x[S_CNV] * cnc < 0.0:
        x[S_CNV] = 0.0  # the vortex lift keeps the sign of the circulatory lift (Eqn 1.47's clip, both signs)
    cnv = x[S_CNV]
    if kp.feed_limit == FEED_OPENFAST and tau <= 0.0:
        cnv = 0.0  # the lagged excess counts only while a vortex is on (Eqn 1.53)

    # --- vortex centre of pressure and moment: LC89 Eq. (33); App. 6 Eq. (39)
    if tau > 0.0:
        r_tau = tau / kp.tvl if kp.feed_limit == FEED_OPENFAST else min(tau / kp.tvl, 1.0)  # Eqn 1.57: no cap
        x[S_CPV] = kp.x_cp_bar * (1.0 - math.cos(math.pi * r_tau))
    cmv = -x[S_CPV] * cnv

    # --- chord force: App. 6 Eqs. (12), (31), LC89 Eq. (29), with the post-stall drop f''^phi
    ae_t = clip(alpha_e, -1.047, 1.047)  # tan kept finite beyond +-60 deg (model not meant for it)
    ccp = cn_alpha * (alpha_e - alpha0) * math.tan(ae_t)
    if kp.cc_mode == CC_TABLE:
        # static chord-force ratio at alpha_f, lagged like f' (after Damiani & Hayman 2019 Eqns 1.32b, 1.36, 1.40:
        # their f_c lag, with the ratio C_C / C_C,pot in place of (sqrt(f_c) - 0.2); static_chord_force_ratio)
        fcp = interp2(alpha_f, kp.f_alpha, kp.fc_value, im, wm)
        dfc = 0.0 if first else fcp - x[S_PC]
        x[S_DC] = deficiency(x[S_DC], dfc, ds / (tf * ff))
        x[S_PC] = fcp
        cc = ccp * (fcp - x[S_DC])
    else:
        cc = kp.eta * ccp * sqf
        if kp.cc_drop == 1 and fpp > 0.0:
            phi = 0.0
            stalled = cn_prime > cn1 or cn_prime < cn2
            if stalled:
                excess = cn_prime - cn1 if cn_prime > cn1 else cn2 - cn_prime
                phi = kp.df * excess  # LB89: D_f (C'_N - C_N1)
                if kp.cc_mode == CC_OPENFAST:
                    phi = phi + fpp - f_static(kp, wrap_pi(alpha), im, wm)  # Eqn 1.56b: + f'' - f
                elif kp.cc_mode == CC_THICK:
                    phi = phi + fpp - fp  # App. 6 Eq. (38): + f_bl - f_p
            if phi != 0.0:
                cc = cc * fpp**phi
            if stalled and kp.cc_mode == CC_THICK:
                cc = cc + kp.k_ct  # App. 6 Eq. (38): K_CT
    if kp.vortex_cc == 1 and tau > 0.0:
        cc = cc + cnv * alpha_e * max(1.0 - tau / kp.tvl, 0.0)  # Damiani & Hayman 2019 Eqn 1.55

    # --- pitching moment: LC89 Eqs. (22), (28); App. 6 Eqs. (32)-(33), (44)
    if kp.moment_ref == 0:
        cn_ref = cn_alpha * kn * (alpha_e - alpha0)
    elif kp.moment_ref == 1:
        cn_ref = cnc
    else:
        cn_ref = cnf  # App. 6 Eq. (32): C^f_N
    cm0 = lerp(kp.cm0, im, wm)
    if kp.cm_mode == CM_FIT:
        fm = fpp * fpp if kp.m == 2.0 else fpp**kp.m  # f"^m; m = 2 (the default) without a pow call (equal to rounding)
        xcp = lerp(kp.k0, im, wm) + lerp(kp.k1, im, wm) * (1.0 - fpp) + lerp(kp.k2, im, wm) * math.sin(math.pi * fm)
        cmf = xcp * cn_ref + cm0
    elif kp.cm_mode == CM_TABLE:
        cmf = interp2(fpp, kp.xcp_f, kp.xcp_value, im, wm) * cn_ref + cm0
    elif kp.cm_mode == CM_ALPHA_LAG:
        # static C_M at alpha_f - D_alphaf, D_alphaf lagging alpha_f with tm_factor T_f (Eqns 1.43-1.44)
        daf = 0.0 if first else alpha_f - x[S_PM]
        x[S_DM] = deficiency(x[S_DM], daf, ds / (kp.tm_factor * tf * ff))
        x[S_PM] = alpha_f
        cmf = interp2(alpha_f - x[S_DM], kp.f_alpha, kp.cm_value, im, wm)
    else:
        # centre of pressure of the static polar at alpha_f, lagged with T_f, times the reference C_N (Eqn 1.45)
        fmp = interp2(alpha_f, kp.f_alpha, kp.xcpa_value, im, wm)
        dfm = 0.0 if first else fmp - x[S_PM]
        x[S_DM] = deficiency(x[S_DM], dfm, ds / (tf * ff))
        x[S_PM] = fmp
        cmf = (fmp - x[S_DM]) * cn_ref + cm0
    cm = cmf + cmv + cmc_q + cmi_a + cmi_q  # App. 6 Eq. (44)

    # --- totals: App. 6 Eqs. (40)-(43)
    cn = cnf + cnv
    cn, cc, cm = static_blend(kp, alpha, alpha0, cn, cc, cm, cni, cmc_q + cmi_a + cmi_q, im, wm)
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    y[Y_CN] = cn
    y[Y_CC] = cc
    y[Y_CL] = cn * ca + cc * sa
    y[Y_CD] = cn * sa - cc * ca + lerp(kp.cd0, im, wm)
    y[Y_CM] = cm
    y[Y_F] = fpp
    y[Y_ALPHA_E] = alpha_e
    y[Y_CN_PRIME] = cn_prime
    y[Y_F_PRIME] = fp
    y[Y_CNV] = cnv
    y[Y_CMV] = cmv
    y[Y_TAU] = tau
    y[Y_CNP] = cnp
    y[Y_CNI] = cni

    # --- memory for the next step
    x[S_A34] = a34
    x[S_ADOT] = adot
    x[S_Q] = q
    x[S_QDOT] = qdot
    x[S_CNP] = cnp
    x[S_FP] = fp
    x[S_CV] = cv
    x[S_FPP] = fpp
    x[S_AE] = alpha_e
    x[S_LESF] = 1.0 if lesf else 0.0


@jit_llvm_inline
def tc_factors(kp, x, lesf, increasing, away, first, alpha0):
    """Multipliers on T_f and T_v for the current flow state.

    ``lb89`` (A, Leishman & Beddoes 1989 as encoded in turbinesFoam): T_f/2 while the vortex is over
    the chord (0 < tau_v <= T_vl), 4 T_f while it passes the trailing edge (T_vl < tau_v <= 2 T_vl),
    T_f/2 during reattachment (``|alpha - alpha0|`` decreasing, no leading-edge separation); T_v/2 when the
    vortex is not accumulating.
    ``openfast`` (B, OpenFAST UAMod 3): ``T_f = T_f0/sigma1`` and ``T_v = T_v0/sigma3`` with the
    sigma tables of D&H Eqns 1.37, 1.48; TESF means the separation point is moving forward (f'' decreasing).
    Returns (factor on T_f, factor on T_v).
    """
    if first or kp.tc_mode == TC_FIXED:
        return 1.0, 1.0
    tesf = x[S_FP] < x[S_FPP]  # f' below f'': f'' decreasing, trailing-edge separation progressing (OpenFAST TESF)
    q_toward = x[S_QDOT] * (x[S_A34] - alpha0) < 0.0
    return tc_rules(kp, x[S_TAU], lesf, increasing, away, tesf, x[S_FPP], q_toward)


@jit_llvm_inline
def tc_rules(kp, tau, lesf, increasing, away, tesf, fpp, q_toward):
    """The rules of :func:`tc_factors` on scalars (shared with the state-space Leishman-Crouse model).

    ``tau``: vortex clock [semichords]; ``lesf``: leading-edge separation; ``increasing``: ``|alpha - alpha0|``
    not decreasing (OpenFAST's ``Kafactor >= 0``); ``away``: strictly increasing (``Kafactor > 0``); ``tesf``:
    trailing-edge separation progressing; ``fpp``: f''; ``q_toward``: the pitch-rate derivative moves toward alpha0
    (last sigma3 rule of UAMod 3).  Returns (factor on T_f, factor on T_v).
    """
    rf, rv = tc_rate_factors(kp.tc_mode, kp.tvl, tau, lesf, increasing, away, tesf, fpp, q_toward)
    return 1.0 / rf, 1.0 / rv


@jit_llvm_inline
def tc_rate_factors(tc_mode, tvl, tau, lesf, increasing, away, tesf, fpp, q_toward):
    """The rules of :func:`tc_rules` as multipliers of the rates ``dt/T_f`` and ``dt/T_v`` (reciprocals of the
    factors on T_f and T_v), written as selects so that a loop over sections vectorises
    (:mod:`dynstall.kernels.lb_simd` uses them as they are).

    ``tc_mode``: :data:`TC_FIXED`, :data:`TC_LB89` or :data:`TC_OPENFAST` (an int or the same number as a float).
    (A) ``lb89``: T_f/2 while the vortex is over the chord, 4 T_f while it passes the trailing edge, T_f/2 during
    reattachment, T_v/2 unless the vortex is accumulating (turbinesFoam's encoding); the rate multipliers 2, 1/4
    and
    1/2 are exact.  (B) ``openfast``: ``T_f = T_f0 / sigma1``, ``T_v = T_v0 / sigma3`` (OpenFAST UAMod 3), so
    the multipliers are the sigmas themselves.  OpenFAST tests ``Kafactor < 0`` (toward alpha0: ``not increasing``)
    and ``Kafactor > 0`` (``away``), so at a turning point or a hold (``Kafactor = 0``) neither rule applies.
    """
    vrtx = (tau > 0.0) & (tau <= tvl)
    past = (tau > tvl) & (tau <= 2.0 * tvl)
    # (A) lb89: factors on T_f and T_v
    ff_a = 0.5 if vrtx else (4.0 if past else (0.5 if ((not increasing) & (not lesf)) else 1.0))
    fv_a = 1.0 if (increasing & vrtx) else 0.5
    # (B) OpenFAST UAMod 3: sigma1 (on T_f; TESF: f'' decreasing) and sigma3 (on T_v)
    s1_sep = 2.0 if (not increasing) else (1.0 if (not lesf) else (2.0 if fpp <= 0.7 else 1.75))
    s1_att = 0.75 if away else (0.25 if vrtx else (0.5 if (not lesf) else 1.0))
    s1 = s1_sep if tesf else s1_att
    in_tv = (tau >= tvl) & (tau <= 2.0 * tvl)
    s3_out = (1.0 if increasing else 2.0) if vrtx else (4.0 if not increasing else 1.0)
    s3 = (3.0 if tesf else 4.0) if in_tv else s3_out
    s3 = 1.0 if ((not tesf) & q_toward) else s3
    rf = 1.0 if tc_mode == TC_FIXED else ((1.0 / ff_a) if tc_mode == TC_LB89 else s1)
    rv = 1.0 if tc_mode == TC_FIXED else ((1.0 / fv_a) if tc_mode == TC_LB89 else s3)
    return rf, rv


def static_cn_fs(polar) -> np.ndarray:
    """Fully separated normal force ``C_N,fs = (C_N - f C_N,att)/(1 - f)`` of the Kirchhoff ``f`` curve
    (``C_N/2`` where ``f = 1``), so that ``f C_N,att + (1 - f) C_N,fs`` is the static ``C_N`` at every table point
    (the "Envision" form of Damiani & Hayman 2019 Eqn 1.38)."""
    f = polar.f_st
    c_att = polar.cn_alpha * (polar.alpha - polar.alpha0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(f < 1.0, (polar.cn - f * c_att) / np.where(f < 1.0, 1.0 - f, 1.0), 0.5 * polar.cn)


#: Angles [deg] from alpha0 and from 0 within which the static chord-force ratio is set to 1 (the ratio of two
#: vanishing quantities is not defined there).
CC_RATIO_GUARD_DEG = 2.0


def static_chord_force_ratio(polar) -> np.ndarray:
    """Ratio of the static chord force to the potential one, ``C_C / (C_Nalpha (alpha - alpha0) tan alpha)``.

    It plays the role of OpenFAST's chord-force separation point ``f_c`` (Damiani & Hayman 2019 Eqn 1.32b):
    ``C_C = C_C,pot (sqrt(f_c) - 0.2)`` there, ``C_C = C_C,pot r`` here, which keeps the sign of a negative chord
    force (``sqrt(f_c) - 0.2`` cannot go below -0.2).  Set to 1 within ``CC_RATIO_GUARD_DEG`` of ``alpha0`` and of 0
    and limited to [-3, 1.5]; beyond +-60 deg the tangent is held as in the model's chord force.
    """
    a = polar.alpha
    pot = polar.cn_alpha * (a - polar.alpha0) * np.tan(np.clip(a, -1.047, 1.047))
    guard = CC_RATIO_GUARD_DEG * DEG
    ok = (np.abs(a - polar.alpha0) >= guard) & (np.abs(a) >= guard) & (np.abs(pot) > 1e-9)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(ok, polar.cc / np.where(ok, pot, 1.0), 1.0)
    return np.clip(r, -3.0, 1.5)


def static_center_of_pressure(polar) -> np.ndarray:
    """Static centre of pressure behind the quarter chord, ``(C_M - C_M0)/C_N`` (0 where ``|C_N| < 0.01``), on the
    polar's grid (OpenFAST's ``f_m``, Damiani & Hayman 2019 Eqn 1.45)."""
    cn = polar.cn
    small = np.abs(cn) < 0.01
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(small, 0.0, (polar.cm - polar.cm0) / np.where(small, 1.0, cn))


class BeddoesLeishman(Model):
    """Leishman–Beddoes (1989) discrete-time dynamic stall model (registry name ``beddoes-leishman``).

    At constant angle of attack the model settles onto the static normal force (exactly wherever the static
    ``f`` lies strictly between 0 and 1, within the linear fit's residual in the attached range) and onto the
    centre-of-pressure fit of the static moment.  C_L and C_D are not the static ones: the chord force is the
    model's own (Kirchhoff ``eta C_Nalpha (alpha_E - alpha0) tan(alpha_E) sqrt(f'')`` with the ``D_f`` drop),
    as in the original model, so drag differs by up to about 0.08 in deep stall (Doosttalab et al. discuss this);
    ``chord_force_model = "table"`` returns the static drag.
    """

    schedule_fields = (
        "cn_alpha",
        "alpha0_deg",
        "cd0",
        "cm0",
        "alpha1_deg",
        "s1_deg",
        "s2_deg",
        "alpha2_deg",
        "s3_deg",
        "s4_deg",
        "k0",
        "k1",
        "k2",
        "cn1",
        "cn2",
    )
    #: steady-state tolerance used by the contract tests (C_L, C_D not reproduced by design, see above)
    steady_tolerance = {"cn": 0.01, "cm": 0.015}
    #: the Kirchhoff/indicial formulation is linear in alpha_E - alpha0 and not periodic: meant for abs(alpha) <= 45 deg
    #: (OpenFAST turns its BL models off beyond 45 deg, its UACutout); beyond, outputs are finite but not physical
    alpha_limit_deg = 45.0

    name = "beddoes-leishman"
    title = "Leishman-Beddoes (1989), discrete-time indicial model"
    family = "Beddoes-Leishman"
    references = (
        "J. G. Leishman and T. S. Beddoes, A semi-empirical model for dynamic stall, J. American Helicopter "
        "Society 34(3):3-17, 1989",
        "J. G. Leishman and G. L. Crouse, State-space model for unsteady airfoil behavior and dynamic stall, "
        "AIAA 89-1319, 1989",
        "J. G. Leishman, Validation of approximate indicial aerodynamic functions for two-dimensional subsonic "
        "flow, J. Aircraft 25(10), 1988",
    )
    kind = "discrete"
    Parameters = BeddoesLeishmanParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    step = staticmethod(lb_step)

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None) -> BeddoesLeishmanParameters:
        """Airfoil quantities derived from ``polar`` (rules in :mod:`dynstall.polar`); LB89 time constants.

        ``f_mode`` is ``"table"`` (the static f curve itself); the exponential-fit constants are fitted too
        so that ``f_mode = "exponential"`` works without further input.  Without a polar (``None``) the
        parameters are the NACA 0012 defaults of the dataclass, to be completed by the caller.
        """
        if polar is None:
            return cls.Parameters()
        values = {
            "cn_alpha": polar.cn_alpha,
            "alpha0_deg": polar.alpha0 / DEG,
            "cd0": polar.cd0,
            "cm0": polar.cm0,
            "cn1": polar.cn1,
            "cn2": polar.cn2,
            "f_mode": "table",
        }
        try:
            pos = polar.fit_f_exponential(+1)
            neg = polar.fit_f_exponential(-1)
            values.update(
                alpha1_deg=pos.alpha1 / DEG,
                s1_deg=pos.s1 / DEG,
                s2_deg=pos.s2 / DEG,
                alpha2_deg=neg.alpha1 / DEG,
                s3_deg=neg.s1 / DEG,
                s4_deg=neg.s2 / DEG,
            )
        except PolarError as exc:
            warnings.warn(
                f"exponential f fit not available ({exc}); keeping the NACA 0012 constants for f_mode='exponential'",
                DynstallWarning,
                stacklevel=2,
            )
            values.update(alpha1_deg=polar.alpha1 / DEG, alpha2_deg=polar.alpha2 / DEG)
        cp = polar.fit_center_of_pressure()
        values.update(k0=cp.k0, k1=cp.k1, k2=cp.k2, m=cp.m)
        return cls.Parameters().replace(**values)

    #: options that read tables of the static polar (beyond the f curve)
    TABLE_OPTIONS = {
        "cm_mode": ("table", "alpha-lag", "xcp-lag"),
        "chord_force_model": ("table",),
        "normal_force": ("blend",),
    }

    def pack(self) -> LBKernel:
        p = self.parameters
        sched = self.schedule()

        fam = self.family
        xf = np.linspace(0.0, 1.0, 41)
        if fam is not None:
            f_alpha = np.ascontiguousarray(fam.alpha_grid, dtype=float)
            f_value = np.ascontiguousarray(fam.table(lambda polar: polar.f_st), dtype=float)
            if p.cm_mode == "table":
                rows = []
                for polar in fam.polars:
                    tf_, tv_ = polar.center_of_pressure_table()
                    rows.append(np.interp(xf, tf_, tv_))
                xv = np.array(rows)
            else:
                xv = np.zeros((len(fam), xf.size))
            tables = {
                name: np.ascontiguousarray(fam.table(func), dtype=float)
                for name, func in (
                    ("cnfs_value", static_cn_fs),
                    ("fc_value", static_chord_force_ratio),
                    ("cm_value", lambda polar: polar.cm),
                    ("xcpa_value", static_center_of_pressure),
                    ("cn_value", lambda polar: polar.cn),
                    ("cc_value", lambda polar: polar.cc),
                )
            }
        else:
            for name, values in (("f_mode", ("table",)), *self.TABLE_OPTIONS.items()):
                if getattr(p, name) in values:
                    raise PolarError(f"{name}={getattr(p, name)!r} needs a polar (it reads the static tables)")
            f_alpha = np.array([0.0, 1.0])
            f_value = np.ones((1, 2))
            xv = np.zeros((1, xf.size))
            names = ("cnfs_value", "fc_value", "cm_value", "xcpa_value", "cn_value", "cc_value")
            tables = {name: np.zeros((1, 2)) for name in names}
        values = kernel_values(p, sched)  # every parameter declared with param(kernel=...)
        if fam is None:  # without a polar there is no static table to blend into: the model's loads at every angle
            values.update(static_from=1e9, static_beyond=2e9)
        return LBKernel(
            mach_grid=self.mach_grid,
            chord=1.0,
            **values,
            f_alpha=f_alpha,
            f_value=f_value,
            xcp_f=xf,
            xcp_value=np.ascontiguousarray(xv, dtype=float),
            **tables,
        )

    def max_step(self) -> float:
        p = self.parameters
        lows = [v for v in (p.tp_low_mach, p.tf_low_mach) if v > 0.0]
        return min(p.tp, p.tf, p.tv, *lows)

    def step_limit_reason(self) -> str:
        return (
            "the smallest of T_p, T_f and T_v: beyond it the deficiency recursions (Leishman & Beddoes 1989) lose "
            "their second-order accuracy"
        )
