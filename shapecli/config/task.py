"""The task file (DESIGN.md §3): pydantic models that mirror the YAML, and its loader.

The models are strict (unknown keys are errors, NaN/inf rejected) and know nothing of the
core; :func:`resolve` turns a validated model into core objects (a mechanism and contact
families, radians and float64 throughout). Every problem is reported as a
:class:`~shapecli.errors.TaskError` whose lines name the file, the line, the YAML path, the
bad value and what was expected.
"""

from __future__ import annotations

import difflib
import math
import re
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    Field,
    ValidationError,
    field_validator,
)

from shapecli import tolerances as tol
from shapecli.errors import TaskError, TaskIssue
from shapecli.config.types import (
    MAX_COORDINATE,
    Coordinate,
    Direction,
    PositiveLength,
    Span,
    Vec2,
)
from shapecli.config.types import Strict as _Strict
from shapecli.config.types import direction as _direction
from shapecli.config.hand import (
    SPATIAL_MECHANISMS,
    DoubleRevoluteModel,
    HandModel,
    Poses3DModel,
    Revolute3DModel,
)
from shapecli.config.targets import TARGET_TYPES, GripperModel, TargetModel

__all__ = [
    "TaskModel",
    "RevoluteModel",
    "PrismaticModel",
    "PosesModel",
    "FourBarModel",
    "HoekensModel",
    "EllipticTrammelModel",
    "MechanismModel",
    "ANGULAR_MECHANISMS",
    "MECHANISM_TYPES",
    "ContactModel",
    "GraspStabilityModel",
    "ExportModel",
    "PartModel",
    "EXPORT_FORMATS",
    "GENERATED_STABILITY_FAMILY",
    "Task",
    "PLANNED_MECHANISMS",
    "load_task",
    "parse_task",
    "resolve",
]

# Mechanism types of DESIGN.md §3 that later issues add; named here so that a task using
# one gets "not available in this version" rather than "unknown type".
PLANNED_MECHANISMS: tuple[str, ...] = ()


class RevoluteModel(_Strict):
    """Planar revolute joint; t turns the effector counter-clockwise about ``center``."""

    type: Literal["revolute"]
    center: Vec2 = Field((0.0, 0.0), description="joint centre [x, y], task units")
    travel_deg: Span = Field(description="[min, max] joint angle in degrees; must contain 0")


class PrismaticModel(_Strict):
    """Planar prismatic joint; t translates the effector along ``direction``."""

    type: Literal["prismatic"]
    direction: Direction
    travel: Span = Field(description="[min, max] displacement, task units; must contain 0")

    _check_direction = field_validator("direction")(_direction)


class FourBarModel(_Strict):
    """Four-bar linkage, effector on the coupler; t turns the crank counter-clockwise."""

    type: Literal["four_bar"]
    crank_pivot: Vec2 = Field(description="ground pivot A of the crank [x, y]")
    rocker_pivot: Vec2 = Field(description="ground pivot D of the rocker [x, y]")
    crank: PositiveLength = Field(description="crank length |AB|")
    coupler: PositiveLength = Field(description="coupler length |BC|")
    rocker: PositiveLength = Field(description="rocker length |DC|")
    crank_angle_deg: float = Field(0.0, description="crank angle at t = 0, from +x")
    branch: Literal["open", "crossed"] = Field(
        "open", description="assembly mode: C left (open) or right (crossed) of B -> D"
    )
    travel_deg: Span = Field(description="[min, max] crank rotation in degrees; contains 0")


class HoekensModel(_Strict):
    """Hoekens straight-line linkage: a four-bar with links 1 : 2.5 : 2.5 and ground 2."""

    type: Literal["hoekens"]
    origin: Vec2 = Field((0.0, 0.0), description="crank pivot [x, y]")
    scale: PositiveLength = Field(description="crank length; the other links scale with it")
    rotation_deg: float = Field(0.0, description="direction of the rocker pivot from origin")
    crank_angle_deg: float = Field(0.0, description="crank angle at t = 0, from +x")
    branch: Literal["open", "crossed"] = "open"
    travel_deg: Span = Field(description="[min, max] crank rotation in degrees; contains 0")


class EllipticTrammelModel(_Strict):
    """A rod whose ends slide on the x and y guides through ``origin``."""

    type: Literal["elliptic_trammel"]
    origin: Vec2 = Field((0.0, 0.0), description="where the guides cross [x, y]")
    length: PositiveLength = Field(description="rod length")
    angle_deg: float = Field(45.0, description="rod angle parameter q at t = 0")
    travel_deg: Span = Field(description="[min, max] change of q in degrees; contains 0")


class PosesModel(_Strict):
    """Effector poses [t, x, y, theta_deg] at tabulated t, interpolated C² in t."""

    type: Literal["poses"]
    table: list[tuple[Coordinate, Coordinate, Coordinate, Coordinate]] = Field(
        min_length=2, description="rows [t, x, y, theta_deg], t strictly increasing"
    )
    travel: Span | None = Field(None, description="[min, max] t; default the table's range")


