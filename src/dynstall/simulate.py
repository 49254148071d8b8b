"""Drive any registered model over a motion and return a :class:`~dynstall.results.Result`."""

from __future__ import annotations

import math

import numpy as np

from . import _version
from .checks import input_warnings, warn_all
from .errors import SimulationError
from .models.base import U_COLUMNS, Model, ParameterSet, reduced_pitch_rate
from .motion import Kinematics, Motion
from .registry import build_model, get_model  # noqa: F401 - build_model re-exported (it lived here)
from .results import Result

#: Runs with more steps than this show a progress bar by default.
PROGRESS_THRESHOLD = 200_000


def inputs_from_kinematics(kin: Kinematics) -> np.ndarray:
    """The model input rows ``u`` (columns :data:`dynstall.models.base.U_COLUMNS`) of a motion.

    ``q = pitch_rate c / U`` (:func:`dynstall.models.base.reduced_pitch_rate`: the speed floored at 0.01 m/s),
    ``q_dot`` by second-order finite differences, ``dt`` from the previous sample (0 in the first row), and, when
    the motion has a flap, the flap deflection, rate and acceleration (without one the rows stop after ``dt``: the
    flap is zero).
    """
    q = reduced_pitch_rate(kin.pitch_rate, kin.chord, kin.speed)
    q_dot = np.gradient(q, kin.t, edge_order=2) if kin.n >= 3 else np.gradient(q, kin.t)
    u = np.empty((kin.n, 7 if kin.flap is None else len(U_COLUMNS)))
    u[:, 0] = kin.alpha
    u[:, 1] = kin.alpha_dot
    u[:, 2] = q
    u[:, 3] = q_dot
    u[:, 4] = kin.speed
    u[:, 5] = kin.mach
    u[0, 6] = 0.0
    u[1:, 6] = np.diff(kin.t)
    if kin.flap is not None:
        u[:, 7] = kin.flap
        u[:, 8] = kin.flap_rate
        u[:, 9] = kin.flap_acc
    return u


def check_flap_input(mdl: Model, kin: Kinematics) -> None:
    """Refuse a non-zero flap deflection for a model without flap terms (one line naming the largest value)."""
    if kin.flap is None or mdl.flap_input:
        return
    moving = np.abs(kin.flap) + np.abs(kin.flap_rate) + np.abs(kin.flap_acc)
    if np.any(moving > 0.0):
        i = int(np.argmax(np.abs(kin.flap)))
        raise SimulationError(
            f"{mdl.name} has no trailing-edge flap terms, but the motion deflects the flap (up to "
            f"{math.degrees(kin.flap[i]):.4g} deg at t = {kin.t[i]:g} s); use a model with flap terms "
            "(ateflap), or leave the flap out"
        )


def _truncate(kin: Kinematics, n: int) -> Kinematics:
    """The first ``n`` samples of a motion."""
    cut = {k: getattr(kin, k)[:n] for k in ("t", "alpha", "alpha_dot", "pitch_rate", "speed", "mach")}
    if kin.flap is not None:
        cut.update({k: getattr(kin, k)[:n] for k in ("flap", "flap_rate", "flap_acc")})
    phase = None if kin.phase_deg is None else kin.phase_deg[:n]
    return Kinematics(chord=kin.chord, period=kin.period, phase_deg=phase, **cut)


