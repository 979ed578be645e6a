"""``shapecli stability``: the grasp energy of thesis §7.2 against the disk's position."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from shapecli.app.files import write_atomic
from shapecli.checks.stability import study as stability_study
from shapecli.cli.common import (
    JsonOption,
    OutOption,
    QuietOption,
    VerboseOption,
    app,
    design_or_fail,
    emit_json,
    fail,
    load,
    save_figure,
)
from shapecli.config import locate
from shapecli.errors import ShapeError
from shapecli.plot.stability import stability_figure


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
    written = [write_atomic(out_dir / f"{task.name}-stability.json", json.dumps(payload, indent=1))]
    written += save_figure(
        stability_figure(task, result), out_dir, f"{task.name}-stability", ("png", "svg")
    )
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
    if verbose:
        typer.echo(f"  {'x':>8}{'U designed':>14}{'U straight':>14}")
        for k in range(0, len(result.designed.x), 10):
            typer.echo(
                f"  {result.designed.x[k]:>8.3f}{result.designed.energy[k]:>14.5f}"
                f"{result.straight.energy[k]:>14.5f}"
            )
    for path in written:
        typer.echo(f"wrote {path}")