MechanismModel = Annotated[
    RevoluteModel
    | PrismaticModel
    | FourBarModel
    | HoekensModel
    | EllipticTrammelModel
    | PosesModel
    | Revolute3DModel
    | DoubleRevoluteModel
    | Poses3DModel,
    Field(discriminator="type"),
]
# Mechanisms whose configuration t is an angle (task files: `travel_deg`, `start_deg`).
ANGULAR_MECHANISMS = (
    "revolute",
    "four_bar",
    "hoekens",
    "elliptic_trammel",
    "revolute3d",
    "double_revolute",
)
MECHANISM_TYPES = (
    "revolute",
    "prismatic",
    "four_bar",
    "hoekens",
    "elliptic_trammel",
    "poses",
    *SPATIAL_MECHANISMS,
)


class ContactModel(_Strict):
    """One contact family: a polyline of contact points with their normals (DESIGN.md §1)."""

    name: str = Field(min_length=1, description="family name, used in reports")
    points: list[Vec2] = Field(
        min_length=2, description="polyline through the contact points, task units"
    )
    normal: Direction | None = Field(
        None, description="one effector-outward normal for all points (n.v > 0)"
    )
    normals: list[Direction] | None = Field(None, description="one normal per point")
    samples: int = Field(200, ge=10, le=100_000, description="resampled constraints")
    start_deg: float | None = Field(
        None, description="angular mechanisms: t (deg) at which points[0] is contacted"
    )
    start: float | None = Field(
        None, description="other mechanisms: t at which points[0] is contacted"
    )

    _check_normal = field_validator("normal")(_direction)

    @field_validator("normals")
    @classmethod
    def _check_normals(cls, value):
        return None if value is None else [_direction(n) for n in value]


class GraspStabilityModel(_Strict):
    """The grasp-stability study of thesis §7.2 (Fig. 23-26), dimensionless as there.

    A two-fingered gripper with a flat palm (y = 0, from -palm_half_width to
    +palm_half_width) grasps a disk resting on the palm at lateral position x. The task's
    mechanism drives the right finger; the left finger is its mirror image about x = 0.
    The right finger's contact constraints follow the thesis's three rules: at the central
    grasp it touches the disk at ``central_contact_deg`` (angle about the disk's centre,
    from +x); a disk displaced towards it (x > 0) is touched nearer the equator, where the
    finger pushes it back easily; a disk displaced away (x < 0) higher up, where pushing
    it further away is hard: the contact angle is central_contact_deg - contact_slope_deg x.
    """

    disk_radius: PositiveLength = Field(0.5, description="disk radius (diameter 1 in §7.2)")
    palm_half_width: PositiveLength = Field(1.0, description="palm radius (1 in §7.2)")
    finger_stiffness: PositiveLength = Field(1.0, description="k_f of eq. (16)")
    stall_torque: PositiveLength = Field(1.0, description="tau_m of eq. (16)")
    central_contact_deg: float = Field(30.0, gt=0, lt=90)
    contact_slope_deg: float = Field(60.0, description="deg of contact angle per unit x")
    displacement: PositiveLength = Field(0.25, description="disk positions x in [-d, d]")
    samples: int = Field(200, ge=10, le=100_000)
    start_deg: float = Field(0.0, description="t at which the disk at x = -d is touched")


GENERATED_STABILITY_FAMILY = "grasp-stability"

EXPORT_FORMATS = ("svg", "dxf", "stl", "3mf", "step")


class PartModel(_Strict):
    """How the working profile becomes a part (a plate), all lengths in task units."""

    thickness: PositiveLength = Field(5.0, description="extrusion depth of the plate")
    back_offset: PositiveLength = Field(
        4.0, description="width of the plate behind the working edge (offset along -n)"
    )
    hub_radius: float = Field(
        6.0, ge=0, le=MAX_COORDINATE, description="revolute: hub round the joint (0: none)"
    )
    bore_diameter: float = Field(
        4.0, ge=0, le=MAX_COORDINATE, description="revolute: bore at the joint (0: none)"
    )
    flange_length: float = Field(
        10.0,
        ge=0,
        le=MAX_COORDINATE,
        description="other mechanisms: mounting tab behind the plate's middle (0: none)",
    )
    flange_width: PositiveLength = Field(8.0, description="width of the mounting tab")


class ExportModel(_Strict):
    """Which files `shapecli synth` writes beside design.json, and the part they show."""

    formats: list[Literal["svg", "dxf", "stl", "3mf", "step"]] = Field(
        default_factory=list, description="export formats"
    )
    part: PartModel = Field(default_factory=PartModel)
    annotate: bool = Field(
        False, description="SVG: mark where each family's contacts are made (not for cutting)"
    )


class TaskModel(_Strict):
    """A shapecli task file."""

    name: str = Field(
        pattern=r"^[A-Za-z0-9][A-Za-z0-9._-]*$",
        description="task name, used for output file names",
    )
    units: Literal["mm", "in"] = "mm"
    mechanism: MechanismModel
    contacts: list[ContactModel] = Field(default_factory=list)
    grasp_stability: GraspStabilityModel | None = None
    targets: list[TargetModel] = Field(
        default_factory=list, description="grasp targets: objects and the grasps wanted on them"
    )
    gripper: GripperModel | None = Field(
        None, description="the whole gripper: mirrored fingers and the palm"
    )
    hand: HandModel | None = Field(
        None, description="spatial: the MLab Hand's grasps on finger 0 (DESIGN.md §6)"
    )
    export: ExportModel = Field(default_factory=ExportModel)


