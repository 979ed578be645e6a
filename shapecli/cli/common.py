"""What the commands that load a task or a design share: loading a task, exporting and
writing files atomically, each failing with a located message (only ``cli`` prints or
exits; the options are :mod:`shapecli.cli.options`)."""

from __future__ import annotations

from pathlib import Path

from shapecli.app.pipeline import synthesize_design
from shapecli.atomic import write_atomic
from shapecli.cli.options import (
    fail,
)
from shapecli.config import ANGULAR_MECHANISMS, load_task, locate
from shapecli.design.file import DesignFile
from shapecli.errors import ShapeError, TaskError
from shapecli.export import export_files
from shapecli.formats import file_units
from shapecli.plot._mpl import figure_bytes
from shapecli.synth.task import Task

__all__ = [
    "angular_design",
    "design_or_fail",
    "export_or_fail",
    "load",
    "save_figure",
    "write_all",
    "written_line",
]


def load(path: Path) -> Task:
    """The resolved task of a file; a bad file's located messages and exit 2."""
    try:
        return load_task(path)
    except TaskError as e:
        raise fail(str(e)) from None


def angular_design(design: DesignFile) -> bool:
    """Whether a design file's mechanism turns (its t values are angles)."""
    return design.mechanism.type in ANGULAR_MECHANISMS


def export_or_fail(
    source: str,
    design: DesignFile,
    part_model,
    formats,
    units,
    annotate: bool = False,
    closed_on=None,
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


def save_figure(fig, out_dir: Path, stem: str, kinds, dpi: int | None = None) -> list[Path]:
    """Write a matplotlib figure once per format (``dpi``: the raster's, None: the
    default), atomically, then close it; the paths."""
    extra = {} if dpi is None else {"dpi": dpi}
    data = {kind: figure_bytes(fig, kind, **extra) for kind in kinds}
    return [write_atomic(out_dir / f"{stem}.{kind}", b) for kind, b in data.items()]
