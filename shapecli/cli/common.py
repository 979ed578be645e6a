"""What every command shares: the typer app, the common options, exit codes, loading a task,
writing files atomically and failing with a located message (only ``cli`` prints or exits)."""

from __future__ import annotations

import json
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from shapecli import __version__
from shapecli.app.files import write_atomic
from shapecli.app.pipeline import synthesize_design
from shapecli.config import ANGULAR_MECHANISMS, load_task, locate
from shapecli.errors import ShapeError, TaskError
from shapecli.export import export_files
from shapecli.export.units import file_units
from shapecli.plot._mpl import figure_bytes
from shapecli.synth.task import Task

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


def emit_json(data) -> None:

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


def fail(message: str, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    """Print ``message`` to stderr; the Exit to raise (2: the input cannot be used)."""
    typer.echo(message, err=True)
    return typer.Exit(code)


def load(path: Path) -> Task:
    """The resolved task of a file; a bad file's located messages and exit 2."""
    try:
        return load_task(path)
    except TaskError as e:
        raise fail(str(e)) from None


def angular_design(design: dict) -> bool:
    """Whether a design file's mechanism turns (its t values are angles)."""
    return design["mechanism"]["type"] in ANGULAR_MECHANISMS


def export_or_fail(
    source: str, design: dict, part_model, formats, units, annotate: bool = False, closed_on=None
) -> dict[str, bytes]:
    """Every requested export of a design, in memory (nothing written if one fails)."""
    try:
        return export_files(design, part_model, formats, units, annotate, closed_on)
    except ShapeError as e:
        raise fail(f"{source}: {e}") from None


def write_all(out_dir: Path, files: dict[str, bytes]) -> list[Path]:
    """Write every file atomically into ``out_dir``; the paths written."""
    try:
        return [write_atomic(out_dir / name, data) for name, data in files.items()]
    except OSError as e:
        raise fail(f"{out_dir}: cannot write there: {e.strerror or e}") from None


def written_line(path: Path, design_units: str, asked: str | None = None) -> str:
    """The report's line for a written file, naming the unit its lengths are in."""
    unit = file_units(path.name, design_units, asked)
    return f"wrote {path}" + (f" ({_UNIT_WORDS[unit]})" if unit else "")


_UNIT_WORDS = {"mm": "mm", "in": "inches", "m": "metres"}


def design_or_fail(task: Task, method: str = "exact", interpolation: str = "rbf"):
    """Synthesise and check a loaded task; a domain error becomes a located message, exit 2."""
    try:
        return synthesize_design(task, method, interpolation)
    except ShapeError as e:
        raise fail(locate(task, e)) from None


def save_figure(fig, out_dir: Path, stem: str, kinds) -> list[Path]:
    """Write a matplotlib figure once per format, atomically, then close it; the paths."""
    data = {kind: figure_bytes(fig, kind) for kind in kinds}
    return [write_atomic(out_dir / f"{stem}.{kind}", b) for kind, b in data.items()]