@dataclass(frozen=True)
class Task:
    """A validated task resolved into core objects.

    Attributes
    ----------
    model : TaskModel
        The task as written (with defaults filled in).
    mechanism : Mechanism
        The core mechanism.
    families : list of ContactFamily
        One per ``contacts`` entry, resampled.
    starts : list of float or None
        Start configuration of each family (rad or length); None: chosen by the solver
        for the smoothest bridge from the previous family.
    size : float, task units
        The task's size: the diagonal of the bounding box of every contact point and the
        mechanism's fixed geometry. Relative tolerances scale with it.
    source : str
        Where the task came from (file path), for messages.
    lines : dict
        YAML path tuple -> 1-based line, for messages about a part of the task.
    targets : list of TargetPlan
        The grasp targets planned: their families (already in ``families``) and the object
        instances the first-contact check closes the gripper on.
    """

    def where(self, loc: tuple) -> str:
        """``FILE:LINE: PATH`` for a YAML path, as error messages start."""
        line = _line_of(loc, self.lines)
        head = f"{self.source}:{line}" if line is not None else self.source
        return f"{head}: {_format_path(loc)}"

    def family_index(self, name: str) -> int:
        return next(i for i, c in enumerate(self.model.contacts) if c.name == name)

    def family_path(self, name: str) -> tuple:
        """The YAML path a family comes from (a generated family: its generating section)."""
        generated = generated_family_paths(self.model)
        if name in generated:
            return generated[name]
        if self.hand is not None:
            hand = self.model.hand
            for k, c in enumerate(hand.contacts):
                if c.name == name:
                    return ("hand", "contacts", k)
            for k, g in enumerate(hand.grasps):
                label = g.name or f"{g.type}-{k}"
                if name == label or name.startswith(label + ".finger"):
                    return ("hand", "grasps", k)
            return ("hand",)
        return ("contacts", self.family_index(name))

    model: TaskModel
    mechanism: Any
    families: list
    starts: list[float | None]
    size: float
    source: str = "<task>"
    lines: dict = field(default_factory=dict, repr=False, compare=False)
    targets: list = field(default_factory=list, repr=False, compare=False)
    hand: Any = field(default=None, repr=False, compare=False)

    @property
    def name(self) -> str:
        return self.model.name

    @property
    def units(self) -> str:
        return self.model.units


# ----------------------------------------------------------------------------- loading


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
    model, lines = parse_task(text, str(path))
    return resolve(model, str(path), lines)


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
    _index_lines(root, (), lines, issues)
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
    try:
        model = TaskModel.model_validate(data)
    except ValidationError as e:
        errors = _without_other_branches(e.errors(), data)
        issues = [_issue_from_pydantic(err, data, lines) for err in errors]
        raise TaskError(source, issues) from None
    if model.grasp_stability is not None:
        from shapecli.targets.stability import stability_contact_model

        model = model.model_copy(
            update={"contacts": [*model.contacts, stability_contact_model(model.grasp_stability)]}
        )
    if model.mechanism.type in SPATIAL_MECHANISMS or model.hand is not None:
        issues = [
            TaskIssue(_format_path(loc), message, _line_of(loc, lines))
            for loc, message in _spatial_problems(model) + _semantic_problems(model)
        ]
        if issues:
            raise TaskError(source, issues)
        return model, lines
    issues = [
        TaskIssue(_format_path(loc), message, _line_of(loc, lines))
        for loc, message in _target_problems(model)
    ]
    if issues:
        raise TaskError(source, issues)
    if model.targets:
        model = model.model_copy(update={"contacts": [*model.contacts, *_target_contacts(model)]})
    if not model.contacts:
        raise TaskError(
            source,
            [
                TaskIssue(
                    "contacts",
                    "missing; give contact families, targets or a grasp_stability section",
                    _line_of((), lines),
                )
            ],
        )
    origins = generated_family_paths(model)
    issues = []
    for loc, message in _semantic_problems(model):
        loc = _origin_path(loc, origins, model)
        issues.append(TaskIssue(_format_path(loc), message, _line_of(loc, lines)))
    if issues:
        raise TaskError(source, issues)
    return model, lines


def _index_lines(node, prefix: tuple, lines: dict, issues: list) -> None:
    """Record the 1-based line of every YAML node by its path; flag duplicate keys."""
    import yaml

    lines[prefix] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        seen: set = set()
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                issues.append(
                    TaskIssue(
                        _format_path(prefix),
                        "a key is itself a list or mapping (stray braces or brackets?); "
                        "expected plain key names",
                        key_node.start_mark.line + 1,
                    )
                )
                continue
            key = key_node.value
            if key in seen:
                issues.append(
                    TaskIssue(
                        _format_path(prefix + (key,)),
                        "duplicate key; each key may appear once",
                        key_node.start_mark.line + 1,
                    )
                )
            seen.add(key)
            _index_lines(value_node, prefix + (key,), lines, issues)
            # A key's own line is where a designer looks, also for block values.
            lines[prefix + (key,)] = key_node.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _index_lines(item, prefix + (i,), lines, issues)


def _format_path(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_-]*", str(part)):
            out += f"[{str(part)!r}]"  # a key with spaces, control characters, or none
        else:
            out += f".{part}" if out else str(part)
    return out


