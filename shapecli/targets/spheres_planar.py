"""The MLab Hand's planar fingers (thesis §8.2.2, Fig. 31-33): enveloping grasps of spheres
resting on the palm on the finger's proximal part, fingertip grasps of smaller spheres on
its distal part. Two families on one finger; the solver joins them by a smooth bridge."""

from __future__ import annotations

import math

import numpy as np

from shapecli.targets.disk_contact import disk_family_line
from shapecli.targets.objects import Disk
from shapecli.targets.plan import FamilySpec, TargetContext, TargetPlan, object_instances

__all__ = ["plan"]


def plan(model, index: int, context: TargetContext) -> TargetPlan:
    """Two families, ``NAME.enveloping`` then ``NAME.fingertip``, and their objects.

    Notes
    -----
    Enveloping: a sphere of radius r rests on the palm, centre (x0, h + r), touched at
    psi_e; the family runs from the smallest sphere to the largest. Fingertip: the centre is
    held at (x0, h + H), touched at psi_f; the family runs from the largest sphere to the
    smallest. With the joint beside the palm both run away from the joint, at monotonically
    increasing distances -- the thesis's condition for a solution (§8.2.2).
    """
    x0 = context.axis_x if model.position is None else model.position
    h = context.palm_height
    families, objects = [], []
    grasps = (
        ("enveloping", model.enveloping, lambda r: Disk(np.array([x0, h + r]), r), False),
        (
            "fingertip",
            model.fingertip,
            lambda r, g=model.fingertip: Disk(np.array([x0, h + (g.height or 0.0)]), r),
            True,
        ),
    )
    for kind, grasp, shape_at, descending in grasps:
        name = f"{model.name}.{kind}"
        lo, hi = grasp.radius
        values = (hi, lo) if descending else (lo, hi)
        points, normals, contact = disk_family_line(
            shape_at, math.radians(grasp.contact_angle_deg), values
        )
        families.append(
            FamilySpec(
                name=name,
                points=points,
                normals=normals,
                samples=grasp.samples,
                start=grasp.start_deg,
                describe=lambda r, s=shape_at: s(r).describe(),
                parameter=values,
            )
        )
        objects += object_instances(
            model.name, name, values, grasp.samples, shape_at, contact, context
        )
    return TargetPlan(model.name, model.type, index, families, objects)
