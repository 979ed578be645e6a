"""``shapecli new``, ``schema`` and ``validate``: starting and checking task files."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Annotated

import typer

from shapecli.app.starters import PLANNED_STARTERS, STARTERS, starter, starter_parts
from shapecli.atomic import write_atomic
from shapecli.cli.options import JsonOption, QuietOption, VerboseOption, emit_json, fail
from shapecli.cli.root import EXIT_BAD_INPUT, app
from shapecli.config import TaskModel, load_text
from shapecli.config.load import read_task_file
from shapecli.config.search import parse_search_space
from shapecli.errors import TaskError

__all__ = ["new", "schema", "validate"]


@app.command()
def new(
    kind: Annotated[
        str, typer.Argument(help="cam, gripper, linkage, mlab-hand or outline-gripper.")
    ],
    path: Annotated[Path, typer.Argument(help="The task file to write (NAME.yaml).")],
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing file.")] = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Write a commented starter task of a kind, valid as written: edit it, then synth it.

    A starter that grasps an object file (outline-gripper: a hex nut's DXF) writes that file
    too, where the task looks for it (parts/ beside the task)."""

    if kind in PLANNED_STARTERS:
        raise fail(
            f"{kind}: that starter is not available in this version; expected one "
            f"of {', '.join(STARTERS)}"
        )
    if kind not in STARTERS:
        raise fail(f"{kind!r}: unknown kind; expected one of {', '.join(STARTERS)}")
    parts = {path.parent / rel: data for rel, data in starter_parts(kind).items()}
    for target in [path, *(p for p, data in parts.items() if not _same(p, data))]:
        if target.exists() and not force:
            raise fail(f"{target}: exists; use --force to overwrite it")
    name = re.sub(r"[^A-Za-z0-9._-]+", "-", path.stem).strip("-.") or "task"
    for target, data in parts.items():
        write_atomic(target, data)
    write_atomic(path, starter(kind, name))
    written = [str(p) for p in parts] + [str(path)]
    if json_out:
        emit_json({"written": written, "kind": kind, "name": name})
    else:
        if verbose:
            typer.echo(starter(kind, name), nl=False)
        for part in parts:
            typer.echo(f"wrote {part} (the object the task grasps)")
        typer.echo(f"wrote {path}; next: shapecli synth {path}")


def _same(path: Path, data: bytes) -> bool:
    """Whether ``path`` already holds exactly ``data`` (a part a starter shares)."""
    return path.is_file() and path.read_bytes() == data


@app.command()
def schema() -> None:
    """Print the JSON Schema of the task file (for editor completion and validation)."""

    typer.echo(json.dumps(TaskModel.model_json_schema(), indent=1))


@app.command()
def validate(
    task_files: Annotated[list[Path], typer.Argument(help="Task files to check.")],
    json_out: JsonOption = False,
    quiet: QuietOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Check task files without solving them; print one line per problem. A file with free
    parameters ({search: [min, max]}) is checked with each at its range's middle."""

    report = []
    for path in task_files:
        try:
            doc = read_task_file(path)  # read and parsed once
            space = parse_search_space(doc)  # free parameters: valid at their ranges' middle
            task = load_text(doc) if space is None else space.task_at(space.midpoint())
            report.append({"file": str(path), "ok": True, "problems": []})
            if not (quiet or json_out):
                detail = ""
                if space is not None:
                    detail = f" ({len(space.parameters)} free parameters for synth to search)"
                if verbose:
                    fams = ", ".join(f"{f.name} ({len(f.l)} samples)" for f in task.families)
                    detail += f" ({task.kind} mechanism, units {task.units}; families: {fams})"
                typer.echo(f"{path}: ok{detail}")
        except TaskError as e:
            lines = str(e).splitlines()
            report.append({"file": str(path), "ok": False, "problems": lines})
            if not json_out:
                typer.echo(str(e), err=True)
    if json_out:
        emit_json(report)
    if not all(r["ok"] for r in report):
        raise typer.Exit(EXIT_BAD_INPUT)
