"""Bielawa's (1975) synthesized unsteady airfoil data method (United Technologies Research Center).

The dynamic loads are the static tables read at angles shifted by synthesized increments, plus synthesized
normal-force and moment increments.  The increments are empirical polynomials in the non-dimensional pitch rate
``A = c alpha_dot/(2V)`` and acceleration ``B = c^2 alpha_ddot/(4V^2)`` and in the angle relative to the static
stall angle ``sigma = |alpha|/alpha_s``, with ``alpha_s = alpha_s0 (1 - M)``.  Every coefficient, the clipping
logic and the load assembly are specified in ``docs/theory/bielawa.md`` (read from the MBDyn implementation
``aerodc81.c`` case 2, which is GPL: this module is written from those equations, not from that code).
Equations:

* data range: ``eta = sqrt((A/0.048)^2 + (B/0.016)^2)``; ``A, B <- s A, s B`` with ``s = sign(alpha)``;
  if ``eta > 1``: ``A, B <- A/eta, B/eta``;
* ``sigma_N = sigma_M = min(|alpha|/alpha_s, sigma_max)``, ``sigma_max = min(1.839 - 70.33 |B|, 1.86)``;
* ``Delta alpha_N = alpha_s [A (P1 + P5 sN) + B (P2 + P6 sN) + e^{-1072.52 A^2} (A (P3 + P7 sN) + A^2 (P9 + P10 sN))
  + e^{-40316.42 B^2} B (P4 + P8 sN)]``;
* ``Delta C_N = A [Q1 + Q3 A^2 + sN (Q7 + Q9 A^2 + Q13 sN) + B^2 (Q5 + Q11 sN)]
  + B [Q2 + Q4 A^2 + sN (Q8 + Q10 A^2 + Q14 sN) + B^2 (Q6 + Q12 sN)]``;
* ``Delta alpha_M = alpha_s [A (R1 + R3 A^2 + R5 B^2 + R10 sM + R7 A) + B (R2 + R4 B^2 + R6 A^2 + R11 sM + R8 B
  + R9 A)]``;
* ``Delta C_M = A [S2 + S8 A + sM (S4 + S10 A) + sM^2 (S6 + S12 A)] + B [S1 + S7 B + sM (S3 + S9 B)
  + sM^2 (S5 + S11 B)]``; all four multiplied by ``s``;
* loads: ``alpha_N = alpha - Delta alpha_N``, ``alpha_M = alpha - Delta alpha_M``;
  ``C_L,s, C_D,s = tables(alpha_N, M)``, ``C_M,s = table(alpha_M, M)``; ``C1 = 0.9457/sqrt(1 - M^2)``;
  ``Delta C_n = C_Lalpha Delta alpha_N + C1 Delta C_N``; ``C_L = C_L,s + Delta C_n cos(alpha)``,
  ``C_D = C_D,s + Delta C_n sin(alpha)``, ``C_M = C_M,s + C_Malpha Delta alpha_M + C1 Delta C_M``.

The term ``C_Lalpha Delta alpha_N`` cancels the angle shift in the linear range, so the shift acts as a stall
delay only where the table is nonlinear.  Variants: ``sigma_max`` with the signed ``B`` of the
Fortran twin (``abs_b = False``); no symmetrization by ``sign(alpha)`` (``symmetric = False``); the stall angle
from the polar at each Mach number instead of Bielawa's ``13 deg (1 - M)`` (``stall_angle = "polar"``).

Rates: ``alpha_dot`` is a model input; ``alpha_ddot`` is the backward difference of ``alpha_dot`` over the step
(MBDyn fits a quadratic through the last three samples, an equivalent first-order estimate).  At constant angle
``A = B = 0`` and the static tables are returned exactly.

Note on the name: Nguyen & Johnson (1998) evaluate CAMRAD II's "Boeing" model, whose delayed angle is
proportional to the square root of the pitch rate (the Boeing–Vertol/Gormont model).  Bielawa's method is the
other classic synthesized-data approach of the same era (UTRC); it is used here as this library's stand-in for
that family in the two-dimensional evaluation (docs/rotorcraft_evaluation.md), which says so.

References
----------
R. L. Bielawa, "Synthesized unsteady airfoil data with applications to stall flutter calculations", 31st Annual
Forum of the American Helicopter Society, Washington DC, May 1975.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..numerics import jit, jit_inline, lerp, mach_weight
from ._rotorcraft import STATIC_TABLE_FIELDS, cm_slope, project, static_table_values, table_at
from .base import (
    SPEED_FLOOR,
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

#: Bielawa (1975) coefficients, ``docs/theory/bielawa.md`` (P = "PN", Q = "QN", R = "PM", S = "QM").
P = np.array([-3.464003e-1, -1.549076e0, 4.306330e1, -5.397529e1, 5.781402e0,
              -3.233003e1, -2.162257e1, 1.866347e1, 4.198390e1, 3.295461e2])  # fmt: skip
Q = np.array([1.533717e0, 6.977203e0, 1.749010e3, 1.694829e3, -1.771899e3,
              -3.291665e4, 2.969051e0, -3.632448e1, -2.268578e3, 6.601995e3,
              -9.654208e3, 8.533930e4, -1.492624e0, 1.163661e1])  # fmt: skip
R = np.array([1.970065e1, -6.751639e1, 7.265269e2, 4.865945e4, 2.086279e4,
              6.024672e3, 1.446334e2, 8.586896e2, -7.550329e2, -1.021613e1, 2.247664e1])  # fmt: skip
S = np.array([-2.322808e0, -1.322257e0, -2.633891e0, -2.180321e-1, 4.580014e0,
              3.125497e-1, -2.828806e1, -4.396734e0, 2.565870e2, -1.204976e1,
              -1.157802e2, 8.612138e0])  # fmt: skip
#: Bielawa's static stall angle at M = 0 for a symmetric airfoil (rad), "0.22689 (1 - M)".
ALPHA_S0 = 0.22689
#: Mach number cap of the compressibility factors (MBDyn caps at 0.99).
MACH_CAP = 0.99


@jit
def bielawa_increments(alpha, a_rate, b_acc, alpha_s, abs_b, symmetric):
    """Synthesized increments (Delta alpha_N [rad], Delta C_N, Delta alpha_M [rad], Delta C_M).

    ``a_rate = c alpha_dot/(2V)``, ``b_acc = c^2 alpha_ddot/(4V^2)``, ``alpha_s`` the stall angle [rad] at the
    current Mach number; ``abs_b`` uses ``|B|`` in ``sigma_max`` (C code) instead of the signed ``B`` (Fortran);
    ``symmetric`` applies the ``sign(alpha)`` symmetrization.
    """
    sg = 1.0
    if symmetric == 1 and alpha < 0.0:
        sg = -1.0
    a = sg * a_rate
    b = sg * b_acc
    eta = math.sqrt((a / 0.048) ** 2 + (b / 0.016) ** 2)  # data-range ellipse
    if eta > 1.0:
        a = a / eta
        b = b / eta
    a2 = a * a
    b2 = b * b
    sig = abs(alpha) / alpha_s
    bb = abs(b) if abs_b == 1 else b
    sig = min(sig, min(1.839 - 70.33 * bb, 1.86))
    dan = alpha_s * (
        a * (P[0] + P[4] * sig)
        + b * (P[1] + P[5] * sig)
        + math.exp(-1072.52 * a2) * (a * (P[2] + P[6] * sig) + a2 * (P[8] + P[9] * sig))
        + math.exp(-40316.42 * b2) * b * (P[3] + P[7] * sig)
    )
    dcn = a * (Q[0] + Q[2] * a2 + sig * (Q[6] + Q[8] * a2 + Q[12] * sig) + b2 * (Q[4] + Q[10] * sig)) + b * (
        Q[1] + Q[3] * a2 + sig * (Q[7] + Q[9] * a2 + Q[13] * sig) + b2 * (Q[5] + Q[11] * sig)
    )
    dam = alpha_s * (
        a * (R[0] + R[2] * a2 + R[4] * b2 + R[9] * sig + R[6] * a)
        + b * (R[1] + R[3] * b2 + R[5] * a2 + R[10] * sig + R[7] * b + R[8] * a)
    )
    s2 = sig * sig
    dcm = a * (S[1] + S[7] * a + sig * (S[3] + S[9] * a) + s2 * (S[5] + S[11] * a)) + b * (
        S[0] + S[6] * b + sig * (S[2] + S[8] * b) + s2 * (S[4] + S[10] * b)
    )
    return sg * dan, sg * dcn, sg * dam, sg * dcm


@jit
def stall_angle(kp, mach, im, wm):
    """Stall angle alpha_s [rad]: Bielawa's ``alpha_s0 (1 - M)`` or the polar's static stall angle at ``M``."""
    if kp.stall_law == 0:
        return kp.alpha_s0 * (1.0 - min(mach, MACH_CAP))
    return lerp(kp.alpha_ss, im, wm)


@dataclass(frozen=True, kw_only=True)
class SynthesizedParameters(Parameters):
    """The parameters of Bielawa's synthesized increments that the Bielawa and Gangwani-type models share: the
    slopes and stall angle of the tables (per Mach) and the choices of ``docs/theory/bielawa.md``."""

    cl_alpha: float = param(2.0 * math.pi, "1/rad", "linear-range lift slope C_Lalpha of the tables", lo=0.0,
                            kernel="per_mach")  # fmt: skip
    cm_alpha: float = param(0.0, "1/rad", "linear-range moment slope C_Malpha of the tables", lo=-5.0, hi=5.0,
                            kernel="per_mach")  # fmt: skip
    alpha_ss_deg: float = param(13.0, "deg", "static stall angle (of the static C_L max; sigma's with "
                                "stall_angle='polar')", lo=1.0, hi=40.0, kernel="per_mach",
                                kernel_name="alpha_ss")  # fmt: skip
    alpha_s0_deg: float = param(
        ALPHA_S0 / DEG, "deg", "Bielawa's M = 0 stall angle (stall angle alpha_s0 (1 - M))", lo=1.0, hi=40.0,
        kernel="scalar", kernel_name="alpha_s0",
    )  # fmt: skip
    stall_angle: str = param(
        "bielawa",
        doc="stall angle in sigma = |alpha|/alpha_s: 'bielawa' (alpha_s0 (1 - M), symmetric NACA 0012-like "
        "airfoil) or 'polar' (the static stall angle of the polar at each Mach)",
        choices=("bielawa", "polar"),
        kernel="enum",
        kernel_name="stall_law",
        kernel_values={"bielawa": 0, "polar": 1},
    )
    abs_b: bool = param(
        True, doc="sigma_max with |B| (C code) rather than the signed B (Fortran)", choices=(True, False),
        kernel="enum",
    )  # fmt: skip
    symmetric: bool = param(
        True, doc="symmetrize the increments by sign(alpha) (MBDyn's choice)", choices=(True, False), kernel="enum"
    )


@dataclass(frozen=True, kw_only=True)
class BielawaParameters(SynthesizedParameters):
    """Parameters of Bielawa's method (the synthesized coefficients themselves are fixed)."""


