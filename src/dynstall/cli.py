"""The ``dynstall`` command line: a thin layer from case files to simulations and output files."""

from __future__ import annotations

import json
import math
import sys
import warnings
from pathlib import Path

import click

from . import _version
from .atomic import staged_outputs
from .compile_notice import compile_notice
from .errors import DynstallError, DynstallWarning

#: The files of ``dynstall run``: written together (a staging folder, then renamed), so that an interrupted run
#: leaves the previous run's files or this run's (``metrics.json`` saying ``"interrupted": true``), never a mix.
RUN_OUTPUTS = ("timeseries.csv", "metrics.json", "loops.png", "history.png")


def _fail(exc: Exception):
    click.echo(f"error: {exc}", err=True)
    sys.exit(2)


class _Warnings:
    """dynstall's warnings inside ``with`` blocks: printed on stderr at the end of each block and kept in
    :attr:`messages` (for ``metrics.json``); with ``strict``, the first one stops the command with an error."""

    def __init__(self, strict: bool = False):
        self.strict = strict
        self.messages: list[str] = []

    def __enter__(self):
        self._cm = warnings.catch_warnings(record=True)
        self._caught = self._cm.__enter__()
        warnings.simplefilter("always", DynstallWarning)
        if self.strict:
            warnings.simplefilter("error", DynstallWarning)
        return self

    def __exit__(self, exc_type, exc, tb):
        self._cm.__exit__(exc_type, exc, tb)
        for w in self._caught:
            if not issubclass(w.category, DynstallWarning):
                warnings.showwarning(w.message, w.category, w.filename, w.lineno)
                continue
            msg = str(w.message)
            if msg not in self.messages:
                self.messages.append(msg)
                click.echo(f"warning: {msg}", err=True)
        if exc_type is not None and issubclass(exc_type, DynstallWarning):
            _fail(DynstallError(f"{exc} (a warning, stopped by --strict)"))
        return False


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if hasattr(obj, "item"):
        return obj.item()
    return obj


def _parse_sets(values: tuple[str, ...]) -> dict:
    out = {}
    for item in values:
        if "=" not in item:
            raise click.BadParameter(f"expected NAME=VALUE, got '{item}'", param_hint="--set")
        key, raw = item.split("=", 1)
        raw = raw.strip()
        if raw.lower() in ("true", "false"):
            out[key.strip()] = raw.lower() == "true"
            continue
        try:
            out[key.strip()] = float(raw)
        except ValueError:
            out[key.strip()] = raw
    return out


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(_version.__version__, prog_name="dynstall")
def main():
    """dynstall: airfoil dynamic stall models, validated against wind-tunnel data."""


def _plot(res, out: Path, title: str, experiment=None, polar=None) -> Path:
    """``OUT/loops.png`` (loops of the last cycle) for a periodic result, ``OUT/history.png`` (time histories) for
    the others; the conditions in the title, the static polar overlaid."""
    target = out / ("loops.png" if res.period else "history.png")
    res.plot(experiment=experiment, path=target, title=title, static_polar=polar)
    return target


def _interpreted_note(engine: str, res, model: str) -> None:
    """Say so on stderr when ``engine="auto"`` ran the interpreted loop because the compiled one is not built yet
    (:meth:`dynstall.models.base.Model.run`).  A short run interpreted because that was quicker than loading the
    compiled loop from the disk cache is not announced (the same numbers, nothing to act on); ``metrics.json``
    records the engine of every run."""
    if engine == "auto" and res.metadata.get("engine") == "python" and res.metadata.get("engine_reason") != "loading":
        click.echo(
            f"ran the interpreted loop: {model}'s compiled loop is not built yet, and these {res.n} steps take less "
            "time interpreted than building it (same numbers; --engine numba builds it)",
            err=True,
        )


def _run_openfast_driver(path, case, out_dir, engine, strict=False, no_plot=False, compare_with=None):
    """``dynstall run --openfast-driver FILE.dvr``: logic in :mod:`dynstall.io.openfast_driver`."""
    from .io.openfast_driver import read_driver_file
    from .openfast_ua import UAMOD_MODELS, run_driver
    from .polar import Polar

    if case:
        _fail(ValueError(f"give a case file or --openfast-driver, not both (got '{case}' and '{path}')"))
    root = Path(path).stem
    try:
        with _Warnings(strict):
            dvr = read_driver_file(path)
            model = UAMOD_MODELS.get(dvr.values["uamod"], "the")
            polar = None if no_plot else Polar.from_openfast(dvr.airfoil_path)
            eng = engine or "auto"
            with staged_outputs(out_dir, (*RUN_OUTPUTS, f"{root}.UA.csv")) as stage:  # all files, or none changed
                with compile_notice(model, "numba" if eng == "auto" else eng):
                    res = run_driver(path, stage, engine=eng)
                _interpreted_note(eng, res, model)
                if not no_plot:
                    plotted = _plot(res, stage, f"{res.metadata['model']} on {Path(path).name}", polar=polar)
                if compare_with:  # what was written against OpenFAST's output
                    from .io import openfast_channels as ofc

                    ours, ref = ofc.read_ua_csv(stage / f"{root}.UA.csv"), ofc.read_openfast_channels(compare_with)
                    compared = ofc.format_differences(*ofc.compare_channels(ours, ref), Path(compare_with).name)
    except DynstallError as exc:
        _fail(exc)
    click.echo(
        f"{res.metadata['model']} (OpenFAST UAMod {res.metadata['uamod']}) on {Path(path).name}: {res.n} steps, "
        f"CL {res.cl.min():.4f}..{res.cl.max():.4f}, CM {res.cm.min():.4f}..{res.cm.max():.4f}"
    )
    files = [Path(out_dir) / "timeseries.csv", Path(out_dir) / (root + ".UA.csv")]
    if not no_plot:
        files.append(Path(out_dir) / plotted.name)
    click.echo(f"wrote {', '.join(str(f) for f in files)}")
    if compare_with:
        click.echo(compared)


