"""What a grasp target asks of the finger: contact families and the objects to check.

Every target kind (one module each) is a pure function from its task-file model to a
:class:`TargetPlan`: the contact families the solver synthesises (thesis §6.2: the contacts
that make the grasp geometry invariant) and the object instances the first-contact check
closes the gripper on -- the sampled ones and ``CHECK_DENSITY - 1`` more between each pair
of samples, because a design that only works at the samples is not a design.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from shapecli.targets.objects import ObjectInstance, mirror_direction, mirror_point

__all__ = [
    "CHECK_DENSITY",
    "FamilySpec",
    "TargetContext",
    "TargetPlan",
    "line_target_plan",
    "object_instances",
]

# Objects checked per sample interval (at least 4x denser than the
# samples); 4 puts three unsampled objects between each pair of samples.
CHECK_DENSITY = 4


@dataclass(frozen=True)
class TargetContext:
    """What a target needs from the rest of the task.

    Attributes
    ----------
    palm_height : float
        y of the palm's surface (objects rest on it).
    axis_x : float
        The gripper's axis: finger 1 is finger 0 mirrored about x = axis_x.
    fingers : int
    mechanism : Spec
        The task's mechanism section (a frozen Spec, not the pydantic model).
    angular : bool
        Whether t is an angle (then starts are in degrees in the task file).
    """

    palm_height: float
    axis_x: float
    fingers: int
    mechanism: object
    angular: bool


@dataclass(frozen=True)
class FamilySpec:
    """A generated contact family, in the task file's terms (becomes a ``contacts`` entry).

    ``start`` is in task-file units: degrees for angular mechanisms; None lets the solver
    choose it (a later family: the smoothest bridge from the previous one).
    """

    name: str
    points: NDArray[np.float64]
    normals: NDArray[np.float64]
    samples: int
    start: float | None
    describe: Callable[[float], str] = field(repr=False, compare=False, default=str)
    parameter: tuple[float, float] = (0.0, 1.0)
    # each vertex's family parameter where the contacts vary along the family (the
    # objects' share of the varying quantity); None: the polyline's chord length
    along: tuple | None = None


@dataclass(frozen=True)
class TargetPlan:
    """A target's families and the object instances that check them."""

    name: str
    kind: str
    index: int
    families: list[FamilySpec]
    objects: list[ObjectInstance]
    # a contact given as a cone: its half-angle and the normal's offset in it (deg)
    cone: dict | None = None
    # a disk target's bound on the finger's curvature at its planned contacts over the
    # disk's (checks.contact_curvature); None: no bound; or its exact hollow curvature
    max_rel: float | None = None
    curvature_equals: float | None = None

    def family_object(self, family: str, sample: int) -> ObjectInstance | None:
        """The sampled object of ``family``'s ``sample`` (finger 0), for messages."""
        spec = next((f for f in self.families if f.name == family), None)
        if spec is None:
            return None
        mine = [o for o in self.objects if o.family == family and o.finger == 0 and o.sampled]
        return mine[sample] if 0 <= sample < len(mine) else None


def object_instances(
    target: str,
    family: str,
    values: tuple[float, float],
    samples: int,
    shape_at: Callable[[float], object],
    contact_on: Callable[[object], tuple[NDArray, NDArray]],
    context: TargetContext,
    contact_for: Callable[[float], Callable] | None = None,
) -> list[ObjectInstance]:
    """Object instances of one family at CHECK_DENSITY x its sample density, for every finger.

    Parameters
    ----------
    values : (lo, hi)
        Range of the target's varying quantity; sample k of the family is at
        lo + k (hi - lo) / (samples - 1).
    shape_at : callable
        The object at a value of the quantity.
    contact_on : callable
        The contact finger 0 makes on an object: (point, normal), the finger's outward
        normal. Finger 1's contact on an object is the mirror image of finger 0's on the
        mirrored object.
    contact_for : callable, optional
        Where the contact varies along the family (a cone's offset that does): the
        ``contact_on`` of the object at a value, used instead of ``contact_on``.
    """
    count = CHECK_DENSITY * (samples - 1) + 1
    out = []
    for k, value in enumerate(np.linspace(values[0], values[1], count)):
        shape = shape_at(float(value))
        if contact_for is not None:
            contact_on = contact_for(float(value))
        p, n = contact_on(shape)
        sampled = k % CHECK_DENSITY == 0
        out.append(ObjectInstance(target, family, 0, shape, float(value), sampled, p, n))
        if context.fingers == 2:
            p1, n1 = contact_on(shape.mirrored(context.axis_x))
            out.append(
                ObjectInstance(
                    target,
                    family,
                    1,
                    shape,
                    float(value),
                    sampled,
                    mirror_point(p1, context.axis_x),
                    mirror_direction(n1),
                )
            )
    return out


def line_target_plan(
    model,
    index: int,
    context: TargetContext,
    shape_at: Callable[[float], object],
    contact_on: Callable[[object], tuple[NDArray, NDArray]],
    values: tuple[float, float],
    describe: Callable[[float], str] | None = None,
    contact_for: Callable[[float], Callable] | None = None,
) -> TargetPlan:
    """The plan of a target with one family whose contacts move linearly with the target's
    varying quantity (all the planar kinds but ``spheres_planar``): the family is the line
    between the contacts on the first and the last object, and its objects the check's.
    With ``contact_for`` (the contact varies along the family: :func:`object_instances`)
    the family is the curve through the contacts on every checked object."""
    along = None
    if contact_for is None:
        ends = [contact_on(shape_at(v)) for v in values]
    else:  # sample k: the contact on the k-th sampled object (every CHECK_DENSITY-th)
        count = CHECK_DENSITY * (model.samples - 1) + 1
        ends = [contact_for(v)(shape_at(v)) for v in np.linspace(*values, count)]
        along = tuple(np.linspace(0.0, 1.0, count))
    family = FamilySpec(
        name=model.name,
        points=np.stack([p for p, _ in ends]),
        normals=np.stack([n for _, n in ends]),
        samples=model.samples,
        start=model.start_deg if context.angular else model.start,
        describe=describe or (lambda v: shape_at(v).describe()),
        parameter=values,
        along=along,
    )
    objects = object_instances(
        model.name, model.name, values, model.samples, shape_at, contact_on, context, contact_for
    )
    bound = getattr(model, "curvature", None)
    max_rel = None if bound is None or bound.max_rel is None else float(bound.max_rel)
    equals = None if bound is None or bound.equals is None else float(bound.equals)
    return TargetPlan(
        model.name,
        model.type,
        index,
        [family],
        objects,
        max_rel=max_rel,
        curvature_equals=equals,
    )