#: The packed parameters: the static tables (:data:`~dynstall.models._rotorcraft.STATIC_TABLE_FIELDS`) and the
#: fields declared with the parameters (``param(kernel=...)``).
BielawaKernel = kernel_tuple("BielawaKernel", BielawaParameters, __name__, before=STATIC_TABLE_FIELDS)


# state: previous alpha_dot, alpha_ddot estimate
S_ADOT, S_ADDOT = range(2)
N_STATES = 2
(Y_A, Y_B, Y_DAN, Y_DCN, Y_DAM, Y_DCM) = range(6, 12)
DIAGNOSTICS = ("a_rate", "b_acc", "dalpha_n", "dcn", "dalpha_m", "dcm")


@jit
def bielawa_loads(kp, alpha, a_rate, b_acc, mach, y):
    """Load assembly at angle ``alpha``; writes the output row ``y``."""
    m = min(mach, MACH_CAP)
    im, wm = mach_weight(kp.mach_grid, m)
    a_s = stall_angle(kp, m, im, wm)
    dan, dcn, dam, dcm = bielawa_increments(alpha, a_rate, b_acc, a_s, kp.abs_b, kp.symmetric)
    g = kp.alpha_grid
    a_n = alpha - dan
    a_m = alpha - dam
    c1 = 0.9457 / math.sqrt(1.0 - m * m)
    dcn_tot = lerp(kp.cl_alpha, im, wm) * dan + c1 * dcn
    cl = table_at(a_n, g, kp.cl_tab, im, wm) + dcn_tot * math.cos(alpha)
    cd = table_at(a_n, g, kp.cd_tab, im, wm) + dcn_tot * math.sin(alpha)
    cm = table_at(a_m, g, kp.cm_tab, im, wm) + lerp(kp.cm_alpha, im, wm) * dam + c1 * dcm
    project(cl, cd, lerp(kp.cd0, im, wm), alpha, y, Y_CN, Y_CC, Y_CL, Y_CD)
    y[Y_CM] = cm
    y[Y_F] = table_at(a_n, g, kp.f_tab, im, wm)
    y[Y_A] = a_rate
    y[Y_B] = b_acc
    y[Y_DAN] = dan
    y[Y_DCN] = dcn
    y[Y_DAM] = dam
    y[Y_DCM] = dcm