@main.command()
@click.argument("case", required=False, type=click.Path(dir_okay=False))
@click.option("--model", "model_name", default=None, help="Registry name of the model (see 'dynstall models').")
@click.option(
    "--out",
    "out_dir",
    default="dynstall-out",
    show_default=True,
    type=click.Path(file_okay=False),
    help="Output folder.",
)
@click.option("--set", "sets", multiple=True, metavar="NAME=VALUE", help="Override a model parameter (repeatable).")
@click.option(
    "--engine",
    type=click.Choice(["numba", "python", "auto"]),
    default=None,
    help="Compiled or interpreted loop; auto (unless the case sets one): compiled, except a short run whose "
    "compiled loop is not built yet, which runs interpreted (the same numbers, without waiting for the compiler).",
)
@click.option(
    "--integrator",
    default=None,
    help="Continuous-time models: integrate the right-hand side (rk4, RK45, BDF, Radau, LSODA, ...) "
    "instead of the compiled step.",
)
@click.option("--no-plot", is_flag=True, help="Skip the plot (loops.png, or history.png for non-periodic motions).")
@click.option(
    "--openfast-driver",
    "openfast_driver",
    default=None,
    type=click.Path(dir_okay=False),
    help="Run an OpenFAST UnsteadyAero driver file (.dvr): its motion, UAMod and airfoil.",
)
@click.option(
    "--keep-every", default=1, show_default=True, type=click.IntRange(min=1), help="Write every N-th time step."
)
@click.option("--last-cycles", default=None, type=click.IntRange(min=1), help="Write only the last N cycles.")
@click.option(
    "--compare",
    "compare_with",
    default=None,
    type=click.Path(exists=True, dir_okay=False),
    help="With --openfast-driver: print the largest difference of each channel against OpenFAST's output of the "
    "same driver file (FILE.UA.out or .out).",
)
@click.option(
    "--strict",
    is_flag=True,
    help="Stop with an error on any warning (motion outside the polar's angle or Mach range, no cm column, "
    "experiment conditions that do not match the motion, ...).",
)
def run(
    case, model_name, out_dir, sets, engine, integrator, no_plot, openfast_driver, keep_every, last_cycles,
    compare_with, strict,
):  # fmt: skip
    """Run CASE (a TOML case file); without CASE, the embedded default (NACA 0012, frame 10022).

    Writes OUT/timeseries.csv (t_s, alpha_deg, cn, cc, cl, cd, cm), OUT/loops.png (OUT/history.png, time
    histories, for non-periodic motions) and OUT/metrics.json, and prints the error table when the case has an
    experiment.  Without [model] in the case (or with --model default) the recommended configuration runs.
    --keep-every and --last-cycles thin the time series written (the metrics use every step).  The files replace
    those of a previous run together; an interrupted run writes its finished steps with "interrupted": true in
    metrics.json.  With --openfast-driver FILE.dvr: runs the OpenFAST UA driver file and writes
    OUT/timeseries.csv, OUT/<root>.UA.csv (OpenFAST's channel names and units, the model's states included) and
    the plot; --compare FILE.UA.out prints the largest difference of each channel against OpenFAST's output.
    Warnings about the physics (printed on stderr) are listed in metrics.json; --strict makes them errors.
    """
    if openfast_driver:
        return _run_openfast_driver(openfast_driver, case, out_dir, engine, strict, no_plot, compare_with)
    if compare_with:
        _fail(DynstallError(f"--compare applies to --openfast-driver runs (got --compare '{compare_with}' without it)"))
    from .cases import default_case_path, load_case

    caught = _Warnings(strict)
    try:
        with caught:
            path = Path(case) if case else default_case_path()
            c = load_case(path)
            if last_cycles and not getattr(c.motion, "period", None):
                raise DynstallError(f"--last-cycles {last_cycles} needs a periodic motion; {c.motion.type_name} is not")
            eng = engine or c.raw.get("simulation", {}).get("engine") or "auto"
            name = model_name or c.model
            if name == "default":  # the recommended configuration (dynstall.recommended)
                from .recommended import recommended

                name = recommended()[0]
            with compile_notice(name, "numba" if eng == "auto" else eng):
                res = c.run(model_name, parameters=_parse_sets(sets), engine=eng, integrator=integrator)
            _interpreted_note(eng, res, name)
            series = res.thin(keep_every, last_cycles if res.period else None)
    except DynstallError as exc:
        _fail(exc)
    out = Path(out_dir)
    try:
        with staged_outputs(out, RUN_OUTPUTS) as stage:
            interrupted, plotted = _write_run(res, series, c, path, stage, no_plot, keep_every, last_cycles, caught)
    except KeyboardInterrupt:
        click.echo(f"interrupted while writing: {out} is unchanged (the previous run's files, if any)", err=True)
        sys.exit(130)
    if interrupted:
        click.echo(f"interrupted after {res.n} steps: the finished steps are in {out / 'timeseries.csv'}", err=True)
        sys.exit(130)
    click.echo(
        f"wrote {out / 'timeseries.csv'}, {out / 'metrics.json'}" + ("" if plotted is None else f", {out / plotted}")
    )


