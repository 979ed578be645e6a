"""``shapecli synth``: a task file in, its design, exports and report out."""

from __future__ import annotations

import os
import time
from pathlib import Path
from typing import Annotated

import typer

from shapecli.app.pipeline import Options, run
from shapecli.cli.common import write_all, written_line
from shapecli.cli.options import (
    Interpolation,
    JsonOption,
    Method,
    OutOption,
    QuietOption,
    VerboseOption,
    emit_json,
    fail,
)
from shapecli.cli.root import EXIT_CHECK_FAILED, app
from shapecli.cli.search import record, search_and_verify, search_lines
from shapecli.cli.tables import fmt_t, hand_summary, summary
from shapecli.config import load_text, locate
from shapecli.config.load import read_task_file
from shapecli.config.relocate import relocated
from shapecli.config.search import parse_search_space
from shapecli.design import HandDesign
from shapecli.errors import ShapeError, TaskError

__all__ = ["synth"]


@app.command()
def synth(
    task_file: Annotated[
        Path, typer.Argument(help="Task file (YAML); every key: docs/task-file.md.")
    ],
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
    jobs: Annotated[
        int | None,
        typer.Option(
            "--jobs",
            "-j",
            min=1,
            help="Processes: the search's candidates screened in parallel (default 1); a "
            "hand's STEP and renders made beside its checks (default: 2 where there are 2 "
            "cores; the same files).",
        ),
    ] = None,
    seed: Annotated[int, typer.Option("--seed", help="Search: the random seed.")] = 0,
    budget: Annotated[
        int,
        typer.Option(
            "--budget",
            min=1,
            help="Search: at most this many candidates (3/5 global, the rest polish).",
        ),
    ] = 400,
    time_limit: Annotated[
        float | None,
        typer.Option("--time-limit", min=0.0, help="Search: stop after this many seconds."),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Search on a Dask cluster (tcp://HOST:8786); needs shapecli[distributed].",
        ),
    ] = None,
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Synthesise the effector's shape for a task, verify it and write OUT/design.json.

    The shape is found exactly (an ODE for the configuration t(l) at which each contact is
    made) and then checked independently: for every contact, the configuration at which the
    produced profile passes through the contact point and the normal error there.

    A task with free parameters (a value written `{search: [min, max]}`, or `{search:
    auto}` for a start) is searched first: a seeded differential evolution, then a compass
    search from its best (a hand with free values in several grasps: grasp by grasp, then
    all together), screens candidates (--jobs in parallel, --budget, --time-limit;
    Ctrl-C stops with the best so far), the best are verified in full, and
    OUT/NAME.resolved.yaml gets the chosen values (synth of it makes the same design
    without searching). Objective: every object passes its first contact and, unless the
    task says `search: {hold: false}`, is held under gravity in all six directions; then
    the largest margin, with a share of the least holding epsilon and of the pushes held.

    Every gripper and hand design also says whether it holds what it touches: the holding
    analysis (friction cones at the first contacts, the motor's torque through each
    finger, at the task's `simulation` friction, grip and mass) against the object's
    weight in six directions and four 1.5 N pushes, per object, with its grasp's epsilon;
    a design that drops an object under gravity warns.

    A contact may be given as a cone (`normal_tolerance_deg`, or `friction` for atan of
    it): its normal is then turned within it by `normal_offset_deg`, or chosen by the
    search (`{search: auto}`). The report gives the working profile's and the part's
    tightest bends; `min_radius` (a cutter's, a nozzle's) and a contact's `curvature`
    bound fail the design when missed.
    """
    started = time.perf_counter()
    try:
        doc = read_task_file(task_file)  # read and parsed once: the search space's and the task's
        space = parse_search_space(doc)
    except TaskError as e:
        raise fail(str(e)) from None
    workers = jobs if jobs is not None else min(2, os.cpu_count() or 1)
    options = Options(method.value, field_interp.value, export=not no_export, workers=workers)
    jobs = jobs or 1
    searched = None
    if space is None:
        try:
            task = load_text(doc)
        except TaskError as e:
            raise fail(str(e)) from None
        loaded = time.perf_counter()
        try:
            outcome = run(task, options)
        except ShapeError as e:
            raise fail(locate(task, e)) from None
    else:
        task, outcome, values, result, verified = search_and_verify(
            space, options, seed, budget, time_limit, jobs, scheduler, quiet or json_out
        )
        record(space, outcome, task, values, result, seed, verified, budget)
        searched = search_lines(space, values, result, verified, outcome.design.passed)
        loaded = time.perf_counter() - sum(outcome.stage_times.values())
    out_dir = out if out is not None else Path("out") / task.name
    resolved = f"{task.name}.resolved.yaml"
    if resolved in outcome.files:  # its object files' paths, relative to where it is written
        text = outcome.files[resolved].decode()
        outcome.files[resolved] = relocated(text, task_file.parent, out_dir).encode()
    written = write_all(out_dir, outcome.files)
    design = outcome.design
    if isinstance(design, HandDesign):
        times = outcome.stage_times
        report = hand_summary(design)
    else:
        times = {"load": loaded - started, **outcome.stage_times}
        times["write"] += time.perf_counter() - loaded - sum(outcome.stage_times.values())
        report = summary(task, design)
    if json_out:
        payload = {"task": task.name}
        if not isinstance(design, HandDesign):
            payload["source"] = task.source
        payload["checks"] = outcome.design_dict["checks"]
        if not isinstance(design, HandDesign):
            payload["families"] = [{"name": f.name, "samples": len(f.l)} for f in design.families]
        if searched:
            payload["search"] = outcome.design_dict["search"]
        emit_json({**payload, "written": [str(p) for p in written], "time_s": times})
    elif not quiet:
        typer.echo(report)
        if searched:
            typer.echo("\n".join(searched))
        if verbose and not isinstance(design, HandDesign):
            _print_samples(design, times)
        units = design.units
        for path in written:
            typer.echo(written_line(path, units))
    else:  # --quiet prints only problems: the checks' findings
        for d in design.diagnostics:
            typer.echo(f"{task.source}: {d.level}: {d}", err=True)
    if not design.passed:
        hint = "" if isinstance(design, HandDesign) else " (see warnings above)"
        raise fail(f"{task.source}: design fails its checks{hint}", EXIT_CHECK_FAILED)


def _print_samples(design, times: dict) -> None:
    """--verbose: the stage times and every sample's configuration and errors."""
    typer.echo(
        f"  times: load {times['load']:.3f} s, synthesis + check "
        f"{times['synthesis']:.3f} s, exports + write {times['write']:.3f} s"
    )
    for fam in design.families:
        for i in range(len(fam.l)):
            typer.echo(
                f"    {fam.name}[{i}] t = {fmt_t(design, fam.t[i])}  "
                f"normal err {fam.normal_error_deg[i]:.2e} deg  "
                f"position err {fam.position_error[i]:.2e}  "
                f"crossings {fam.crossings[i]}"
            )
