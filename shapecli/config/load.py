"""Reading a task file: YAML with its line index, the pydantic models, the section checks."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from pydantic import (
    ValidationError,
)

from shapecli.config.free import free_values
from shapecli.config.hand import (
    SPATIAL_MECHANISMS,
)
from shapecli.config.lines import format_path, index_lines, index_nodes, line_of
from shapecli.config.messages import issue_from_pydantic, without_other_branches
from shapecli.config.models import (
    GENERATED_STABILITY_FAMILY,
    ContactModel,
    GraspStabilityModel,
    TaskModel,
)
from shapecli.config.problems import semantic_problems, spatial_problems, target_problems
from shapecli.config.resolve import resolve
from shapecli.config.yaml_numbers import task_loader
from shapecli.errors import TaskError, TaskIssue
from shapecli.synth.task import Task
from shapecli.targets.stability import stability_contact

__all__ = ["TaskText", "load_task", "load_text", "parse_task", "read_task_file", "read_yaml"]


@dataclass(frozen=True)
class TaskText:
    """A task file's text with its YAML read once (:func:`read_yaml`), for the task loader
    and the search space alike: the node tree's line index and nodes by path (taken before
    the data is built from it: building merges ``<<`` keys into the nodes), the data, and
    the YAML error, if any, the loader reports (located)."""

    text: str
    source: str
    root: object = None  # the composed node tree (None: empty, or not YAML)
    data: object = None
    lines: dict = field(default_factory=dict)
    issues: list = field(default_factory=list)  # the line index's (duplicate keys, ...)
    nodes: dict = field(default_factory=dict)
    error: TaskError | None = None  # the text is not valid YAML


def read_task_file(path: str | Path) -> TaskText:
    """A task file read and its YAML parsed, once.

    Raises
    ------
    TaskError
        The file cannot be read (its YAML's problems are the loader's to report).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError as e:
        raise TaskError(str(path), [TaskIssue("", "no such file")]) from e
    except (OSError, UnicodeDecodeError) as e:
        raise TaskError(str(path), [TaskIssue("", f"cannot read the file: {e}")]) from e
    return read_yaml(text, str(path))


def read_yaml(text: str, source: str = "<task>") -> TaskText:
    """``text``'s YAML composed once, indexed, then built into data (safe loader)."""
    import yaml

    try:
        loader = task_loader()(text)  # its reader refuses some characters already
    except yaml.YAMLError as e:
        return TaskText(text, source, error=_yaml_error(source, e))
    try:
        try:
            root = loader.get_single_node()
        except yaml.YAMLError as e:
            return TaskText(text, source, error=_yaml_error(source, e))
        if root is None:
            return TaskText(text, source)
        lines: dict[tuple, int] = {}
        issues: list[TaskIssue] = []
        index_lines(root, (), lines, issues)
        nodes: dict = {}
        index_nodes(root, (), nodes)
        try:
            data = loader.construct_document(root)
        except yaml.YAMLError as e:  # e.g. a tag the safe loader refuses
            error = TaskError(source, [TaskIssue("", f"not valid YAML: {e}")])
            return TaskText(text, source, root, None, lines, issues, nodes, error)
        return TaskText(text, source, root, data, lines, issues, nodes)
    finally:
        loader.dispose()


def _yaml_error(source: str, e) -> TaskError:
    mark = getattr(e, "problem_mark", None)
    line = mark.line + 1 if mark is not None else None
    problem = getattr(e, "problem", None) or str(e)
    context, context_mark = getattr(e, "context", None), getattr(e, "context_mark", None)
    if context and context_mark is not None:
        problem += f" ({context} that starts at line {context_mark.line + 1})"
    return TaskError(source, [TaskIssue("", f"not valid YAML: {problem}", line)])


def load_task(path: str | Path) -> Task:
    """Read, validate and resolve a task file.

    Raises
    ------
    TaskError
        With one line per problem: ``FILE:LINE: PATH: message``.
    """
    return load_text(read_task_file(path))


def load_text(text: str | TaskText, source: str = "<task>") -> Task:
    """Validate and resolve a task file's text (``source`` names it in messages; a
    :class:`TaskText` names itself)."""
    model, lines = parse_task(text, source)
    source = text.source if isinstance(text, TaskText) else source
    return resolve(model, source, lines)


def parse_task(text: str | TaskText, source: str = "<task>") -> tuple[TaskModel, dict]:
    """Parse YAML text (or a :class:`TaskText`, read already) into a validated
    :class:`TaskModel` and its line index.

    Returns
    -------
    model : TaskModel
    lines : dict
        YAML path tuple -> 1-based line number.
    """
    doc = text if isinstance(text, TaskText) else read_yaml(text, source)
    source = doc.source
    if doc.error is not None and doc.root is None:
        raise doc.error  # not YAML
    root, lines = doc.root, doc.lines
    if root is None:
        raise TaskError(source, [TaskIssue("", "empty file; expected a task mapping")])
    if doc.issues:
        raise TaskError(source, doc.issues)
    if doc.error is not None:
        raise doc.error  # composed, but its data cannot be built
    data = doc.data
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
