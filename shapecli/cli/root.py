"""The ``shapecli`` command group, which loads a command's module only when it runs.

``shapecli --help`` and ``--version`` import typer alone: each command's module (and with it
numpy, scipy, the task models, ...) is imported when that command is asked for. The short
help of the listing lives in :data:`COMMANDS` (a test holds it to each command's own).
"""

from __future__ import annotations

from importlib import import_module
from typing import Annotated

import click
import typer
from typer.core import TyperGroup

from shapecli import __version__

__all__ = ["COMMANDS", "EXIT_BAD_INPUT", "EXIT_CHECK_FAILED", "LazyGroup", "app"]

EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2

# name: (module under shapecli.cli, the listing's one line)
COMMANDS = {
    "synth": (
        "synth",
        "Synthesise the effector's shape for a task, verify it and write OUT/design.json.",
    ),
    "export": (
        "export",
        "Write a design's part as SVG, DXF, STL, 3MF, STEP and GLB, from its design.json alone.",
    ),
    "check": (
        "check",
        "Re-run a design's first-contact check and its holding analysis from its file alone.",
    ),
    "simulate": (
        "simulate",
        "Close a gripper (or the MLab Hand) on its objects in MuJoCo and hold them.",
    ),
    "plot": ("plot", "Draw the mechanism, the loci of the contacts and the synthesised shape."),
    "stability": (
        "stability",
        "Grasp energy U(x) of eq. (16) against the disk's position (thesis §7.2, Fig. 26).",
    ),
    "batch": (
        "batch",
        "Synthesise, check and export many tasks in parallel; write OUT/summary.json.",
    ),
    "new": (
        "tasks",
        "Write a commented starter task of a kind, valid as written: edit it, then synth it.",
    ),
    "validate": ("tasks", "Check task files without solving them; print one line per problem."),
    "schema": (
        "tasks",
        "Print the JSON Schema of the task file (for editor completion and validation).",
    ),
}


class LazyGroup(TyperGroup):
    """A command group whose commands are imported on first use; the help listing shows
    each command's line from :data:`COMMANDS` without importing it."""

    _listing = False

    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in COMMANDS:
            return None
        if self._listing:
            line = COMMANDS[cmd_name][1]
            return click.Command(cmd_name, help=line, short_help=line)
        if cmd_name not in self.commands:
            import_module(f"shapecli.cli.{COMMANDS[cmd_name][0]}")  # registers on `app`
            built = typer.main.get_command(app)
            self.commands[cmd_name] = built.commands[cmd_name]
        return self.commands[cmd_name]

    def format_help(self, ctx: click.Context, formatter) -> None:
        self._listing = True
        try:
            super().format_help(ctx, formatter)
        finally:
            self._listing = False


app = typer.Typer(
    name="shapecli",
    cls=LazyGroup,
    help=(
        "Shape for contact: compute the shape of a rigid finger, gripper jaw or cam from the "
        "contacts it must make, for a known 1-DOF mechanism (Rodriguez, CMU 2013)."
    ),
    no_args_is_help=True,
    rich_markup_mode="markdown",
    add_completion=True,
    pretty_exceptions_enable=False,
)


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
