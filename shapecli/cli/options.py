"""The options every command shares, JSON output and failing with a message: what a command
needs before it loads any of the library (``validate``, ``new``, ``schema``)."""

from __future__ import annotations

import json
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from shapecli.cli.root import EXIT_BAD_INPUT

__all__ = [
    "Interpolation",
    "JsonOption",
    "Method",
    "OutOption",
    "QuietOption",
    "Units",
    "VerboseOption",
    "emit_json",
    "fail",
]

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


def fail(message: str, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    """Print ``message`` to stderr; the Exit to raise (2: the input cannot be used)."""
    typer.echo(message, err=True)
    return typer.Exit(code)
