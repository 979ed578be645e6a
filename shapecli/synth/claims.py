"""Two grasps that claim one part of the finger (thesis §8.2.3: one rigid finger for every
grasp of the MLab Hand).

Each grasp's strip is exact on its own; whether two fit on one finger is the surface fit's
question. When the fit fails, this says whether any finger could: a strip whose points lie
inside another grasp's objects where the finger touches them (each object moved into the
finger's frame at t = 0 by its planned configuration) is finger material inside those
objects, so no rigid finger makes both grasps, whatever surface joins them.
"""

from __future__ import annotations

import numpy as np

from shapecli import tolerances as tol
from shapecli.geometry.se3 import axis_rotation

__all__ = ["claimed_twice", "claims"]

# grasps whose strip is the straight line between its end contacts, its objects evenly
# spaced along it (shapecli.targets.mlab_hand.plan_hand): object k at k / (count - 1)
STRAIGHT_STRIPS = ("circular_enveloping", "circular_fingertip", "prismatic_fingertip")


def claims(mechanism, strips, objects, size: float) -> list[tuple]:
    """Every pair (count, total, deepest, grasp A, strip B): strip B's points inside
    ``count`` of grasp A's ``total`` objects where the finger touches them, ``deepest``
    into one. ``objects``: the plan's sphere and cylinder objects per family
    (:class:`shapecli.targets.hand_objects.RoundObjects` of the ``STRAIGHT_STRIPS`` grasps;
    prisms and lying cylinders are not looked at); ``strips``: solved strips (finger 0,
    t = 0), any subset of the plan's."""
    by_name = {s.name: s for s in strips}
    deep = tol.CLAIM_DEPTH_REL * size
    found = []
    for obj in objects:
        own = by_name.get(obj.family)
        if own is None or getattr(obj, "grasp", None) not in STRAIGHT_STRIPS:
            continue
        centres, axes = _at_rest(mechanism, own, obj)
        for other in strips:
            if other.name == obj.family:
                continue
            depth = _depths(np.asarray(other.shape, dtype=float), centres, axes, obj.radii)
            hit = depth > deep
            if hit.any():
                found.append(
                    (int(hit.sum()), len(depth), float(depth.max()), obj.family, other.name)
                )
    return found


def claimed_twice(mechanism, strips, objects, size: float) -> str | None:
    """The worst of :func:`claims` said in a sentence, or None when no strip lies inside
    another grasp's objects."""
    found = claims(mechanism, strips, objects, size)
    if not found:
        return None
    count, total, depth, grasp, strip = max(found, key=lambda c: c[0])
    return (
        f"no finger can make both: the '{strip}' strip lies inside {count} of the "
        f"{total} '{grasp}' objects where the finger touches them (up to {depth:.4g} deep): "
        "the two grasps claim the same part of the finger"
    )


def _at_rest(mechanism, strip, obj):
    """The objects' centres (and cylinders' axes) moved into the finger's frame at t = 0:
    each by the inverse of the motion at which the finger touches it (its strip's t at the
    object's place along the strip)."""
    along = np.linspace(0.0, 1.0, len(obj.radii))
    t = np.interp(along, np.asarray(strip.l, dtype=float), np.asarray(strip.t, dtype=float))
    R = axis_rotation(mechanism.axis, -t)  # (k, 3, 3): back to t = 0
    c = np.asarray(mechanism.point, dtype=float)
    centres = np.einsum("kij,kj->ki", R, np.asarray(obj.centres, dtype=float) - c) + c
    axes = None if obj.axes is None else np.einsum("kij,kj->ki", R, np.asarray(obj.axes))
    return centres, axes


def _depths(points, centres, axes, radii) -> np.ndarray:
    """Per object: how deep the deepest of ``points`` lies inside it (negative: clear)."""
    rel = points[None, :, :] - centres[:, None, :]  # (k, m, 3)
    if axes is not None:  # a long cylinder: the distance from its axis
        rel = rel - np.einsum("kmi,ki->km", rel, axes)[..., None] * axes[:, None, :]
    return np.asarray(radii, dtype=float) - np.linalg.norm(rel, axis=-1).min(axis=1)