def _write_run(res, series, c, path, stage, no_plot, keep_every, last_cycles, caught) -> tuple[bool, str | None]:
    """The files of ``dynstall run`` into the staging folder ``stage``: ``(interrupted, name of the plot)``."""
    from .metrics import compare, format_table
    from .plotting import mathtext_safe

    series.to_csv(stage / "timeseries.csv")
    summary = {
        "case": str(path),
        "model": res.metadata["model"],
        "polar": res.metadata["polar"],
        "motion": res.metadata["motion"],
        "parameters": res.metadata["parameters"],
        "version": res.metadata["version"],
        "engine": res.metadata.get("engine"),
        "steps": int(res.n),
        "warnings": caught.messages,
    }
    for key in ("limit_cycle", "equilibrium"):  # typical-section runs (dynstall.aeroelastic)
        if key in res.metadata:
            summary[key] = res.metadata[key]
    if "limit_cycle" in summary:
        lco = summary["limit_cycle"]
        click.echo(
            f"typical section: pitch oscillation {lco['amplitude_deg']:.3g} deg about {lco['mean_deg']:.4g} deg, "
            f"period {lco['period_s']:.4g} s, amplitude ratio over the last 5 periods {lco['growth']:.4g}"
        )
    if keep_every > 1 or last_cycles:
        summary["timeseries"] = {"keep_every": keep_every, "last_cycles": last_cycles, "rows": int(series.n)}
    if res.metadata.get("interrupted"):
        summary["interrupted"] = True
        (stage / "metrics.json").write_text(json.dumps(_jsonable(summary), indent=2) + "\n")
        return True, None
    has_cm = res.metadata.get("polar_has_cm", True)
    if res.period:
        cyc = res.last_cycle()
        summary["last_cycle"] = {
            "cl_max": float(cyc.cl.max()),
            "cm_min": float(cyc.cm.min()) if has_cm else None,
            "cd_max": float(cyc.cd.max()),
            "cn_max": float(cyc.cn.max()),
        }
    title = f"{res.metadata['model']} on {path.name}"
    if c.experiment is not None:
        try:
            with caught:
                metrics = compare(res, c.experiment)
        except DynstallError as exc:
            _fail(exc)
        summary["experiment"] = c.experiment.name
        summary["metrics"] = metrics
        click.echo(format_table(metrics, title=f"{title} vs {c.experiment.name} (last cycle)"))
        if not has_cm:
            click.echo("CM: not compared (the polar has no cm column)")
    else:
        line = f"{title}: {res.n} steps"
        if res.period:
            last = summary["last_cycle"]
            cm_text = f"CM min {last['cm_min']:.3f}" if has_cm else "no CM (the polar has no cm column)"
            line += f", last cycle CL max {last['cl_max']:.3f}, {cm_text}"
        click.echo(line)
    (stage / "metrics.json").write_text(json.dumps(_jsonable(summary), indent=2) + "\n")
    if no_plot:
        return False, None
    return False, _plot(res, stage, mathtext_safe(title), experiment=c.experiment, polar=c.polar).name


@main.command()
@click.option("--json", "as_json", is_flag=True, help="Print the registry as JSON.")
def models(as_json):
    """List the registered models with their references."""
    from .registry import list_models

    entries = list_models()
    from .recommended import recommended

    rec_name, rec_values = recommended()
    for e in entries:
        if e["name"] == rec_name:
            e["recommended"] = {"label": "default", "parameters": rec_values}
    if as_json:
        click.echo(json.dumps(entries, indent=2))
        return
    from .recommended import describe, recommended

    rec_name, _ = recommended()
    for e in entries:
        label = "" if e["provenance"] == "faithful" else f"  [{e['provenance']}]"
        mark = "*" if e["name"] == rec_name else " "
        click.echo(f"{mark}{e['name']:<22} {e['title']}{label}")
        for ref in e["references"]:
            click.echo(f"{'':<25}- {ref}")
    click.echo(
        f"\n* recommended (a case without [model], '--model default', '--models default'): {describe()}; chosen by "
        "cross-validation across airfoils (docs/crossval.md)"
    )


