"""Domain errors. Each carries the context a user needs to find and fix the problem.

Every error shapecli reports to a user is a :class:`ShapeError` defined here; the core
raises them and only the CLI turns them into printed lines and exit codes
(:mod:`shapecli.cli`: 2 for a task or design that cannot be used, 1 for a design that
fails its checks).
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = [
    "ShapeError",
    "TaskIssue",
    "TaskError",
    "InfeasibleFamily",
    "LeavesTravel",
    "ConflictingFamilies",
    "SelfIntersection",
    "ConflictingLoci",
    "DesignFileError",
    "ExportError",
    "FirstContactError",
    "LinkageError",
    "PartError",
    "PhysicsError",
    "RenderError",
    "SchedulerError",
    "SurfaceError",
]


class ShapeError(Exception):
    """Base class of every error shapecli reports to a user."""


class _ContextError(ShapeError):
    """A ShapeError dataclass whose message is its ``__str__`` (built from its fields)."""

    def __post_init__(self) -> None:
        super().__init__(self.__str__())


@dataclass(frozen=True)
class TaskIssue:
    """One problem in a task file.

    Attributes
    ----------
    path : str
        The YAML path of the bad value, e.g. ``contacts[0].normal`` (empty: the whole file).
    message : str
        What is wrong, what arrived and what was expected.
    line : int or None
        1-based line in the YAML file, when known.
    """

    path: str
    message: str
    line: int | None = None

    def render(self, source: str) -> str:
        """One line: ``FILE:LINE: PATH: message`` (line breaks in the parts become spaces)."""
        where = f"{source}:{self.line}" if self.line is not None else source
        text = f"{where}: {self.path}: {self.message}" if self.path else f"{where}: {self.message}"
        return " ".join(text.splitlines())


@dataclass
class TaskError(_ContextError):
    """A task file that cannot be used as written (bad YAML, wrong keys, bad values)."""

    source: str
    issues: list[TaskIssue] = field(default_factory=list)

    def __str__(self) -> str:
        return "\n".join(issue.render(self.source) for issue in self.issues)


@dataclass
class InfeasibleFamily(_ContextError):
    """A contact family the mechanism cannot produce (docs/conventions.md §2, failure modes).

    Attributes
    ----------
    family : str
        Name of the contact family.
    sample : int
        Index of the sample (0-based, in the resampled family) where it fails.
    reason : str
        Why, in the designer's terms.
    hint : str
        What to change, when there is an obvious fix.
    """

    family: str
    sample: int
    reason: str
    hint: str = ""

    def __str__(self) -> str:
        text = f"family '{self.family}', sample {self.sample}: {self.reason}"
        return f"{text}; {self.hint}" if self.hint else text


@dataclass
class LeavesTravel(InfeasibleFamily):
    """A family whose configurations run past an end of the mechanism's travel (a travel
    that may widen widens instead: :mod:`shapecli.design.travel`)."""


@dataclass
class ConflictingFamilies(_ContextError):
    """Two families ask for different normals on the same motion orbit (thesis §4.1, §5)."""

    first: str
    first_sample: int
    second: str
    second_sample: int
    point: tuple[float, float]
    angle_deg: float

    def __str__(self) -> str:
        x, y = self.point
        return (
            f"families '{self.first}' (sample {self.first_sample}) and '{self.second}' "
            f"(sample {self.second_sample}) claim the same motion orbit at t = 0, point "
            f"({x:.6g}, {y:.6g}), with normals {self.angle_deg:.3g} deg apart: only one "
            "contact per orbit can be imposed; move one family's contacts or its start"
        )


@dataclass
class SelfIntersection(_ContextError):
    """The synthesised shape curve of one family crosses itself."""

    family: str
    first_sample: int
    second_sample: int
    point: tuple[float, float]
    message: str = ""

    def __str__(self) -> str:
        x, y = self.point
        if self.message:
            return f"family '{self.family}': {self.message}"
        return (
            f"family '{self.family}': the synthesised profile crosses itself between samples "
            f"{self.first_sample} and {self.second_sample} near ({x:.6g}, {y:.6g}); "
            "shorten the family or reduce the travel it needs"
        )


@dataclass
class ConflictingLoci(_ContextError):
    """The vector-field method's loci cross with different directions (thesis §7.1)."""

    family: str
    sample: int
    other_sample: int
    point: tuple[float, float]
    angle_deg: float

    def __str__(self) -> str:
        x, y = self.point
        return (
            f"family '{self.family}': the loci of samples {self.sample} and "
            f"{self.other_sample} cross near ({x:.6g}, {y:.6g}) with directions "
            f"{self.angle_deg:.3g} deg apart, so the vector field of the loci is not defined "
            "there; use --method exact, which does not need disjoint loci"
        )


class ExportError(ShapeError):
    """An export that cannot be written: a format that does not apply to the design, or
    one whose optional package is not installed."""


class DesignFileError(ShapeError):
    """A design file that cannot be read: not JSON, not a design, from a newer shapecli, or
    missing a section every reader needs (``key``: its top-level key, empty for the
    whole file)."""

    def __init__(self, source: str, key: str, message: str, newer: bool = False) -> None:
        where = f"{key}: " if key else ""
        what = "" if newer else "not a shapecli design file: "
        super().__init__(f"{source}: {what}{where}{message}")
        self.source, self.key = source, key
        self._args = (source, key, message, newer)

    def __reduce__(self):  # raised in a worker process, it is pickled back to the parent
        return type(self), self._args


class FirstContactError(ShapeError):
    """A first-contact check that cannot be run as set up (e.g. the object is inside the
    open effector, or the effector never reaches it)."""


class PartError(ShapeError):
    """A planar part that cannot be built with the requested parameters (``key``: the
    ``export.part`` key at fault)."""

    def __init__(self, key: str, message: str) -> None:
        super().__init__(f"export.part.{key}: {message}")
        self.key = key


class SurfaceError(ShapeError, ValueError):
    """Constraints that the graph x = F(y, z) cannot hold (outside the outline, or a
    normal that does not face -x); ``index`` is the first such constraint's row."""

    def __init__(self, message: str, index: int | None = None):
        super().__init__(message)
        self.index = index


class LinkageError(ShapeError):
    """A linkage that cannot assemble, or reaches a dead point, somewhere in its travel."""


class PhysicsError(ShapeError):
    """The physics check cannot run as asked: MuJoCo is not installed, the design is not
    one it simulates, an object placed overlapping a finger, a cluster not reachable."""


class RenderError(PhysicsError):
    """MuJoCo's offscreen renderer cannot start on this machine."""


class SchedulerError(ShapeError):
    """The Dask scheduler cannot be used (not installed, or not reachable)."""
