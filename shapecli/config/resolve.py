"""resolve(): a validated task model into the core's :class:`~shapecli.synth.task.Task`.

The targets are planned once here: their families go to the solver as they are planned,
and the same plans, checked like the file's own ``contacts``, carry the objects the
first-contact check closes on. Every section the core reads is handed over as a frozen
:class:`~shapecli.spec.Spec`.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np
from pydantic import TypeAdapter

from shapecli.config.hand import pinch_height
from shapecli.config.lines import format_path, line_of
from shapecli.config.mesh_file import hand_meshes
from shapecli.config.models import (
    ANGULAR_MECHANISMS,
    GENERATED_STABILITY_FAMILY,
    MechanismModel,
    PartModel,
    TaskModel,
)
from shapecli.config.outline import outline_spec
from shapecli.config.problems import points_size, semantic_problems
from shapecli.config.types import direction
from shapecli.errors import LinkageError, TaskError, TaskIssue
from shapecli.geometry.units import UNIT_SCALE
from shapecli.mechanisms import from_spec
from shapecli.spec import Spec
from shapecli.synth.task import Task
from shapecli.targets import plan_targets
from shapecli.targets.family import ContactFamily
from shapecli.targets.hand_frame import finger_strips
from shapecli.targets.hand_grasps import pinch_on_crown
from shapecli.targets.hand_mesh import MeshContactProblem
from shapecli.targets.mlab_hand import hand_size, plan_hand
from shapecli.targets.outline import OutlineProblem

__all__ = [
    "design_mechanism",
    "design_part_model",
    "generated_family_paths",
    "locate",
    "origin_path",
    "resolve",
    "spec_of",
    "where",
]


def spec_of(section) -> Spec | None:
    """A pydantic section as the core's frozen Spec (its JSON form: what design.json keeps)."""
    if section is None:
        return None
    return Spec(section.model_dump(mode="json"), frozenset(section.model_fields_set))


@dataclass(frozen=True)
class _GeneratedContact:
    """A family a target generates, in the terms the ``contacts`` checks read (its normals
    made unit as a written family's are)."""

    name: str
    points: list
    normals: list
    samples: int
    start_deg: float | None
    start: float | None
    normal: None = None
    # each vertex's family parameter (0 .. 1) where the contacts vary along the family
    # (a cone's offset along it); None: the chord length's share
    along: tuple | None = None


def resolve(model: TaskModel, source: str = "<task>", lines: dict | None = None) -> Task:
    """Plan the targets, check every family, build the mechanism: the core's Task.

    Raises
    ------
    TaskError
        One line per problem, located in the file.
    """
    lines = lines or {}
    if model.hand is not None:
        return _resolve_hand(model, source, lines)
    mechanism_spec = spec_of(model.mechanism)
    gripper = spec_of(model.gripper)
    angular = model.mechanism.type in ANGULAR_MECHANISMS
    plans = _plans(model, source, lines, gripper, mechanism_spec, angular)
    generated = [
        _GeneratedContact(
            fam.name,
            [tuple(map(float, p)) for p in fam.points],
            [direction(tuple(map(float, n))) for n in fam.normals],
            fam.samples,
            fam.start if angular else None,
            None if angular else fam.start,
            along=fam.along,
        )
        for plan in plans
        for fam in plan.families
    ]
    contacts = [*model.contacts, *generated]
    if not contacts:
        raise TaskError(
            source,
            [
                TaskIssue(
                    "contacts",
                    "missing; give contact families, targets or a grasp_stability section",
                    line_of((), lines),
                )
            ],
        )
    origins = generated_family_paths(model)
    issues = []
    for loc, message in semantic_problems(model, contacts):
        loc = origin_path(loc, origins, contacts)
        issues.append(TaskIssue(format_path(loc), message, line_of(loc, lines)))
    if issues:
        raise TaskError(source, issues)
    mechanism = _mechanism(mechanism_spec, source, lines)
    families, starts = [], []
    for c in contacts:
        normals = [c.normal] * len(c.points) if c.normal is not None else c.normals
        families.append(
            ContactFamily.from_polyline(
                c.name,
                np.asarray(c.points),
                np.asarray(normals),
                c.samples,
                along=getattr(c, "along", None),
            )
        )
        start = c.start_deg if mechanism.angular else c.start
        if start is None:
            # the first family starts at t = 0 unless told; a later one is placed by the
            # solver, for the smoothest bridge from the family before it
            starts.append(0.0 if not families[:-1] else None)
        else:
            starts.append(math.radians(start) if mechanism.angular else float(start))
    size = points_size(model, contacts)
    if size <= 0.0:
        raise TaskError(source, [TaskIssue("contacts", "all contact points coincide")])
    paths = {c.name: ("contacts", k) for k, c in enumerate(model.contacts)}
    paths.update(origins)
    return Task(
        name=model.name,
        units=model.units,
        mechanism=mechanism,
        mechanism_spec=mechanism_spec,
        families=families,
        starts=starts,
        size=size,
        export=spec_of(model.export),
        simulation=spec_of(model.simulation),
        min_radius=model.min_radius,
        search=spec_of(model.search),
        source=source,
        lines=lines,
        family_paths=paths,
        targets=plans,
        gripper=gripper,
        stability=spec_of(model.grasp_stability),
    )