@jit_inline
def rate_terms(x, s_adot, s_addot, adot, dt, chord, v):
    """Bielawa's (1975) non-dimensional rates ``(A, B) = (c alpha_dot/(2V), c^2 alpha_ddot/(4V^2))``, ``alpha_ddot``
    the backward difference of ``alpha_dot`` over the step (0 at the first row, ``dt <= 0``), as the module
    docstring's "Rates" states them; the previous ``alpha_dot`` and the estimate are kept at ``x[s_adot]``,
    ``x[s_addot]``."""
    if dt > 0.0:
        x[s_addot] = (adot - x[s_adot]) / dt
    else:
        x[s_addot] = 0.0
    x[s_adot] = adot
    return chord * adot / (2.0 * v), chord * chord * x[s_addot] / (4.0 * v * v)


@jit
def bielawa_step(kp, x, u, y):
    """One step: ``alpha_ddot`` by backward difference of ``alpha_dot``, then the loads (no other state).

    The steady state is the generated default (one step with ``dt = 0``: no acceleration history)."""
    v = max(u[U_SPEED], SPEED_FLOOR)
    a_rate, b_acc = rate_terms(x, S_ADOT, S_ADDOT, u[U_ALPHA_DOT], u[U_DT], kp.chord, v)
    bielawa_loads(kp, u[U_ALPHA], a_rate, b_acc, u[U_MACH], y)