def _line_of(loc: tuple, lines: dict) -> int | None:
    for n in range(len(loc), -1, -1):
        if loc[:n] in lines:
            return lines[loc[:n]]
    return None


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _data_path(loc: tuple, data: Any) -> tuple[tuple, bool]:
    """pydantic's error location as a path in the task file, and whether a union member's
    label was dropped from it. Unions put labels in the location that are no key of the
    file: a discriminated union its tag (mechanism.revolute.center, targets.0.disk_scale,
    hand.grasps.4.pinch.side), a plain one its member's type (offset.constrained-float,
    offset.list[constrained-float].0). Each is dropped where the file has no such key: at a
    mapping whose ``type`` it is, or inside a value that is no mapping."""
    out, node, dropped = [], data, False
    for part in loc:
        if isinstance(part, int):
            out.append(part)
            ok = isinstance(node, list) and 0 <= part < len(node)
            node = node[part] if ok else None
        elif isinstance(node, dict) and part in node:
            out.append(part)
            node = node[part]
        elif isinstance(node, dict) and node.get("type") == part:
            pass  # a discriminated union's tag
        elif node is not None and not isinstance(node, dict):
            dropped = True  # a plain union's member label, inside the value
        else:
            out.append(part)  # a missing or unknown key
            node = None
    return tuple(out), dropped


# pydantic's "input is not of this member's type" errors: where a value may be one number or a
# list of them, the member that does not fit the given kind says only that
_WRONG_KIND = ("float_type", "int_type", "list_type", "string_type", "tuple_type", "dict_type")


def _without_other_branches(errors: list[dict], data: Any) -> list[dict]:
    """Drop a plain union member's "not of my kind" error where another member of the same
    value says what is wrong with it (offset: [-0.4, ...] is reported as its first element
    being negative, not also as "not a number")."""
    paths = [_data_path(tuple(err["loc"]), data) for err in errors]
    out = []
    for k, (err, (path, dropped)) in enumerate(zip(errors, paths, strict=True)):
        told = any(p[: len(path)] == path for j, (p, _) in enumerate(paths) if j != k)
        if not (dropped and err["type"] in _WRONG_KIND and told):
            out.append(err)
    return out


def _issue_from_pydantic(err: dict, data: Any, lines: dict) -> TaskIssue:
    """Turn one pydantic error into a TaskIssue that says what arrived and what was expected."""
    loc = list(_data_path(tuple(err["loc"]), data)[0])
    kind = err["type"]
    types = TARGET_TYPES if loc and loc[0] == "targets" else MECHANISM_TYPES
    loc_t = tuple(loc)
    line = _line_of(loc_t, lines)
    value = err.get("input")
    if kind == "union_tag_invalid":
        tag = err.get("ctx", {}).get("tag")
        what = "target" if types is TARGET_TYPES else "mechanism"
        if tag in PLANNED_MECHANISMS:
            msg = (
                f"mechanism type {tag!r} is not available in this version of shapecli; "
                f"expected one of {', '.join(types)}"
            )
        else:
            msg = f"unknown {what} type {tag!r}; expected one of {', '.join(types)}"
        return TaskIssue(_format_path(loc_t + ("type",)), msg, _line_of(loc_t + ("type",), lines))
    if kind == "union_tag_not_found":
        return TaskIssue(
            _format_path(loc_t + ("type",)),
            f"missing; expected one of {', '.join(types)}",
            line,
        )
    if kind == "missing":
        return TaskIssue(_format_path(loc_t), "missing required key", line)
    if kind == "extra_forbidden":
        allowed = _allowed_keys(loc_t[:-1], data)
        msg = "unknown key"
        if allowed:
            close = difflib.get_close_matches(str(loc_t[-1]), allowed, n=1)
            msg += f" (did you mean {close[0]!r}?)" if close else ""
            msg += f"; expected one of: {', '.join(allowed)}"
        return TaskIssue(_format_path(loc_t), msg, line)
    if kind in ("too_short", "too_long") and isinstance(value, (list, tuple)):
        if isinstance(loc_t[-1], str) and loc_t[-1] == "points":
            return TaskIssue(_format_path(loc_t), f"need at least 2 points, got {len(value)}", line)
        return TaskIssue(_format_path(loc_t), f"{err['msg']}; got {_show(value)}", line)
    if kind == "string_pattern_mismatch" and loc_t == ("name",):
        return TaskIssue(
            "name",
            f"{_show(value)} cannot name output files; expected letters, digits, '.', '_' or "
            "'-', starting with a letter or digit",
            line,
        )
    if kind == "zero_vector":
        return TaskIssue(_format_path(loc_t), err["msg"], line)
    if kind in ("finite_number",):
        return TaskIssue(_format_path(loc_t), f"expected a finite number; got {_show(value)}", line)
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    return TaskIssue(_format_path(loc_t), f"{msg[0].lower()}{msg[1:]}; got {_show(value)}", line)


def _allowed_keys(loc: tuple, data: Any) -> list[str]:
    """The keys the model at ``loc`` accepts (resolving list items and the union's tag)."""
    model: Any = TaskModel
    obj = data
    item = None  # a list field's item annotation, resolved once the index says which item
    for part in loc:
        try:
            obj = obj[part]
        except (KeyError, IndexError, TypeError):
            return []
        if isinstance(part, int):
            if item is not None:
                model, item = _inner_model(item, obj), None
            continue
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return []
        field = model.model_fields.get(part)
        if field is None:
            return []
        item = _list_item(field.annotation)
        model = _inner_model(field.annotation, obj)
    if isinstance(model, type) and issubclass(model, BaseModel):
        return list(model.model_fields)
    return []