def _plans(model: TaskModel, source: str, lines: dict, gripper, mechanism_spec, angular):
    """The targets planned (an outline target's outlines read first); a file that cannot
    be read or a contact that cannot be planned is a located task error."""
    specs, issues = [], []
    for i, target in enumerate(model.targets):
        if target.type != "outline":
            specs.append(spec_of(target))
            continue
        spec, problems = outline_spec(target, i, source, lines, model.units)
        specs.append(spec)
        issues += problems
    if issues:
        raise TaskError(source, issues)
    try:
        return plan_targets(specs, gripper, mechanism_spec, angular)
    except OutlineProblem as e:
        loc = ("targets", e.index) + e.key
        raise TaskError(
            source, [TaskIssue(format_path(loc), e.message, line_of(loc, lines))]
        ) from None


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


def origin_path(loc: tuple, origins: dict[str, tuple], contacts=None) -> tuple:
    """A problem found in a generated ``contacts`` entry, moved to the section it came from
    (keys the section has too, like ``start_deg``, are kept; generated points are not)."""
    if contacts is None or len(loc) < 2 or loc[0] != "contacts" or not isinstance(loc[1], int):
        return loc
    name = contacts[loc[1]].name
    if name not in origins:
        return loc
    rest = loc[2:3] if loc[2:3] and loc[2] in ("start_deg", "start", "samples", "name") else ()
    return origins[name] + rest


def _mechanism(spec: Spec, source: str, lines: dict):
    """The core mechanism; a linkage that cannot be assembled is a located task error."""
    try:
        return from_spec(spec)
    except LinkageError as e:
        key = "travel_deg"
        raise TaskError(
            source,
            [TaskIssue(f"mechanism.{key}", str(e), line_of(("mechanism", key), lines))],
        ) from None