def polar_quantities(polar) -> dict:
    """Lift and moment slopes and the static stall angle (angle of the maximum C_L within +-30 deg)."""
    return dict(cl_alpha=polar.cl_alpha, cm_alpha=cm_slope(polar), alpha_ss_deg=polar.alpha_cl_max / DEG)


class Bielawa(Model):
    """Bielawa (1975) synthesized unsteady airfoil data method (registry name ``bielawa``).

    No dynamic state: the loads depend on the instantaneous angle, rate and acceleration (one state holds the
    previous ``alpha_dot`` for the acceleration estimate).  Steady state: the static tables exactly.
    """

    name = "bielawa"
    title = "Bielawa (1975) synthesized unsteady airfoil data (UTRC), shifted static tables plus increments"
    family = "synthesized data"
    references = (
        "R. L. Bielawa, Synthesized unsteady airfoil data with applications to stall flutter calculations, 31st "
        "Annual Forum of the American Helicopter Society, Washington DC, May 1975",
        "coefficients and load assembly as specified in ``docs/theory/bielawa.md`` (from MBDyn aerodc81.c case 2)",
    )
    kind = "discrete"
    Parameters = BielawaParameters
    n_states = N_STATES
    diagnostic_names = DIAGNOSTICS
    schedule_fields = ("cl_alpha", "cm_alpha", "alpha_ss_deg")
    step = staticmethod(bielawa_step)

    @classmethod
    def default_parameters(cls, polar, mach: float | None = None):
        if polar is None:
            return cls.Parameters()
        return cls.Parameters().replace(**polar_quantities(polar))

    def pack(self) -> BielawaKernel:
        return BielawaKernel(
            **static_table_values(self, "it reads the static tables at shifted angles"),
            **kernel_values(self.parameters, self.schedule()),  # every parameter declared with param(kernel=...)
        )

    def max_step(self) -> float:
        return 2.0

    def step_limit_reason(self) -> str:
        return "accuracy of the backward-difference estimate of alpha_ddot"
