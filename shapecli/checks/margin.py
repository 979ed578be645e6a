"""A design's margin: how far the nearest unplanned touch is from each planned first
contact (thesis §9.2), so a design that tolerates errors in
manufacturing and object placement can be told from one that just passes.

A planar gripper's (:func:`planar_margin`):

At each object's first contact (the configuration the finger stops at) three numbers:
- the **palm gap**: the working profile's smallest height above the palm (task units);
- the **finger gap**: the smallest distance between the two fingers (coplanar mirror
  fingers: twice the profile's smallest distance to the mirror axis, exactly, while the
  finger stays on its side);
- the **palm travel**: how much further the finger could close before it reaches the palm
  (first-touch configuration of the palm less the contact's, over the travel's span).
The margin is the smallest over every object of the gaps over the task's size and the palm
travel: dimensionless, 0 where an unplanned touch is as near as the planned one; infinite
when the gripper has neither a palm nor a second coplanar finger.

A hand finger's (:func:`hand_margin`): the first-contact check's slack at the object
nearest to failing, and how far inside the working surface's edges the contacts lie.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapecli.checks.grasp import GripperGeometry
from shapecli.geometry.gripper import gripper_layout
from shapecli.geometry.se2 import apply, inverse_pose

__all__ = ["HandMargin", "Margin", "hand_margin", "planar_margin"]


@dataclass(frozen=True)
class Margin:
    """The margin (dimensionless) and its parts, smallest over the objects (task units for
    the gaps, a share of the travel for ``palm_travel``); ``limiting``: the object and part
    that set it."""

    value: float
    palm_gap: float
    finger_gap: float
    palm_travel: float
    limiting: str

    def to_dict(self) -> dict:
        def f(x):
            return float(x) if math.isfinite(x) else None

        return {
            "value": f(self.value),
            "palm_gap": f(self.palm_gap),
            "finger_gap": f(self.finger_gap),
            "palm_travel": f(self.palm_travel),
            "limiting": self.limiting,
        }


def planar_margin(mechanism, points, gripper, checks, size: float) -> Margin:
    """The margin of a working profile (``points`` at t = 0, (n, 2)) closed on the objects
    of ``checks`` (:class:`shapecli.checks.grasp.ObjectCheck`, those that reached their
    object), for ``gripper`` (design.json's section, or None)."""
    reached = [c for c in checks if math.isfinite(c.t)]
    inf = math.inf
    layout = gripper_layout(gripper)
    if not reached or layout is None:
        return Margin(inf, inf, inf, inf, "")
    fingers = layout.fingers
    gripper = GripperGeometry.from_dict(layout)
    lo, hi = (float(v) for v in mechanism.travel)
    ts = np.array([c.t for c in reached])
    posed = apply(mechanism.pose(ts)[:, None], np.asarray(points, dtype=float)[None])
    x, y = posed[..., 0], posed[..., 1]
    n = len(reached)
    palm_gap = np.full(n, inf)
    palm_travel = np.full(n, inf)
    finger_gap = np.full(n, inf)
    if gripper.palm_height is not None:
        a, b = gripper.palm_range
        over = (x >= a) & (x <= b)
        palm_gap = np.min(np.where(over, y - gripper.palm_height, inf), axis=1)
        palm_t = np.array([c.palm_t for c in reached])
        palm_travel = np.where(np.isfinite(palm_t), (palm_t - ts) / (hi - lo), inf)
    if gripper.coplanar and fingers == 2:
        side = np.sign(np.median(x[0] - gripper.axis_x)) or 1.0
        finger_gap = 2.0 * np.min(side * (x - gripper.axis_x), axis=1)
    parts = {
        "palm gap": palm_gap / size,
        "finger gap": finger_gap / size,
        "palm travel": palm_travel,
    }
    worst = {k: (float(np.min(v)), int(np.argmin(v))) for k, v in parts.items()}
    which = min(worst, key=lambda k: worst[k][0])
    value, k = worst[which]
    limiting = (
        "" if not math.isfinite(value) else f"{which} at {reached[k].instance.shape.describe()}"
    )
    return Margin(
        value=value,
        palm_gap=float(np.min(palm_gap)),
        finger_gap=float(np.min(finger_gap)),
        palm_travel=float(np.min(palm_travel)),
        limiting=limiting,
    )


@dataclass(frozen=True)
class HandMargin:
    """A hand finger's margin. ``value`` is its **slack**: at the object nearest to failing,
    the share of the first-contact check's limits its contact leaves unused (1 - the
    largest of normal error, off-geometry angle and point error over their limits; 0 where
    one reaches its limit): how far the touch may drift with errors in the part or the
    object's placement before it is no longer the planned one. ``edge``: the smallest
    distance (task units) from a first contact to the working surface's side or tip edge
    (a contact near an edge is made by the edge when the part or the object is a little
    off); ``limiting`` and ``edge_limiting``: the objects that set them."""

    value: float
    edge: float
    limiting: str
    edge_limiting: str

    def to_dict(self) -> dict:
        def f(x):
            return float(x) if math.isfinite(x) else None

        return {
            "value": f(self.value),
            "slack": f(self.value),
            "edge": f(self.edge),
            "limiting": self.limiting,
            "edge_limiting": self.edge_limiting,
        }


def _describe(c) -> str:
    return f"{c.grasp} {c.size_label} = {c.size:.4g} ({c.family})"


def hand_margin(mechanism, surface, checks, size: float) -> HandMargin:
    """The margin of a hand finger closed on ``checks``
    (:class:`shapecli.checks.hand.HandObjectCheck`, points in finger 0's frame at their
    configurations): the check's slack and the contacts' distance inside the outline."""
    reached = [c for c in checks if math.isfinite(c.t) and np.all(np.isfinite(c.point))]
    if not reached:
        return HandMargin(math.inf, math.inf, "", "")
    used = [
        max((v for v in c.limit_shares(size) if math.isfinite(v)), default=0.0) for c in reached
    ]
    worst = int(np.argmax(used))
    ts = np.array([c.t for c in reached])
    points = np.stack([c.point for c in reached])
    body = apply(inverse_pose(mechanism.pose(ts)), points)  # on the finger at t = 0
    edge = surface.edge_distance(body[:, 1], body[:, 2])
    k = int(np.argmin(edge))
    return HandMargin(
        max(0.0, 1.0 - float(used[worst])),
        float(edge[k]),
        _describe(reached[worst]),
        _describe(reached[k]),
    )
