"""Reading a design file (``design.json``, docs/conventions.md §4): the one place that parses
and validates it, so that every command that takes one (``export``, ``check``,
``simulate``) refuses a file that is not a design, or one from a newer shapecli, with the
same located message.

:func:`read_design` gives a :class:`DesignFile`: what every reader needs (its name, units,
kind and mechanism) checked and typed, and the whole JSON form (``data``) for the
exporters, the checks and the simulator.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

from shapecli.design.planar import SCHEMA
from shapecli.errors import DesignFileError

__all__ = ["FORMAT_VERSION", "DesignFile", "design_file_of", "is_hand_design", "read_design"]

FORMAT_VERSION = int(SCHEMA.rsplit("/", 1)[1])
_SCHEMA = re.compile(r"shapecli\.design/(\d+)")
_UNITS = ("mm", "in")


@dataclass(frozen=True)
class DesignFile:
    """A validated design file: ``kind`` is ``planar`` (a profile) or ``hand`` (a finger
    surface); ``data`` the file's JSON form as written."""

    source: str
    name: str
    units: str
    kind: str
    mechanism: MappingProxyType
    data: dict

    @property
    def is_hand(self) -> bool:
        return self.kind == "hand"


def is_hand_design(design: dict) -> bool:
    """Whether a design file's JSON form is a hand's (spatial finger) rather than a planar
    part's."""
    return design.get("hand") is not None


def read_design(path: str | Path) -> DesignFile:
    """Read and validate a design file; :class:`~shapecli.errors.DesignFileError` naming
    the file, the line (for bad JSON) or key, and what was expected."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DesignFileError(source, "", "no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise DesignFileError(source, "", f"cannot read the file: {e}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise DesignFileError(
            source, "", f"not JSON at line {e.lineno}, column {e.colno}: {e.msg}"
        ) from None
    return design_file_of(data, source)


def design_file_of(data: Any, source: str = "<design>") -> DesignFile:
    """Validate a design file's parsed JSON (see :func:`read_design`)."""
    if not isinstance(data, dict):
        raise DesignFileError(source, "", f"expected a JSON object, got {type(data).__name__}")
    schema = data.get("schema")
    match = _SCHEMA.fullmatch(schema) if isinstance(schema, str) else None
    if match is None:
        raise DesignFileError(source, "schema", f"{schema!r}; expected {SCHEMA!r}")
    version = int(match.group(1))
    if version > FORMAT_VERSION:
        raise DesignFileError(
            source,
            "schema",
            f"{schema!r}: written by a newer shapecli (format {version}); this one reads "
            f"format {FORMAT_VERSION}: update shapecli",
            newer=True,
        )
    name = data.get("name")
    if not isinstance(name, str) or not name:
        raise DesignFileError(source, "name", f"{name!r}: expected the design's name")
    units = data.get("units")
    if units not in _UNITS:
        raise DesignFileError(source, "units", f"{units!r}: expected one of {', '.join(_UNITS)}")
    mechanism = data.get("mechanism")
    if not isinstance(mechanism, dict) or not isinstance(mechanism.get("type"), str):
        raise DesignFileError(source, "mechanism", "expected a mechanism section with its type")
    kind = "hand" if is_hand_design(data) else "planar"
    shape = "surface" if kind == "hand" else "profile"
    if not isinstance(data.get(shape), dict):
        raise DesignFileError(
            source, shape, f"a {kind} design keeps its shape here; the section is missing"
        )
    return DesignFile(source, name, units, kind, MappingProxyType(mechanism), data)
