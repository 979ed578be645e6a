"""``shapecli simulate``: do a design's grasps hold? (MuJoCo; the ``sim`` extra)."""

from __future__ import annotations

import json
import math
import sys
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from shapecli.checks.hold_conditions import HoldConditions
from shapecli.checks.stability import study as stability_study
from shapecli.cli.common import design_or_fail, load, write_all
from shapecli.cli.options import JsonOption, QuietOption, VerboseOption, emit_json, fail
from shapecli.cli.root import EXIT_CHECK_FAILED, app
from shapecli.cli.stability import simulated_lines, simulated_study
from shapecli.cli.tables import simulation_problems, simulation_table
from shapecli.config import design_part_model
from shapecli.design.file import DesignFile, read_design
from shapecli.design.stability_file import stability_study_inputs
from shapecli.errors import DesignFileError, RenderError, ShapeError
from shapecli.plot._mpl import figure_bytes
from shapecli.plot.simulation import simulation_figure
from shapecli.plot.stability import stability_figure
from shapecli.sim import has_mujoco, simulate_design, simulation_plan
from shapecli.sim.agreement import analysis_agreement, matched_analysis
from shapecli.sim.video import grasp_video, use_offscreen_gl
from shapecli.sim.world import settings_of

__all__ = ["Objects", "simulate"]


class Objects(StrEnum):
    sampled = "sampled"
    all = "all"
    thesis = "thesis"


def _positive(value: float | None) -> float | None:
    """A force or mass option: above 0 (MuJoCo refuses a massless object or a motor without
    force)."""
    if value is not None and not value > 0.0:
        raise typer.BadParameter(f"{value:g} is not above 0")
    return value


