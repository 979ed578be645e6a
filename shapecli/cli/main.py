"""The shapecli command line (the only module that prints).

Exit codes: 0 success; 1 the design was made but fails its checks; 2 the task cannot be
used (bad file, bad values, or constraints no shape can meet), nothing written.
"""

from __future__ import annotations

import math
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from shapecli import __version__

app = typer.Typer(
    name="shapecli",
    help=(
        "Shape for contact: compute the shape of a rigid finger, gripper jaw or cam from the "
        "contacts it must make, for a known 1-DOF mechanism (Rodriguez, CMU 2013)."
    ),
    no_args_is_help=True,
    rich_markup_mode="markdown",
    add_completion=True,
    pretty_exceptions_enable=False,
)

EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2


OutOption = Annotated[
    Path | None, typer.Option("--out", "-o", help="Output folder (default: out/NAME).")
]
QuietOption = Annotated[bool, typer.Option("--quiet", "-q", help="Print only problems.")]
JsonOption = Annotated[
    bool, typer.Option("--json", help="Machine-readable JSON on stdout instead of the report.")
]
VerboseOption = Annotated[bool, typer.Option("--verbose", "-v", help="More detail in the report.")]


def _emit_json(data) -> None:
    import json

    typer.echo(json.dumps(data, indent=1, default=str))


class Units(StrEnum):
    mm = "mm"
    inch = "in"


class Method(StrEnum):
    exact = "exact"
    field = "field"


class Interpolation(StrEnum):
    rbf = "rbf"
    linear = "linear"


def _version(value: bool) -> None:
    if value:
        typer.echo(f"shapecli {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool,
        typer.Option("--version", callback=_version, is_eager=True, help="Print the version."),
    ] = False,
) -> None:
    pass


