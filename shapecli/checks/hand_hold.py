"""Whether the hand holds what it first touches (thesis §9.2: "being able to produce a given
contact normal does not mean the effector will be able to exert enough force"): for every
sampled object of every grasp, the fingers' first contacts (and the palm's, where the
object rests on it) as friction cones, each finger's normal force bounded by what the
motor gives through its joint, against the physics check's loads — the object's weight in
six directions and four pushes in the palm's plane (:mod:`shapecli.checks.hold`).

The actuation as it is: one motor drives the fingers through springs, so their joint
torques (each >= 0: a finger pushes) share the motor's stall torque tau (the grip force at
the object's centre from finger 0's joint, as the physics check sets it); each finger's
contact forces balance its joint torque about its axis, friction's moment included
(:class:`shapecli.checks.hold.Joints`). The palm pushes without bound. Contacts, loads
and torques are taken in W, about the object's centroid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.hand_object import strips_by_grasp
from shapecli.checks.hold import (
    Contacts,
    Hold,
    Joints,
    gravity_loads,
    hold_loads_many,
    push_loads,
)
from shapecli.checks.hold_conditions import HoldConditions
from shapecli.checks.hold_epsilon import epsilon_from, least_epsilons
from shapecli.diagnostics import Diagnostic, warning
from shapecli.geometry.se3 import rz
from shapecli.targets.hand_frame import FINGER_AZIMUTHS

__all__ = [
    "ObjectHold",
    "gravity_drops",
    "hand_holds",
    "hold_summary",
    "hold_warnings",
    "least_gravity",
]


@dataclass(frozen=True)
class ObjectHold:
    """One object's holding analysis: its grasp (strip family of finger 0's view), size,
    centre (W), the contacts used (fingers, palm), each load's :class:`Hold` and the
    grasp's epsilon (L1, torque over the object's size)."""

    family: str
    grasp: str
    size: float
    centre: NDArray[np.float64]
    fingers: int
    palm_points: int
    loads: tuple[Hold, ...]
    epsilon: float
    name: str = ""  # as reports name the object ("disk r = 15 at (0, 15)", "sphere r = 0.7")

    @property
    def held_gravity(self) -> bool:
        return all(h.held for h in self.loads if h.load.startswith("gravity"))

    @property
    def held_pushes(self) -> bool:
        return all(h.held for h in self.loads if h.load.startswith("push"))

    def to_dict(self) -> dict:
        return {
            "family": self.family,
            "grasp": self.grasp,
            "size": self.size,
            "center": self.centre.tolist(),
            "fingers": self.fingers,
            "palm_points": self.palm_points,
            "held_gravity": self.held_gravity,
            "held_pushes": self.held_pushes,
            "epsilon": self.epsilon,
            "loads": [h.to_dict() for h in self.loads],
        }


def _joint(setting, finger: int) -> tuple[NDArray, NDArray]:
    R = rz(FINGER_AZIMUTHS[finger])
    m = setting.mechanism
    a = np.asarray(m.axis, dtype=float)
    return R @ np.asarray(m.point, dtype=float), R @ (a / np.linalg.norm(a))


def _palm_points(obj, i: int, check, turn: NDArray) -> NDArray[np.float64]:
    """Where object i rests on the palm (W; none when it does not reach it): a sphere's
    lowest point, a lying cylinder's line (two points a radius apart), a prism's bottom
    corners, a mesh's lowest vertices (their hull's corners)."""
    reach = tol.HOLD_PALM_REL * max(check.size, 1e-300)
    c = turn @ check.centre
    if check.kind == "mesh":
        mesh = obj.instance(i).turned(turn)
        reach = tol.HOLD_PALM_REL * mesh.size  # (a mesh's size is its scale: a ratio)
        z = mesh.vertices[:, 2]
        if z.min() > reach:
            return np.zeros((0, 3))
        flat = tol.HOLD_PALM_FLAT_REL * mesh.size  # a face resting flat: its corners tie
        return _footprint(mesh.vertices[z <= z.min() + flat], flat)
    if check.kind == "prism":
        half = np.asarray(check.extra["half_sizes"], dtype=float)
        axes = turn @ np.asarray(check.extra["box_axes"], dtype=float)
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        pts = c + (corners * half) @ axes.T
        low = pts[pts[:, 2] <= pts[:, 2].min() + reach]
        return low if pts[:, 2].min() <= reach else np.zeros((0, 3))
    r = check.size
    if check.axis is None:  # a sphere
        return (c - [0, 0, r])[None] if c[2] - r <= reach else np.zeros((0, 3))
    axis = turn @ check.axis
    if abs(axis[2]) > 0.5:  # an upright cylinder: held up, not stood on the palm here
        return np.zeros((0, 3))
    bottom = c - [0, 0, r]
    return np.stack([bottom - r * axis, bottom + r * axis]) if bottom[2] <= reach else bottom[:0]


def _footprint(low: NDArray, reach: float) -> NDArray[np.float64]:
    """The contacts of a resting face: the corners of the lowest points' footprint on the
    palm (at most ``HOLD_PALM_CORNERS``, evenly round it), or their middle where the
    footprint is within ``reach`` across (a curved bottom: a point contact)."""
    from scipy.spatial import ConvexHull, QhullError

    xy = low[:, :2]
    if len(low) < 3 or np.ptp(xy, axis=0).max() <= reach:
        return low.mean(axis=0)[None]
    try:
        corners = low[ConvexHull(xy).vertices]
    except QhullError:  # collinear: the two ends of the line
        ends = np.argsort(xy @ (xy[-1] - xy[0]))
        return low[[ends[0], ends[-1]]]
    step = max(1, int(np.ceil(len(corners) / tol.HOLD_PALM_CORNERS)))
    return corners[::step]


def hand_holds(
    setting, checks, conditions: HoldConditions, objects=None, screen: bool = False
) -> list[ObjectHold]:
    """The holding analysis of every sampled object the checks closed the fingers on
    (``checks``: :class:`shapecli.checks.hand.HandObjectCheck`, finger 0's frame;
    ``objects``: the setting's objects, for meshes' palm contacts). ``screen`` (the design
    search's, which reads a load's margin only up to 1 and ranks a candidate by its least
    epsilon): margins of 1 or more as lower bounds (:func:`hold_loads_many`'s ``enough``),
    and the epsilons only when every object is held under gravity (a candidate that drops
    one fails whatever its epsilon), and then only those that may be the least
    (:func:`least_epsilons`; a hull each is half the analysis's time), else NaN."""
    by_family = {o.family: o for o in (objects or setting.objects)}
    loads = {  # the same for every object: its weight and the pushes, about its centre
        **gravity_loads(conditions.mass, conditions.gravity),
        **(push_loads(conditions.push) if conditions.pushes else {}),
    }
    out = []
    for grasp, strips in strips_by_grasp(checks).items():
        shared = len(strips) == 1  # every finger meets the object as finger 0 does
        fingers = range(setting.fingers) if shared else None
        for i, first in enumerate(strips[0]):
            if not first.sampled:
                continue
            rows = (
                [(j, first) for j in fingers]
                if shared
                else [(s[i].finger, s[i]) for s in strips if i < len(s)]
            )
            out.append(_object_hold(setting, grasp, rows, by_family, i, conditions, loads))
    # every object's loads in few LPs (HOLD_BATCH objects a HiGHS call: its setting up shared)
    solved = iter(
        hold_loads_many(
            ((c, loads) for _, c, loads in out if c is not None), 1.0 if screen else None
        )
    )
    holds = [
        replace(hold, loads=next(solved)) if contacts is not None else hold
        for hold, contacts, _ in out
    ]
    if screen:
        return _least_epsilon(holds, [c for _, c, _ in out])
    start: dict[str, int] = {}  # per family: the qhull options its last hull needed
    with_epsilon = []
    for h, (_, contacts, _) in zip(holds, out, strict=True):
        eps = 0.0
        if contacts is not None:
            eps, start[h.family] = _epsilon(contacts, start.get(h.family, 0))
        with_epsilon.append(replace(h, epsilon=eps))
    return with_epsilon


def _least_epsilon(holds: list[ObjectHold], contacts: list) -> list[ObjectHold]:
    """The holds with the epsilons that may be the least (the rest NaN; all NaN when an
    object is not held under gravity), :func:`hand_holds`' families in its order."""
    if not all(h.held_gravity for h in holds):
        return holds
    # (an object without contacts holds nothing: every object here has them)
    families: dict[str, list[int]] = {}
    for k, h in enumerate(holds):
        families.setdefault(h.family, []).append(k)
    found = least_epsilons(
        [[contacts[k] for k in ks] for ks in families.values()], edges=tol.HOLD_EPSILON_EDGES
    )
    eps = {
        k: e
        for ks, es in zip(families.values(), found, strict=True)
        for k, e in zip(ks, es, strict=True)
    }
    return [replace(h, epsilon=eps[k]) for k, h in enumerate(holds)]


def _object_hold(setting, grasp, rows, by_family, i, conditions, loads):
    """(the object's ObjectHold, its Contacts and loads to solve, or None: too few
    contacts, every load not held)."""
    first = rows[0][1]
    turn0 = rz(FINGER_AZIMUTHS[first.finger])
    centre = turn0 @ first.centre
    points, normals, friction, on = [], [], [], []
    pivots, axes = [], []
    for finger, c in rows:
        if not c.touches:  # never reached, or closed into another finger first
            continue
        turn = rz(FINGER_AZIMUTHS[finger])  # its strip's view turned to its own place
        o, a = _joint(setting, finger)
        points.append(turn @ c.point)
        normals.append(turn @ c.normal)
        friction.append(conditions.friction)
        on.append(len(pivots))
        pivots.append(o)
        axes.append(a)
    palm = _palm_points(by_family.get(first.family), i, first, turn0)
    for q in palm:
        points.append(q)
        normals.append([0.0, 0.0, 1.0])
        friction.append(conditions.palm_friction)
        on.append(-1)
    # the motor's stall torque: the grip force at the centre from finger 0's joint
    torque = conditions.stall_torque / conditions.metres  # N m in N task-unit
    if not math.isfinite(torque):
        torque = conditions.grip_force * float(np.linalg.norm(centre - _joint(setting, 0)[0]))
    contacts = None
    holds = tuple(Hold(name, False, 0.0, math.inf, math.inf) for name in loads)
    if len(points) >= 2:
        joints = Joints(np.array(on), np.array(pivots).reshape(-1, 3), np.array(axes), torque)
        contacts = Contacts(
            np.array(points),
            np.array(normals),
            np.array(friction),
            centre=centre,
            length=first.size if first.kind != "mesh" else None,
            joints=joints if pivots else None,
        )
    hold = ObjectHold(
        first.family,
        grasp,
        float(first.size),
        centre,
        sum(1 for _, c in rows if c.touches),
        len(palm),
        holds,
        math.nan,  # :func:`_epsilon`, once the loads are solved
        f"{first.object_type} {first.size_label} = {first.size:.4g}",
    )
    return hold, contacts, loads


def _epsilon(contacts: Contacts, first: int) -> tuple[float, int]:
    """The grasp's epsilon on the contacts of its loads' LP, their cones cut to
    HOLD_EPSILON_EDGES (every third edge), qhull's options tried from the ``first``-th
    (:func:`epsilon_from`), and the one used."""
    eps, used = epsilon_from(contacts, first, edges=tol.HOLD_EPSILON_EDGES)
    return float(eps), used


def hold_summary(holds: list[ObjectHold]) -> list[dict]:
    """Per grasp: objects analysed, held under gravity in all six directions, against all
    four pushes, the least epsilon."""
    out = []
    for grasp in dict.fromkeys(h.grasp for h in holds):
        mine = [h for h in holds if h.grasp == grasp]
        out.append(
            {
                "grasp": grasp,
                "objects": len(mine),
                "held_gravity": sum(h.held_gravity for h in mine),
                "held_pushes": sum(h.held_pushes for h in mine),
                "least_epsilon": min(h.epsilon for h in mine),
            }
        )
    return out


def least_gravity(hold) -> Hold:
    """An object's (anything with ``loads``) gravity load with the least margin."""
    return min((h for h in hold.loads if h.load.startswith("gravity")), key=lambda h: h.margin)


def gravity_drops(holds: list[ObjectHold], friction: float | None = None, first: int = 2):
    """Why objects are not held under gravity: for the ``first`` whose least gravity margin
    is least, its grasp, size and load, at ``friction`` (named when given), how much of it
    the grip balances and how many objects are not held (none: every one is)."""
    dropped = [h for h in holds if not h.held_gravity]
    at = "" if friction is None else f" at friction {friction:g}"
    worst = sorted(((least_gravity(h), h) for h in dropped), key=lambda lh: lh[0].margin)
    return [
        f"{h.grasp}: {h.name or f'the object of size {h.size:.4g}'} is not held under "
        f"{load.load}{at} "
        f"(the grip balances {max(0.0, load.margin):.3g} of it; {len(dropped)} of {len(holds)} "
        "objects not held under gravity)"
        for load, h in worst[:first]
    ]


def hold_warnings(holds, simulation: dict | None, units: str) -> list[Diagnostic]:
    """A design's warning when its holding analysis (``holds``; None: not run) drops an
    object under gravity: the worst, at the friction of its ``simulation`` section."""
    if not holds:
        return []
    drops = gravity_drops(holds, HoldConditions.of(simulation, units).friction, first=1)
    return [warning("checks", "", f"holding analysis: {drops[0]}")] if drops else []
