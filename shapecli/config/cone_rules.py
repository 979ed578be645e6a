"""The rules of a contact given as a cone (thesis §9.2's friction cones in place of exact
normals): which targets and grasps take one, and an offset only inside its cone."""

from __future__ import annotations

from shapecli.targets.cone import cone_deg, offset_varies

__all__ = ["CONE_KEYS", "CONE_TARGETS", "cone_problems"]

# the targets whose contact may be a cone (the disks' and the outlines'; a hand's sphere
# grasps too), and the keys that give one
CONE_TARGETS = ("disk_scale", "disk_pose", "disk_lift", "outline")
CONE_KEYS = ("normal_tolerance_deg", "friction", "normal_offset_deg")
# the targets whose offset is one number: an outline's contact, and a lift (its disk
# keeps one contact as it rises)
_ONE_OFFSET = {"outline": "an outline's contact", "disk_lift": "a lift's one contact"}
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
    listed = offset_varies(offset)
    if listed and target.type in _ONE_OFFSET:
        return [
            (
                where + ("normal_offset_deg",),
                f"{[float(v) for v in offset]}: {_ONE_OFFSET[target.type]} takes one normal "
                "offset; expected a number (a list along the family is for a family of disks "
                "or spheres)",
            )
        ]
    for k, value in enumerate(offset if listed else (offset,)):
        at = where + (("normal_offset_deg", k) if listed else ("normal_offset_deg",))
        if value != 0.0 and cone is None:
            return [
                (
                    at,
                    f"{value:g}: a normal offset needs the contact's cone; expected "
                    "normal_tolerance_deg or friction beside it",
                )
            ]
        if cone is not None and abs(value) > cone + _CONE_SLACK_DEG:
            return [
                (at, f"{value:g}: outside the contact's cone; expected -{cone:.6g} .. {cone:.6g}")
            ]
    return []