def _range_text(entry: dict) -> str:
    """The valid range of a parameter (:meth:`dynstall.models.base.Parameters.describe` entry) as text."""
    if entry["choices"] is not None:
        return "|".join(str(c).lower() if isinstance(c, bool) else str(c) for c in entry["choices"])
    lo, hi = entry["range"]
    if lo is None and hi is None:
        return ""
    if hi is None:
        return f"{'>' if entry.get('lo_open') else '>='} {lo:g}"
    if lo is None:
        return f"<= {hi:g}"
    return f"{'(' if entry.get('lo_open') else '['}{lo:g}, {hi:g}]"


def _value_text(value) -> str:
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def parameter_table(model: str, polar=None, mach: float | None = None) -> list[dict]:
    """Every parameter of ``model`` with the value it takes for ``polar``: name, value, default, unit, range, source
    (``"polar"`` when derived from the polar, else ``"default"``), aliases and meaning."""
    from .registry import build_model, get_model

    cls = get_model(model)
    values = build_model(cls, polar, mach=mach).parameters.to_dict()
    rows = []
    for entry in cls.Parameters.describe():
        name = entry["name"]
        derived = name in cls.schedule_fields or values[name] != entry["default"]
        rows.append(
            {
                "name": name,
                "value": values[name],
                "default": entry["default"],
                "unit": entry["unit"],
                "range": _range_text(entry),
                "source": "polar" if derived else "default",
                "aliases": entry["aliases"],
                "meaning": entry["doc"],
            }
        )
    return rows


@main.command()
@click.argument("model_name", metavar="MODEL")
@click.option(
    "--polar",
    "polar_file",
    default=None,
    type=click.Path(exists=True, dir_okay=False),
    help="Static polar the values are derived from (default: the shipped NACA 0012 M 0.3 polar).",
)
@click.option("--mach", type=float, default=None, help="Mach number (picks the member of a C81 polar family).")
@click.option("--json", "as_json", is_flag=True, help="Print the table as JSON.")
def params(model_name, polar_file, mach, as_json):
    """List every parameter of MODEL with the value it takes for a polar, unit, range, source and meaning.

    Names in the 'also' column (OpenFAST's T_f0, Cn1, UACutout, ...; other models' spellings) are accepted as
    aliases in case files, --set, parameter sets and 'fit --free'.
    """
    from .cases import shipped_data
    from .io import read_polar
    from .registry import get_model

    try:
        cls = get_model(model_name)
        path = Path(polar_file) if polar_file else shipped_data("naca0012_m03_static_polar.csv")
        rows = parameter_table(cls.name, read_polar(path), mach=mach)
    except DynstallError as exc:
        _fail(exc)
    if as_json:
        click.echo(json.dumps(_jsonable({"model": cls.name, "polar": str(path), "parameters": rows}), indent=2))
        return
    click.echo(
        f"{cls.name}: {cls.title}; values for polar {path.name}" + ("" if polar_file else " (give --polar FILE)")
    )
    width = max(len(r["name"]) for r in rows)
    click.echo(f"{'name':<{width}}  {'value':>12}  {'unit':<10} {'range':<22} {'from':<8} meaning")
    for r in rows:
        also = f" (also {', '.join(r['aliases'])})" if r["aliases"] else ""
        click.echo(
            f"{r['name']:<{width}}  {_value_text(r['value']):>12}  {r['unit']:<10} {r['range']:<22} "
            f"{r['source']:<8} {r['meaning']}{also}"
        )


def _write_openfast(members, out: Path, uamod: int) -> list[Path]:
    """AirfoilInfo files of ``members`` with the UA coefficients OpenFAST computes (one file per Mach number)."""
    from .io.openfast import UA_KEYS, write_airfoil_file
    from .openfast_ua import polar_coefficients

    files = []
    for p in members:
        target = out if len(members) == 1 else out.with_name(f"{out.stem}_M{p.mach:.3f}{out.suffix}")
        deg = polar_coefficients(p, uamod).summary_deg()
        files.append(write_airfoil_file(target, p, ua={k: deg[k] for k in UA_KEYS if k in deg}))
    return files


@main.command()
@click.argument("polar_file", type=click.Path(exists=True, dir_okay=False))
@click.option(
    "--write-openfast",
    "openfast_out",
    default=None,
    type=click.Path(dir_okay=False),
    metavar="OUT.dat",
    help="Write an AeroDyn (AirfoilInfo) airfoil file with the UA coefficient block computed as OpenFAST computes "
    "it (a C81 family: one file per Mach number, OUT_M0.300.dat, ...).",
)
@click.option(
    "--uamod",
    type=click.IntRange(2, 7),
    default=3,
    show_default=True,
    help="OpenFAST UAMod whose separation tables (Cl-based for 4 and 6, Cn-based otherwise) give alpha1, alpha2.",
)
def polar(polar_file, openfast_out, uamod):
    """Print the quantities derived from a static polar (alpha0, slopes, f = 0.7 angles, C_N1, fits)."""
    from .io import read_polar

    try:
        loaded = read_polar(polar_file)
        members = getattr(loaded, "polars", [loaded])  # a C81 file gives a polar family: one block per Mach number
        if openfast_out:
            files = _write_openfast(members, Path(openfast_out), uamod)
            click.echo(
                f"wrote {', '.join(str(f) for f in files)} (UA coefficients as OpenFAST computes them, UAMod {uamod})"
            )
            return
        for p in members:
            if len(members) > 1:
                click.echo(f"--- Mach {p.mach:g}")
            s = p.summary()
            for key, value in s.items():
                click.echo(f"{key:<18} {value:.6g}" if isinstance(value, float) else f"{key:<18} {value}")
            fit = p.fit_center_of_pressure()
            click.echo(f"{'K0, K1, K2, m':<18} {fit.k0:.5g}, {fit.k1:.5g}, {fit.k2:.5g}, {fit.m:g} (rms {fit.rms:.3g})")
            for side, label in ((+1, "positive"), (-1, "negative")):
                e = p.fit_f_exponential(side)
                click.echo(
                    f"{'f fit ' + label:<18} alpha1 {e.alpha1_deg:.4g} deg, S1 {e.s1_deg:.4g}"
                    f" deg, S2 {e.s2_deg:.4g} deg (rms {e.rms:.3g})"
                )
    except DynstallError as exc:
        _fail(exc)