def _list_item(annotation: Any) -> Any:
    """The item annotation of a list-valued field (through Annotated), else None."""
    origin = typing.get_origin(annotation)
    if origin is Annotated:
        return _list_item(typing.get_args(annotation)[0])
    return typing.get_args(annotation)[0] if origin is list else None


def _inner_model(annotation: Any, obj: Any) -> Any:
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is Annotated:
        return _inner_model(args[0], obj)
    if origin is list:
        return _inner_model(args[0], obj[0] if isinstance(obj, list) and obj else None)
    if origin is Union or (origin is not None and type(annotation).__name__ == "UnionType"):
        for member in args:
            if isinstance(member, type) and issubclass(member, BaseModel):
                tag = member.model_fields.get("type")
                if tag is None or not isinstance(obj, dict):
                    return member
                if obj.get("type") in typing.get_args(tag.annotation):
                    return member
        return None
    return annotation


def generated_family_paths(model: TaskModel) -> dict[str, tuple]:
    """Name -> YAML path of every contact family a section generates (not ``contacts``)."""
    out: dict[str, tuple] = {}
    if model.grasp_stability is not None:
        out[GENERATED_STABILITY_FAMILY] = ("grasp_stability",)
    for i, target in enumerate(model.targets):
        if target.type == "spheres_planar":
            for kind in ("enveloping", "fingertip"):
                out[f"{target.name}.{kind}"] = ("targets", i, kind)
        else:
            out[target.name] = ("targets", i)
    return out


def _origin_path(loc: tuple, origins: dict[str, tuple], model: TaskModel | None = None) -> tuple:
    """A problem found in a generated ``contacts`` entry, moved to the section it came from
    (keys the section has too, like ``start_deg``, are kept; generated points are not)."""
    if model is None or len(loc) < 2 or loc[0] != "contacts" or not isinstance(loc[1], int):
        return loc
    name = model.contacts[loc[1]].name
    if name not in origins:
        return loc
    rest = loc[2:3] if loc[2:3] and loc[2] in ("start_deg", "start", "samples", "name") else ()
    return origins[name] + rest


def _target_contacts(model: TaskModel) -> list[ContactModel]:
    """The ``contacts`` entries the targets generate (thesis §6.2: grasp -> contacts)."""
    from shapecli.targets import plan_targets

    angular = model.mechanism.type in ANGULAR_MECHANISMS
    out = []
    for plan in plan_targets(model):
        for fam in plan.families:
            out.append(
                ContactModel(
                    name=fam.name,
                    points=[tuple(map(float, p)) for p in fam.points],
                    normals=[tuple(map(float, n)) for n in fam.normals],
                    samples=fam.samples,
                    start_deg=fam.start if angular else None,
                    start=None if angular else fam.start,
                )
            )
    return out


def _spatial_problems(model: TaskModel) -> list[tuple[tuple, str]]:
    """A spatial task: a spatial mechanism with a ``hand`` section, nothing planar."""
    problems: list[tuple[tuple, str]] = []
    spatial = model.mechanism.type in SPATIAL_MECHANISMS
    if not spatial:
        return [
            (
                ("hand",),
                f"the hand is spatial; expected a revolute3d mechanism for finger 0, got "
                f"{model.mechanism.type}",
            )
        ]
    if model.hand is None:
        return [
            (
                ("hand",),
                "missing; a spatial mechanism's task needs a hand section in this version "
                "(explicit spatial contacts are not available yet)",
            )
        ]
    if model.mechanism.type != "revolute3d":
        problems.append(
            (
                ("mechanism", "type"),
                f"the hand's fingers turn on revolute3d joints; got {model.mechanism.type}",
            )
        )
    for key in ("contacts", "targets", "grasp_stability", "gripper"):
        if getattr(model, key):
            problems.append(((key,), "planar section; a spatial task takes a hand section"))
    lo, hi = model.hand.outline.z or (0.0, 1.0)
    if not lo < hi:
        problems.append((("hand", "outline", "z"), f"[{lo:g}, {hi:g}]: expected min < max"))
    outline = model.hand.outline
    if outline.taper_z is not None:
        za, zb = outline.taper_z
        if not za < zb:
            problems.append(
                (("hand", "outline", "taper_z"), f"[{za:g}, {zb:g}]: expected start < end")
            )
        if outline.tip_width is None:
            problems.append((("hand", "outline", "taper_z"), "given without a tip_width"))
    if outline.tip_width is not None and outline.tip_width > outline.width:
        problems.append(
            (
                ("hand", "outline", "tip_width"),
                f"{outline.tip_width:g}: expected at most the width ({outline.width:g}); "
                "the fingertip narrows",
            )
        )
    if not model.hand.grasps and not model.hand.contacts:
        problems.append((("hand",), "no grasps and no contacts: nothing to shape the finger"))
    problems += _hand_contact_problems(model.hand.contacts)
    for i, grasp in enumerate(model.hand.grasps):
        where = ("hand", "grasps", i)
        if grasp.type == "pinch":
            a0, a1 = grasp.side
            if not 0 < a0 < a1:
                problems.append((where + ("side",), f"[{a0:g}, {a1:g}]: expected 0 < min < max"))
            length = grasp.length or 2 * grasp.height
            if length <= grasp.height:
                problems.append(
                    (
                        where + ("length",),
                        f"{length:g}: expected more than the contact height ({grasp.height:g})",
                    )
                )
            if model.hand.fingers < 3:
                problems.append((where, "a pinch is made by fingers 1 and 2; expected fingers: 3"))
            continue
        r0, r1 = grasp.radius
        if not 0 < r0 < r1:
            problems.append((where + ("radius",), f"[{r0:g}, {r1:g}]: expected 0 < min < max"))
        if grasp.type == "prismatic_enveloping":
            if model.hand.fingers < 3:
                problems.append(
                    (where, "fingers 1 and 2 make half of this grasp; expected fingers: 3")
                )
            if grasp.finger0 is not None:
                problems += _shared_strip_problems(model, grasp, where)
            continue
        if grasp.type == "circular_fingertip" and grasp.height is None:
            problems.append((where, "missing height: the held spheres' centre above the palm"))
        if grasp.type == "prismatic_fingertip" and grasp.height is None:
            problems.append((where, "missing height: where the fingertips touch the cylinders"))
        if grasp.type.startswith("circular") and grasp.elevation_deg is None:
            problems.append((where, "missing elevation_deg: where each finger touches the sphere"))
        if grasp.type == "prismatic_fingertip" and grasp.elevation_deg is not None:
            problems.append(
                (where + ("elevation_deg",), "cylinders are touched square on; expected none")
            )
        if grasp.type == "circular_enveloping" and grasp.height is not None:
            problems.append((where + ("height",), "enveloped spheres rest on the palm"))
    return problems


