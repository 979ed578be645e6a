"""Pose-invariant grasping (thesis §6.2.2, Fig. 20 and 21b): a disk of one radius anywhere
along a segment of the palm, always touched at the same angle on the disk."""

from __future__ import annotations

import numpy as np

from shapecli.targets.disk_contact import disk_contacts
from shapecli.targets.objects import Disk
from shapecli.targets.plan import TargetContext, TargetPlan, line_target_plan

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
    contact, contact_for = disk_contacts(model, values)
    return line_target_plan(
        model, index, context, shape_at, contact, values, contact_for=contact_for
    )
