"""Reading a task file: YAML with its line index, the pydantic models, the section checks."""

from __future__ import annotations

from pathlib import Path

from pydantic import (
    ValidationError,
)

from shapecli.config.free import free_values
from shapecli.config.hand import (
    SPATIAL_MECHANISMS,
)
from shapecli.config.lines import format_path, index_lines, line_of
from shapecli.config.messages import issue_from_pydantic, without_other_branches
from shapecli.config.models import (
    GENERATED_STABILITY_FAMILY,
    ContactModel,
    GraspStabilityModel,
    TaskModel,
)
from shapecli.config.problems import semantic_problems, spatial_problems, target_problems
from shapecli.config.resolve import resolve
from shapecli.errors import TaskError, TaskIssue
from shapecli.synth.task import Task
from shapecli.targets.stability import stability_contact

__all__ = ["load_task", "load_text", "parse_task"]


def load_task(path: str | Path) -> Task:
    """Read, validate and resolve a task file.

    Raises
    ------
    TaskError
        With one line per problem: ``FILE:LINE: PATH: message``.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError as e:
        raise TaskError(str(path), [TaskIssue("", "no such file")]) from e
    except (OSError, UnicodeDecodeError) as e:
        raise TaskError(str(path), [TaskIssue("", f"cannot read the file: {e}")]) from e
    return load_text(text, str(path))


def load_text(text: str, source: str = "<task>") -> Task:
    """Validate and resolve a task file's text (``source`` names it in messages)."""
    model, lines = parse_task(text, source)
    return resolve(model, source, lines)


def parse_task(text: str, source: str = "<task>") -> tuple[TaskModel, dict]:
    """Parse YAML text into a validated :class:`TaskModel` and its line index.

    Returns
    -------
    model : TaskModel
    lines : dict
        YAML path tuple -> 1-based line number.
    """
    import yaml

    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        problem = getattr(e, "problem", None) or str(e)
        context, context_mark = getattr(e, "context", None), getattr(e, "context_mark", None)
        if context and context_mark is not None:
            problem += f" ({context} that starts at line {context_mark.line + 1})"
        raise TaskError(source, [TaskIssue("", f"not valid YAML: {problem}", line)]) from e
    if root is None:
        raise TaskError(source, [TaskIssue("", "empty file; expected a task mapping")])
    lines: dict[tuple, int] = {}
    issues: list[TaskIssue] = []
    index_lines(root, (), lines, issues)
    if issues:
        raise TaskError(source, issues)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:  # e.g. a tag the safe loader refuses
        raise TaskError(source, [TaskIssue("", f"not valid YAML: {e}")]) from e
    if not isinstance(data, dict):
        raise TaskError(
            source,
            [
                TaskIssue(
                    "",
                    f"expected a mapping of task keys, got {type(data).__name__}",
                    root.start_mark.line + 1,
                )
            ],
        )
    free = free_values(data)
    if free:
        raise TaskError(
            source,
            [
                TaskIssue(
                    format_path(path),
                    "a free parameter ({search: ...}): only `shapecli synth` searches; use "
                    "the file it writes, OUT/NAME.resolved.yaml, which has the chosen values",
                    line_of(path, lines),
                )
                for path, _ in free
            ],
        )
    try:
        model = TaskModel.model_validate(data)
    except ValidationError as e:
        errors = without_other_branches(e.errors(), data)
        issues = [issue_from_pydantic(err, data, lines) for err in errors]
        # union members that fail alike (a span of numbers or of a number and auto)
        raise TaskError(source, list(dict.fromkeys(issues))) from None
    if model.grasp_stability is not None:
        model = model.model_copy(
            update={"contacts": [*model.contacts, _stability_contact(model.grasp_stability)]}
        )
    if model.mechanism.type in SPATIAL_MECHANISMS or model.hand is not None:
        issues = [
            TaskIssue(format_path(loc), message, line_of(loc, lines))
            for loc, message in spatial_problems(model) + semantic_problems(model)
        ]
        if issues:
            raise TaskError(source, issues)
        return model, lines
    issues = [
        TaskIssue(format_path(loc), message, line_of(loc, lines))
        for loc, message in target_problems(model)
    ]
    if issues:
        raise TaskError(source, issues)
    return model, lines


def _stability_contact(section: GraspStabilityModel) -> ContactModel:
    """The grasp-stability study's right-finger family as a ``contacts`` entry (§7.2)."""
    points, normals = stability_contact(section)
    return ContactModel(
        name=GENERATED_STABILITY_FAMILY,
        points=[tuple(map(float, p)) for p in points],
        normals=[tuple(map(float, n)) for n in normals],
        samples=section.samples,
        start_deg=section.start_deg,
    )
