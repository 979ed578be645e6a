"""The rules of a contact given as a cone (thesis §9.2's friction cones in place of exact
normals): which targets and grasps take one, and an offset only inside its cone."""

from __future__ import annotations

from shapecli.targets.cone import cone_deg

__all__ = ["CONE_KEYS", "CONE_TARGETS", "cone_problems"]

# the targets whose contact may be a cone (the disks' and the outlines'; a hand's sphere
# grasps too), and the keys that give one
CONE_TARGETS = ("disk_scale", "disk_pose", "disk_lift", "outline")
CONE_KEYS = ("normal_tolerance_deg", "friction", "normal_offset_deg")
# an offset this far past its cone's edge is round-off (a search range's end), not outside
_CONE_SLACK_DEG = 1e-9


def cone_problems(target, where: tuple) -> list[tuple[tuple, str]]:
    """A contact cone given twice, or a normal offset with no cone or outside it."""
    if target.normal_tolerance_deg is not None and target.friction is not None:
        return [
            (
                where + ("friction",),
                "the cone is given twice; expected one of normal_tolerance_deg and friction",
            )
        ]
    offset, cone = target.normal_offset_deg, cone_deg(target)
    if offset != 0.0 and cone is None:
        return [
            (
                where + ("normal_offset_deg",),
                f"{offset:g}: a normal offset needs the contact's cone; expected "
                "normal_tolerance_deg or friction beside it",
            )
        ]
    if cone is not None and abs(offset) > cone + _CONE_SLACK_DEG:
        return [
            (
                where + ("normal_offset_deg",),
                f"{offset:g}: outside the contact's cone; expected -{cone:.6g} .. {cone:.6g}",
            )
        ]
    return []
