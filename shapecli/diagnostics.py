"""Diagnostics: what a design's checks found, as data with a level and a location.

A *failure* is a check the design does not pass (it makes ``design.passed`` false); a
*warning* is worth reading but does not fail the design. The location says where in
the design it applies (``family``, ``target`` or ``grasp`` with its name; ``checks``
for a whole-design limit), so a report, a batch row or a search can group and count
them without parsing text. ``str()`` gives the line design.json and the reports print.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

__all__ = ["Diagnostic", "failure", "warning"]

Level = Literal["warning", "failure"]


@dataclass(frozen=True)
class Diagnostic:
    """One finding of a design's checks.

    Attributes
    ----------
    level : {"warning", "failure"}
    kind : str
        What the location names: "family", "target", "grasp" or "checks".
    name : str
        The family's, target's or grasp's name ("" for ``checks``).
    message : str
        What was found, in the words of the report.
    """

    level: Level
    kind: str
    name: str
    message: str

    @property
    def location(self) -> str:
        """The location as the report names it: ``family 'tip'``, ``checks``."""
        return f"{self.kind} '{self.name}'" if self.name else self.kind

    def __str__(self) -> str:
        return f"{self.location}: {self.message}" if self.name else self.message

    def to_dict(self) -> dict:
        return {"level": self.level, "location": self.location, "message": str(self)}


def warning(kind: str, name: str, message: str) -> Diagnostic:
    return Diagnostic("warning", kind, name, message)


def failure(kind: str, name: str, message: str) -> Diagnostic:
    return Diagnostic("failure", kind, name, message)
