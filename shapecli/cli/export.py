"""``shapecli export``: a design file's part(s) as SVG, DXF, STL, 3MF, STEP and GLB, planar or
hand."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from shapecli.cli.common import export_or_fail, write_all, written_line
from shapecli.cli.options import (
    JsonOption,
    OutOption,
    QuietOption,
    Units,
    VerboseOption,
    emit_json,
    fail,
)
from shapecli.cli.root import app
from shapecli.config import EXPORT_FORMATS, design_part_model
from shapecli.design.file import DesignFile, read_design
from shapecli.errors import DesignFileError, ShapeError
from shapecli.export import part_for_design
from shapecli.export.hand import hand_default_formats
from shapecli.formats import FORMATS
from shapecli.sim import has_mujoco
from shapecli.sim.mjcf import gripper_mjcf, hand_mjcf
from shapecli.sim.urdf import gripper_urdf, hand_urdf
from shapecli.sim.world import settings_of

__all__ = ["export"]


def _help(key: str) -> str:
    """A format flag's help: the registry's line for it."""
    return FORMATS[key].title + "."


@app.command()
def export(
    design_file: Annotated[Path, typer.Argument(help="A design.json written by synth.")],
    svg: Annotated[bool, typer.Option("--svg", help=_help("svg"))] = False,
    dxf: Annotated[bool, typer.Option("--dxf", help=_help("dxf"))] = False,
    stl: Annotated[bool, typer.Option("--stl", help=_help("stl"))] = False,
    three_mf: Annotated[bool, typer.Option("--3mf", help=_help("3mf"))] = False,
    glb: Annotated[bool, typer.Option("--glb", help=_help("glb"))] = False,
    closed_on: Annotated[
        int | None,
        typer.Option(
            "--closed-on",
            help="GLB: the gripper closed on this object (its index in design.json's "
            "checks.first_contact), with the object (a hand: a sphere or upright cylinder "
            "on its axis, or a user's mesh).",
            metavar="INDEX",
        ),
    ] = None,
    step: Annotated[bool, typer.Option("--step", help=_help("step"))] = False,
    mjcf: Annotated[
        bool,
        typer.Option(
            "--mjcf",
            help="MuJoCo model (NAME.xml, metres, gravity on, the palm facing up): palm, "
            "convex finger pieces with the solids' inertias, joints that stop where a finger "
            "meets the palm or another finger, one motor, as `simulate` builds it; a comment "
            "at its top says how to drive it and add an object (a gripper or a hand; needs "
            "shapecli[sim]).",
        ),
    ] = False,
    urdf: Annotated[
        bool,
        typer.Option(
            "--urdf",
            help="URDF robot in the MJCF's frames (NAME.urdf, NAME-meshes/: binary STL in "
            "metres; visual parts, convex collision pieces, inertias at the simulation "
            "section's density (PLA's by default), the MJCF's joint limits; a gripper or a "
            "hand).",
        ),
    ] = False,
    annotate: Annotated[
        bool, typer.Option("--annotate", help="SVG: mark each family's contacts (not for cutting).")
    ] = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
    out: OutOption = None,
    units: Annotated[
        Units | None,
        typer.Option(
            "--units",
            help="Convert to these units (default: the design's; STL and 3MF millimetres).",
        ),
    ] = None,
    quiet: QuietOption = False,
) -> None:
    """Write a design's part as SVG, DXF, STL, 3MF, STEP and GLB, from its design.json alone.

    A planar design: the profile closed into a plate (a hub and bore at a revolute joint, a
    mounting flange otherwise; dimensions from the task's `export.part` section, stored in
    design.json), and the gripper's assembly when it has one. Without a format flag it
    writes the formats the task asked for, or all of them. A hand design: finger 0 (STL,
    3MF, STEP), the hand's assembly (STL, 3MF, GLB) and the finger's drawing (SVG, DXF); without
    a flag STL and STEP, as synth does. A format or option that does not apply to the
    design is refused (exit 2).
    """

    import numpy as np

    source = str(design_file)
    try:
        design = read_design(design_file)
    except DesignFileError as e:
        raise fail(str(e)) from None
    hand = design.is_hand
    try:
        part_model = None if hand else design_part_model(design)
    except (ValueError, KeyError, TypeError, AttributeError) as e:
        raise fail(f"{source}: export.part: not a part section ({e})") from None
    if hand:
        asked = list(hand_default_formats())
    else:
        asked = list(design.export.formats) or list(EXPORT_FORMATS)
    flags = {"svg": svg, "dxf": dxf, "stl": stl, "3mf": three_mf, "step": step, "glb": glb}
    formats = [f for f, on in flags.items() if on] or ([] if mjcf or urdf else asked)
    out_dir = out if out is not None else design_file.parent
    files = export_or_fail(
        source,
        design,
        part_model,
        formats,
        units.value if units else None,
        annotate or (design.export is not None and design.export.annotate),
        closed_on,
    )
    if mjcf:
        files[f"{design.name}.xml"] = _robot_or_fail(source, design, part_model, "mjcf")
    if urdf:
        files.update(_robot_or_fail(source, design, part_model, "urdf"))
    written = write_all(out_dir, files)
    if json_out:
        emit_json({"written": [str(p) for p in written]})
    elif not quiet:
        if verbose and not hand:
            part, part_units = part_for_design(design, part_model, units.value if units else None)
            lo, hi = np.concatenate(part.polygons).min(0), np.concatenate(part.polygons).max(0)
            typer.echo(
                f"part: {hi[0] - lo[0]:.4g} x {hi[1] - lo[1]:.4g} x {part.thickness:.4g} "
                f"{part_units}, area {part.area:.6g}, volume "
                f"{part.area * part.thickness:.6g} {part_units}^3, "
                f"{len(part.polygons)} contour(s)"
            )
        meshes: dict = {}  # a robot's mesh folder: one line
        for path in written:
            if path.parent.name.endswith("-meshes"):
                meshes[path.parent] = meshes.get(path.parent, 0) + 1
            else:
                typer.echo(written_line(path, design.units, units.value if units else None))
        for folder, count in meshes.items():
            typer.echo(f"wrote {folder}/ ({count} binary STL meshes, metres)")


def _robot_or_fail(source: str, design: DesignFile, part_model, kind: str):
    """The design's MuJoCo model (``mjcf``: its bytes) or URDF robot (``urdf``: its files),
    a planar gripper's or a hand's, with the task's ``simulation`` section (grip, density),
    or exit 2 saying why not."""

    if kind == "mjcf" and not has_mujoco():
        raise fail("--mjcf needs MuJoCo: pip install 'shapecli[sim]'")

    try:
        settings = settings_of(design.simulation)
    except (TypeError, ValueError, AttributeError) as e:
        raise fail(f"{source}: the design's simulation section is not one ({e})") from None
    try:
        if part_model is None:  # a hand
            return hand_mjcf(design, settings) if kind == "mjcf" else hand_urdf(design, settings)
        if kind == "mjcf":
            return gripper_mjcf(design, part_model, settings)
        return gripper_urdf(design, part_model, settings)
    except ShapeError as e:
        raise fail(f"{source}: --{kind}: {e}") from None