def _hand_contact_problems(contacts) -> list[tuple[tuple, str]]:
    """Explicit spatial strips and patches: one kind each, matching shapes, real normals."""
    import numpy as np

    problems: list[tuple[tuple, str]] = []
    names: dict[str, int] = {}
    for i, c in enumerate(contacts):
        where = ("hand", "contacts", i)
        if c.name in names:
            problems.append((where + ("name",), f"{c.name!r} is used by contacts[{names[c.name]}]"))
        names.setdefault(c.name, i)
        strip, patch = c.points is not None or c.normals is not None, c.grid is not None
        if strip == patch:
            problems.append(
                (where, "expected a strip (points and normals) or a patch (grid), not both/none")
            )
            continue
        if strip:
            if c.points is None or c.normals is None:
                problems.append((where, "a strip needs both points and normals"))
                continue
            if len(c.points) != len(c.normals):
                problems.append(
                    (
                        where + ("normals",),
                        f"{len(c.normals)} normals for {len(c.points)} points: expected one each",
                    )
                )
            pts = np.asarray(c.points, dtype=float)
            if np.any(np.linalg.norm(np.diff(pts, axis=0), axis=1) == 0.0):
                problems.append((where + ("points",), "two consecutive points coincide"))
            normals = c.normals
        else:
            rows = [len(r) for r in c.grid.points]
            if len(set(rows)) != 1 or rows[0] < 3:
                problems.append(
                    (
                        where + ("grid", "points"),
                        f"rows of {rows} points: expected equal rows of >= 3",
                    )
                )
                continue
            if [len(r) for r in c.grid.normals] != rows:
                problems.append(
                    (where + ("grid", "normals"), "expected one normal per grid point, row by row")
                )
                continue
            if c.start_deg is None:
                problems.append((where, "a patch needs start_deg (t at its first grid point)"))
            normals = [n for r in c.grid.normals for n in r]
        for k, n in enumerate(normals):
            if np.linalg.norm(n) == 0.0:
                problems.append((where, f"normal {k} is zero; expected a direction"))
                break
    return problems


def _target_problems(model: TaskModel) -> list[tuple[tuple, str]]:
    """Checks of the targets and gripper sections that involve several fields."""
    problems: list[tuple[tuple, str]] = []
    mech = model.mechanism
    angular = mech.type in ANGULAR_MECHANISMS
    start_key, other_key = ("start_deg", "start") if angular else ("start", "start_deg")
    seen: dict[str, int] = {}

    def span(loc: tuple, value, what: str, positive: bool) -> None:
        lo, hi = value
        if not lo < hi:
            problems.append((loc, f"[{lo:g}, {hi:g}]: expected [min, max] {what} with min < max"))
        elif positive and not lo > 0:
            problems.append((loc, f"[{lo:g}, {hi:g}]: expected positive {what}"))

    for i, target in enumerate(model.targets):
        where = ("targets", i)
        if target.name in seen:
            problems.append(
                (
                    where + ("name",),
                    f"{target.name!r} is already the name of targets[{seen[target.name]}]; "
                    "expected a unique target name",
                )
            )
        seen.setdefault(target.name, i)
        starts = (
            [(where + (kind,), getattr(target, kind)) for kind in ("enveloping", "fingertip")]
            if target.type == "spheres_planar"
            else [(where, target)]
        )
        for loc, section in starts:
            if getattr(section, other_key, None) is not None:
                what = "an angle" if angular else "not an angle"
                problems.append(
                    (
                        loc + (other_key,),
                        f"a {mech.type} mechanism's configuration is {what}; use {start_key}",
                    )
                )
        if target.type == "disk_scale":
            span(where + ("radius",), target.radius, "radii", True)
        elif target.type == "disk_pose":
            span(where + ("position",), target.position, "positions", False)
        elif target.type == "crack":
            span(where + ("width",), target.width, "widths", True)
            if mech.type != "revolute":
                problems.append(
                    (
                        where + ("type",),
                        f"a crack target needs a revolute mechanism (the cam's axle); the "
                        f"mechanism is {mech.type}",
                    )
                )
        elif target.type == "spheres_planar":
            if not angular:
                problems.append(
                    (
                        where + ("type",),
                        f"spheres_planar gives its starts in degrees and needs an angular "
                        f"mechanism; the mechanism is {mech.type}",
                    )
                )
            for kind in ("enveloping", "fingertip"):
                grasp = getattr(target, kind)
                span(where + (kind, "radius"), grasp.radius, "radii", True)
            if target.enveloping.height is not None:
                problems.append(
                    (
                        where + ("enveloping", "height"),
                        "enveloped spheres rest on the palm; expected no height here",
                    )
                )
            if target.fingertip.height is None:
                problems.append(
                    (
                        where + ("fingertip",),
                        "missing height: the height of the held spheres' centres above the palm",
                    )
                )
    return problems


