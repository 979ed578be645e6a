"""Whole-part clearance of a planar gripper: the part's
whole outline (web, hub, plate, tab), not only its working profile, closed on each object.

For every object instance, the part is turned through the configurations it goes through
(from the open end of the travel to the object's first contact) and intersected with the
palm's rectangle and with the other finger (the mirror image, at the same configuration,
when the fingers share a plane); at the first contact it is intersected with the object,
which only the working profile may touch. Each overlap is the area of a polygon
intersection (manifold3d), so a clear part measures 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapecli import tolerances as tol
from shapecli.geometry.gripper import GripperLayout, gripper_layout
from shapecli.geometry.sweep import outline_and_palm, swept_samples
from shapecli.targets.objects import Disk, Outline

__all__ = ["PartClearance", "part_clearance"]

# vertices of the polygon standing for a disk (inscribed, so it never reaches past it)
DISK_SEGMENTS = 256


@dataclass(frozen=True)
class PartClearance:
    """The whole part's overlaps on the way to one object's first contact (task units^2).

    ``palm`` and ``finger``: the largest overlap with the palm and with the other finger
    from the open end of the travel to the first contact; ``object``: with the object at
    the first contact (the working profile's touch measures 0).
    """

    target: str
    finger: int
    object: str
    t: float
    palm: float
    other_finger: float
    object_overlap: float
    limit: float

    @property
    def overlap(self) -> float:
        """The largest of the three overlaps (task units^2)."""
        return max(self.palm, self.other_finger, self.object_overlap)

    @property
    def ok(self) -> bool:
        return self.overlap <= self.limit

    @property
    def reason(self) -> str:
        what = [
            f"{name} (overlap {area:.3g})"
            for name, area in (
                ("enters the palm", self.palm),
                ("meets the other finger", self.other_finger),
                ("reaches the object before its working profile does", self.object_overlap),
            )
            if area > self.limit
        ]
        return "the part " + " and ".join(what) if what else ""

    def to_dict(self) -> dict:
        return {
            "target": self.target,
            "finger": self.finger,
            "object": self.object,
            "t": self.t,
            "palm_overlap": self.palm,
            "finger_overlap": self.other_finger,
            "object_overlap": self.object_overlap,
            "ok": self.ok,
        }


def _turned(section, pose):
    return section.transform(pose[:2, :].tolist())


def part_clearance(
    mechanism,
    polygons,
    gripper: GripperLayout | dict | None,
    checks,
    size: float,
    step: float | None = None,
) -> list:
    """One :class:`PartClearance` per first-contact check (``checks``: the design's
    :class:`shapecli.checks.grasp.ObjectCheck`) of a part outline (``polygons`` at t = 0).
    ``step``: how far the part's vertices move between the configurations it is checked
    at (default a quarter of the object slack; the design search screens coarser)."""
    import manifold3d

    gripper = gripper_layout(gripper)
    part, axis, vertices, palm = outline_and_palm(polygons, gripper)
    other = gripper is not None and gripper.fingers_meet
    limit = tol.PART_OVERLAP_REL * size**2
    slack = tol.PART_OBJECT_SLACK_REL * size
    ts = [c.t for c in checks if math.isfinite(c.t)]
    t0 = float(mechanism.travel[0])
    step = 0.25 * slack if step is None else step
    grid = swept_samples(mechanism.pose, (t0, max(ts, default=t0)), vertices, step)
    sweep = {"palm": np.zeros(len(grid)), "finger": np.zeros(len(grid))}
    for k, pose in enumerate(mechanism.pose(grid)):
        placed = _turned(part, pose)
        if palm is not None:
            sweep["palm"][k] = (placed ^ palm).area()
        if other:
            sweep["finger"][k] = (
                placed ^ placed.mirror((1.0, 0.0)).translate((2 * axis, 0))
            ).area()
    out = []
    for c in checks:
        inst = c.instance
        if not math.isfinite(c.t):
            continue
        upto = grid <= c.t
        placed = _turned(part, mechanism.pose(np.array(c.t)))
        at_touch = 0.0 if palm is None else (placed ^ palm).area()
        overlap = 0.0
        shape = inst.shape if inst.finger == 0 else inst.shape.mirrored(axis)
        if isinstance(shape, Disk) and shape.radius > slack:
            disk = manifold3d.CrossSection.circle(shape.radius - slack, DISK_SEGMENTS)
            overlap = (placed ^ disk.translate(tuple(map(float, shape.center)))).area()
        elif isinstance(shape, Outline):
            # the outline shrunk by the slack (mitred, so it never reaches past the outline)
            body = manifold3d.CrossSection([shape.vertices], manifold3d.FillRule.EvenOdd)
            body = body.offset(-slack, manifold3d.JoinType.Miter, 2.0, 0)
            overlap = (placed ^ body).area()
        out.append(
            PartClearance(
                target=inst.target,
                finger=inst.finger,
                object=inst.shape.describe(),
                t=float(c.t),
                palm=float(max(sweep["palm"][upto].max(initial=0.0), at_touch)),
                other_finger=float(sweep["finger"][upto].max(initial=0.0)),
                object_overlap=float(overlap),
                limit=limit,
            )
        )
    return out