@main.command()
@click.option(
    "--models",
    "model_specs",
    multiple=True,
    metavar="SPEC",
    help="Models (comma-separated or repeated); "
    "'name[key=value,...]' sets parameters, e.g. 'beddoes-leishman[vortex=false]'. Default: every model.",
)
@click.option(
    "--datasets",
    "dataset_names",
    multiple=True,
    metavar="NAME",
    help="Datasets (comma-separated or "
    "repeated): names in shared/data or folders of a user dataset (index.csv). Default: every one found.",
)
@click.option("--data", "data_dir", type=click.Path(file_okay=False), default=None, help="The shared/data folder.")
@click.option("--out", "out_dir", default="dynstall-validation", show_default=True, type=click.Path(file_okay=False))
@click.option("--quick", is_flag=True, help="A few cases per dataset and short runs (smoke test).")
@click.option("--cycles", type=int, default=None, help="Cycles of each sinusoidal motion (default 6; quick 3).")
@click.option("--steps-per-cycle", type=int, default=None, help="Time steps per cycle (default 720; quick 360).")
@click.option("--max-figures", type=int, default=None, help="Loop figures per dataset (default: every case).")
@click.option(
    "--cross-validate",
    "cross",
    type=click.Choice(["airfoil"]),
    default=None,
    help="Leave one airfoil out at a time: every choice (the recommended configuration 'default') is made on the "
    "other airfoils and scored on the one left out; writes OUT/crossval.csv and OUT/report.html.",
)
@click.option("--scheduler", default=None, help="Cross-validation on an existing Dask scheduler (address).")
@click.option("--workers", type=int, default=None, help="Cross-validation on a local Dask cluster of N processes.")
@click.option(
    "--restart", is_flag=True, help="Start afresh instead of resuming an interrupted run of the same models and cases."
)
def validate(
    model_specs, dataset_names, data_dir, out_dir, quick, cycles, steps_per_cycle, max_figures, cross, scheduler,
    workers, restart,
):  # fmt: skip
    """Run models on validation datasets; write OUT/metrics.csv and OUT/report.html.

    Finished runs are kept in OUT/metrics.csv.partial until all are done: an interrupted call leaves the previous
    metrics.csv and report.html as they were, and the same command resumes it (--restart starts afresh).
    With --cross-validate airfoil: the leave-one-airfoil-out table of the models, the recommended configuration
    ('default', chosen afresh on each training set) and the OpenFAST-equivalent peers.
    """
    from .validation.datasets import load_cases
    from .validation.report import parse_model_specs, run_validation, write_html

    def split(items):
        return [x.strip() for item in items for x in item.split(",") if x.strip()]

    if cross:
        return _cross_validate(split(model_specs), split(dataset_names), data_dir, out_dir, quick, cycles,
                               steps_per_cycle, scheduler, workers)  # fmt: skip
    if scheduler or workers:
        _fail(DynstallError("--scheduler and --workers apply to --cross-validate"))
    try:
        specs = parse_model_specs(list(model_specs))
        cases = load_cases(
            split(dataset_names) or None,
            data_dir,
            quick=quick,
            cycles=cycles or (3 if quick else 6),
            steps_per_cycle=steps_per_cycle or (360 if quick else 720),
        )
    except DynstallError as exc:
        _fail(exc)
    if not cases:
        _fail(DynstallError("no validation cases found: give --data DIR (the shared/data folder) or --datasets"))
    out = Path(out_dir)
    click.echo(f"{len(cases)} cases x {len(specs)} models -> {out / 'metrics.csv'}")

    def progress(done, total, rec):
        if rec.status != "ok" or done == total or done % 50 == 0:
            note = "" if rec.ok else f"  {rec.status.upper()}: {rec.error[:100]}"
            click.echo(f"[{done}/{total}] {rec.case.label} / {rec.spec.label}{note}")

    try:
        val = run_validation(cases, specs, out, progress=progress, resume=not restart)
    except KeyboardInterrupt:
        click.echo(
            f"interrupted: the finished runs are in {out / 'metrics.csv.partial'} (the same command resumes them); "
            f"{out / 'metrics.csv'} and {out / 'report.html'}, if any, are the previous run's",
            err=True,
        )
        sys.exit(130)
    resumed = sum(1 for r in val.records if r.row is not None)
    if resumed:
        click.echo(f"resumed {resumed} finished runs of an interrupted call (their loops are not drawn)")
    page = write_html(val, out / "report.html", max_figures=max_figures)
    failed = sum(1 for r in val.records if not r.ok)
    click.echo(f"wrote {out / 'metrics.csv'} and {page} ({len(val.records)} runs, {failed} failed)")


