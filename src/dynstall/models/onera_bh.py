"""Hopf-bifurcation ONERA model after Truong (1993) ("ONERA BH") — a labelled reconstruction.

Public detail: the description in Nguyen & Johnson's CAMRAD II evaluation (AHS Forum 54, 1998) — three nonlinear
second-order systems for the leading-edge-vortex load increments, driven by the time derivatives of the angle
of attack, with 18 parameters whose values differ between separating flow (a Van der Pol–Duffing equation, "a
chaotic response") and reattaching flow (a damped oscillator); the switch (the "Hopf condition") when the
trailing-edge separation crosses a critical value; the delayed angle "adapted from the Leishman–Beddoes model" —
and the abstract of Truong (2017).  This module implements the reconstruction of ``docs/theory/onera_bh.md``:

* attached part: the classical ONERA attached lift, drag and moment (:mod:`dynstall.models.onera`, Eqs. 1.1,
  1.4-1.6) with their Mach laws;
* delayed separation, adapted from LB: the angle lagged by the pressure time constant ``T_p``
  (``T_p alpha_f' + alpha_f = alpha``; LB lags ``C_N`` and divides by ``C_Nalpha``, identical in the linear
  range), ``f' = f_st(alpha_f)`` (Kirchhoff separation point of the static ``C_N``) and the boundary-layer lag
  ``T_f f''' + f'' = f'``;
* static part (3.1): ``C_X,sep = C_X,attached - DeltaC_X(alpha_f)`` (static deficit at the delayed angle);
* vortex increments ``z_X`` (3.2), reduced time, integrated in the Gamma form (states ``W z_X``):
  separating (Hopf on): ``z'' - mu w (1 - (z/Z)^2) z' + w^2 (z + beta z^3/Z^2) = E alpha' (1 - f'')``;
  reattaching: ``z'' + 2 zeta w z' + w^2 z = E alpha' (1 - f'')``.
  The factor ``(1 - f'')`` (our choice) keeps the vortex increments out of attached flow; the optional
  ``F alpha''`` term of the reconstruction is not included (the inputs carry no ``alpha_ddot``);
* loads ``C_X = C_X,sep + z_X``.

Boundedness (the CAMRAD II implementation diverged in the UH-60A rotor runs, Nguyen & Johnson 1998; Truong 2017
stresses a convergence-safe scheme).  Ours cannot diverge, for three reasons that the tests check on every shipped case
and on random motions:

1. the regime switch is hysteretic — on when ``f'' < f_on`` and ``f''`` decreasing, off only when ``f'' > f_off``
   or ``f''`` rises faster than ``df_off`` (``f' - f'' > df_off``) — so it cannot chatter;
2. ``|z_X|`` is limited to ``z_clip Z_X`` after every step (the outward rate is removed at the limit), so the
   cubic stiffness and the Van der Pol damping stay bounded and the fixed-step RK4 stays stable;
3. the forcing is bounded by the angle-of-attack rate, and every coefficient is scaled by ``1/T = W/b`` with the
   speed floored, so nothing grows as the speed goes to zero.

Starting from rest at a constant angle the flow stays on the static tables exactly (the steady state).  After a
motion into stall, however, the separating (Van der Pol-Duffing) regime has no switch back at a constant angle, so
the vortex loads keep oscillating about the static values — the self-sustained shedding the model is meant to
represent (e.g. C_L between 0.36 and 1.37 at 18 deg after a ramp, static 0.86); the regime turns back when the
separation point recovers on the downstroke.  The defaults of the 18 oscillator parameters, ``T_p`` and ``T_f``
are a least-squares fit to NACA 0012 data (McAlister et al. 1982 frames 10022, 9302 and 14208;
``tools/fit_rotorcraft.py``, parameter set ``onera_bh_naca0012_fit``).  They are **not** Truong's values.

References
----------
K. V. Truong, "A 2-D dynamic stall model based on a Hopf bifurcation", 19th European Rotorcraft Forum, paper C23,
1993.
K. V. Truong, "Modeling aerodynamics, including dynamic stall, for comprehensive analysis of helicopter rotors",
Aerospace 4(2):21, 2017.
K. Nguyen and W. Johnson, AHS Forum 54, 1998.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .base import param
from .onera import VARIANT_BH, Onera, OneraAttachedParameters

#: Fitted defaults (tools/fit_rotorcraft.py; data/parameters/onera_bh_naca0012_fit.toml holds the provenance).
FIT = dict(
    tp=3.399419005030129,
    tf=0.1618751266381223,
    omega_l=0.43289541830602907,
    mu_l=0.08282516639223694,
    z_l=0.2576740269275706,
    beta_l=0.3555405049381692,
    zeta_l=1.4440428590520455,
    e_l=15.036463943509062,
    omega_d=0.4366453582911722,
    mu_d=1.9601404543828214,
    z_d=0.06539407470133742,
    beta_d=2.223718683254638e-05,
    zeta_d=0.11034927957698597,
    e_d=9.172240093658313,
    omega_m=0.7856410322567506,
    mu_m=0.028495854807915572,
    z_m=0.04671254592536625,
    beta_m=8.889929068555012e-06,
    zeta_m=0.3254698812469486,
    e_m=-4.419824607764045,
)  # fmt: skip


def _osc(load: str, what: str):
    spec = {
        "omega": ("-", "reduced natural frequency w (per semichord)", 0.01, 10.0),
        "mu": ("-", "Van der Pol gain mu (> 0) of the separating regime", 0.0, 10.0),
        "z": ("-", "limit-cycle amplitude scale Z", 1e-3, 5.0),
        "beta": ("-", "Duffing coefficient beta of the separating regime", 0.0, 10.0),
        "zeta": ("-", "damping ratio zeta of the reattaching regime", 0.0, 10.0),
        "e": ("-", "forcing gain E on alpha' (1 - f'')", -50.0, 50.0),
    }[what]
    unit, doc, lo, hi = spec
    return param(
        FIT[f"{what}_{load}"], unit, f"{ {'l': 'lift', 'd': 'drag', 'm': 'moment'}[load] } {doc}", lo=lo, hi=hi
    )


@dataclass(frozen=True, kw_only=True)
class OneraBHParameters(OneraAttachedParameters):
    """Parameters of the Hopf-bifurcation reconstruction (defaults: least-squares fit to NACA 0012).

    The unfitted starting values are ``T_p 1.7, T_f 3``; ``w 0.6, mu 0.2, beta 0, zeta 0.5`` for every load;
    ``Z_L 0.3, Z_D 0.15, Z_M 0.08``; ``E_L 2, E_D 1, E_M -0.5``; ``f_on 0.7``.
    """

    tp: float = param(FIT["tp"], "semichords", "pressure lag T_p of the delayed angle alpha_f", lo=0.01, hi=50.0,
                      kernel="scalar", kernel_name="td")  # fmt: skip
    tf: float = param(FIT["tf"], "semichords", "boundary-layer lag T_f of f''", lo=0.01, hi=50.0, kernel="scalar")
    f_on: float = param(0.7, "-", "Hopf switch: separating when f'' < f_on and f'' decreasing", lo=0.0, hi=1.0,
                        kernel="scalar")  # fmt: skip
    f_off: float = param(0.8, "-", "back to reattaching when f'' > f_off", lo=0.0, hi=1.0, kernel="scalar")
    df_off: float = param(0.02, "-", "... or when f' - f'' > df_off (f'' rising)", lo=0.0, hi=1.0, kernel="scalar")
    z_clip: float = param(3.0, "-", "limit on |z_X| in units of Z_X (bounds the cubic terms)", lo=1.0, hi=20.0,
                          kernel="scalar")  # fmt: skip
    omega_l: float = _osc("l", "omega")
    mu_l: float = _osc("l", "mu")
    z_l: float = _osc("l", "z")
    beta_l: float = _osc("l", "beta")
    zeta_l: float = _osc("l", "zeta")
    e_l: float = _osc("l", "e")
    omega_d: float = _osc("d", "omega")
    mu_d: float = _osc("d", "mu")
    z_d: float = _osc("d", "z")
    beta_d: float = _osc("d", "beta")
    zeta_d: float = _osc("d", "zeta")
    e_d: float = _osc("d", "e")
    omega_m: float = _osc("m", "omega")
    mu_m: float = _osc("m", "mu")
    z_m: float = _osc("m", "z")
    beta_m: float = _osc("m", "beta")
    zeta_m: float = _osc("m", "zeta")
    e_m: float = _osc("m", "e")

    def check(self) -> None:
        super().check()
        if not self.f_on < self.f_off:
            raise ParameterError(
                f"the Hopf switch needs f_on < f_off (hysteresis), got {self.f_on:g} and {self.f_off:g}"
            )


class OneraBH(Onera):
    """Hopf-bifurcation ONERA model after Truong (1993), labelled reconstruction (registry name ``onera-bh``).

    States: as :class:`~dynstall.models.onera.Onera`, with the stall states holding the vortex increments
    ``W z_X`` and their rates, plus ``alpha_f``, ``f''`` and the regime flag (1 separating).  Steady state: the
    static C_L, C_D and C_M exactly.
    """

    name = "onera-bh"
    title = "Hopf-bifurcation ONERA after Truong (1993): Van der Pol-Duffing vortex loads (reconstruction, fitted)"
    family = "ONERA"
    provenance = "reconstruction"
    fitted_on = ("NACA 0012",)  # defaults fitted on McAlister et al. (1982) frames
    references = (
        "reconstruction after K. V. Truong, A 2-D dynamic stall model based on a Hopf bifurcation, 19th European "
        "Rotorcraft Forum, 1993, from the description in K. Nguyen and W. Johnson, AHS Forum 54, 1998 "
        "(``docs/theory/onera_bh.md``); defaults fitted to NACA 0012 (McAlister et al. 1982)",
        "K. V. Truong, Modeling aerodynamics, including dynamic stall, for comprehensive analysis of helicopter "
        "rotors, Aerospace 4(2):21, 2017",
    )
    Parameters = OneraBHParameters
    variant = VARIANT_BH

    def _variant_fields(self) -> dict:
        """The oscillator rows L, D, M (the lags and switch thresholds are declared, ``param(kernel=...)``)."""
        p = self.parameters

        def row(what):
            return np.array([getattr(p, f"{what}_{x}") for x in "ldm"], dtype=float)

        return dict(omega=row("omega"), mu=row("mu"), zamp=row("z"), beta=row("beta"), zeta=row("zeta"), efor=row("e"))
