"""EDlin-type ONERA model after Petot (1989) — a labelled reconstruction.

Public detail on ONERA EDlin ("Equations Différentielles linéaires", Petot 1989) is limited to its description
in Nguyen & Johnson's CAMRAD II evaluation (AHS Forum 54, 1998): "three second-order linear dynamic systems for the
leading vortex load increments, driven by the differences between the linear and nonlinear lift, drag, and pitching
moment", a "delayed angle of attack computed based on a first-order linear dynamic model", 22 parameters, static
airfoil tables retained.  This module implements the reconstruction of ``docs/theory/onera_edlin.md`` from that
description and the classical ONERA equations (:mod:`dynstall.models.onera`):

* attached part: the classical ONERA attached lift, drag and moment with their Mach laws (Eqs. 1.1, 1.4-1.6);
* stall delay (2.1): ``T_d alpha_d' + alpha_d = alpha`` (reduced time, ``T_d`` in semichords);
* stall part (2.2): ``C_2X'' + a_X C_2X' + r_X C_2X = -(r_X DeltaC_X(alpha_d) + e_X alpha_d')`` for
  ``X in {L, D, M}`` with **constant** ``a_X, r_X, e_X`` (linear equations), integrated in the Gamma form of the
  classical model (states ``W C_2X``) so that the speed may vary;
* loads ``C_X = C_X,attached + C_2X``.  Note that with the forcing ``e_X alpha_d'`` written in (2.2) the "stall"
  equations also respond in attached flow (``e_X`` is constant), whereas Nguyen & Johnson have them "driven by the
  differences between the linear and nonlinear" loads; ``forcing = "dDeltaC"`` (``e_X DeltaC_X(alpha_d)'``,
  the Peters form) keeps them out of attached flow.  The default follows (2.2) as written;
* at constant angle ``alpha_d = alpha`` and ``C_2X = -DeltaC_X(alpha)``, so the
  static tables are retained exactly.

It has 19 parameters (5 attached lift + 3 attached moment + sigma_D + T_d + 9 stall constants); the original
has 22, the other 3 are unknown.  The defaults of ``td`` and the nine stall constants are a least-squares fit
to NACA 0012 data (McAlister et al. 1982 frames 10022, 9302 and 14208; see ``tools/fit_rotorcraft.py`` and the
parameter set ``onera_edlin_naca0012_fit``, which records the fit's provenance).  They are **not** Petot's values.

References
----------
D. Petot, "Differential equation modeling of dynamic stall", La Recherche Aérospatiale 1989-5 (ONERA TP 1989-90).
K. Nguyen and W. Johnson, "Evaluation of dynamic stall models with UH-60A airloads flight test data", AHS Forum 54,
1998.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .base import param
from .onera import FORCING, VARIANT_EDLIN, Onera, OneraAttachedParameters

#: Fitted defaults (tools/fit_rotorcraft.py; data/parameters/onera_edlin_naca0012_fit.toml holds the provenance).
FIT = dict(
    td=2.1824164144564615,
    a_l=0.6149006138804692,
    r_l=0.12715165709016293,
    e_l=-0.7512365782463737,
    a_d=0.1725845320915156,
    r_d=0.632562317438941,
    e_d=-6.195389684705997,
    a_m=0.18151229831378352,
    r_m=0.5078707922671633,
    e_m=1.295135738611319,
)


@dataclass(frozen=True, kw_only=True)
class OneraEdlinParameters(OneraAttachedParameters):
    """Parameters of the EDlin-type reconstruction (defaults: least-squares fit to NACA 0012, see module docs).

    The unfitted starting values (the classical laws evaluated at DeltaC_ref = 0.5, T_d = 3) are
    ``td 3.0; lift a 0.35, r 0.0506, e -0.375; drag 0.25, 0.0729, -0.2875; moment 0.2625, 0.0729, 0.356``.
    """

    forcing: str = param(
        "alpha_rate",
        doc="stall forcing: 'alpha_rate' (e_X alpha_d', Eq. 2.2 as written; it also acts in attached flow) or "
        "'dDeltaC' (e_X DeltaC_X(alpha_d)', driven by the deficits only)",
        choices=("alpha_rate", "dDeltaC"),
        kernel="enum",
        kernel_values=FORCING,
    )
    td: float = param(FIT["td"], "semichords", "stall-delay time constant T_d of alpha_d (Eq. 2.1)", lo=0.01, hi=50.0,
                      kernel="scalar")  # fmt: skip
    a_l: float = param(FIT["a_l"], "-", "lift stall damping a_L (constant)", lo=0.0, hi=20.0)
    r_l: float = param(FIT["r_l"], "-", "lift stall stiffness r_L (constant)", lo=1e-4, hi=20.0)
    e_l: float = param(FIT["e_l"], "-", "lift stall forcing e_L on alpha_d'", lo=-50.0, hi=50.0)
    a_d: float = param(FIT["a_d"], "-", "drag stall damping a_D", lo=0.0, hi=20.0)
    r_d: float = param(FIT["r_d"], "-", "drag stall stiffness r_D", lo=1e-4, hi=20.0)
    e_d: float = param(FIT["e_d"], "-", "drag stall forcing e_D", lo=-50.0, hi=50.0)
    a_m: float = param(FIT["a_m"], "-", "moment stall damping a_M", lo=0.0, hi=20.0)
    r_m: float = param(FIT["r_m"], "-", "moment stall stiffness r_M", lo=1e-4, hi=20.0)
    e_m: float = param(FIT["e_m"], "-", "moment stall forcing e_M", lo=-50.0, hi=50.0)


class OneraEdlin(Onera):
    """EDlin-type ONERA model after Petot (1989), labelled reconstruction (registry name ``onera-edlin``).

    States: as :class:`~dynstall.models.onera.Onera` plus the delayed angle ``alpha_d`` (Eq. 2.1).  Steady state:
    the static C_L, C_D and C_M exactly.
    """

    name = "onera-edlin"
    title = "EDlin-type ONERA after Petot (1989): linear stall ODEs, delayed angle (reconstruction, fitted defaults)"
    family = "ONERA"
    provenance = "reconstruction"
    fitted_on = ("NACA 0012",)  # defaults fitted on McAlister et al. (1982) frames
    references = (
        "reconstruction after D. Petot, Differential equation modeling of dynamic stall, La Recherche Aerospatiale "
        "1989-5 (ONERA TP 1989-90), from the description in K. Nguyen and W. Johnson, AHS Forum 54, 1998 "
        "(``docs/theory/onera_edlin.md``); defaults fitted to NACA 0012 (McAlister et al. 1982)",
    )
    Parameters = OneraEdlinParameters
    variant = VARIANT_EDLIN

    def _variant_fields(self) -> dict:
        """The stall-law rows L, D, M: the constants a, r, e in the ``*0`` slots, the ``*2`` slots zero (``td`` and
        ``forcing`` are declared, ``param(kernel=...)``)."""
        p = self.parameters
        z = np.zeros(3)
        return dict(
            sa0=np.array([p.a_l, p.a_d, p.a_m]),
            sa2=z,
            sr0=np.array([p.r_l, p.r_d, p.r_m]),
            sr2=z,
            se2=np.array([p.e_l, p.e_d, p.e_m]),
        )
