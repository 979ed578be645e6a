"""A contact given as a cone instead of an exact normal (thesis §9.2: "we could consider
replacing the imposed contact normals by friction cones"): the contact may move on the
object so that its normal turns by the target's ``normal_offset_deg`` from the stated one,
within the cone's half-angle (``normal_tolerance_deg``, or atan ``friction``). The offset
may vary along the family (a list over its varying quantity's range: a disk's or sphere's
radius from the smallest, a disk's place from the first; linear between): the search then
chooses where in the cone each object is touched."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.targets.family import along_family

__all__ = [
    "cone_deg",
    "cone_record",
    "half_angle",
    "offset_varies",
    "planned_elevation",
    "planned_elevations",
]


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
    offset = target.normal_offset_deg
    record = [float(v) for v in offset] if offset_varies(offset) else float(offset)
    return {"half_angle_deg": half, "normal_offset_deg": record}


def offset_varies(offset) -> bool:
    """Whether a normal offset is a list along the family (else one number)."""
    return np.ndim(offset) > 0


def planned_elevation(grasp) -> float | None:
    """A hand's sphere grasp's contact elevation (deg): the stated one raised by its cone's
    normal offset (the normal turns with the contact up the sphere's meridian); None also
    where the offset varies along the radii (:func:`planned_elevations`)."""
    offset = getattr(grasp, "normal_offset_deg", 0.0)
    if grasp.elevation_deg is None or offset_varies(offset):
        return None
    return float(grasp.elevation_deg) + float(offset or 0.0)


def planned_elevations(grasp, radii: ArrayLike) -> NDArray[np.float64]:
    """A hand's sphere grasp's contact elevation (deg) at each of ``radii``: the stated one
    raised by the normal offset there (from the smallest radius to the largest)."""
    lo, hi = (float(v) for v in grasp.radius)  # lo < hi (the loader's rule)
    share = (np.asarray(radii, dtype=float) - lo) / (hi - lo)
    offset = along_family(getattr(grasp, "normal_offset_deg", 0.0), share, 0.0, 1.0)
    return float(grasp.elevation_deg) + offset
