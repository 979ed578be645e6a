"""``shapecli plot``: the mechanism, the loci and the shape, as figures; a hand's grasp
renders, from its task or its design file."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from shapecli.cli.common import design_or_fail, load, save_figure
from shapecli.cli.options import JsonOption, OutOption, QuietOption, VerboseOption, emit_json, fail
from shapecli.cli.root import app
from shapecli.cli.tables import summary
from shapecli.design.file import as_design_file, read_design
from shapecli.design.hand import HandDesign
from shapecli.errors import DesignFileError
from shapecli.plot.hand import RENDER_DPI, design_render_figures
from shapecli.plot.planar import figures

__all__ = ["plot"]


@app.command()
def plot(
    task_file: Annotated[Path, typer.Argument(help="Task file (YAML), or a hand's design.json.")],
    out: OutOption = None,
    formats: Annotated[
        str | None,
        typer.Option(
            "--formats",
            help="Comma-separated image formats (default: png,svg; a hand's renders: png).",
        ),
    ] = None,
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Draw the mechanism, the loci of the contacts and the synthesised shape.

    Writes OUT/NAME-motion (motion field slices and orbits, thesis Fig. 11-12),
    OUT/NAME-loci (loci in orbit space, Fig. 14), OUT/NAME-shape (the profile over the
    loci, Fig. 25) and OUT/NAME-contacts (the effector moved to make its contacts), each as
    PNG and SVG. A hand (its task, or a design.json synth wrote): OUT/NAME-GRASP.png, the
    renders synth writes (each grasp's smallest, middle and largest object, a user's mesh
    at those scales, the fingers at their first contact, the contacts marked).
    """

    hand_file = task_file.suffix.lower() == ".json"
    text = formats if formats is not None else ("png" if hand_file else "png,svg")
    kinds = [f.strip().lower() for f in text.split(",") if f.strip()]
    bad = [f for f in kinds if f not in ("png", "svg", "pdf")]
    if bad or not kinds:
        raise fail(f"--formats: {text!r}; expected a comma-separated list of png, svg, pdf")
    if hand_file:
        try:
            design = read_design(task_file)
        except DesignFileError as e:
            raise fail(str(e)) from None
        if not design.is_hand:
            raise fail(
                f"{task_file}: plot draws a design file's grasps for a hand design; a planar "
                "design's figures come from its task: shapecli plot TASK.yaml"
            )
        name, task, hand = design.name, None, True
        made = design_render_figures(design)
    else:
        task = load(task_file)
        design = design_or_fail(task)
        name, hand = task.name, isinstance(design, HandDesign)
        if hand:  # the renders synth writes, drawn from the design's file form
            made = design_render_figures(as_design_file(design.to_dict()))
        else:
            made = figures(task, design)
    out_dir = out if out is not None else Path("out") / name
    dpi = RENDER_DPI if hand else None
    written = []
    for fig_name, fig in made.items():
        written += save_figure(fig, out_dir, f"{name}-{fig_name}", kinds, dpi)
    if json_out:
        emit_json({"written": [str(p) for p in written]})
    elif not quiet:
        if verbose and not hand:
            typer.echo(summary(task, design))
        for path in written:
            typer.echo(f"wrote {path}")