def _cross_validate(models, datasets, data_dir, out_dir, quick, cycles, steps_per_cycle, scheduler, workers):
    """``dynstall validate --cross-validate airfoil``."""
    from .recommended import DEFAULT_LABEL, PEERS
    from .validation.crossval import ALL, cross_validate, default_selector, format_rows, write_html
    from .validation.datasets import load_cases
    from .validation.report import parse_model_specs

    names = models or [DEFAULT_LABEL]
    want_default = DEFAULT_LABEL in names
    try:
        specs = parse_model_specs([n for n in names if n != DEFAULT_LABEL] + list(PEERS)) if names else []
        unique = list({s.label: s for s in specs}.values())
        selectors = [default_selector(quick=quick)] if want_default else []
        cyc, spc = cycles or (3 if quick else 6), steps_per_cycle or (360 if quick else 720)
        loader_args = (tuple(datasets), data_dir, cyc, spc, True)
        cases = load_cases(datasets or None, data_dir, quick=quick, cycles=cyc, steps_per_cycle=spc, extended=True)
    except DynstallError as exc:
        _fail(exc)
    if not cases:
        _fail(DynstallError("no validation cases found: give --data DIR (the shared/data folder) or --datasets"))
    n_runs = len(unique) + sum(len(sel.candidates) for sel in selectors)
    n_airfoils = len({c.airfoil for c in cases})
    click.echo(f"{len(cases)} cases on {n_airfoils} airfoils x {n_runs} configurations -> {out_dir}")
    client = cluster = None
    if scheduler or workers:
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - depends on the environment
            _fail(DynstallError("--scheduler/--workers need dask.distributed: pip install 'dynstall[dask]'"))
        if scheduler:
            client = Client(scheduler)
        else:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster)
    from tqdm.auto import tqdm

    bar = tqdm(total=n_runs, unit="config", desc="cross-validation")

    def progress(done, total, label):
        bar.n = done
        bar.set_postfix_str(label[-40:])
        bar.refresh()

    try:
        cv = cross_validate(
            cases, unique, selectors, out_dir, client=client, loader_args=loader_args if client else None,
            progress=progress,
        )  # fmt: skip
    except DynstallError as exc:
        _fail(exc)
    finally:
        bar.close()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    page = write_html(cv, Path(out_dir) / "report.html")
    click.echo(format_rows([r for r in cv.all_rows() if r.airfoil == ALL]))
    click.echo(f"wrote {Path(out_dir) / 'crossval.csv'} and {page} ({cv.seconds:.0f} s)")


def _pairs(items: tuple[str, ...], what: str) -> dict:
    out = {}
    for item in items:
        for part in item.split(","):
            if not part.strip():
                continue
            if "=" not in part:
                raise click.BadParameter(f"expected NAME=VALUE, got '{part.strip()}'", param_hint=what)
            key, raw = (s.strip() for s in part.split("=", 1))
            out[key] = raw
    return out


