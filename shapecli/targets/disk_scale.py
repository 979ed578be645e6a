"""Scale-invariant grasping (thesis §6.2.1, Fig. 19 and 21a): disks of every radius in a
range, resting on the palm at one point, all touched at the same angle on the disk."""

from __future__ import annotations

import math

import numpy as np

from shapecli.targets.disk_contact import disk_family_line
from shapecli.targets.objects import Disk
from shapecli.targets.plan import FamilySpec, TargetContext, TargetPlan, object_instances

__all__ = ["plan"]


def plan(model, index: int, context: TargetContext) -> TargetPlan:
    """The family (one contact line from the smallest disk to the largest) and its objects.

    Notes
    -----
    A disk of radius r resting on the palm (y = h) at x0 has its centre at (x0, h + r); the
    contact at angle psi is (x0, h) + r (cos psi, 1 + sin psi): a line from the disk's
    resting point with the constant normal -(cos psi, sin psi) (Fig. 19a).
    """
    x0 = context.axis_x if model.position is None else model.position
    h = context.palm_height

    def shape_at(r: float) -> Disk:
        return Disk(np.array([x0, h + r]), r)

    values = tuple(model.radius)
    points, normals, contact = disk_family_line(
        shape_at, math.radians(model.contact_angle_deg), values
    )
    family = FamilySpec(
        name=model.name,
        points=points,
        normals=normals,
        samples=model.samples,
        start=model.start_deg if context.angular else model.start,
        describe=lambda r: shape_at(r).describe(),
        parameter=values,
    )
    objects = object_instances(
        model.name, model.name, values, model.samples, shape_at, contact, context
    )
    return TargetPlan(model.name, model.type, index, [family], objects)