def _fail(message: str, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    typer.echo(message, err=True)
    return typer.Exit(code)


def _load(path: Path):
    from shapecli.errors import TaskError
    from shapecli.config.task import load_task

    try:
        return load_task(path)
    except TaskError as e:
        raise _fail(str(e)) from None


@app.command()
def synth(
    task_file: Annotated[Path, typer.Argument(help="Task file (YAML), see DESIGN.md §3.")],
    out: OutOption = None,
    method: Annotated[
        Method,
        typer.Option(
            "--method",
            help="exact: the ODE solver (default); field: the thesis's loci -> vector field "
            "-> integral curve method (§7.1), for comparison.",
        ),
    ] = Method.exact,
    field_interp: Annotated[
        Interpolation,
        typer.Option("--field-interp", help="How --method field interpolates the loci."),
    ] = Interpolation.rbf,
    no_export: Annotated[
        bool, typer.Option("--no-export", help="Write design.json only, skip the task's exports.")
    ] = False,
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Synthesise the effector's shape for a task, verify it and write OUT/design.json.

    The shape is found exactly (an ODE for the configuration t(l) at which each contact is
    made) and then checked independently: for every contact, the configuration at which the
    produced profile passes through the contact point and the normal error there.
    """
    import time

    started = time.perf_counter()
    task = _load(task_file)
    loaded = time.perf_counter()
    design = _synthesize(task, method.value, field_interp.value)
    solved = time.perf_counter()
    out_dir = out if out is not None else Path("out") / task.name
    if task.hand is not None:
        _synth_hand(task, design, out_dir, no_export, quiet, json_out, solved - started)
        return
    design_dict = design.to_dict()
    files = {"design.json": design.to_json(design_dict).encode()}
    formats = [] if no_export else task.model.export.formats
    if formats:
        files.update(
            _export_files(
                task.source,
                design_dict,
                task.model.export.part,
                formats,
                None,
                task.model.export.annotate,
            )
        )
    written = _write_all(out_dir, files)
    finished = time.perf_counter()
    if json_out:
        _emit_json(
            {
                "task": task.name,
                "source": task.source,
                "checks": design_dict["checks"],
                "families": [{"name": f.name, "samples": len(f.l)} for f in design.families],
                "written": [str(p) for p in written],
                "time_s": {
                    "load": loaded - started,
                    "synthesis": solved - loaded,
                    "write": finished - solved,
                },
            }
        )
    elif not quiet:
        typer.echo(_summary(task, design))
        if verbose:
            typer.echo(
                f"  times: load {loaded - started:.3f} s, synthesis + check "
                f"{solved - loaded:.3f} s, exports + write {finished - solved:.3f} s"
            )
            for fam in design.families:
                for i in range(len(fam.l)):
                    typer.echo(
                        f"    {fam.name}[{i}] t = {_fmt_t(design, fam.t[i])}  "
                        f"normal err {fam.normal_error_deg[i]:.2e} deg  "
                        f"position err {fam.position_error[i]:.2e}  "
                        f"crossings {fam.crossings[i]}"
                    )
        for path in written:
            typer.echo(f"wrote {path}")
    if not design.passed:
        raise _fail(
            f"{task.source}: design fails its checks (see warnings above)", EXIT_CHECK_FAILED
        )


@app.command()
def export(
    design_file: Annotated[Path, typer.Argument(help="A design.json written by synth.")],
    svg: Annotated[bool, typer.Option("--svg", help="SVG outline in true units.")] = False,
    dxf: Annotated[bool, typer.Option("--dxf", help="DXF outline on named layers.")] = False,
    stl: Annotated[bool, typer.Option("--stl", help="Binary STL of the plate.")] = False,
    three_mf: Annotated[bool, typer.Option("--3mf", help="3MF of the plate.")] = False,
    step: Annotated[
        bool, typer.Option("--step", help="STEP B-rep solid (needs shapecli[step]).")
    ] = False,
    annotate: Annotated[
        bool, typer.Option("--annotate", help="SVG: mark each family's contacts (not for cutting).")
    ] = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
    out: OutOption = None,
    units: Annotated[
        Units | None,
        typer.Option("--units", help="Convert to these units (default: the design's)."),
    ] = None,
    quiet: QuietOption = False,
) -> None:
    """Write a design's part (the profile closed into a plate, with a hub and bore at a
    revolute joint or a mounting flange otherwise) as SVG, DXF, STL, 3MF and STEP.

    Without a format flag it writes the formats the task asked for, or all of them. The
    part's dimensions come from the task's `export.part` section (stored in design.json).
    """
    import json

    import numpy as np

    from shapecli.config.task import EXPORT_FORMATS, PartModel

    source = str(design_file)
    try:
        design = json.loads(design_file.read_text(encoding="utf-8"))
        part_model = PartModel.model_validate(design.get("export", {}).get("part", {}))
        asked = design.get("export", {}).get("formats") or list(EXPORT_FORMATS)
        design["profile"], design["mechanism"], design["units"], design["name"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise _fail(f"{source}: not a shapecli design file ({e})") from None
    flags = {"svg": svg, "dxf": dxf, "stl": stl, "3mf": three_mf, "step": step}
    formats = [f for f, on in flags.items() if on] or asked
    out_dir = out if out is not None else design_file.parent
    files = _export_files(
        source,
        design,
        part_model,
        formats,
        units.value if units else None,
        annotate or design.get("export", {}).get("annotate", False),
    )
    written = _write_all(out_dir, files)
    if json_out:
        _emit_json({"written": [str(p) for p in written]})
    elif not quiet:
        if verbose:
            from shapecli.export import part_for_design

            part, part_units = part_for_design(design, part_model, units.value if units else None)
            lo, hi = np.concatenate(part.polygons).min(0), np.concatenate(part.polygons).max(0)
            typer.echo(
                f"part: {hi[0] - lo[0]:.4g} x {hi[1] - lo[1]:.4g} x {part.thickness:.4g} "
                f"{part_units}, area {part.area:.6g}, volume "
                f"{part.area * part.thickness:.6g} {part_units}^3, "
                f"{len(part.polygons)} contour(s)"
            )
        for path in written:
            typer.echo(f"wrote {path}")


@app.command()
def check(
    design_file: Annotated[Path, typer.Argument(help="A design.json written by synth.")],
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Re-run the first-contact check of a design from its file alone.

    For every object instance the design lists under `targets` (the sampled objects and
    those between them, for each finger), close the finger from t_min until it first
    touches the object and compare the contact with the planned one. `synth` runs the same
    check at its end; this command lets anyone re-check a design file. A hand design
    (spatial) is re-checked from its joint, surface spline and objects: spheres, upright
    cylinders and pinched prisms. Exit 0 when every object gets its planned first contact,
    1 otherwise, 2 for a file that is not a design.
    """
    import json

    from shapecli.errors import ShapeError
    from shapecli.checks.grasp import check_design_file, summarize

    source = str(design_file)
    try:
        design = json.loads(design_file.read_text(encoding="utf-8"))
        if isinstance(design, dict) and design.get("hand") is not None:
            from shapecli.checks.recheck import check_hand_design_file

            _report_hand_check(
                source, design, check_hand_design_file(design), quiet, json_out, verbose
            )
            return
        checks = check_design_file(design)
    except ShapeError as e:
        raise _fail(f"{source}: {e}") from None
    except (OSError, ValueError, KeyError, TypeError, IndexError) as e:
        raise _fail(f"{source}: not a shapecli design file ({type(e).__name__}: {e})") from None
    failed = sum(not c.ok for c in checks)
    if json_out:
        _emit_json(
            {
                "design": source,
                "passed": failed == 0,
                "summary": summarize(checks),
                "first_contact": [
                    c.to_dict(_angular(design)) for c in checks if verbose or not c.ok
                ],
            }
        )
    elif not quiet:
        if not checks:
            typer.echo(f"{source}: the design has no targets, so there is nothing to close on")
        else:
            typer.echo(
                f"{design.get('name', source)}: first-contact check of {len(checks)} objects"
            )
            table = _first_contact_table(checks, design.get("units", ""), verbose, _angular(design))
            typer.echo("\n".join(table))
    if failed:
        raise _fail(f"{source}: {failed} objects fail their first contact", EXIT_CHECK_FAILED)


def _report_hand_check(source: str, design: dict, checks, quiet, json_out, verbose) -> None:
    """`check` on a hand design: the table, and how the re-run compares with the file."""
    import math

    from shapecli.synth.hand import summary_rows

    recorded = {
        (o["family"], i): o.get("t_deg")
        for t in design.get("targets", [])
        for i, o in enumerate(t["objects"])
    }
    seen: dict[str, int] = {}
    drift = 0.0
    for c in checks:
        i = seen.get(c.family, 0)
        seen[c.family] = i + 1
        before = recorded.get((c.family, i))
        if before is not None and math.isfinite(c.t):
            drift = max(drift, abs(math.degrees(c.t) - before))
    failed = sum(not c.ok for c in checks)
    if json_out:
        _emit_json(
            {
                "design": source,
                "passed": failed == 0,
                "summary": summary_rows(checks),
                "max_t_change_deg": drift,
                "first_contact": [c.to_dict() for c in checks if verbose or not c.ok],
            }
        )
    elif not quiet:
        u = design.get("units", "")
        typer.echo(
            f"{design.get('name', source)}: first-contact check of {len(checks)} objects "
            f"re-run from the file (first-touch t within {drift:.2g} deg of the file's)"
        )
        typer.echo("\n".join(_hand_contact_table(checks, u, verbose)))
    if failed:
        raise _fail(f"{source}: {failed} objects fail their first contact", EXIT_CHECK_FAILED)


def _angular(design: dict) -> bool:
    from shapecli.config.task import ANGULAR_MECHANISMS

    return design["mechanism"]["type"] in ANGULAR_MECHANISMS


def _export_files(
    source: str, design: dict, part_model, formats, units, annotate: bool = False
) -> dict[str, bytes]:
    """Every requested export of a design, in memory (nothing written if one fails)."""
    from shapecli.errors import ShapeError
    from shapecli.export import export_files

    try:
        return export_files(design, part_model, formats, units, annotate)
    except ShapeError as e:
        raise _fail(f"{source}: {e}") from None


def _write_all(out_dir: Path, files: dict[str, bytes]) -> list[Path]:
    from shapecli.app.files import write_atomic

    try:
        return [write_atomic(out_dir / name, data) for name, data in files.items()]
    except OSError as e:
        raise _fail(f"{out_dir}: cannot write there: {e.strerror or e}") from None


@app.command()
def plot(
    task_file: Annotated[Path, typer.Argument(help="Task file (YAML).")],
    out: OutOption = None,
    formats: Annotated[
        str, typer.Option("--formats", help="Comma-separated image formats.")
    ] = "png,svg",
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Draw the mechanism, the loci of the contacts and the synthesised shape.

    Writes OUT/NAME-motion (motion field slices and orbits, thesis Fig. 11-12),
    OUT/NAME-loci (loci in orbit space, Fig. 14), OUT/NAME-shape (the profile over the
    loci, Fig. 25) and OUT/NAME-contacts (the effector moved to make its contacts), each as
    PNG and SVG.
    """
    from shapecli.plot.planar import figures

    kinds = [f.strip().lower() for f in formats.split(",") if f.strip()]
    bad = [f for f in kinds if f not in ("png", "svg", "pdf")]
    if bad or not kinds:
        raise _fail(f"--formats: {formats!r}; expected a comma-separated list of png, svg, pdf")
    task = _load(task_file)
    design = _synthesize(task)
    out_dir = out if out is not None else Path("out") / task.name
    written = []
    for name, fig in figures(task, design).items():
        written += _save_figure(fig, out_dir, f"{task.name}-{name}", kinds)
    if json_out:
        _emit_json({"written": [str(p) for p in written]})
    elif not quiet:
        if verbose:
            typer.echo(_summary(task, design))
        for path in written:
            typer.echo(f"wrote {path}")


@app.command()
def stability(
    task_file: Annotated[Path, typer.Argument(help="Task file with a grasp_stability section.")],
    out: OutOption = None,
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Grasp energy U(x) of eq. (16) against the disk's position (thesis §7.2, Fig. 26).

    Synthesises the fingers, closes them on disks across the designed range (first-contact
    simulation) for the designed and for straight fingers on the same mechanism, prints
    the energy wells and writes OUT/NAME-stability.json and OUT/NAME-stability.png/.svg.
    """
    import json

    import numpy as np

    from shapecli.errors import ShapeError
    from shapecli.app.files import write_atomic
    from shapecli.checks.stability import study as stability_study

    task = _load(task_file)
    if task.model.grasp_stability is None:
        raise _fail(f"{task.source}: grasp_stability: missing; this command needs that section")
    design = _synthesize(task)
    try:
        result = stability_study(task, design)
    except ShapeError as e:
        raise _fail(_locate(task, e)) from None
    out_dir = out if out is not None else Path("out") / task.name
    curves = (result.designed, result.straight)
    payload = {
        "name": task.name,
        "mechanism": task.model.mechanism.type,
        "x": result.designed.x.tolist(),
        "curves": [
            {
                "label": c.label,
                "energy": c.energy.tolist(),
                "theta_right": c.theta_right.tolist(),
                "curvature": c.curvature(),
                "rise_at_0.1": c.rise(0.1),
                "minimum_x": c.minimum_x,
            }
            for c in curves
        ],
    }
    written = [write_atomic(out_dir / f"{task.name}-stability.json", json.dumps(payload, indent=1))]
    written += _save_figure(
        _stability_figure(task, result), out_dir, f"{task.name}-stability", ("png", "svg")
    )
    if json_out:
        _emit_json({**payload, "written": [str(p) for p in written]})
        return
    if quiet:
        return
    typer.echo(f"{task.name}: grasp energy U(x) of eq. (16), {task.model.mechanism.type} fingers")
    typer.echo(
        f"  {'fingers':<20}{'minimum at x':>14}{'U at x=0':>12}{chr(85) + chr(39) * 2 + '(0)':>10}"
        f"{'U(+-0.1) - U(0)':>18}"
    )
    for c in curves:
        u0 = float(np.interp(0.0, c.x, c.energy))
        typer.echo(
            f"  {c.label:<20}{c.minimum_x:>14.3g}{u0:>12.3g}{c.curvature():>10.3f}"
            f"{c.rise(0.1):>18.4f}"
        )
    typer.echo(
        f"  designed / straight: curvature x{curves[0].curvature() / curves[1].curvature():.2f}, "
        f"rise x{curves[0].rise(0.1) / curves[1].rise(0.1):.2f}"
    )
    if verbose:
        typer.echo(f"  {'x':>8}{'U designed':>14}{'U straight':>14}")
        for k in range(0, len(result.designed.x), 10):
            typer.echo(
                f"  {result.designed.x[k]:>8.3f}{result.designed.energy[k]:>14.5f}"
                f"{result.straight.energy[k]:>14.5f}"
            )
    for path in written:
        typer.echo(f"wrote {path}")


def _stability_figure(task, result):
    from shapecli.plot.planar import _pyplot

    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    for c, style in zip((result.designed, result.straight), ("-", "--"), strict=True):
        ax.plot(c.x, c.energy, style, lw=2, label=f"{c.label} (U''(0) = {c.curvature():.2f})")
    ax.set_xlabel("disk position x (palm radius = 1)")
    ax.set_ylabel("grasp energy U, zeroed at its minimum")
    ax.set_title(f"{task.name}: grasp energy of eq. (16), {task.model.mechanism.type} fingers")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return fig


@app.command()
def batch(
    specs: Annotated[
        list[str], typer.Argument(help="Task folders, globs, task files or .txt lists of them.")
    ],
    out: Annotated[
        Path, typer.Option("--out", "-o", help="Output root: OUT/NAME/ per task.")
    ] = Path("out"),
    jobs: Annotated[int, typer.Option("--jobs", "-j", min=1, help="Worker processes.")] = 1,
    sweep: Annotated[
        list[str] | None,
        typer.Option("--sweep", help="key=start:stop:count, repeatable: a grid of variants."),
    ] = None,
    rank_by: Annotated[
        str, typer.Option("--rank-by", help="Summary order: task, max_normal_error_deg, time_s.")
    ] = "task",
    changed_only: Annotated[
        bool, typer.Option("--changed-only", help="Skip tasks unchanged since the last run.")
    ] = False,
    junit: Annotated[
        Path | None, typer.Option("--junit", help="Also write a JUnit XML report here.")
    ] = None,
    no_export: Annotated[bool, typer.Option("--no-export", help="design.json only.")] = False,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Run on a Dask cluster (tcp://HOST:8786); needs shapecli[distributed]. "
            "Default: a local process pool.",
        ),
    ] = None,
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Synthesise, check and export many tasks in parallel; write OUT/summary.json.

    Exit code 0 when every task passes, 1 when any fails its checks, 2 when any task file
    cannot be used (the others still run). Each task's outputs land atomically in
    OUT/NAME/. Interrupted (Ctrl-C), it keeps the finished tasks, lists the rest as not
    run in summary.json, and exits 130; a rerun with --changed-only completes them.
    """
    import json

    from shapecli import __version__
    from shapecli.app.batch import (
        TaskResult,
        collect_tasks,
        expand_sweeps,
        junit_xml,
        run_task,
        task_hash,
    )
    from shapecli.app.files import write_atomic

    if rank_by not in ("task", "max_normal_error_deg", "time_s"):
        raise _fail(f"--rank-by: {rank_by!r}; expected task, max_normal_error_deg or time_s")
    paths = collect_tasks(specs)
    if not paths:
        raise _fail(f"{' '.join(specs)}: no task files found")
    items, results = [], []
    stems = [p.stem for p in paths]
    for path in paths:
        # OUT/NAME: the file's stem, or parent-stem where two files share a stem
        name = path.stem if stems.count(path.stem) == 1 else f"{path.parent.name}-{path.stem}"
        try:
            text = path.read_text(encoding="utf-8")
            items += expand_sweeps(name, str(path), text, sweep or [])
        except (OSError, UnicodeDecodeError) as e:
            results.append(TaskResult(path.stem, str(path), "error", "", f"{path}: {e}"))
        except ValueError as e:
            raise _fail(str(e)) from None
    previous = {}
    summary_path = out / "summary.json"
    if changed_only and summary_path.exists():
        try:
            old = json.loads(summary_path.read_text())
            previous = {t["task"]: t for t in old.get("tasks", [])}
        except (OSError, ValueError):
            previous = {}
    todo = []
    for item in items:
        before = previous.get(item.name)
        if (
            before
            and before.get("hash") == task_hash(item.text)
            and before["status"] in ("passed", "skipped")
        ):
            skipped = TaskResult(**{**before, "status": "skipped"})
            results.append(skipped)
        else:
            todo.append(item)
    progress = _BatchProgress(len(todo), quiet or json_out)
    not_run: list[str] = []
    interrupted = False
    try:
        if scheduler is not None:
            results += _run_on_cluster(scheduler, todo, str(out), not no_export, progress)
        elif jobs == 1:
            for item in todo:
                progress.start(item.name)
                results.append(run_task(item, str(out), not no_export))
                progress.done(results[-1])
        else:
            results += _run_in_pool(jobs, todo, str(out), not no_export, progress)
    except _Interrupted as e:
        interrupted = True
        results += e.finished
    except KeyboardInterrupt:
        interrupted = True
    finally:
        progress.close()
    if interrupted:
        finished = {r.task for r in results}
        not_run = [item.name for item in todo if item.name not in finished]
    key = {
        "task": lambda r: r.task,
        "max_normal_error_deg": lambda r: (
            r.max_normal_error_deg is None,
            r.max_normal_error_deg or 0.0,
        ),
        "time_s": lambda r: r.time_s,
    }[rank_by]
    results.sort(key=key)
    summary = {
        "shapecli_version": __version__,
        "tasks": [r.to_dict() for r in results],
        "not_run": not_run,
        "interrupted": interrupted,
    }
    write_atomic(summary_path, json.dumps(summary, indent=1) + "\n")
    if junit is not None:
        write_atomic(junit, junit_xml(results, not_run))
    if json_out:
        _emit_json(summary)
    elif not quiet:
        typer.echo(_batch_table(results, not_run, verbose))
        typer.echo(f"wrote {summary_path}" + (f" and {junit}" if junit else ""))
    for r in results:
        if r.status in ("error", "failed"):
            typer.echo(r.message.splitlines()[0] if r.message else r.task, err=True)
    if interrupted:
        raise typer.Exit(130)
    statuses = {r.status for r in results}
    if "error" in statuses:
        raise typer.Exit(EXIT_BAD_INPUT)
    if "failed" in statuses:
        raise typer.Exit(EXIT_CHECK_FAILED)


class _Interrupted(Exception):
    def __init__(self, finished) -> None:
        super().__init__("interrupted")
        self.finished = finished


def _ignore_sigint() -> None:
    """Pool workers leave Ctrl-C to the parent, which lets running tasks finish."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _run_in_pool(jobs, todo, out_root, export, progress):
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # Import the heavy modules once here: forked workers inherit them instead of each
    # importing scipy, manifold3d and friends again.
    import shapecli.export  # noqa: F401
    import shapecli.synth  # noqa: F401
    import shapecli.checks.local  # noqa: F401
    from shapecli.app.batch import run_task

    results = []
    pool = ProcessPoolExecutor(max_workers=jobs, initializer=_ignore_sigint)
    futures = [pool.submit(run_task, item, out_root, export) for item in todo]
    try:
        for future in as_completed(futures):
            results.append(future.result())
            progress.done(results[-1])
    except KeyboardInterrupt:
        for future in futures:
            future.cancel()
        pool.shutdown(wait=True)  # running tasks finish and land; queued ones do not start
        seen = {r.task for r in results}
        late = [f.result() for f in futures if f.done() and not f.cancelled()]
        raise _Interrupted(results + [r for r in late if r.task not in seen]) from None
    pool.shutdown(wait=True)
    return results


def _run_on_cluster(address, todo, out_root, export, progress):
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise _fail(
            "--scheduler needs dask.distributed: pip install 'shapecli[distributed]'"
        ) from None
    from shapecli.app.batch import run_task

    results = []
    try:
        client = Client(address, timeout="3s")
    except OSError as e:
        raise _fail(f"--scheduler {address}: cannot connect ({e})") from None
    with client:
        futures = client.map(run_task, todo, out_root=out_root, export=export, pure=False)
        try:
            for future in as_completed(futures):
                results.append(future.result())
                progress.done(results[-1])
        except KeyboardInterrupt:
            client.cancel(futures)
            raise _Interrupted(results) from None
    return results


class _BatchProgress:
    """A rich progress bar on a terminal, plain lines otherwise (CI logs)."""

    def __init__(self, total: int, quiet: bool) -> None:
        import sys

        self.total, self.count, self.failed, self.quiet = total, 0, 0, quiet
        self.bar = None
        if not quiet and sys.stdout.isatty() and total:
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeRemainingColumn,
            )

            self.bar = Progress(
                TextColumn("{task.description}"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("failed: {task.fields[failed]}"),
                TimeRemainingColumn(),
            )
            self.bar.start()
            self.task = self.bar.add_task("batch", total=total, failed=0)

    def start(self, name: str) -> None:
        if self.bar is not None:
            self.bar.update(self.task, description=name)

    def done(self, result) -> None:
        self.count += 1
        self.failed += result.status in ("failed", "error")
        if self.bar is not None:
            self.bar.update(self.task, advance=1, failed=self.failed, description=result.task)
        elif not self.quiet:
            typer.echo(
                f"[{self.count}/{self.total}] {result.status:<7} {result.task} "
                f"({result.time_s:.2f} s)"
            )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _batch_table(results, not_run, verbose: bool = False) -> str:
    rows = [
        f"  {'task':<40}{'status':<9}{'max normal err':>16}{'first contact':>15}"
        f"{'time':>8}  outputs"
    ]
    for r in results:
        err = f"{r.max_normal_error_deg:.2e} deg" if r.max_normal_error_deg is not None else "-"
        if r.first_contact_checked == 0:
            first = "no targets"
        else:
            bad = r.first_contact_failed
            first = f"{r.first_contact_checked - bad}/{r.first_contact_checked} ok"
        rows.append(
            f"  {r.task:<40}{r.status:<9}{err:>16}{first:>15}{r.time_s:>7.2f}s  {len(r.outputs)}"
        )
        if verbose:
            rows += [f"      {line}" for line in r.message.splitlines()]
            rows += [f"      -> {path}" for path in r.outputs]
    for name in not_run:
        rows.append(f"  {name:<40}{'not run':<9}")
    counts = {
        s: sum(r.status == s for r in results) for s in ("passed", "failed", "error", "skipped")
    }
    rows.append(
        "  "
        + ", ".join(f"{v} {k}" for k, v in counts.items() if v)
        + (f", {len(not_run)} not run" if not_run else "")
    )
    return "\n".join(rows)


@app.command()
def new(
    kind: Annotated[str, typer.Argument(help="cam, gripper, linkage or mlab-hand.")],
    path: Annotated[Path, typer.Argument(help="The task file to write (NAME.yaml).")],
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Write a commented starter task of a kind, valid as written: edit it, then synth it."""
    import re

    from shapecli.app.files import write_atomic
    from shapecli.app.starters import PLANNED_STARTERS, STARTERS, starter

    if kind in PLANNED_STARTERS:
        raise _fail(
            f"{kind}: that starter is not available in this version; expected one "
            f"of {', '.join(STARTERS)}"
        )
    if kind not in STARTERS:
        raise _fail(f"{kind!r}: unknown kind; expected one of {', '.join(STARTERS)}")
    if path.exists() and not force:
        raise _fail(f"{path}: exists; use --force to overwrite it")
    name = re.sub(r"[^A-Za-z0-9._-]+", "-", path.stem).strip("-.") or "task"
    write_atomic(path, starter(kind, name))
    if json_out:
        _emit_json({"written": [str(path)], "kind": kind, "name": name})
    else:
        if verbose:
            typer.echo(starter(kind, name), nl=False)
        typer.echo(f"wrote {path}; next: shapecli synth {path}")


@app.command()
def schema() -> None:
    """Print the JSON Schema of the task file (for editor completion and validation)."""
    import json

    from shapecli.config.task import TaskModel

    typer.echo(json.dumps(TaskModel.model_json_schema(), indent=1))


@app.command()
def validate(
    task_files: Annotated[list[Path], typer.Argument(help="Task files to check.")],
    json_out: JsonOption = False,
    quiet: QuietOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Check task files without solving them; print one line per problem."""
    from shapecli.errors import TaskError
    from shapecli.config.task import load_task

    report = []
    for path in task_files:
        try:
            task = load_task(path)
            report.append({"file": str(path), "ok": True, "problems": []})
            if not (quiet or json_out):
                detail = ""
                if verbose:
                    fams = ", ".join(f"{f.name} ({len(f.l)} samples)" for f in task.families)
                    detail = (
                        f" ({task.model.mechanism.type} mechanism, units {task.units}; "
                        f"families: {fams})"
                    )
                typer.echo(f"{path}: ok{detail}")
        except TaskError as e:
            lines = str(e).splitlines()
            report.append({"file": str(path), "ok": False, "problems": lines})
            if not json_out:
                typer.echo(str(e), err=True)
    if json_out:
        _emit_json(report)
    if not all(r["ok"] for r in report):
        raise typer.Exit(EXIT_BAD_INPUT)


def _synthesize(task, method: str = "exact", interpolation: str = "rbf"):
    """Synthesise a loaded task; a domain error becomes a located message and exit 2."""
    from shapecli.errors import ShapeError
    from shapecli.synth import synthesize

    try:
        return synthesize(task, method, interpolation)
    except ShapeError as e:
        raise _fail(_locate(task, e)) from None


def _save_figure(fig, out_dir: Path, stem: str, kinds) -> list[Path]:
    """Write a matplotlib figure once per format, atomically, then close it; the paths."""
    import io

    import matplotlib.pyplot as plt

    from shapecli.app.files import write_atomic

    written = []
    try:
        for kind in kinds:
            buffer = io.BytesIO()
            fig.savefig(buffer, format=kind, dpi=130)
            written.append(write_atomic(out_dir / f"{stem}.{kind}", buffer.getvalue()))
    finally:
        plt.close(fig)  # pyplot keeps every figure alive until closed
    return written


def _locate(task, error) -> str:
    """Prefix a domain error with the file, line and YAML path of the family it concerns."""
    family = getattr(error, "family", None) or getattr(error, "first", None)
    if family is None:
        return f"{task.source}: {error}"
    text = f"{task.where(task.family_path(family))}: {error}"
    sample = getattr(error, "sample", None)
    for plan in task.targets:
        obj = plan.family_object(family, sample) if sample is not None else None
        if obj is not None:
            text += f" (target '{plan.name}', object: {obj.shape.describe()})"
    return text


def _fmt_t(design, t: float) -> str:
    return f"{math.degrees(t):.4g} deg" if design.angular else f"{t:.4g}"


def _summary(task, design) -> str:
    from shapecli.design.planar import nanmax as _nanmax

    units = design.units
    width = max(16, *(len(f.name) + 2 for f in design.families))
    lines = [
        f"{design.name}: {design.mechanism['type']} mechanism, units {units}, "
        f"{len(design.families)} contact famil{'y' if len(design.families) == 1 else 'ies'}",
        "",
        f"  {'family':<{width}}{'samples':>8}  {'configuration range':<26}"
        f"{'max normal err':>16}{'max position err':>20}",
    ]
    for f in design.families:
        t_range = f"{_fmt_t(design, f.t.min())} .. {_fmt_t(design, f.t.max())}"
        ne = _nanmax(f.normal_error_deg)
        pe = _nanmax(f.position_error)
        lines.append(
            f"  {f.name:<{width}}{len(f.l):>8}  {t_range:<26}{ne:>12.2e} deg{pe:>16.2e} {units}"
        )
    tol = design.tolerances
    status = "OK" if design.local_passed else "FAIL"
    lo, hi = design.profile_points.min(axis=0), design.profile_points.max(axis=0)
    lines += [
        "",
        f"  profile at t = 0: {len(design.profile_points)} points, spans "
        f"x {lo[0]:.4g} .. {hi[0]:.4g}, y {lo[1]:.4g} .. {hi[1]:.4g} {units}",
        f"  local check: {status} (limits {tol['normal_error_deg']:.0e} deg, "
        f"{tol['position_error']:.1e} {units}); solver and verifier agree on t to "
        f"{_fmt_t(design, design.max_t_disagreement)}",
    ]
    for b in design.bridges:
        how = "start chosen for it" if b.start_chosen else "start given"
        lines.append(
            f"  bridge {b.name}: G2, length {b.length:.4g} {units}, "
            f"bending int k^2 ds {b.bending:.3g} /{units} ({how})"
        )
    if design.first_contact:
        lines += ["", *_first_contact_table(design.first_contact, units, angular=design.angular)]
    lines.append("  warnings: " + ("none" if not design.warnings else ""))
    lines += [f"    - {w}" for w in design.warnings]
    return "\n".join(lines)


def _synth_hand(task, design, out_dir: Path, no_export, quiet, json_out, elapsed) -> None:
    """`synth` for a spatial hand task: design.json, the finger and hand STL, renders."""
    import time

    mark = time.perf_counter()
    design_dict = design.to_dict()
    files = {"design.json": design.to_json(design_dict).encode()}
    if not no_export:
        from shapecli.errors import ShapeError
        from shapecli.export.hand import hand_files

        try:
            files.update(hand_files(task, design, design_dict))
        except ShapeError as e:
            raise _fail(f"{task.source}: {e}") from None
    design.stage_times["export"] = time.perf_counter() - mark
    written = _write_all(out_dir, files)
    if json_out:
        _emit_json(
            {
                "task": task.name,
                "checks": design_dict["checks"],
                "written": [str(p) for p in written],
                "time_s": design.stage_times,
            }
        )
    elif not quiet:
        typer.echo(_hand_summary(design))
        for path in written:
            typer.echo(f"wrote {path}")
    if not design.passed:
        raise _fail(f"{task.source}: design fails its checks", EXIT_CHECK_FAILED)


def _hand_summary(design) -> str:
    from shapecli import tolerances as tol

    u = design.units
    lines = [
        f"{design.name}: hand finger on a revolute3d joint, units {u}, "
        f"{len(design.strips)} strip{'' if len(design.strips) == 1 else 's'}"
        + (f", {len(design.patches)} patch(es)" if design.patches else ""),
        "",
        f"  strips (exact, before fitting): max normal error {design.strip_normal_error_deg:.2e} "
        f"deg (limit {tol.STRIP_NORMAL_DEG:g})",
        f"  surface x = F(y, z) on y {design.surface.outline[0]:g}..{design.surface.outline[1]:g}"
        f", z {design.surface.outline[2]:g}..{design.surface.outline[3]:g} {u}: every strip "
        f"sample within {design.max_normal_error_deg:.3g} deg and {design.max_position_error:.2e}"
        f" {u} (limits {tol.SURFACE_NORMAL_DEG:g} deg, "
        f"{tol.SURFACE_POSITION_REL * design.size:.3g} {u}); worst per strip:",
    ]
    rows = design.surface_fit_rows()
    for k in range(0, len(rows), 3):  # three strips a line
        lines.append(
            "    "
            + "; ".join(
                f"{r['family']} {r['max_normal_error_deg']:.3g} deg, "
                f"{r['max_position_error']:.1e} {u}"
                for r in rows[k : k + 3]
            )
        )
    if design.surface.taper is not None:
        za, zb, scale = design.surface.taper
        width = design.surface.outline[1] - design.surface.outline[0]
        lines.append(
            f"  outline narrows from {width:g} to {scale * width:g} {u} between z {za:g} and "
            f"{zb:g} {u}"
        )
    for b in design.bridges:
        lines.append(
            f"  bridge {b.name}: G2 in the centre plane, length {b.length:.4g} {u}, bending "
            f"int k^2 ds {b.bending:.3g} /{u}"
            + (" (start chosen for it)" if b.start_chosen else "")
        )
    for p in design.patches:
        sol = p.patch
        lines.append(
            f"  patch {sol.name}: t {math.degrees(sol.t.min()):.4g}.."
            f"{math.degrees(sol.t.max()):.4g} deg, incompatibility residual "
            f"{sol.gradient_residual:.2g}, mapped surface "
            f"{sol.normal_error_deg.max():.2g} deg off the normals; fitted within "
            f"{p.normal_error_deg:.3g} deg and {p.point_error:.2e} {u}"
        )
    if design.first_contact:
        lines += [""] + _hand_contact_table(design.first_contact, u)
    else:
        lines += ["", "  first contact: no grasps, so no objects to close the finger on"]
    times = ", ".join(f"{k} {v:.2f} s" for k, v in design.stage_times.items())
    lines += ["", f"  times: {times}", "  warnings: " + ("none" if not design.warnings else "")]
    lines += [f"    - {w}" for w in design.warnings]
    return "\n".join(lines)


def _hand_contact_table(checks, u: str, verbose: bool = False) -> list[str]:
    """The hand's first-contact table: per strip, and what finger 0 does in a pinch."""
    from shapecli.synth.hand import summary_rows

    lines = [
        "  first contact (every object closed on by finger 0, fingers 1 and 2 by symmetry, "
        "where a strip is a finger's (NAME.fingerK) by that finger; 'off geometry': a "
        "sphere's normal from its centre, a cylinder's from square to its axis, a pinch's "
        "from opposite the other finger's):",
        f"  {'grasp (strip)':<36}{'objects':>8}{'failed':>8}{'max normal err':>18}"
        f"{'off geometry':>16}{'max point err':>16}",
    ]
    for row in summary_rows(checks):
        label = f"{row['grasp']} ({row['family']})"
        lines.append(
            f"  {label:<36}{row['objects']:>8}{row['failed']:>8}"
            f"{row['max_normal_error_deg']:>14.3g} deg{row['max_through_centre_deg']:>12.3g} deg"
            f"{row['max_point_error']:>13.2e} {u}"
        )
    pinch = [c for c in checks if c.kind == "prism" and c.extra["finger"] == 1]
    if pinch:
        by0 = [c.extra["finger0"] for c in pinch if c.extra["finger0"] is not None]
        faces = ", ".join(sorted({f["face"] for f in by0}))
        lines.append(
            f"  pinch, finger 0 (closing on its own): touches {len(by0)} of {len(pinch)} prisms"
            + (
                f" on their {faces} face at t {min(f['t_deg'] for f in by0):.3g}.."
                f"{max(f['t_deg'] for f in by0):.3g} deg"
                if by0
                else ", misses every prism within its travel"
            )
        )
    shown = [c for c in checks if verbose or not c.ok]
    for c in shown[: None if verbose else 5]:
        what = "side" if c.kind == "prism" else "r"
        lines.append(
            f"    {'OK  ' if c.ok else 'FAIL'} {c.family}, {what} = {c.radius:.6g} {u}: "
            + (c.reason or "as planned")
        )
    if not verbose and len(shown) > 5:
        lines.append(f"    ... {len(shown) - 5} more (--verbose lists them)")
    return lines


def _first_contact_table(
    checks, units: str, verbose: bool = False, angular: bool = True
) -> list[str]:
    """The first-contact check per target: objects, failures, worst errors."""
    from shapecli import tolerances as tol
    from shapecli.checks.grasp import summarize

    lines = [
        "  first contact: each finger closed from t_min on every object, sampled and "
        f"between (limits {tol.FIRST_CONTACT_NORMAL_DEG:g} deg, "
        f"{tol.FIRST_CONTACT_POINT_REL:.0e} x object size)",
        f"  {'target':<16}{'objects':>8}{'failed':>8}{'max normal err':>18}"
        f"{'max point err / size':>22}  result",
    ]
    for row in summarize(checks):
        ne, pe = row["max_normal_error_deg"], row["max_point_error_rel"]
        lines.append(
            f"  {row['target']:<16}{row['objects']:>8}{row['failed']:>8}"
            f"{(f'{ne:.2e} deg' if ne is not None else '-'):>18}"
            f"{(f'{pe:.2e}' if pe is not None else '-'):>22}  "
            + ("OK" if row["failed"] == 0 else "FAIL")
        )
    if verbose:
        lines.append(
            f"    {'finger':>6}  {'object':<34}{'t':>12}  {'contact point':<26}"
            f"{'normal':<22}{'planned point':<26}{'planned normal':<22}result"
        )
        for c in checks:
            if not math.isfinite(c.t):
                t = "never"
            else:
                t = f"{math.degrees(c.t):.5g} deg" if angular else f"{c.t:.5g}"

            def vec(v):
                return "(" + ", ".join(f"{x:.5g}" for x in v) + ")"

            lines.append(
                f"    {c.instance.finger:>6}  {c.instance.shape.describe():<34}{t:>12}  "
                f"{vec(c.point):<26}{vec(c.normal):<22}{vec(c.instance.planned_point):<26}"
                f"{vec(c.instance.planned_normal):<22}{'OK' if c.ok else 'FAIL'}"
            )
    failed = [c for c in checks if not c.ok]
    for c in failed if verbose else failed[:3]:
        lines.append(
            f"    FAIL {c.instance.target} / {c.instance.family}, finger {c.instance.finger}, "
            f"{c.instance.shape.describe()}: {c.reason}"
        )
    if len(failed) > 3 and not verbose:
        lines.append(f"    ... {len(failed) - 3} more (--verbose lists them)")
    return lines


def main() -> None:
    app()


if __name__ == "__main__":
    main()