@main.command()
@click.option("--model", "model_name", required=True, help="Registry name of the model (see 'dynstall models').")
@click.option("--free", "free", required=True, multiple=True, metavar="NAMES", help="Parameters to fit, e.g. tp,tf.")
@click.option("--datasets", "dataset_names", multiple=True, metavar="NAME", help="Datasets or user folders.")
@click.option(
    "--cases",
    "case_patterns",
    multiple=True,
    metavar="PATTERN",
    help="Cases to fit (name or glob; repeatable). Default: every case of the datasets.",
)
@click.option("--check", "check_patterns", multiple=True, metavar="PATTERN", help="Cases to check, not fitted.")
@click.option("--bounds", "bounds", multiple=True, metavar="NAME=LO:HI", help="Bounds of free parameters.")
@click.option(
    "--weights",
    "weights",
    multiple=True,
    metavar="KEY=W",
    help="Weights: cl, cn, cm, cd, cc, mlos, dsaoa (default cl=1,cm=1,cd=1).",
)
@click.option("--set", "sets", multiple=True, metavar="NAME=VALUE", help="Fixed parameter overrides.")
@click.option("--data", "data_dir", type=click.Path(file_okay=False), default=None, help="The shared/data folder.")
@click.option("--out", "out_dir", default="dynstall-fit", show_default=True, type=click.Path(file_okay=False))
@click.option("--cycles", type=int, default=6, show_default=True, help="Cycles of each sinusoidal motion.")
@click.option("--steps-per-cycle", type=int, default=720, show_default=True)
def fit(
    model_name,
    free,
    dataset_names,
    case_patterns,
    check_patterns,
    bounds,
    weights,
    sets,
    data_dir,
    out_dir,
    cycles,
    steps_per_cycle,
):
    """Fit parameters of a model to measured cases; write OUT/parameters.toml (a parameter set for
    'dynstall run'), OUT/fit_report.md (before/after, fit and check cases) and OUT/fit_loops.png."""
    from .calibrate import run_fit, select_cases
    from .validation.datasets import load_cases

    try:
        names = [x.strip() for item in dataset_names for x in item.split(",") if x.strip()]
        cases = load_cases(names or None, data_dir, cycles=cycles, steps_per_cycle=steps_per_cycle)
        fit_cases = select_cases(cases, case_patterns) if case_patterns else cases
        check_cases = select_cases(cases, check_patterns) if check_patterns else []
        bnd = {}
        for key, raw in _pairs(bounds, "--bounds").items():
            try:
                lo, hi = (float(v) for v in raw.split(":"))
            except ValueError:
                raise click.BadParameter(f"expected NAME=LO:HI, got '{key}={raw}'", param_hint="--bounds") from None
            bnd[key] = (lo, hi)
        wts = {}
        for key, raw in _pairs(weights, "--weights").items():
            try:
                wts[key] = float(raw)
            except ValueError:
                raise click.BadParameter(
                    f"weight {key} must be a number, got '{raw}'", param_hint="--weights"
                ) from None
        free_names = [x.strip() for item in free for x in item.split(",") if x.strip()]
        with staged_outputs(out_dir, ("parameters.toml", "fit_report.md", "fit_loops.png")) as stage:
            run = run_fit(
                model_name,
                fit_cases,
                free_names,
                check_cases=check_cases,
                out_dir=stage,
                weights=wts or None,
                bounds=bnd or None,
                fixed=_parse_sets(sets) or None,
            )
        run.files = {k: Path(out_dir) / p.name for k, p in run.files.items()}  # where they are now
    except DynstallError as exc:
        _fail(exc)
    r = run.result
    click.echo(
        f"fit of {r.model} on {len(r.cases)} case(s): cost {r.cost_initial:.5g} -> {r.cost:.5g}, "
        f"{r.nfev} evaluations, converged: {r.success}"
    )
    for n in r.free:
        lo, hi = r.ci95[n]
        click.echo(f"  {n:<12} {r.initial[n]:10.4g} -> {r.values[n]:10.4g}   95 % [{lo:.4g}, {hi:.4g}]")
    click.echo(f"wrote {', '.join(str(p) for p in run.files.values())}")


@main.command()
@click.argument("case", type=click.Path(dir_okay=False))
@click.option("--model", "model_name", default=None, help="Dynamic stall model (registry name) or 'static'.")
@click.option("--out", "out_dir", default="dynstall-rotor", show_default=True, type=click.Path(file_okay=False))
@click.option("--no-plot", is_flag=True, help="Skip the disk plots.")
def rotor(case, model_name, out_dir, no_plot):
    """Trim and solve the rotor of CASE (a rotor TOML file, see dynstall.rotor.config) with its model.

    Writes OUT/maps.csv (disk maps of the reference blade: alpha, Mach, C_N, C_M, C_N M^2, C_M M^2, ...),
    OUT/blade.csv (flapping and loads by azimuth), OUT/history.csv, OUT/summary.json, OUT/rotor.nc (when h5netcdf
    is installed: the netcdf extra) and the disk plots OUT/disk_cnm2.png, OUT/disk_cmm2.png.
    """
    from .rotor import load_rotor_case

    try:
        c = load_rotor_case(case)
        name = model_name or c.model
        with compile_notice(name):
            res = c.run(model=model_name)
    except DynstallError as exc:
        _fail(exc)
    out = Path(out_dir)
    names = ("maps.csv", "blade.csv", "history.csv", "summary.json", "rotor.nc", "disk_cnm2.png", "disk_cmm2.png")
    with staged_outputs(out, names) as stage:  # every file of this run, or (interrupted) the previous ones
        files = res.to_csv(stage)
        try:
            files.append(res.to_netcdf(stage / "rotor.nc"))
        except ImportError:
            pass
        if not no_plot:
            for name, mean_removed in (("cnm2", False), ("cmm2", True)):
                res.plot_disk(name, mean_removed=mean_removed, path=stage / f"disk_{name}.png")
                files.append(stage / f"disk_{name}.png")
    files = [out / p.name for p in files]
    co, ctl = res.coefficients, res.controls
    missed = res.trim.get("missed") or []
    status = f"{res.trim.get('status')}"
    if res.trim.get("limited_by"):
        status += f" by {res.trim['limited_by']}"
    status += f" (missed: {', '.join(missed)})" if missed else ""
    click.echo(
        f"{res.metadata['rotor']}, model {res.metadata['model']}, inflow {res.metadata['inflow_model']}: trim "
        f"{status}; C_T/sigma {co['ct_sigma']:.4f}, power {co['power_w'] / 1e3:.1f} kW; controls "
        f"theta75 {ctl.theta75_deg:.2f}, theta1c {ctl.theta1c_deg:.2f}, theta1s {ctl.theta1s_deg:.2f} deg; flapping "
        f"beta0 {res.flapping['beta0_deg'][0]:.2f}, beta1c {res.flapping['beta1c_deg'][0]:.2f}, "
        f"beta1s {res.flapping['beta1s_deg'][0]:.2f} deg; periodic: {res.converged} after {len(res.history)} revs"
    )
    click.echo(f"wrote {', '.join(str(p) for p in files)}")


