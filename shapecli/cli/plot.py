"""``shapecli plot``: the mechanism, the loci and the shape, as figures."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from shapecli.cli.common import design_or_fail, load, save_figure
from shapecli.cli.options import JsonOption, OutOption, QuietOption, VerboseOption, emit_json, fail
from shapecli.cli.root import app
from shapecli.cli.tables import summary
from shapecli.plot.planar import figures

__all__ = ["plot"]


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

    kinds = [f.strip().lower() for f in formats.split(",") if f.strip()]
    bad = [f for f in kinds if f not in ("png", "svg", "pdf")]
    if bad or not kinds:
        raise fail(f"--formats: {formats!r}; expected a comma-separated list of png, svg, pdf")
    task = load(task_file)
    design = design_or_fail(task)
    out_dir = out if out is not None else Path("out") / task.name
    written = []
    for name, fig in figures(task, design).items():
        written += save_figure(fig, out_dir, f"{task.name}-{name}", kinds)
    if json_out:
        emit_json({"written": [str(p) for p in written]})
    elif not quiet:
        if verbose:
            typer.echo(summary(task, design))
        for path in written:
            typer.echo(f"wrote {path}")