@app.command()
def simulate(
    design_file: Annotated[
        Path,
        typer.Argument(
            help="A gripper's or hand's design.json, or a task file with a grasp_stability "
            "section or its design.json (thesis §7.2: designed against straight fingers)."
        ),
    ],
    objects: Annotated[
        Objects,
        typer.Option(
            "--objects",
            help="Which of the design's objects to close on: the check's sampled ones, all, "
            "or per target the thesis's range ends and its middle.",
        ),
    ] = Objects.sampled,
    friction: Annotated[
        float | None,
        typer.Option(
            "--friction",
            min=0.0,
            help="Finger-object and palm-object friction [default: the design's simulation "
            "section, else 0.5].",
        ),
    ] = None,
    grip: Annotated[
        float | None,
        typer.Option(
            "--grip",
            callback=_positive,
            help="The motor's stall force, N: at the planned contact (a gripper), at the "
            "object's centre from finger 0's joint (a hand) [default: the section's motor, "
            "else 2].",
        ),
    ] = None,
    mass: Annotated[
        float | None,
        typer.Option(
            "--mass",
            callback=_positive,
            help="The object's mass, kg [default: the design's simulation section, else 0.05].",
        ),
    ] = None,
    offset: Annotated[
        float | None,
        typer.Option(
            "--offset",
            help="Place each object this share of its radius off its plan along x (a "
            "placement error; §7.2's displacement): where does it settle? [default: 0]",
        ),
    ] = None,
    turn: Annotated[
        float | None,
        typer.Option(
            "--turn",
            min=-90.0,
            max=90.0,
            help="Objects turned this many degrees about the palm's normal (the hand's, "
            "through their centres; a gripper's outlines, about their centroids; a "
            "placement error; Fit2Form: 10, 20, 30) [default: 0].",
        ),
    ] = None,
    jobs: Annotated[
        int, typer.Option("--jobs", "-j", min=1, help="Processes: objects simulated in parallel.")
    ] = 1,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Simulate on a Dask cluster (tcp://HOST:8786); needs shapecli[distributed].",
        ),
    ] = None,
    friction_needed: Annotated[
        bool,
        typer.Option(
            "--friction-needed",
            help="Simulate each object not held under gravity again with friction 0.3, "
            "0.5, 1.0, 2.0 (GraspIt!'s plastic, rubber pairs) above --friction until it "
            "is: the friction each grasp type needs.",
        ),
    ] = False,
    video: Annotated[
        bool,
        typer.Option(
            "--video",
            help="Also write NAME-grasp.gif: the first object that is not held (else the "
            "first) closed on and tested, drawn by MuJoCo's offscreen renderer (EGL).",
        ),
    ] = False,
    out: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="Folder for simulation.json and simulation.png (default: the design's).",
        ),
    ] = None,
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Close a gripper (or the MLab Hand) on its objects in MuJoCo and hold them.

    A planar gripper: the finger plate is the exported part, cut into convex pieces
    (MuJoCo collides a mesh by its hull) and extruded to the part's thickness; a mirrored
    finger follows finger 0 on one motor. The MLab Hand: each finger's solid cut into
    convex cells, the three fingers each driven from the motor through a spring. Per
    object: the fingers close under the motor's stall torque (the grip force at the
    planned contact) until the object rests, a gripper's from 5 % of the travel short of
    where one first touches the object (the travel's open end at the earliest), the
    hand's and a lift's from the travel's open end; the settled
    contact is compared with the planned one (a share of the object's size); then gravity
    (9.81 m/s^2) is held for 0.5 s in each of +-x, +-y and +-z, and the object is pushed
    with 1.5 N in the four directions of the plane. A disk_lift target's disk is lifted
    off the ground once, as planned (the lift reached, the contact on the way up). Writes
    OUT/simulation.json and OUT/simulation.png (each object's settled contact error and
    tests held against its size, per target; --video a GIF of one grasp). Exit 0 when
    every object is held in every test, 1 otherwise, 2 for a file that is not a design.
    A task file with a grasp_stability section: thesis §7.2's disk displaced by 0.05-0.2
    between the designed and between straight fingers (frictionless, springs k_f, stall
    torque tau_m): the force pushing it back, and the share of the displacement removed
    once let go (summary.recentring: designed and straight at x = 0.1); OUT/simulation.json
    and simulation.png (default out/NAME); exit 1 when a displaced disk is not recentred.
    The design.json synth writes of such a task runs the same study (its grasp_stability
    section kept there; OUT by default the design's folder).
    The task's `simulation` section (kept in design.json) sets friction, mass, motor,
    timestep and protocol; the options here override it. Each object's verdicts are set
    beside those of the design's holding analysis (design.json `checks.hold`; not when
    --friction, --grip or --mass change what it was run at).
    """
    source = str(design_file)
    if video:
        use_offscreen_gl()  # before MuJoCo is imported
    if not has_mujoco():
        raise fail("simulate needs MuJoCo: pip install 'shapecli[sim]'")
    if design_file.suffix.lower() in (".yaml", ".yml"):
        if video:
            typer.echo(f"{source}: a stability study has no grasp to film; no video", err=True)
        _stability_task(design_file, out, quiet, json_out)
        return
    try:
        design = read_design(design_file)
    except DesignFileError as e:
        raise fail(str(e)) from None
    try:
        part_model = None if design.is_hand else design_part_model(design)
    except (ValueError, KeyError, TypeError, AttributeError) as e:
        raise fail(f"{source}: export.part: not a part section ({e})") from None
    if part_model is not None and design.stability is not None:  # its task file's study
        if video:
            typer.echo(f"{source}: a stability study has no grasp to film; no video", err=True)
        task, study_design = stability_study_inputs(design, source, part_model)
        out_dir = out if out is not None else design_file.parent
        _stability_study(task, study_design, {"design": source}, out_dir, quiet, json_out)
        return
    overrides = {"friction": friction, "palm_friction": friction, "grip_force": grip}
    try:
        settings = settings_of(
            design.simulation, **overrides, object_mass=mass, offset=offset, turn_deg=turn
        )
    except (TypeError, ValueError, AttributeError) as e:
        raise fail(f"{source}: the design's simulation section is not one ({e})") from None

    terminal = sys.stderr.isatty()

    def progress(done: int, total: int, what: str = "objects") -> None:
        """A line updated in place on a terminal; in a log, a line at each tenth."""
        if quiet or json_out:
            return
        if terminal:
            typer.echo(f"\rsimulated {done} of {total} {what}", err=True, nl=done == total)
        elif done == total or done % max(1, total // 10) == 0:
            typer.echo(f"simulated {done} of {total} {what}", err=True)

    try:
        result = simulate_design(
            design, part_model, settings, objects.value, progress, jobs, scheduler, friction_needed
        )
    except ShapeError as e:
        raise fail(f"{source}: {e}") from None
    result = {"design": source, **result}
    _compare_with_analysis(result, design, settings)
    files = {
        "simulation.json": (json.dumps(result, indent=1) + "\n").encode(),
        "simulation.png": simulation_figure(result, design.units),
    }
    if video:
        try:
            files[f"{design.name}-grasp.gif"] = _video(
                design, part_model, settings, objects, result
            )
        except RenderError as e:
            typer.echo(f"{source}: {e}; no video written", err=True)
    out_dir = out if out is not None else design_file.parent
    written = write_all(out_dir, files)
    if json_out:
        emit_json(result)
    elif not quiet:
        typer.echo(simulation_table(result, design.units, verbose))
        for path in written:
            typer.echo(f"wrote {path}")
    else:  # only problems
        for line in simulation_problems(result, design.units):
            typer.echo(f"{source}: {line}", err=True)
    summary = result["summary"]
    if summary["success"] < summary["objects"]:
        raise typer.Exit(EXIT_CHECK_FAILED)


def _compare_with_analysis(result: dict, design: DesignFile, settings) -> None:
    """Each simulated object's verdicts from the design's holding analysis (``analysis``
    in its row) and the agreement per target (``summary.analysis_agreement``), when the
    analysis was made under the simulation's conditions (else ``summary.analysis`` says
    why there is no comparison)."""
    holds = (design.checks.get("hold") or {}).get("objects") or []
    if not holds:
        result["summary"]["analysis"] = "the design has no holding analysis"
        return
    planned = HoldConditions.of(design.simulation, design.units)
    # each setting as simulated and as the analysis took it
    pairs = {
        "friction": (settings.friction, planned.friction),
        "object_mass": (settings.object_mass, planned.mass),
        "grip_force": (settings.grip_force, planned.grip_force),
        "push_force": (settings.push_force, planned.push),
        "stall_torque": (settings.stall_torque, planned.stall_torque),
    }
    differ = {k: (a, b) for k, (a, b) in pairs.items() if not _same(a, b)}
    if differ:
        what = ", ".join(f"{k} {b:g} (simulated {a:g})" for k, (a, b) in differ.items())
        result["summary"]["analysis"] = (
            f"the design's holding analysis is at {what}: not compared; simulate at the "
            "design's settings to compare"
        )
        return
    rows = result["objects"]
    analysis = matched_analysis(rows, holds)
    for row, mine in zip(rows, analysis, strict=True):
        if mine is not None:
            row["analysis"] = mine
    result["summary"]["analysis_agreement"] = analysis_agreement(rows, analysis)


def _same(a: float, b: float) -> bool:
    """The same setting (both NaN: both not given)."""
    return (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=1e-12)


def _video(design: DesignFile, part_model, settings, objects: Objects, result: dict) -> bytes:
    """The GIF of the first object not held (else the first), simulated again."""

    simulate, model, items = simulation_plan(design, part_model, settings, objects.value)
    rows = result["objects"]
    pick = next((k for k, r in enumerate(rows) if not r["success"]), 0)
    return grasp_video(design, simulate, model, items[pick], settings)


def _stability_task(task_file: Path, out: Path | None, quiet: bool, json_out: bool) -> None:
    """Thesis §7.2 in MuJoCo for a task with a grasp_stability section: a row per finger
    set and displacement, summary.recentring at x = 0.1 (designed, straight)."""

    task = load(task_file)
    if task.stability is None:
        raise fail(
            f"{task.source}: a task file is simulated for its grasp_stability study only; "
            "for a gripper or a hand, run `shapecli synth` and simulate OUT/design.json"
        )
    out_dir = out if out is not None else Path("out") / task.name
    _stability_study(task, design_or_fail(task), {"task": str(task_file)}, out_dir, quiet, json_out)


def _stability_study(task, design, head: dict, out_dir: Path, quiet: bool, json_out: bool):
    """The study of :func:`_stability_task`, of a task and its design or of a design file's
    (:mod:`shapecli.design.stability_file`); ``head``: the result's first key, naming the file."""
    sim = simulated_study(task, design)
    try:
        energy = stability_study(task, design)
    except ShapeError as e:
        raise fail(f"{task.source}: {e}") from None
    radius = float(task.stability.disk_radius)
    rows = [
        {
            "target": "grasp_stability",
            "object": f"disk r = {radius:.4g} at x = {run['x0']:g}",
            "finger": label,
            "success": run[label]["recentring"] > 0.0,
            "settled_contact_error": None,
            "final_offset": run[label]["final_offset"],
            "creep_rate": None,
            "penetration": None,
            "x0": run["x0"],
            **run[label],
        }
        for run in sim["sweep"]
        for label in ("designed", "straight")
    ]
    summary = {
        "objects": len(rows),
        "success": sum(r["success"] for r in rows),
        "x0": sim["x0"],
        "recentring": {k: sim[k]["recentring"] for k in ("designed", "straight")},
        "restoring_force": {k: sim[k]["restoring_force"] for k in ("designed", "straight")},
        "hold_s": sim["hold_s"],
    }
    result = {**head, "objects": rows, "summary": summary}
    files = {
        "simulation.json": (json.dumps(result, indent=1) + "\n").encode(),
        # the energy curve, and the simulated force and recentring against the displacement
        "simulation.png": figure_bytes(stability_figure(task, energy, sim), "png"),
    }
    written = write_all(out_dir, files)
    if json_out:
        emit_json(result)
    elif not quiet:
        typer.echo(f"{task.name}: thesis §7.2 in MuJoCo")
        for line in simulated_lines(sim):
            typer.echo(line)
        for path in written:
            typer.echo(f"wrote {path}")
    if summary["success"] < summary["objects"]:
        raise typer.Exit(EXIT_CHECK_FAILED)
