"""Free parameters of a task file: a value written ``{search: [min, max]}`` (or
``{search: auto}`` where the task gives the range) is left to the design search (thesis
§9.2: choose the mechanism's and the shape's free parameters together).

A :class:`SearchSpace` keeps the file's text and where each free value is written; a
candidate is that text with numbers written in place of the free values (the same lines,
comments kept), read by :func:`shapecli.config.load_text` like any task file. The resolved
file a search writes is the same text at the chosen values, so ``shapecli synth`` of it
reproduces the design exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from shapecli import tolerances as tol
from shapecli.config.free import SEARCH_KEY, free_values
from shapecli.config.lines import format_path
from shapecli.config.load import TaskText, load_text, read_task_file, read_yaml
from shapecli.config.plain import written
from shapecli.config.yaml_numbers import task_loader
from shapecli.errors import TaskError, TaskIssue
from shapecli.targets.cone import half_angle

__all__ = [
    "FreeParameter",
    "SearchSpace",
    "free_values",
    "load_search_space",
    "parse_search_space",
]

# where `search: auto` knows the range: the start of a family or grasp within the travel
AUTO_FROM_TRAVEL = {"start_deg": "travel_deg", "start": "travel"}
# a contact's normal offset: `search: auto` searches its cone
CONE_OFFSET = "normal_offset_deg"


@dataclass(frozen=True)
class FreeParameter:
    """One free value: its YAML path, its range, its 1-based line and where its
    ``{search: ...}`` is written in the text (character offsets)."""

    path: tuple
    lo: float
    hi: float
    line: int
    span: tuple[int, int]
    # the range is a contact's cone (a normal offset's `search: auto`): past it the task
    # is invalid, a wider range means a wider cone
    cone: bool = False

    @property
    def name(self) -> str:
        return format_path(self.path)

    def to_dict(self, value: float | None = None, passed: bool = True) -> dict:
        out = {"path": self.name, "min": self.lo, "max": self.hi, "line": self.line}
        if value is not None:
            out["value"] = value
            end = self.end_pressed(value, passed)
            if end is not None:
                out["at_end"] = end
        return out

    def end_pressed(self, value: float, passed: bool = True) -> str | None:
        """``"lower"``/``"upper"`` where a chosen value presses against an end of the range:
        within ``SEARCH_AT_END_REL`` of the span when the search passed (the range cut its
        polish off there), within ``SEARCH_FAILED_AT_END_REL`` when nothing passed (its
        best candidate is graded towards passing: the passing values may lie past it)."""
        share = tol.SEARCH_AT_END_REL if passed else tol.SEARCH_FAILED_AT_END_REL
        near = share * (self.hi - self.lo)
        if value - self.lo <= near:
            return "lower"
        if self.hi - value <= near:
            return "upper"
        return None


@dataclass(frozen=True)
class SearchSpace:
    """A task file with free parameters: its text, source and the parameters in order of
    appearance."""

    text: str
    source: str
    parameters: tuple[FreeParameter, ...]

    @property
    def bounds(self) -> list[tuple[float, float]]:
        return [(p.lo, p.hi) for p in self.parameters]

    def text_at(self, values) -> str:
        """The task file with ``values`` written in place of the free parameters."""
        if len(values) != len(self.parameters):
            raise ValueError(f"{len(values)} values for {len(self.parameters)} free parameters")
        out, at = [], 0
        for p, v in zip(self.parameters, values, strict=True):
            a, b = p.span
            out += [self.text[at:a], repr(float(v)), "\n" * self.text[a:b].count("\n")]
            at = b
        return "".join(out) + self.text[at:]

    def task_at(self, values):
        """The resolved task at ``values`` (:class:`shapecli.errors.TaskError` where these
        values make the file invalid, located in the original file's lines)."""
        return load_text(self.text_at(values), self.source)

    def midpoint(self) -> list[float]:
        return [0.5 * (p.lo + p.hi) for p in self.parameters]

    def grasp_of(self, parameter: FreeParameter) -> int | None:
        """The index of the hand grasp a free parameter belongs to (None: not a grasp's)."""
        path = parameter.path
        return path[2] if len(path) > 3 and path[:2] == ("hand", "grasps") else None

    def cut_to_grasps(self, count: int | None, fixed: dict) -> SearchSpace:
        """The hand specification cut to its first ``count`` grasps (None: all), the free
        parameters in ``fixed`` (path -> value) written in: one stage of a grasp-by-grasp
        search. Its text is the cut data dumped again (comments and lines are not the
        file's)."""
        import yaml

        data = yaml.load(self.text, Loader=task_loader())
        for path, value in fixed.items():
            node = data
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = float(value)
        if count is not None:
            data["hand"]["grasps"] = data["hand"]["grasps"][:count]
        return parse_search_space(yaml.safe_dump(data, sort_keys=False), self.source)


def _offset_key(path: tuple) -> bool:
    """Whether a free value is a contact's normal offset (one, or one of a list of them
    along the family)."""
    if path and path[-1] == CONE_OFFSET:
        return True
    return len(path) >= 2 and isinstance(path[-1], int) and path[-2] == CONE_OFFSET


def _cone_range(path: tuple, data: dict) -> list[float] | str:
    """A contact's ``normal_offset_deg: {search: auto}`` (or an entry of a list of them):
    [-P, P] for its cone of half-angle P (``normal_tolerance_deg``, or atan ``friction``),
    or what is missing."""
    node = data
    for key in path[: -1 if path[-1] == CONE_OFFSET else -2]:
        node = node[key]

    def number(value, ok) -> float | None:  # a valid YAML number, else None
        plain = isinstance(value, int | float) and not isinstance(value, bool)
        return float(value) if plain and ok(value) else None

    half = half_angle(
        number(node.get("normal_tolerance_deg"), lambda v: 0 < v < 90),
        number(node.get("friction"), lambda v: v > 0),
    )
    if half is None:
        given = [k for k in ("normal_tolerance_deg", "friction") if node.get(k) is not None]
        if given:
            return (
                f"`search: auto` takes a normal offset's range from its cone, whose "
                f"{given[0]} is {written(node[given[0]])}: expected normal_tolerance_deg "
                "(0 < P < 90) or friction (> 0), a number"
            )
        return (
            "`search: auto` takes a normal offset's range from its cone, which is not given: "
            "expected normal_tolerance_deg (0 < P < 90) or friction (> 0) beside it"
        )
    return [-half, half]


def _travel(data: dict, key: str):
    mech = data.get("mechanism")
    return mech.get(key) if isinstance(mech, dict) else None


def _range(path: tuple, spec, data: dict) -> tuple[float, float] | str:
    """(lo, hi) of one free value, or what is wrong with it."""
    if set(spec) != {SEARCH_KEY}:
        extra = ", ".join(sorted(str(k) for k in spec if k != SEARCH_KEY))
        return f"a free parameter takes only `search`, got also {extra}"
    value = spec[SEARCH_KEY]
    key = path[-1] if path and isinstance(path[-1], str) else None
    if value == "auto" and _offset_key(path):
        value = _cone_range(path, data)
        if isinstance(value, str):
            return value
    elif value == "auto":
        travel = _travel(data, AUTO_FROM_TRAVEL[key]) if key in AUTO_FROM_TRAVEL else None
        if key not in AUTO_FROM_TRAVEL:
            return (
                "`search: auto` knows the range of a start (start_deg, start) and of a "
                "normal_offset_deg (its cone) only; "
                "expected search: [min, max] here"
            )
        if not (isinstance(travel, list) and len(travel) == 2):
            where = f"mechanism.{AUTO_FROM_TRAVEL[key]}"
            return f"`search: auto` takes the range from {where}, which is not given"
        value = travel
    ok = (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
    )
    if not ok or not all(math.isfinite(v) for v in value):
        pair = isinstance(value, list) and len(value) == 2
        bad = [v for v in value if isinstance(v, str | bool)] if pair else []
        if bad:
            return f"expected search: [min, max] with two numbers, got {written(bad[0])} in it"
        return f"expected search: [min, max] with two numbers (or search: auto), got {value!r}"
    lo, hi = float(value[0]), float(value[1])
    if not lo < hi:
        return f"expected min < max, got [{value[0]}, {value[1]}]"
    return lo, hi


def parse_search_space(text: str | TaskText, source: str = "<task>") -> SearchSpace | None:
    """The free parameters of a task file's text, or of a :class:`TaskText` read already
    (None when it has none).

    Raises
    ------
    TaskError
        A free value written wrongly, or a file that is not valid at the ranges' middle
        (the located messages of any task file).
    """
    doc = text if isinstance(text, TaskText) else read_yaml(text, source)
    if doc.error is not None or not isinstance(doc.data, dict):
        return None  # the task loader reports it, located
    text, source, data, nodes = doc.text, doc.source, doc.data, doc.nodes
    hits = free_values(data)
    if not hits:
        return None
    params, issues = [], []
    for path, spec in hits:
        node = nodes[path]
        found = _range(path, spec, data)
        line = node.start_mark.line + 1
        if isinstance(found, str):
            issues.append(TaskIssue(format_path(path), found, line))
            continue
        # a block mapping ends where the next key starts: its indentation is not the
        # value's, so the span stops at the value's last character
        start, end = node.start_mark.index, node.end_mark.index
        span = (start, start + len(text[start:end].rstrip()))
        cone = spec.get(SEARCH_KEY) == "auto" and _offset_key(path)
        params.append(FreeParameter(path, found[0], found[1], line, span, cone))
    if issues:
        raise TaskError(source, issues)
    space = SearchSpace(text, source, tuple(params))
    space.task_at(space.midpoint())  # a file that is wrong whatever the values: exit 2 now
    return space


def load_search_space(path: str | Path) -> SearchSpace | None:
    """:func:`parse_search_space` of a file (None without free parameters, or when the
    file cannot be read: the task loader reports that)."""
    try:
        doc = read_task_file(path)
    except TaskError:
        return None
    return parse_search_space(doc)