def _shared_strip_problems(model: TaskModel, grasp, where: tuple) -> list[tuple[tuple, str]]:
    """A prismatic enveloping whose finger 0 shares a circular_enveloping grasp's strip: that
    grasp exists, and its circles are the cylinders' (axis on the palm's axis, its
    elevation, radii within its range)."""
    names = {g.name: g for g in model.hand.grasps if g.type == "circular_enveloping"}
    shared = names.get(grasp.finger0)
    if shared is None:
        listed = ", ".join(repr(n) for n in names if n) or "none named"
        return [
            (
                where + ("finger0",),
                f"{grasp.finger0!r}: expected the name of a circular_enveloping grasp ({listed})",
            )
        ]
    problems = []
    if grasp.axis_x != 0.0:
        problems.append(
            (
                where + ("axis_x",),
                f"{grasp.axis_x:g}: finger 0 shares the strip of {grasp.finger0!r}, whose spheres "
                "are on the palm's axis; expected 0",
            )
        )
    for key in ("elevation_deg", "start_deg"):
        if key in grasp.model_fields_set:
            problems.append(
                (
                    where + (key,),
                    f"finger 0 shares the strip of {grasp.finger0!r} (its elevation and start); "
                    "expected none",
                )
            )
    (r0, r1), (s0, s1) = grasp.radius, shared.radius
    if not (s0 <= r0 and r1 <= s1):
        problems.append(
            (
                where + ("radius",),
                f"[{r0:g}, {r1:g}]: finger 0 shares the strip of {grasp.finger0!r}; expected "
                f"radii within its [{s0:g}, {s1:g}]",
            )
        )
    return problems


def _semantic_problems(model: TaskModel) -> list[tuple[tuple, str]]:
    """Checks that involve several fields; each problem is (YAML path, message)."""
    problems: list[tuple[tuple, str]] = []
    mech = model.mechanism
    angular = mech.type in ANGULAR_MECHANISMS
    if angular:
        travel, travel_key, unit = mech.travel_deg, "travel_deg", "deg"
    elif mech.type == "prismatic":
        travel, travel_key, unit = mech.travel, "travel", model.units
    else:
        rows = mech.table
        ts = [row[0] for row in rows]
        for i in range(1, len(ts)):
            if ts[i] <= ts[i - 1]:
                problems.append(
                    (
                        ("mechanism", "table", i, 0),
                        f"t = {ts[i]:g} does not increase (previous row has t = {ts[i - 1]:g}); "
                        "expected rows sorted by strictly increasing t",
                    )
                )
                return problems
        travel_key, unit = "travel", ""
        travel = mech.travel if mech.travel is not None else (ts[0], ts[-1])
        if not ts[0] <= 0.0 <= ts[-1]:
            problems.append(
                (
                    ("mechanism", "table"),
                    f"the table covers t in [{ts[0]:g}, {ts[-1]:g}], which does not contain 0; "
                    "expected a row range containing t = 0, the reference configuration",
                )
            )
        elif mech.travel is not None and not (ts[0] <= travel[0] and travel[1] <= ts[-1]):
            problems.append(
                (
                    ("mechanism", "travel"),
                    f"[{travel[0]:g}, {travel[1]:g}] reaches beyond the table's t range "
                    f"[{ts[0]:g}, {ts[-1]:g}]; expected a travel inside the table",
                )
            )
        if problems:
            return problems
    lo, hi = travel
    span_min = tol.TRAVEL_MIN_SPAN * (1.0 if angular else max(1.0, _points_size(model)))
    u = f" {unit}" if unit else ""
    if not hi - lo > span_min:
        problems.append(
            (
                ("mechanism", travel_key),
                f"degenerate travel [{lo:g}, {hi:g}]{u}; expected [min, max] with min < max",
            )
        )
    elif not lo <= 0.0 <= hi:
        problems.append(
            (
                ("mechanism", travel_key),
                f"[{lo:g}, {hi:g}]{u} does not contain 0; expected a travel containing the "
                "reference configuration t = 0, where the shape is defined",
            )
        )
    start_key, other_key = ("start_deg", "start") if angular else ("start", "start_deg")
    seen_names: dict[str, int] = {}
    for i, c in enumerate(model.contacts):
        where = ("contacts", i)
        if c.name in seen_names:
            problems.append(
                (
                    where + ("name",),
                    f"{c.name!r} is already the name of contacts[{seen_names[c.name]}]; expected "
                    "a unique family name",
                )
            )
        seen_names.setdefault(c.name, i)
        if getattr(c, other_key) is not None:
            what = "an angle" if angular else "not an angle"
            problems.append(
                (
                    where + (other_key,),
                    f"a {mech.type} mechanism's configuration is {what}; use {start_key}",
                )
            )
        start = getattr(c, start_key)
        if start is not None and not lo <= start <= hi:
            problems.append(
                (
                    where + (start_key,),
                    f"{start:g}{u} is outside the travel [{lo:g}, {hi:g}]{u}; expected a start "
                    "inside the travel",
                )
            )
        xs, ys = [p[0] for p in c.points], [p[1] for p in c.points]
        extent = math.hypot(max(xs) - min(xs), max(ys) - min(ys))
        for j in range(1, len(c.points)):
            if math.dist(c.points[j], c.points[j - 1]) <= tol.INTERSECT_TOL_REL * max(1.0, extent):
                problems.append(
                    (
                        where + ("points", j),
                        f"{list(c.points[j])} repeats the previous point; expected distinct "
                        "consecutive points",
                    )
                )
        if (c.normal is None) == (c.normals is None):
            problems.append(
                (
                    where,
                    "give exactly one of `normal` (one direction for all points) or `normals` "
                    "(one per point)",
                )
            )
        elif c.normals is not None:
            if len(c.normals) != len(c.points):
                problems.append(
                    (
                        where + ("normals",),
                        f"{len(c.normals)} normals for {len(c.points)} points; expected one "
                        "normal per point",
                    )
                )
            else:
                for j in range(1, len(c.normals)):
                    a, b = c.normals[j - 1], c.normals[j]
                    cos = (a[0] * b[0] + a[1] * b[1]) / (math.hypot(*a) * math.hypot(*b))
                    if cos < tol.NORMAL_FLIP_COS:
                        problems.append(
                            (
                                where + ("normals", j),
                                f"{list(b)} nearly opposes the previous normal {list(a)}; "
                                "expected normals that turn smoothly along the family",
                            )
                        )
    return problems