@main.command()
@click.option("--model", "model_name", default="beddoes-leishman", show_default=True, help="Registry name.")
@click.option("--sections", default=1000, show_default=True, type=click.IntRange(min=1), help="Sections N.")
@click.option("--steps", default=10_000, show_default=True, type=click.IntRange(min=8), help="Time steps T.")
@click.option("--repeats", default=5, show_default=True, type=click.IntRange(min=1), help="Timed repeats.")
@click.option("--serial", is_flag=True, help="One thread (default: numba's threads over sections when N > 1).")
@click.option("--baseline", is_flag=True, help="Also time simulate() per section: interpreted and compiled loops.")
@click.option(
    "--kernel",
    type=click.Choice(["auto", "simd", "generic"]),
    default="auto",
    show_default=True,
    help="Batch kernel: vectorised across sections (simd, Leishman-Beddoes), generated around the model's step "
    "(generic), or simd where it applies (auto).",
)
@click.option("--json", "as_json", is_flag=True, help="End with one line: the record as a JSON object.")
def bench(model_name, sections, steps, repeats, serial, baseline, kernel, as_json):
    """Time the batch kernel on a stall cycle with time-varying speed (microseconds per section-step).

    The median of the repeats is reported, compilation (or loading the disk cache) separately; see
    benchmarks/README.md for the case and the results.
    """
    from .kernels.bench import bench as run_bench
    from .kernels.bench import bench_simulate

    try:
        with compile_notice(model_name):
            rec = run_bench(
                model_name, sections, steps, repeats=repeats, parallel=False if serial else None, kernel=kernel
            )
        if baseline:
            py = bench_simulate(model_name, steps=min(steps, 2000), engine="python", repeats=1)
            nb = bench_simulate(model_name, steps=min(steps, 10_000), engine="numba", repeats=3)
            rec["baseline_python_us_per_step"] = py["us_per_step"]
            rec["baseline_simulate_numba_us_per_step"] = nb["us_per_step"]
            rec["speedup_vs_python"] = py["us_per_step"] / rec["us_per_section_step"]
    except DynstallError as exc:
        _fail(exc)
    m = rec["machine"]
    click.echo(
        f"{rec['model']}: {rec['sections']} sections x {rec['steps']} steps, "
        f"{rec['us_per_section_step']:.4g} us/section-step ({rec['kernel']} kernel, median of {rec['repeats']}; "
        "compile/load "
        f"{rec['compile_s']:.2f} s; {m['cpu']}, {m['numba_threads']} threads, load {m['load_average_1min']})"
    )
    if baseline:
        click.echo(
            f"  per-section simulate(): interpreted {rec['baseline_python_us_per_step']:.4g} us/step, compiled "
            f"{rec['baseline_simulate_numba_us_per_step']:.4g} us/step; batch speed-up over the interpreted "
            f"loop {rec['speedup_vs_python']:.0f}x"
        )
    if as_json:
        click.echo(json.dumps(_jsonable(rec)))


@main.command()
@click.argument("sweep_file", type=click.Path(exists=True, dir_okay=False))
@click.option("--scheduler", default=None, metavar="ADDRESS", help="Existing Dask scheduler (used unchanged).")
@click.option("--workers", default=None, type=click.IntRange(min=1), help="Local cluster size (default: cores).")
@click.option("--limit", default=None, type=click.IntRange(min=0), help="Run at most this many new cases.")
@click.option("--no-progress", is_flag=True, help="No progress bar.")
@click.option("--out", "out_dir", default=None, type=click.Path(file_okay=False), help="Folder of the results table.")
@click.option("--restart", is_flag=True, help="Start the results table afresh (discard its rows).")
def sweep(sweep_file, scheduler, workers, limit, no_progress, out_dir, restart):
    """Run the cases of SWEEP_FILE on Dask; finished cases go to the results table at once.

    An interrupted sweep resumes where it stopped (torn rows, rows of cases no longer in the sweep and cases
    lost to the cluster are run again); failing cases are recorded with their error.  The file format is in
    examples/sweep_*.toml and the dynstall.sweep docstring.
    """
    from .sweep import run_sweep

    try:
        rep = run_sweep(
            sweep_file,
            scheduler=scheduler,
            workers=workers,
            limit=limit,
            progress=not no_progress,
            out=out_dir,
            restart=restart,
        )
    except (DynstallError, ImportError) as exc:
        _fail(exc)
    done = rep.skipped + rep.ran - rep.retry
    click.echo(
        f"{rep.output}: {done} of {rep.total} cases done ({rep.ran} run now, {rep.skipped} already there, "
        f"{rep.failed} failed now"
        + (f", {rep.retry} lost to the cluster" if rep.retry else "")
        + (f"; {rep.dropped} stale or torn rows dropped" if rep.dropped else "")
        + ")"
        + ("" if rep.complete else "; run again to continue")
    )


if __name__ == "__main__":  # pragma: no cover
    main()
