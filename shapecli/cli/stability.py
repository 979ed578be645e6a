"""``shapecli stability``: the grasp energy of thesis §7.2 against the disk's position."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from shapecli.atomic import write_atomic
from shapecli.checks.stability import study as stability_study
from shapecli.cli.common import design_or_fail, load, save_figure
from shapecli.cli.options import JsonOption, OutOption, QuietOption, VerboseOption, emit_json, fail
from shapecli.cli.root import app
from shapecli.config import locate
from shapecli.errors import ShapeError
from shapecli.plot.stability import stability_figure
from shapecli.sim import SimSettings, has_mujoco
from shapecli.sim.stability import displaced_sweep

__all__ = ["simulated_lines", "simulated_study", "stability"]


@app.command()
def stability(
    task_file: Annotated[Path, typer.Argument(help="Task file with a grasp_stability section.")],
    out: OutOption = None,
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    simulate: Annotated[
        bool,
        typer.Option(
            "--simulate",
            help="Also in MuJoCo (the sim extra): the disk displaced by 0.1, the force with "
            "which each pair of fingers pushes it back, and how much of it they remove.",
        ),
    ] = False,
    verbose: VerboseOption = False,
) -> None:
    """Grasp energy U(x) of eq. (16) against the disk's position (thesis §7.2, Fig. 26).

    Synthesises the fingers, closes them on disks across the designed range (first-contact
    simulation) for the designed and for straight fingers on the same mechanism, prints
    the energy wells and writes OUT/NAME-stability.json and OUT/NAME-stability.png/.svg.
    """

    import numpy as np

    task = load(task_file)
    if task.stability is None:
        raise fail(f"{task.source}: grasp_stability: missing; this command needs that section")
    design = design_or_fail(task)
    try:
        result = stability_study(task, design)
    except ShapeError as e:
        raise fail(locate(task, e)) from None
    out_dir = out if out is not None else Path("out") / task.name
    curves = (result.designed, result.straight)
    payload = {
        "name": task.name,
        "mechanism": task.kind,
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
    if simulate:
        payload["simulation"] = simulated_study(task, design)
    written = [write_atomic(out_dir / f"{task.name}-stability.json", json.dumps(payload, indent=1))]
    figure = stability_figure(task, result, payload.get("simulation"))
    written += save_figure(figure, out_dir, f"{task.name}-stability", ("png", "svg"))
    if json_out:
        emit_json({**payload, "written": [str(p) for p in written]})
        return
    if quiet:
        return
    typer.echo(f"{task.name}: grasp energy U(x) of eq. (16), {task.kind} fingers")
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
    if simulate:
        for line in simulated_lines(payload["simulation"]):
            typer.echo(line)
    if verbose:
        typer.echo(f"  {'x':>8}{'U designed':>14}{'U straight':>14}")
        for k in range(0, len(result.designed.x), 10):
            typer.echo(
                f"  {result.designed.x[k]:>8.3f}{result.designed.energy[k]:>14.5f}"
                f"{result.straight.energy[k]:>14.5f}"
            )
    for path in written:
        typer.echo(f"wrote {path}")


def simulated_study(task, design) -> dict:
    """The §7.2 displaced-disk simulation (:mod:`shapecli.sim.stability`), or exit 2."""

    if not has_mujoco():
        raise fail("--simulate needs MuJoCo: pip install 'shapecli[sim]'")

    try:
        sweep = displaced_sweep(task, design)
    except ShapeError as e:
        raise fail(f"{task.source}: --simulate: {e}") from None
    headline = min(sweep, key=lambda r: abs(r["x0"] - 0.1))  # the thesis's displacement
    return {**headline, "hold_s": SimSettings().hold_s, "sweep": sweep}


def simulated_lines(sim: dict) -> list[str]:
    """The report of :func:`simulated_study`: the headline displacement, then the sweep."""
    d, st = sim["designed"], sim["straight"]
    lines = [
        f"  MuJoCo, the disk displaced by {sim['x0']:g} (springs k_f, stall torque tau_m, "
        "frictionless): pushed back with",
        f"    {d['restoring_force']:.4g} tau_m/unit (designed) and {st['restoring_force']:.4g}"
        f" (straight): x{d['restoring_force'] / st['restoring_force']:.2f}; eq. 16 predicts "
        f"{d['predicted_force']:.4g} and {st['predicted_force']:.4g}",
        f"    let go for {sim['hold_s']:g} s: recentring {d['recentring']:.4f} (designed), "
        f"{st['recentring']:.4f} (straight)",
        f"    {'x':>6}{'designed: sim':>16}{'eq. 16':>8}{'recentring':>12}"
        f"{'straight: sim':>16}{'eq. 16':>8}{'recentring':>12}",
    ]
    for run in sim["sweep"]:
        cells = "".join(
            f"{run[k]['restoring_force']:>16.4g}{run[k]['predicted_force']:>8.4g}"
            f"{run[k]['recentring']:>12.4f}"
            for k in ("designed", "straight")
        )
        lines.append(f"    {run['x0']:>6g}{cells}")
    return lines
