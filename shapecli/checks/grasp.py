"""The first-contact check of a design's grasp targets (docs/conventions.md §2, verification 2).

For every object instance of every target -- the sampled ones and those between -- close
the finger from t_min towards t_max until it first touches the object, and compare that
contact with the planned one: the normal within ``FIRST_CONTACT_NORMAL_DEG``, the point
within ``FIRST_CONTACT_POINT_REL`` x the object's size. The palm counts too: a finger that
reaches the palm before the object fails. Finger 1 (the mirror image of finger 0) is
checked on the mirrored object, which is the same simulation by symmetry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.first_contact import (
    TouchProfile,
    first_touch_disks,
    first_touch_half_planes,
    first_touch_palm,
)
from shapecli.checks.first_contact_outline import first_touch_polygons, seated_many
from shapecli.geometry.gripper import GripperLayout, gripper_layout
from shapecli.geometry.polyline import angle_between, segment_crossings
from shapecli.geometry.se2 import apply
from shapecli.targets.objects import (
    Crack,
    Disk,
    ObjectInstance,
    Outline,
    mirror_direction,
    mirror_point,
)

__all__ = ["GripperGeometry", "ObjectCheck", "check_objects", "summarize"]


@dataclass(frozen=True)
class GripperGeometry:
    """What the check needs of the gripper: the mirror axis and the palm.

    ``palm_height`` is None without a palm; ``palm_range`` is the palm's x extent.
    """

    axis_x: float = 0.0
    palm_height: float | None = None
    palm_range: tuple[float, float] = (-math.inf, math.inf)
    coplanar: bool = True

    @classmethod
    def from_dict(cls, data: GripperLayout | dict | None) -> GripperGeometry:
        """From the ``gripper`` section (the task's, with defaults; or its layout)."""
        layout = gripper_layout(data)
        if layout is None:
            return cls()
        axis, palm, coplanar = layout.axis_x, layout.palm, layout.coplanar
        if palm is None:
            return cls(axis_x=axis, coplanar=coplanar)
        half = palm.half_width
        rng = (-math.inf, math.inf) if half is None else (axis - half, axis + half)
        return cls(axis_x=axis, palm_height=palm.height, palm_range=rng, coplanar=coplanar)


@dataclass(frozen=True)
class ObjectCheck:
    """The simulated first contact on one object instance against its plan.

    Attributes
    ----------
    instance : ObjectInstance
    t : float
        First-contact configuration (NaN: none).
    point, normal : (2,) float
        The simulated contact in the workspace (on the instance's finger).
    piece : str
        The part of the profile that touched (a family or a bridge).
    normal_error_deg, point_error : float
        Against the planned contact (point error in task units).
    palm_t : float
        When the finger would reach the palm (NaN: never, or no palm).
    ok : bool
    reason : str
        Why it fails ("" when ok).
    """

    instance: ObjectInstance
    t: float
    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    piece: str
    normal_error_deg: float
    point_error: float
    palm_t: float
    ok: bool
    reason: str

    @property
    def touches(self) -> bool:
        """Whether the finger reaches the object: a first contact within its travel and
        before the palm stops the finger."""
        return (
            math.isfinite(self.t)
            and not (math.isfinite(self.palm_t) and self.palm_t < self.t)
            and bool(np.all(np.isfinite(self.point)))
        )

    def to_dict(self, angular: bool) -> dict:
        def f(x):
            return float(x) if math.isfinite(x) else None

        out = {
            "target": self.instance.target,
            "family": self.instance.family,
            "finger": self.instance.finger,
            "object": self.instance.shape.describe(),
            "sampled": self.instance.sampled,
            "ok": self.ok,
            "t": f(self.t),
        }
        if angular:
            out["t_deg"] = f(math.degrees(self.t)) if math.isfinite(self.t) else None
        out.update(
            point=[f(x) for x in self.point],
            normal=[f(x) for x in self.normal],
            planned_point=self.instance.planned_point.tolist(),
            planned_normal=self.instance.planned_normal.tolist(),
            touched_by=self.piece,
            normal_error_deg=f(self.normal_error_deg),
            point_error=f(self.point_error),
            palm_t=f(self.palm_t),
            reason=self.reason,
        )
        return out


def _in_finger0_frame(instance: ObjectInstance, axis_x: float):
    """The object and planned contact as finger 0 meets them (mirrored for finger 1)."""
    if instance.finger == 0:
        return instance.shape, instance.planned_point, instance.planned_normal
    return (
        instance.shape.mirrored(axis_x),
        mirror_point(instance.planned_point, axis_x),
        mirror_direction(instance.planned_normal),
    )


def _key(shape) -> tuple:
    """Identity of an object's geometry, to simulate each distinct one once (an outline's:
    its vertices, without its centre and size, which cost a pass over them each)."""
    if isinstance(shape, Outline):  # (+ 0.0: -0.0 is 0.0, as in a tuple of floats)
        return (shape.type, (np.round(shape.vertices, 12) + 0.0).tobytes())
    values = [shape.type, *np.round(np.atleast_1d(shape.center), 12).tolist()]
    values.append(round(shape.size, 12))
    if isinstance(shape, Crack):
        values += np.round(np.abs(shape.axis), 12).tolist()
    return tuple(values)


def check_objects(
    mechanism,
    pieces: list[tuple[str, NDArray, NDArray]],
    instances: list[ObjectInstance],
    gripper: GripperGeometry,
) -> list[ObjectCheck]:
    """Simulate the first contact on every object instance and compare it with its plan.

    Parameters
    ----------
    mechanism : Mechanism
        Finger 0's mechanism.
    pieces : list of (name, (n, 2) points, (n, 2) normals)
        The profile at t = 0, piece by piece (families and bridges, in order).
    instances : list of ObjectInstance
    gripper : GripperGeometry
    """
    if not instances:
        return []
    profile = TouchProfile([(p, n) for _, p, n in pieces])
    names = [name for name, _, _ in pieces]
    frames = [_in_finger0_frame(inst, gripper.axis_x) for inst in instances]
    unique: dict[tuple, int] = {}
    shapes = []
    keys = [_key(shape) for shape, _, _ in frames]
    for (shape, _, _), key in zip(frames, keys, strict=True):
        if key not in unique:
            unique[key] = len(shapes)
            shapes.append(shape)
    sims = _simulate(mechanism, profile, shapes)
    palm_t = math.nan
    if gripper.palm_height is not None:
        palm_t = first_touch_palm(mechanism, profile, gripper.palm_height, gripper.palm_range)
    out, seats = [], []
    for i, (inst, (shape, p_plan, n_plan), key) in enumerate(
        zip(instances, frames, keys, strict=True)
    ):
        t, point, normal, piece, overlapping = sims[unique[key]]
        check = _judge(
            inst, gripper, t, point, normal, names, piece, overlapping, palm_t, p_plan, n_plan
        )
        # an outline touched off its planned point (not the palm first, not a miss) may
        # still be seated on it (checks/first_contact_outline.py: seated): its contact is
        # then the one at the planned point, measured there
        off_plan = check.reason.startswith("first touched by")
        if not check.ok and isinstance(shape, Outline) and off_plan:
            seats.append(i)
        out.append(check)
    if seats:
        sim = [sims[unique[keys[i]]] for i in seats]
        ok, points, normals = seated_many(
            mechanism,
            profile,
            np.array([s[0] for s in sim]),
            np.array([frames[i][1] for i in seats]),
            # (the object's own size: its mirror image's, without a pass over its vertices)
            np.array([instances[i].shape.size for i in seats]),
        )
        for j, i in enumerate(seats):
            if ok[j]:
                inst, (_, p_plan, n_plan), piece = instances[i], frames[i], sim[j][3]
                args = (points[j], normals[j], names, piece, False, palm_t, p_plan, n_plan)
                check = _judge(inst, gripper, sim[j][0], *args)
                out[i] = replace(check, ok=True, reason="")
    if not gripper.coplanar:
        return out
    return _check_fingers_clear(mechanism, profile.points, out, gripper.axis_x)


def _check_fingers_clear(mechanism, points, checks: list[ObjectCheck], axis_x: float):
    """Fail both fingers' checks of an object where, closed on it, their working profiles
    cross each other (the two fingers would collide)."""

    from scipy.spatial import cKDTree

    pairs: dict[tuple, dict[int, int]] = {}
    for k, c in enumerate(checks):
        key = (c.instance.target, c.instance.family, c.instance.parameter)
        pairs.setdefault(key, {})[c.instance.finger] = k
    spacing = float(np.max(np.linalg.norm(np.diff(points, axis=0), axis=1)))
    size = float(np.max(np.ptp(points, axis=0)))
    for both in pairs.values():
        if set(both) != {0, 1}:
            continue
        c0, c1 = checks[both[0]], checks[both[1]]
        if not (c0.ok and c1.ok):
            continue
        f0 = apply(mechanism.pose(c0.t), points)
        f1 = mirror_point(apply(mechanism.pose(c1.t), points), axis_x)
        if cKDTree(f1).query(f0, distance_upper_bound=2 * spacing)[0].min() == np.inf:
            continue  # farther apart than two vertex spacings: cannot cross
        hits = segment_crossings(f0, f1, tol=tol.INTERSECT_TOL_REL * size)
        if hits:
            x, y = hits[0][2]
            reason = f"the two fingers, closed on it, cross each other near ({x:.4g}, {y:.4g})"
            checks[both[0]] = replace(c0, ok=False, reason=reason)
            checks[both[1]] = replace(c1, ok=False, reason=reason)
    return checks


def _simulate(mechanism, profile: TouchProfile, shapes) -> list[tuple]:
    """(t, point, normal, piece, overlapping) per shape, in finger 0's workspace."""
    results: list[tuple | None] = [None] * len(shapes)
    disks = [k for k, s in enumerate(shapes) if isinstance(s, Disk)]
    if disks:
        touch = first_touch_disks(
            mechanism,
            profile,
            np.array([shapes[k].center for k in disks]),
            np.array([shapes[k].radius for k in disks]),
        )
        for i, k in enumerate(disks):
            results[k] = (
                touch.t[i],
                touch.point[i],
                touch.normal[i],
                int(touch.piece[i]),
                bool(touch.overlapping[i]),
            )
    cracks = [k for k, s in enumerate(shapes) if isinstance(s, Crack)]
    if cracks:
        walls = [shapes[k].walls() for k in cracks]
        touch = first_touch_half_planes(
            mechanism,
            profile,
            np.concatenate([w[0] for w in walls]),
            np.concatenate([w[1] for w in walls]),
        )
        for i, k in enumerate(cracks):
            pair = [2 * i, 2 * i + 1]
            ts = np.where(np.isnan(touch.t[pair]), np.inf, touch.t[pair])
            j = pair[int(np.argmin(ts))]  # the wall touched first
            results[k] = (
                touch.t[j],
                touch.point[j],
                touch.normal[j],
                int(touch.piece[j]),
                bool(touch.overlapping[pair].any()),
            )
    outlines = [k for k, s in enumerate(shapes) if isinstance(s, Outline)]
    if outlines:
        touch = first_touch_polygons(mechanism, profile, [shapes[k].vertices for k in outlines])
        for i, k in enumerate(outlines):
            results[k] = (
                touch.t[i],
                touch.point[i],
                touch.normal[i],
                int(touch.piece[i]),
                bool(touch.overlapping[i]),
            )
    return results


def _judge(inst, gripper, t, point, normal, names, piece, overlapping, palm_t, p_plan, n_plan):
    """Compare one simulated contact (finger 0's frame) with its plan; report in W."""
    size = inst.shape.size
    point_limit = tol.FIRST_CONTACT_POINT_REL * size
    if math.isfinite(t):
        normal_error = math.degrees(float(angle_between(normal, n_plan)))
        point_error = float(np.linalg.norm(point - p_plan))
    else:
        normal_error = point_error = math.nan
    if inst.finger == 1:  # report on finger 1, in the workspace
        point, normal = mirror_point(point, gripper.axis_x), mirror_direction(normal)
    piece_name = names[piece] if math.isfinite(t) else ""
    if overlapping:
        reason = "the object already overlaps the open finger at t_min"
    elif not math.isfinite(t):
        reason = "the finger never touches the object within its travel"
    elif math.isfinite(palm_t) and palm_t < t:
        reason = f"the finger reaches the palm (t = {palm_t:.6g}) before the object (t = {t:.6g})"
    elif normal_error > tol.FIRST_CONTACT_NORMAL_DEG or point_error > point_limit:
        where = (
            f"another part of its own family '{inst.family}'"
            if piece_name == inst.family
            else f"'{piece_name}', not the planned family '{inst.family}',"
        )
        reason = (
            f"first touched by {where} {point_error:.3g} from the planned point with the "
            f"normal {normal_error:.3g} deg off (limits {point_limit:.3g}, "
            f"{tol.FIRST_CONTACT_NORMAL_DEG:g} deg)"
        )
    else:
        reason = ""
    return ObjectCheck(
        instance=inst,
        t=float(t),
        point=np.asarray(point, dtype=float),
        normal=np.asarray(normal, dtype=float),
        piece=piece_name,
        normal_error_deg=normal_error,
        point_error=point_error,
        palm_t=palm_t,
        ok=reason == "",
        reason=reason,
    )


def summarize(checks: list[ObjectCheck]) -> list[dict]:
    """Per target: objects checked, failures, worst normal and relative point errors."""
    out = []
    for target in dict.fromkeys(c.instance.target for c in checks):
        mine = [c for c in checks if c.instance.target == target]
        normal = [c.normal_error_deg for c in mine if math.isfinite(c.normal_error_deg)]
        rel = [c.point_error / c.instance.shape.size for c in mine if math.isfinite(c.point_error)]
        out.append(
            {
                "target": target,
                "objects": len(mine),
                "failed": sum(not c.ok for c in mine),
                "max_normal_error_deg": max(normal) if normal else None,
                "max_point_error_rel": max(rel) if rel else None,
            }
        )
    return out
