"""Where a part's travel really ends: the first configuration, from the open end of the
travel, at which the whole part meets the gripper's or hand's own other parts (the palm,
the other finger), all fingers at the same configuration. The simulation does not collide
a finger with the palm or with the other fingers (their solids meet at the joint and at
the palm's rim by construction), so a planar gripper's joints stop there (its fingers are
geared: always at the same configuration); a hand's fingers are sprung apart, so where
they meet closed together is only reported.

The overlap (an area of two outlines, or a volume of two solids, manifold3d's booleans)
is sampled along the travel, finely enough that the part's points move at most
``TRAVEL_STOP_STEP_REL`` of the size between samples, and its first rise above the
clearance's overlap limit is bisected to ``TRAVEL_STOP_XTOL`` of the travel's span.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapecli import tolerances as tol
from shapecli.geometry.finger_solid import hand_assembly
from shapecli.geometry.gripper import GripperLayout, gripper_layout
from shapecli.geometry.se3 import rz
from shapecli.geometry.sweep import outline_and_palm, swept_samples

__all__ = ["TravelStop", "first_overlap", "hand_stop", "planar_stop"]


@dataclass(frozen=True)
class TravelStop:
    """The configuration ``t`` (rad or task units) at which the part first meets ``what``
    (``"palm"`` or ``"finger"``: the other finger); ``skipped``: the parts it overlaps
    already at the open end of the travel (so they cannot stop it: their solids meet by
    construction, e.g. a hand's finger at the palm's rim)."""

    t: float
    what: str
    skipped: tuple = ()

    def describe(self, angular: bool = True) -> str:
        """Where it stops (deg on a revolute joint, else task units) and why."""
        where = f"{math.degrees(self.t):.6g} deg" if angular else f"{self.t:.6g}"
        meet = "the fingers meet each other" if self.what == "finger" else "a finger meets the palm"
        return f"{where}, where {meet}"


def first_overlap(overlap, ts: np.ndarray, limit: float) -> float:
    """The first configuration of the sorted samples ``ts`` and the bisection between
    them at which ``overlap(t)`` exceeds ``limit`` (NaN: at none; the first sample
    itself when it already does)."""
    over = np.array([overlap(float(t)) > limit for t in ts])
    if not over.any():
        return math.nan
    k = int(np.argmax(over))
    if k == 0:
        return float(ts[0])
    a, b = float(ts[k - 1]), float(ts[k])
    xtol = tol.TRAVEL_STOP_XTOL * abs(float(ts[-1] - ts[0]))
    while b - a > xtol:
        m = 0.5 * (a + b)
        a, b = (a, m) if overlap(m) > limit else (m, b)
    return b


def _earliest(candidates: dict, ts: np.ndarray, limit: float) -> TravelStop | None:
    """The earliest stop of ``candidates`` ({what: overlap(t)}), those overlapping at the
    first sample skipped."""
    skipped = tuple(w for w, f in candidates.items() if f(float(ts[0])) > limit)
    stops = []
    for what, overlap in candidates.items():
        if what in skipped:
            continue
        t = first_overlap(overlap, ts, limit)
        if math.isfinite(t):
            stops.append((t, what))
    if not stops:
        return TravelStop(math.nan, "", skipped) if skipped else None
    t, what = min(stops)
    return TravelStop(t, what, skipped)


def planar_stop(
    mechanism, polygons, gripper: GripperLayout | dict | None, size: float
) -> TravelStop | None:
    """Where a planar part (``polygons`` at t = 0) first meets the palm (the rectangle of
    :func:`~shapecli.geometry.sweep.palm_polygon`, an unbounded one a half-plane) or the
    other finger (the mirror image, when the fingers share a plane) along its travel;
    None when it meets neither. Areas count above ``PART_OVERLAP_REL`` x size^2."""
    gripper = gripper_layout(gripper)
    part, axis, vertices, palm = outline_and_palm(polygons, gripper)

    def placed(t: float):
        return part.transform(mechanism.pose(np.array(t))[:2, :].tolist())

    candidates = {}
    if palm is not None:
        candidates["palm"] = lambda t: (placed(t) ^ palm).area()
    if gripper is not None and gripper.fingers_meet:

        def other(t: float) -> float:
            here = placed(t)
            return (here ^ here.mirror((1.0, 0.0)).translate((2 * axis, 0))).area()

        candidates["finger"] = other
    if not candidates:
        return None
    step = tol.TRAVEL_STOP_STEP_REL * size
    ts = swept_samples(mechanism.pose, tuple(map(float, mechanism.travel)), vertices, step)
    return _earliest(candidates, ts, tol.PART_OVERLAP_REL * size**2)


def hand_stop(solid, mechanism, hand: dict, size: float) -> TravelStop | None:
    """Where finger 0's solid (manifold3d, W at t = 0) on its spatial joint first meets
    the palm disk (top face z = 0, as the hand's assembly has it) or finger 1 (the same
    solid turned 120 deg about the palm's axis, at the same configuration) along the
    travel; volumes count above ``COLLISION_VOLUME_REL`` x size^3."""

    fingers = int(hand.get("fingers", 3))
    palm = hand_assembly(solid, {**hand, "fingers": 0})[-1]
    turn = rz(2 * math.pi / 3)

    def placed(t: float, R=None):
        R = np.eye(3) if R is None else R
        A = mechanism.pose(t)
        return solid.transform(np.hstack([R @ A[:3, :3], (R @ A[:3, 3])[:, None]]).tolist())

    candidates = {"palm": lambda t: (placed(t) ^ palm).volume()}
    if fingers > 1:
        candidates["finger"] = lambda t: (placed(t) ^ placed(t, turn)).volume()
    mesh = solid.to_mesh()
    points = np.asarray(mesh.vert_properties[:, :3], dtype=float)
    axis, point = np.asarray(mechanism.axis), np.asarray(mechanism.point)
    rel = points - point
    radius = float(np.max(np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)))
    lo, hi = (float(v) for v in mechanism.travel)
    n = max(2, math.ceil((hi - lo) * radius / (tol.TRAVEL_STOP_HAND_STEP_REL * size)) + 1)
    return _earliest(candidates, np.linspace(lo, hi, n), tol.COLLISION_VOLUME_REL * size**3)
