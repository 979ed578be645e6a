"""A contact given as a cone instead of an exact normal (thesis §9.2: "we could consider
replacing the imposed contact normals by friction cones"): the contact may move on the
object so that its normal turns by the target's ``normal_offset_deg`` from the stated one,
within the cone's half-angle (``normal_tolerance_deg``, or atan ``friction``)."""

from __future__ import annotations

import math

__all__ = ["cone_deg", "cone_record", "half_angle", "planned_elevation"]


def cone_deg(target) -> float | None:
    """The half-angle (deg) of a target's contact cone, None: an exact normal."""
    return half_angle(
        getattr(target, "normal_tolerance_deg", None), getattr(target, "friction", None)
    )


def half_angle(tolerance_deg: float | None, friction: float | None) -> float | None:
    """A contact cone's half-angle (deg): the tolerance where given, else atan friction;
    None: neither (an exact normal)."""
    if tolerance_deg is not None:
        return float(tolerance_deg)
    if friction is not None:
        return math.degrees(math.atan(float(friction)))
    return None


def cone_record(target) -> dict | None:
    """What design.json keeps of a target's cone: its half-angle and the chosen offset."""
    half = cone_deg(target)
    if half is None:
        return None
    return {"half_angle_deg": half, "normal_offset_deg": float(target.normal_offset_deg)}


def planned_elevation(grasp) -> float | None:
    """A hand's sphere grasp's contact elevation (deg): the stated one raised by its cone's
    normal offset (the normal turns with the contact up the sphere's meridian)."""
    if grasp.elevation_deg is None:
        return None
    return float(grasp.elevation_deg) + float(getattr(grasp, "normal_offset_deg", 0.0) or 0.0)
