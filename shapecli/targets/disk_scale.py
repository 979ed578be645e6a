"""Scale-invariant grasping (thesis §6.2.1, Fig. 19 and 21a): disks of every radius in a
range, resting on the palm at one point, all touched at the same angle on the disk."""

from __future__ import annotations

import numpy as np

from shapecli.targets.disk_contact import disk_contacts
from shapecli.targets.objects import Disk
from shapecli.targets.plan import TargetContext, TargetPlan, line_target_plan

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
    contact, contact_for = disk_contacts(model, values)
    return line_target_plan(
        model, index, context, shape_at, contact, values, contact_for=contact_for
    )
