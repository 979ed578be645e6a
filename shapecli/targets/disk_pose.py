"""Pose-invariant grasping (thesis §6.2.2, Fig. 20 and 21b): a disk of one radius anywhere
along a segment of the palm, always touched at the same angle on the disk."""

from __future__ import annotations

import math

import numpy as np

from shapecli.targets.disk_contact import disk_family_line
from shapecli.targets.objects import Disk
from shapecli.targets.plan import FamilySpec, TargetContext, TargetPlan, object_instances

__all__ = ["plan"]


def plan(model, index: int, context: TargetContext) -> TargetPlan:
    """The family (a contact line parallel to the palm) and its objects.

    Notes
    -----
    The disk's centre (x, h + r) moves along the palm, so the contacts at angle psi lie on
    the line y = h + r (1 + sin psi) with the constant normal -(cos psi, sin psi) (Fig. 20a).
    """
    r = model.radius
    h = context.palm_height

    def shape_at(x: float) -> Disk:
        return Disk(np.array([x, h + r]), r)

    values = tuple(model.position)
    points, normals, contact = disk_family_line(
        shape_at, math.radians(model.contact_angle_deg), values
    )
    family = FamilySpec(
        name=model.name,
        points=points,
        normals=normals,
        samples=model.samples,
        start=model.start_deg if context.angular else model.start,
        describe=lambda x: shape_at(x).describe(),
        parameter=values,
    )
    objects = object_instances(
        model.name, model.name, values, model.samples, shape_at, contact, context
    )
    return TargetPlan(model.name, model.type, index, [family], objects)
