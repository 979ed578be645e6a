"""The rock-climbing cam's cracks (thesis §1.1, Fig. 2-4; §6.1.1 Case I): walls of every
width in a range, each met by the lobe at the camming angle beta."""

from __future__ import annotations

import math

import numpy as np

from shapecli.targets.objects import Crack
from shapecli.targets.plan import TargetContext, TargetPlan, line_target_plan

__all__ = ["plan"]


def plan(model, index: int, context: TargetContext) -> TargetPlan:
    """The family (a ray from the axle at -beta) and the cracks that check it.

    Notes
    -----
    The crack's walls are x = c_x +- w/2 about the axle c (the revolute's centre). The lobe
    pushes the right wall with the wall's normal n = (1, 0); the line from the axle to the
    contact makes the camming angle beta with n, so p = c + (w/2) (1, -tan beta) -- below the
    axle, where a counter-clockwise (closing) turn moves the lobe into the wall. Over the
    widths, the contacts lie on one ray through the axle with a constant normal: the
    logarithmic spiral of Case I.
    """
    center = np.asarray(context.mechanism.center, dtype=float)
    beta = math.radians(model.camming_angle_deg)
    axis = np.array([0.0, 1.0])

    def shape_at(w: float) -> Crack:
        return Crack(center.copy(), axis, w)

    def contact(crack: Crack):
        # the crack's centre is the axle, by construction (mirroring keeps it on the axis
        # only when the axle is on the gripper's axis; the lobe then meets the other wall)
        return crack.center + 0.5 * crack.width * np.array([1.0, -math.tan(beta)]), np.array(
            [1.0, 0.0]
        )

    return line_target_plan(model, index, context, shape_at, contact, tuple(model.width))
