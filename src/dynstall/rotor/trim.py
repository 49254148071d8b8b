"""Wind-tunnel trim (as in Nguyen & Johnson 1998): prescribed shaft tilt and first-harmonic flapping.

Modes:

* ``thrust``: solve for collective ``theta75`` and cyclic ``theta1c``, ``theta1s`` so that ``C_T/sigma`` and the
  flapping ``beta1c``, ``beta1s`` of the reference blade (relative to the shaft) reach their targets;
* ``fixed-collective``: collective prescribed, cyclic solved for the flapping (what Nguyen & Johnson (1998) did for
  counter 9017 when the thrust trim failed to converge with stall);
* ``prescribed``: every control given, no trim.

Method: Newton iterations on the quasi-static solution (static tables or the linear airfoil: the loads do not
jump), finite-difference Jacobian (one periodic solve per unknown, restarted from the same state), steps limited
to ``max_step_deg``, a backtracking line search, Broyden updates of the Jacobian, and a fresh finite-difference
Jacobian when a step fails.  Then, with a dynamic stall model, one of two methods (``TrimTarget.method``):

* ``quasi-static`` (the default): the controls are corrected with the frozen quasi-static Jacobian from periodic
  solutions with the model ("delta trim"), capped at ``max_delta_iterations``; a thrust target beyond the static
  tables' maximum thrust stops the thrust trim there (``thrust-limited`` by the static tables) and only the
  flapping is corrected;
* ``dynamic``: the same Newton-Broyden iterations on the periodic solution *with the model driving the loads*
  (collective and cyclic against ``C_T/sigma`` and the flapping), started from the quasi-static controls and
  Jacobian; the thrust is declared limited only when a fresh finite-difference Jacobian of the periodic solution
  with the model says so (``d(C_T/sigma)/d theta_75`` below :data:`SATURATION_SLOPE`), and ``trim["limited_by"]``
  names that model.  This is the trim of Nguyen & Johnson (1998): a wind-tunnel trim of the aeroelastic periodic
  solution to ``C_W/sigma`` and the cyclic flapping.

Non-convergence is reported in ``result.trim["status"]`` (``"converged"``, ``"thrust-limited"`` when the thrust
target lies beyond what the rotor produces, ``"not-converged"``, ``"not-periodic"`` when the targets are met but the
last solution did not become periodic within ``max_revolutions``, e.g. a wake that did not settle), never hidden.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .geometry import Controls

#: Ways a dynamic stall model enters the trim (module docstring).
TRIM_METHODS = ("quasi-static", "dynamic")

#: Scale of the thrust residual: 0.01 in C_T/sigma counts like 1 deg of flapping.
CT_SCALE = 0.01


@dataclass(frozen=True)
class TrimTarget:
    """What the trim aims at.

    Parameters
    ----------
    mode : {"thrust", "fixed-collective", "prescribed"}
    ct_sigma : float, optional
        Target ``C_T/sigma`` (``thrust`` mode).
    beta1c_deg, beta1s_deg : float
        Target flapping relative to the shaft [deg] (0, 0: tip-path plane perpendicular to the shaft).
    tolerance_ct_sigma, tolerance_flap_deg : float
    max_iterations : int
        Newton iterations on the quasi-static solution.
    max_delta_iterations : int
        Control corrections with the dynamic stall model.
    max_step_deg : float
        Largest control change per iteration [deg].
    method : {"quasi-static", "dynamic"}
        How a dynamic stall model enters the trim (module docstring).
    """

    mode: str = "thrust"
    ct_sigma: float | None = None
    beta1c_deg: float = 0.0
    beta1s_deg: float = 0.0
    tolerance_ct_sigma: float = 2e-4
    tolerance_flap_deg: float = 0.02
    max_iterations: int = 25
    max_delta_iterations: int = 6
    max_step_deg: float = 2.0
    method: str = "quasi-static"

    def __post_init__(self):
        if self.method not in TRIM_METHODS:
            raise ParameterError(f"trim method must be one of {list(TRIM_METHODS)}, got {self.method!r}")
        if self.mode not in ("thrust", "fixed-collective", "prescribed"):
            raise ParameterError(f"trim mode must be 'thrust', 'fixed-collective' or 'prescribed', got {self.mode!r}")
        if self.mode == "thrust" and (self.ct_sigma is None or not 0.0 < self.ct_sigma < 0.5):
            raise ParameterError(f"thrust trim needs ct_sigma in (0, 0.5), got {self.ct_sigma!r}")
        if self.max_iterations < 1 or self.max_delta_iterations < 0 or self.max_step_deg <= 0:
            raise ParameterError("max_iterations >= 1, max_delta_iterations >= 0 and max_step_deg > 0 are required")

    @property
    def unknowns(self) -> tuple[int, ...]:
        """Indices of the solved controls in ``(theta75, theta1c, theta1s)``."""
        return {"thrust": (0, 1, 2), "fixed-collective": (1, 2), "prescribed": ()}[self.mode]

    def residual(self, result) -> np.ndarray:
        """Scaled residuals of the solved targets (thrust in units of ``CT_SCALE``, flapping in degrees)."""
        out = []
        if self.mode == "thrust":
            out.append((result.coefficients["ct_sigma"] - self.ct_sigma) / CT_SCALE)
        if self.mode != "prescribed":
            out.append(result.flapping["beta1c_deg"][0] - self.beta1c_deg)
            out.append(result.flapping["beta1s_deg"][0] - self.beta1s_deg)
        return np.array(out)

    def missed(self, result) -> list[str]:
        """The targets ``result`` misses, each with the value it reached (empty when :meth:`satisfied`)."""
        if self.mode == "prescribed":
            return []
        out = []
        ct = result.coefficients["ct_sigma"]
        if self.mode == "thrust" and abs(ct - self.ct_sigma) > self.tolerance_ct_sigma:
            out.append(f"C_T/sigma {self.ct_sigma:.4f} (reached {ct:.4f})")
        for name, want in (("beta1c", self.beta1c_deg), ("beta1s", self.beta1s_deg)):
            got = result.flapping[f"{name}_deg"][0]
            if abs(got - want) > self.tolerance_flap_deg:
                out.append(f"{name} {want:.2f} deg (reached {got:.2f} deg)")
        return out

    def satisfied(self, result) -> bool:
        r = self.residual(result)
        if self.mode == "prescribed":
            return True
        flap = np.max(np.abs(r[-2:]))
        ok = flap <= self.tolerance_flap_deg
        if self.mode == "thrust":
            ok = ok and abs(r[0]) * CT_SCALE <= self.tolerance_ct_sigma
        return bool(ok)


def _solve(solver, controls, base_state, progress=None):
    solver.restore(base_state)
    return solver.solve(controls, warm=base_state is not None, progress=progress)


#: Thrust saturation: d(C_T/sigma)/d(theta75) below this [per deg] with the thrust still short of the target.
SATURATION_SLOPE = 5e-4


def _saturated(target, jac, r) -> bool:
    return target.mode == "thrust" and r[0] < 0 and jac[0, 0] * CT_SCALE < SATURATION_SLOPE


def _newton(solver, make, target, u, res, note, jac=None, stage="quasi-static", confirm=False):
    """Newton iterations of ``solver``'s periodic solution from controls ``u`` and their solution ``res``.

    ``jac`` is the starting Jacobian (default: finite differences with ``solver``); ``stage`` labels the log
    entries.  With ``confirm``, saturation is declared only from a fresh finite-difference Jacobian (not from a
    Broyden update or the starting one) and a failed line search is ``not-converged``, not ``saturated``.
    Returns ``(u, res, r, jac, status, iterations)``; ``status`` is ``converged``, ``saturated`` (thrust target
    beyond the rotor's maximum) or ``not-converged``.
    """
    unk = target.unknowns
    r = target.residual(res)
    if target.satisfied(res):
        return u, res, r, jac, "converged", 0
    base = solver.snapshot()
    fresh = False
    if jac is None or np.shape(jac) != (r.size, len(unk)):
        jac, fresh = _fd_jacobian(solver, make, target, u, res, base), True
    for it in range(target.max_iterations):
        if confirm and not fresh and _saturated(target, jac, r):
            jac, fresh = _fd_jacobian(solver, make, target, u, res, base), True  # a verdict from a measured slope
        if _saturated(target, jac, r):
            return u, res, r, jac, "saturated", it
        fresh = False
        found = False
        for attempt in range(2):  # the current Jacobian, then a fresh finite-difference one
            du = np.zeros(3)
            du[list(unk)] = -np.linalg.lstsq(jac, r, rcond=None)[0]
            scale = min(1.0, target.max_step_deg / max(np.max(np.abs(du)), 1e-12))
            for _ in range(4):  # backtracking line search on the residual norm
                trial = u + scale * du
                res_t = _solve(solver, make(trial), base)
                r_t = target.residual(res_t)
                if np.linalg.norm(r_t) < (1.0 - 1e-3 * scale) * np.linalg.norm(r):
                    found = True
                    break
                scale *= 0.5
            if found or attempt == 1:
                break
            jac = _fd_jacobian(solver, make, target, u, res, base)
            if _saturated(target, jac, r):
                return u, res, r, jac, "saturated", it
        if not found:
            short = target.mode == "thrust" and r[0] < 0
            return u, res, r, jac, ("saturated" if short and not confirm else "not-converged"), it
        step = (trial - u)[list(unk)]
        denom = float(step @ step)
        if denom > 0:
            jac = jac + np.outer(r_t - r - jac @ step, step) / denom  # Broyden update
        u, res, r = trial, res_t, r_t
        base = solver.snapshot()
        note(stage, u, res, r)
        if target.satisfied(res):
            return u, res, r, jac, "converged", it + 1
    return u, res, r, jac, "not-converged", target.max_iterations


def _flap_only(target: TrimTarget) -> TrimTarget:
    return TrimTarget(
        "fixed-collective",
        beta1c_deg=target.beta1c_deg,
        beta1s_deg=target.beta1s_deg,
        tolerance_flap_deg=target.tolerance_flap_deg,
        max_iterations=target.max_iterations,
        max_delta_iterations=target.max_delta_iterations,
        max_step_deg=target.max_step_deg,
    )


def _max_thrust(solver, make, target, u, res, note, stage="quasi-static", jac=None):
    """Collective of maximum thrust with the flapping trimmed (three-point parabola around the saturation).

    ``jac`` (optional): the Jacobian of the full residual in ``(theta75, theta1c, theta1s)`` at ``u`` (the one
    that declared the saturation).  Each collective's flapping trim starts from what the earlier ones found: the
    flapping Jacobian (the block of ``jac``, then the Broyden-updated one of the last trimmed collective), the
    cyclic predicted through the trimmed collectives nearest the new one (quadratic between them, linear beyond
    them, or with one point to first order with the collective column of ``jac``), and the periodic state of the
    nearest one.  A prediction only saves iterations: each point is trimmed to the flapping tolerance (a line search
    that fails gets a fresh finite-difference Jacobian, :func:`_newton`), and a flapping trim that fails from the
    prediction is run again from the plain start (the cyclic of ``u``, the state on arrival, a fresh Jacobian).
    """
    flap = _flap_only(target)
    pts = {}
    full = None if jac is None or np.shape(jac) != (3, 3) else np.asarray(jac, dtype=float)
    carried = [None if full is None else full[1:, 1:]]

    def trimmed_at(v, start, jac0):
        res0 = _solve(solver, make(v), start)
        v, res1, _, jac1, status, _ = _newton(solver, make, flap, v, res0, note, jac=jac0, stage=stage)
        return v, res1, jac1, status == "converged"

    def at(theta):
        key = round(float(theta), 6)
        if key not in pts:
            arrival = solver.snapshot()
            plain = u.copy()
            plain[0] = theta
            v = plain.copy()
            ranked = sorted((p for p in pts.values() if p[5]), key=lambda p: abs(p[1][0] - theta))
            if len(ranked) >= 2:  # through the nearest trimmed collectives
                th_k = np.array([p[1][0] for p in ranked[:3]])
                deg = len(th_k) - 1 if th_k.min() <= theta <= th_k.max() else 1
                for i in (1, 2):
                    cyc = [p[1][i] for p in ranked[: deg + 1]]
                    v[i] = np.polyval(np.polyfit(th_k[: deg + 1], cyc, deg), theta)
            elif ranked and full is not None:  # first order from the nearest trimmed point with the Jacobian
                near = ranked[0][1]
                v[1:] = near[1:] - np.linalg.solve(full[1:, 1:], full[1:, 0] * (theta - near[0]))
            guided = bool(ranked) or carried[0] is not None
            v, res1, jac1, ok = trimmed_at(v, ranked[0][4] if ranked else arrival, carried[0])
            if not ok and guided:  # again from the plain start
                v, res1, jac1, ok = trimmed_at(plain, arrival, None)
            if ok and jac1 is not None:
                carried[0] = jac1
            pts[key] = (res1.coefficients["ct_sigma"], v, res1, jac1, solver.snapshot(), ok)
        return pts[key]

    th = u[0]
    step = 1.0
    for _ in range(8):  # walk uphill in thrust
        c0, c_plus, c_minus = at(th)[0], at(th + step)[0], at(th - step)[0]
        if c_plus > c0:
            th += step
        elif c_minus > c0:
            th -= step
        else:
            break
    c0, c_plus, c_minus = at(th)[0], at(th + step)[0], at(th - step)[0]
    curv = c_plus - 2 * c0 + c_minus
    th_best = th + (0.5 * step * (c_minus - c_plus) / curv if curv < 0 else 0.0)
    th_best = float(np.clip(th_best, th - step, th + step))
    ct, v, res1, jac1, _, _ = at(th_best)
    return v, res1, flap.residual(res1), jac1


def trim(solver, target: TrimTarget, initial: Controls, final_solver=None, progress=None):
    """Trim ``solver`` (quasi-static) to ``target`` from ``initial``; then correct with ``final_solver`` if given.

    Returns the :class:`~dynstall.rotor.results.RotorResult` of the last solution (with ``final_solver`` when
    given), its ``trim`` dictionary holding ``status``, ``converged`` (the status is ``converged`` or
    ``prescribed``), ``missed`` (the targets not met, with the values reached), ``iterations`` (quasi-static Newton
    plus dynamic corrections, also given apart), the residual and control histories and the Jacobian.  A thrust
    target beyond the rotor's maximum thrust gives ``status = "thrust-limited"`` and the solution at the collective
    of maximum thrust (flapping trimmed) and ``limited_by`` naming the model whose periodic solution saturates
    (the static tables of the quasi-static trim, or the dynamic stall model with ``method = "dynamic"``).
    """
    log = []

    def note(stage, u, res, r):
        log.append(
            {
                "stage": stage,
                "controls_deg": [float(v) for v in u],
                "ct_sigma": float(res.coefficients["ct_sigma"]),
                "beta1c_deg": float(res.flapping["beta1c_deg"][0]),
                "beta1s_deg": float(res.flapping["beta1s_deg"][0]),
                "residual": [float(v) for v in r],
                "periodic": res.converged,
            }
        )
        if progress is not None:
            progress(stage, log[-1])

    make = initial.with_values
    u = initial.as_array().astype(float)
    res = solver.solve(make(u), warm=False)
    note("quasi-static", u, res, target.residual(res))
    jac, iterations = None, 0
    dynamic = target.method == "dynamic" and final_solver is not None and bool(target.unknowns)
    limited_by = None
    if target.unknowns:
        u, res, r, jac, status, iterations = _newton(solver, make, target, u, res, note)
        if status == "saturated" and not dynamic:  # the static tables' limit (the dynamic trim goes on from here)
            u, res, r, jac = _max_thrust(solver, make, target, u, res, note, jac=jac)
            status = "thrust-limited"
            limited_by = f"{solver.model_name} (quasi-static trim)"
    else:
        status, r = "prescribed", target.residual(res)
    quasi_static_status = status
    out = res
    dynamic_iterations = 0
    if dynamic:
        # Newton-Broyden on the periodic solution with the model, from the quasi-static controls and Jacobian
        out = final_solver.solve(make(u), warm=False)
        r = target.residual(out)
        note("dynamic", u, out, r)
        u, out, r, jac, status, dynamic_iterations = _newton(
            final_solver, make, target, u, out, note, jac=jac, stage="dynamic", confirm=True
        )
        if status == "saturated":
            u, out, r, jac = _max_thrust(final_solver, make, target, u, out, note, stage="dynamic", jac=jac)
            status = "thrust-limited"
            limited_by = final_solver.model_name
            if not _flap_only(target).satisfied(out):
                status = "thrust-limited, flapping not converged"
    elif final_solver is not None:
        dyn_target = _flap_only(target) if status == "thrust-limited" else target
        if status == "thrust-limited" and jac is not None and jac.shape[1] == 3:
            jac = jac[1:, 1:]
        out = final_solver.solve(make(u), warm=False)
        r = dyn_target.residual(out)
        note("dynamic", u, out, r)
        if dyn_target.unknowns and jac is not None and not dyn_target.satisfied(out):
            unk = list(dyn_target.unknowns)
            for _ in range(dyn_target.max_delta_iterations):
                dynamic_iterations += 1
                du = np.zeros(3)
                du[unk] = -np.linalg.lstsq(jac, r, rcond=None)[0]
                scale = min(1.0, target.max_step_deg / max(np.max(np.abs(du)), 1e-12))
                base = final_solver.snapshot()
                accepted = False
                for _ in range(3):
                    trial = u + scale * du
                    out_t = _solve(final_solver, make(trial), base)
                    r_t = dyn_target.residual(out_t)
                    if np.linalg.norm(r_t) < np.linalg.norm(r):
                        accepted = True
                        break
                    scale *= 0.5
                if not accepted:
                    final_solver.restore(base)
                    break
                u, out, r = trial, out_t, r_t
                note("dynamic", u, out, r)
                if dyn_target.satisfied(out):
                    break
        if status != "thrust-limited" and dyn_target.unknowns:
            status = "converged" if dyn_target.satisfied(out) else "not-converged"
        elif status == "thrust-limited" and not dyn_target.satisfied(out):
            status = "thrust-limited, flapping not converged"
    if not out.converged and status in ("converged", "prescribed"):
        status = "not-periodic"  # targets met by a solution that is not periodic (e.g. a wake that did not settle)
    out.trim = {
        "mode": target.mode,
        "method": target.method,
        "status": status,
        "limited_by": limited_by,
        "quasi_static_status": quasi_static_status,
        "converged": status in ("converged", "prescribed"),
        "missed": target.missed(out),
        "iterations": iterations + dynamic_iterations,
        "iterations_quasi_static": iterations,
        "iterations_dynamic": dynamic_iterations,
        "target": {"ct_sigma": target.ct_sigma, "beta1c_deg": target.beta1c_deg, "beta1s_deg": target.beta1s_deg},
        "residual": [float(v) for v in r],
        "jacobian": None if jac is None else np.asarray(jac).tolist(),
        "log": log,
    }
    return out


def _fd_jacobian(solver, make, target, u, res, base, delta_deg: float = 0.25):
    """Finite-difference Jacobian of the residual in the solved controls, each solve from the same state."""
    unk = target.unknowns
    r0 = target.residual(res)
    jac = np.zeros((r0.size, len(unk)))
    for j, k in enumerate(unk):
        up = u.copy()
        up[k] += delta_deg
        rj = target.residual(_solve(solver, make(up), base))
        jac[:, j] = (rj - r0) / delta_deg
    solver.restore(base)
    return jac