def _points_size(model: TaskModel) -> float:
    xs = [p[0] for c in model.contacts for p in c.points]
    ys = [p[1] for c in model.contacts for p in c.points]
    if model.mechanism.type == "revolute":
        xs.append(model.mechanism.center[0])
        ys.append(model.mechanism.center[1])
    return math.hypot(max(xs) - min(xs), max(ys) - min(ys)) if xs else 0.0


# ----------------------------------------------------------------------------- resolving


def resolve(model: TaskModel, source: str = "<task>", lines: dict | None = None) -> Task:
    """Resolve a validated model into core objects (mechanism, families) in radians."""
    import numpy as np

    from shapecli.targets.family import ContactFamily
    from shapecli.mechanisms import from_model
    from shapecli.mechanisms.four_bar import LinkageError

    try:
        mechanism = from_model(model.mechanism)
    except LinkageError as e:
        key = "travel_deg"
        raise TaskError(
            source,
            [TaskIssue(f"mechanism.{key}", str(e), _line_of(("mechanism", key), lines or {}))],
        ) from None
    if model.hand is not None:
        return _resolve_hand(model, mechanism, source, lines)
    families = []
    starts = []
    for c in model.contacts:
        normals = [c.normal] * len(c.points) if c.normal is not None else c.normals
        families.append(
            ContactFamily.from_polyline(
                c.name, np.asarray(c.points), np.asarray(normals), c.samples
            )
        )
        start = c.start_deg if mechanism.angular else c.start
        if start is None:
            # the first family starts at t = 0 unless told; a later one is placed by the
            # solver, for the smoothest bridge from the family before it
            starts.append(0.0 if not families[:-1] else None)
        else:
            starts.append(math.radians(start) if mechanism.angular else float(start))
    from shapecli.targets import plan_targets

    targets = plan_targets(model)
    size = _points_size(model)
    if size <= 0.0:
        raise TaskError(source, [TaskIssue("contacts", "all contact points coincide")])
    return Task(
        model=model,
        mechanism=mechanism,
        families=families,
        starts=starts,
        size=size,
        source=source,
        lines=lines or {},
        targets=targets,
    )


def _resolve_hand(model: TaskModel, mechanism, source: str, lines: dict | None) -> Task:
    """A spatial hand task: its grasps as strips on finger 0 (DESIGN.md §6)."""
    import time
    from dataclasses import replace

    import numpy as np

    from shapecli.targets.mlab_hand import plan_hand

    started = time.perf_counter()
    plan = plan_hand(model.hand)
    plan = replace(plan, seconds=time.perf_counter() - started)
    pts = np.concatenate(
        [f.points for f in plan.families]
        + [p[1].reshape(-1, 3) for p in plan.patches]
        + [np.atleast_2d(model.mechanism.point)]
    )
    size = float(np.linalg.norm(np.ptp(pts, axis=0)))
    return Task(
        model=model,
        mechanism=mechanism,
        families=plan.families,
        starts=plan.starts,
        size=size,
        source=source,
        lines=lines or {},
        targets=[],
        hand=plan,
    )