def _resolve_hand(model: TaskModel, source: str, lines: dict) -> Task:
    """A spatial hand task: its grasps as strips on finger 0 (docs/conventions.md §6)."""
    mechanism_spec = spec_of(model.mechanism)
    mechanism = _mechanism(mechanism_spec, source, lines)
    hand = spec_of(model.hand)
    # a pinch's auto offset and crown follow from the finger's crown, its auto height from
    # the pad's: numbers from here on
    hand = hand.replace(
        grasps=tuple(
            pinch_on_crown(g, hand.surface.crown_radius).replace(height=pinch_height(hand, g))
            if g.type == "pinch"
            else g
            for g in hand.grasps
        )
    )
    meshes = hand_meshes(model, source, lines)
    # a mesh grasp's given points: from the file's units to the task's
    hand = hand.replace(
        grasps=tuple(
            g.replace(points=tuple(_in_task_units(p, g, model.units) for p in g.points))
            if g.type == "mesh" and g.points is not None
            else g
            for g in hand.grasps
        )
    )
    started = time.perf_counter()
    try:
        plan = plan_hand(hand, meshes)
    except MeshContactProblem as e:
        loc = ("hand", "grasps", e.index) + e.key
        raise TaskError(
            source, [TaskIssue(format_path(loc), e.message, line_of(loc, lines))]
        ) from None
    plan = replace(plan, seconds=time.perf_counter() - started)
    size = hand_size(plan, model.mechanism.point)
    paths = {}
    for f in plan.families:
        paths[f.name] = _hand_family_path(model, f.name)
    for k, g in enumerate(hand.grasps):  # strips found later (auto) are the grasp's too
        for name in finger_strips(g.name or f"{g.type}-{k}"):
            paths.setdefault(name, ("hand", "grasps", k))
    return Task(
        name=model.name,
        units=model.units,
        mechanism=mechanism,
        mechanism_spec=mechanism_spec,
        families=plan.families,
        starts=plan.starts,
        size=size,
        export=spec_of(model.export),
        simulation=spec_of(model.simulation),
        min_radius=model.min_radius,
        search=spec_of(model.search),
        source=source,
        lines=lines,
        family_paths=paths,
        hand=plan,
        hand_spec=hand,
    )


def _in_task_units(point, grasp, task_units: str) -> tuple:
    """A point given in a mesh file's units (the grasp's ``object.units``, else the task's)
    in the task's."""
    scale = UNIT_SCALE[(grasp.object.units or task_units, task_units)]
    return tuple(scale * float(v) for v in point)


def _hand_family_path(model: TaskModel, name: str) -> tuple:
    """The YAML path of a hand strip: its explicit contact or the grasp that makes it."""
    hand = model.hand
    for k, c in enumerate(hand.contacts):
        if c.name == name:
            return ("hand", "contacts", k)
    for k, g in enumerate(hand.grasps):
        label = g.name or f"{g.type}-{k}"
        if name == label or name in finger_strips(label):
            return ("hand", "grasps", k)
    return ("hand",)


def where(task: Task, loc: tuple) -> str:
    """``FILE:LINE: PATH`` for a YAML path of a task, as error messages start."""
    line = line_of(loc, task.lines)
    head = f"{task.source}:{line}" if line is not None else task.source
    return f"{head}: {format_path(loc)}"


def locate(task: Task, error) -> str:
    """A domain error prefixed with the file, line and YAML path of the family it concerns
    (and the target's object, where the error names a sample of a target's family)."""
    family = getattr(error, "family", None) or getattr(error, "first", None)
    if family is None:
        return f"{task.source}: {error}"
    text = f"{where(task, task.family_paths.get(family, ()))}: {error}"
    sample = getattr(error, "sample", None)
    for plan in task.targets:
        obj = plan.family_object(family, sample) if sample is not None else None
        if obj is not None:
            text += f" (target '{plan.name}', object: {obj.shape.describe()})"
    return text


def design_mechanism(section: dict):
    """The core mechanism of a design file's ``mechanism`` section, validated as a task's.

    Raises
    ------
    pydantic.ValidationError (a ValueError)
        The section is no mechanism (the CLI reports the file as not a design).
    """
    model = TypeAdapter(MechanismModel).validate_python(section)
    return from_spec(spec_of(model))


def design_part_model(design):
    """The part dimensions a planar design file records (``export.part``, validated as a
    task's; defaults where the file has none), as the exporters take them. ``design``: its
    :class:`~shapecli.design.file.DesignFile` or its JSON form.

    Raises
    ------
    pydantic.ValidationError (a ValueError)
        The section is not a part (the CLI reports the file as not a design).
    """
    if isinstance(design, Mapping):
        part = (design.get("export") or {}).get("part") or {}
    else:
        part = {} if design.export is None else design.export.part
    return spec_of(PartModel.model_validate(dict(part)))