def simulate(
    model,
    polar=None,
    motion: Motion | Kinematics | None = None,
    *,
    parameters=None,
    parameter_set: ParameterSet | None = None,
    engine: str = "numba",
    progress: bool | None = None,
    allow_large_step: bool = False,
    integrator: str | None = None,
) -> Result:
    """Simulate ``model`` on ``polar`` over ``motion``.

    Parameters
    ----------
    model : str, Model class or Model instance
        Registry name (see ``dynstall models``), class, or configured instance.
    polar : Polar
        Static polar (not needed when ``model`` is an instance).
    motion : Motion or Kinematics
        Prescribed motion.
    parameters : dict or Parameters, optional
        Overrides of the defaults derived from the polar (a dict, names checked), or a complete
        parameter object.
    parameter_set : ParameterSet, optional
        A parameter set file's values, applied before ``parameters``.
    engine : {"numba", "python", "auto"}
        Compiled loop or the interpreted reference; ``"auto"`` (the command line's default): the compiled loop,
        except for a short run whose loop is not compiled yet, which is interpreted instead of compiled
        (:meth:`dynstall.models.base.Model.run`; same numbers).  ``metadata["engine"]`` says which ran.
    progress : bool, optional
        Show a progress bar (default: for runs above 200 000 steps).
    allow_large_step : bool
        Run even when the time step exceeds the model's stated limit.
    integrator : str, optional
        For continuous-time models: integrate the right-hand side with :mod:`dynstall.integrate`
        (e.g. ``"rk4"`` or a scipy ``solve_ivp`` method such as ``"BDF"``) instead of the model's compiled step.

    Returns
    -------
    Result
        ``metadata["warnings"]`` lists the :class:`~dynstall.errors.PhysicsWarning` messages of the run.

    Warns
    -----
    PhysicsWarning
        When the motion leaves the polar's angle or Mach range, or the polar has no ``cm`` column
        (:func:`dynstall.checks.input_warnings`).
    """
    if motion is None:
        raise SimulationError("simulate() needs a motion")
    if getattr(motion, "coupled", False):  # a structure responding to the loads runs itself (dynstall.aeroelastic)
        return motion.run(
            model, polar, parameters=parameters, parameter_set=parameter_set,
            engine="numba" if engine == "auto" else engine, integrator=integrator,
        )  # fmt: skip
    kin = motion.sample() if isinstance(motion, Motion) else motion
    mach_mean = float(np.mean(kin.mach))
    mdl = build_model(model, polar, parameters=parameters, parameter_set=parameter_set, mach=mach_mean)
    data = polar
    if data is None and mdl.family is not None:
        data = mdl.family.polars[0] if len(mdl.family) == 1 else mdl.family
    check_flap_input(mdl, kin)
    check_flap = getattr(mdl, "check_flap_range", None)
    if check_flap is not None:
        check_flap(kin)
    physics = input_warnings(data, kin.alpha, kin.mach)
    warn_all(physics)
    u = inputs_from_kinematics(kin)
    if not allow_large_step:
        mdl.check_time_step(u, kin.chord)
    show = (kin.n > PROGRESS_THRESHOLD) if progress is None else progress
    bar = None
    callback = None
    if show:
        from tqdm.auto import tqdm

        bar = tqdm(total=kin.n, unit="step", desc=mdl.name, leave=False)

        def callback(done, total):
            bar.n = done
            bar.refresh()

    try:
        if integrator is None:
            run = mdl.run(u, kin.chord, engine=engine, progress=callback)
        else:
            if mdl.rhs is None:
                raise SimulationError(
                    f"{mdl.name} is a discrete-time model: it has no right-hand side to integrate "
                    f"(integrator={integrator!r} needs a continuous model)"
                )
            from .integrate import integrate_model  # provided with the continuous-time models

            run = integrate_model(mdl, u, kin.chord, method=integrator, t=kin.t)
    finally:
        if bar is not None:
            bar.close()
    if run.interrupted:
        import warnings

        from .errors import DynstallWarning

        done = run.y.shape[0]
        if done < 2:
            raise KeyboardInterrupt
        warnings.warn(
            f"{mdl.name}: run interrupted after {done} of {kin.n} steps; returning the finished steps",
            DynstallWarning,
            stacklevel=2,
        )
        kin = _truncate(kin, done)
    cols = {name: run.y[:, j] for j, name in enumerate(run.columns)}
    if not np.all(np.isfinite(run.y[:, :5])):
        bad = int(np.flatnonzero(~np.all(np.isfinite(run.y[:, :5]), axis=1))[0])
        raise SimulationError(
            f"{mdl.name} produced a non-finite load at step {bad} (t = {kin.t[bad]:g} s, "
            f"alpha = {math.degrees(kin.alpha[bad]):g} deg)"
        )
    states = {k: v for k, v in cols.items() if k not in Result.COEFFICIENTS}
    metadata = {
        "model": mdl.name,
        "model_title": mdl.title,
        "parameters": mdl.parameters.to_dict(),
        "motion": motion.describe() if isinstance(motion, Motion) else {"type": "kinematics"},
        "polar": getattr(polar if polar is not None else mdl.polar, "name", ""),
        "version": _version.__version__,
        "references": list(mdl.references),
        "engine": run.engine if integrator is None else f"integrate:{integrator}",
        "engine_reason": run.reason if integrator is None else "",
        "chord_m": kin.chord,
        "interrupted": run.interrupted,
        "polar_has_cm": bool(getattr(data, "has_cm", True)),
        "polar_re": getattr(mdl.polar, "re", None),
        "warnings": physics,
    }
    return Result(
        t=kin.t,
        alpha=kin.alpha,
        speed=kin.speed,
        mach=kin.mach,
        cn=cols["cn"],
        cc=cols["cc"],
        cl=cols["cl"],
        cd=cols["cd"],
        cm=cols["cm"],
        f=cols["f"],
        states=states,
        metadata=metadata,
        period=kin.period,
        phase_deg=kin.phase_deg,
        flap=kin.flap,
        flap_rate=kin.flap_rate,
    )
