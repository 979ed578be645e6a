"""The pick-up tool (thesis §6.2.3, Fig. 22): the closing fingers lift a disk off the
ground, the disk sliding along them with the contact geometry invariant during the lift."""

from __future__ import annotations

from functools import partial

import numpy as np

from shapecli.targets.disk_contact import contact_at_angle, planned_angle
from shapecli.targets.objects import Disk
from shapecli.targets.plan import TargetContext, TargetPlan, line_target_plan

__all__ = ["plan"]


def plan(model, index: int, context: TargetContext) -> TargetPlan:
    """The family (a vertical contact line, from the disk on the ground upwards).

    Notes
    -----
    Lifted by z in [0, lift], the disk's centre is (x0, h + r + z); the contact at angle psi
    (below the equator, so the finger pushes the disk up) rises along the vertical line
    x = x0 + r cos psi with the constant normal -(cos psi, sin psi). The object instances
    are the disk at each height of the lift: closing the finger from open must first touch
    it at the planned contact, the configuration the lift has reached there.
    """
    x0 = context.axis_x if model.position is None else model.position
    r = model.radius
    h = context.palm_height

    def shape_at(z: float) -> Disk:
        return Disk(np.array([x0, h + r + z]), r)

    contact = partial(contact_at_angle, planned_angle(model))
    return line_target_plan(
        model,
        index,
        context,
        shape_at,
        contact,
        (0.0, float(model.lift)),
        lambda z: f"{shape_at(z).describe()} (lifted {z:.6g})",
    )
