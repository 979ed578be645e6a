"""Whether a planar gripper holds what it first touches (thesis §9.2: "being able to
produce a given contact normal does not mean the effector will be able to exert enough
force"): for every sampled object of a gripper's targets (disks and outlines), finger 0's
first contact, the mirrored finger's (two fingers) and the palm's (where the object rests
on it) as friction cones, each finger's forces bounded through its joint by the motor,
against the planar physics check's loads (:mod:`shapecli.checks.hold`).

The model follows ``shapecli simulate``'s (``shapecli.sim.planar``):

- the fingers: finger 0 on its mechanism, finger 1 (``gripper.fingers: 2``) its mirror
  image about x = ``axis_x``, both at their own first-contact rows of the check
  (:class:`shapecli.checks.grasp.ObjectCheck`, in W);
- the joints: each contact's instantaneous Jacobian, the mechanism's motion field
  v(p, t) at the contact (closing positive; finger 1's the mirror image of finger 0's at
  the mirrored point): the finger's generalised force is sum f . v (a revolute joint's
  moment about its centre, a slide's force along it, a linkage's or pose table's
  generalised force), >= 0;
- the motor: its stall torque as the simulation sets it, the grip force (N) at finger 0's
  planned contact (revolute: grip x the planned point's distance from the centre; any
  other mechanism: grip x |v| there, a slide's force itself) or the section's
  ``stall_torque`` (N m on a revolute joint; N on a slide). Geared rigidly (no
  ``stiffness``), the motor's tendon turns every finger's joint with that torque: the
  fingers' generalised forces share fingers x T; with springs they share T;
- the palm (y = its height, x within its half width): where the object's lowest point
  (a disk's; an outline's lowest vertices, their extremes) is within ``HOLD_PALM_REL`` of
  its size of it, a contact of normal +y without bound, at the palm's friction;
- the loads: the object's weight along +-x and +-y (the plane's, wrenches (fx, fy, mz)
  about its centroid, ``planar=True``) and the four pushes in the plane at the centroid;
  its weight along +-z (out of the plane, held by friction alone) with each contact as
  the line it is across the object's thickness (its two ends, spatial cones), which also
  resists the object tipping out of the plane.

Lengths in task units, forces in N (torques N x task unit).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.hand_hold import ObjectHold
from shapecli.checks.hold import (
    Contacts,
    Hold,
    Joints,
    epsilon,
    gravity_loads,
    hold_loads_many,
    push_loads,
)
from shapecli.checks.hold_conditions import HoldConditions
from shapecli.geometry.gripper import gripper_layout
from shapecli.targets.objects import Outline, mirror_point

__all__ = ["object_contacts", "planar_holds"]

# the simulated object's share of the plate's thickness (shapecli.sim.planar's)
OBJECT_THICKNESS = 0.9


def _pairs(checks) -> list[tuple]:
    """Each sampled object of finger 0 with finger 1's row on the same object (or None)."""

    def key(c):
        shape = c.instance.shape
        extra = shape.vertices.round(9).tobytes() if isinstance(shape, Outline) else b""
        return c.instance.target, tuple(np.round(shape.center, 9)), round(shape.size, 9), extra

    mates = {key(c): c for c in checks if c.instance.finger == 1}
    return [
        (c, mates.get(key(c)))
        for c in checks
        if c.instance.finger == 0 and c.instance.sampled and hasattr(c.instance.shape, "size")
    ]


def _palm_points(shape, layout) -> NDArray[np.float64]:
    """Where the object rests on the palm (none when it does not reach it, or no palm):
    a disk's lowest point, an outline's lowest vertices' extremes."""
    palm = None if layout is None else layout.palm
    if palm is None:
        return np.zeros((0, 2))
    reach = tol.HOLD_PALM_REL * max(shape.size, 1e-300)
    if isinstance(shape, Outline):
        v = np.asarray(shape.vertices, dtype=float)
        low = v[v[:, 1] <= v[:, 1].min() + reach]
        low = low[[int(np.argmin(low[:, 0])), int(np.argmax(low[:, 0]))]]
        low = np.unique(low, axis=0)
    else:
        c = np.asarray(shape.center, dtype=float)
        low = (c - [0.0, shape.radius])[None]
    if low[:, 1].min() > palm.height + reach:
        return np.zeros((0, 2))
    if palm.half_width is not None:
        low = low[np.abs(low[:, 0] - layout.axis_x) <= palm.half_width + reach]
    return np.column_stack([low[:, 0], np.full(len(low), palm.height)])


def object_contacts(mechanism, first, mate, layout, conditions: HoldConditions) -> dict:
    """One object's contacts (W, task units): ``points``, ``normals`` (into the object),
    ``friction``, ``finger`` (-1: the palm), ``jacobians`` (each finger contact's
    velocity per unit joint speed; 0 on the palm), the motor's budget ``torque`` (shared by
    the fingers), ``centre`` and ``size``."""
    shape = first.instance.shape
    points, normals, friction, finger, jac = [], [], [], [], []
    rows = [(0, first)] + ([] if mate is None else [(1, mate)])
    axis_x = 0.0 if layout is None else layout.axis_x
    for j, c in rows:
        if not c.touches:  # never reached, or the palm stops the finger first
            continue
        p = np.asarray(c.point, dtype=float)
        if j == 0:
            v = np.asarray(mechanism.velocity(p, c.t), dtype=float)
        else:  # the mirror image's motion at its point: finger 0's at the mirrored point
            v = np.asarray(mechanism.velocity(mirror_point(p, axis_x), c.t), dtype=float)
            v = v * [-1.0, 1.0]
        points.append(p)
        normals.append(np.asarray(c.normal, dtype=float))
        friction.append(conditions.friction)
        finger.append(j)
        jac.append(v)
    for q in _palm_points(shape, layout):
        points.append(q)
        normals.append(np.array([0.0, 1.0]))
        friction.append(conditions.palm_friction)
        finger.append(-1)
        jac.append(np.zeros(2))
    plan = np.asarray(first.instance.planned_point, dtype=float)
    t = first.t if math.isfinite(first.t) else 0.0
    if mechanism.kind == "revolute":
        lever = float(np.linalg.norm(plan - np.asarray(mechanism.center, dtype=float)))
        stall = conditions.stall_torque / conditions.metres
    else:
        lever = float(np.linalg.norm(mechanism.velocity(plan, t)))
        stall = conditions.stall_torque * lever
    torque = stall if math.isfinite(stall) else conditions.grip_force * lever
    fingers = 2 if layout is not None and layout.mirrored else 1
    return {
        "points": np.array(points).reshape(-1, 2),
        "normals": np.array(normals).reshape(-1, 2),
        "friction": np.array(friction),
        "finger": np.array(finger, dtype=int),
        "jacobians": np.array(jac).reshape(-1, 2),
        "torque": torque * (fingers if conditions.geared else 1),
        "centre": np.asarray(shape.center, dtype=float),
        "size": float(shape.size),
    }


def _joints(c: dict, lift: bool = False) -> Joints | None:
    on = c["finger"]
    count = int(on.max()) + 1 if len(on) and on.max() >= 0 else 0
    if count == 0:
        return None
    jac = np.column_stack([c["jacobians"], np.zeros(len(on))])
    if lift:
        on, jac = np.repeat(on, 2), np.repeat(jac, 2, axis=0)
    return Joints(on, np.zeros((count, 3)), np.tile([0.0, 0.0, 1.0], (count, 1)), c["torque"], jac)


def _lifted(c: dict, thickness: float) -> Contacts:
    """The contacts as lines across the object's thickness (each its two ends at
    z = +-thickness / 2): the spatial problem for a load out of the plane."""
    half = 0.5 * thickness
    p = np.repeat(np.column_stack([c["points"], np.zeros(len(c["points"]))]), 2, axis=0)
    p[:, 2] = np.tile([-half, half], len(c["points"]))
    n = np.repeat(np.column_stack([c["normals"], np.zeros(len(c["normals"]))]), 2, axis=0)
    return Contacts(
        p,
        n,
        np.repeat(c["friction"], 2),
        centre=np.append(c["centre"], 0.0),
        length=c["size"],
        joints=_joints(c, lift=True),
    )


def planar_holds(
    mechanism, checks, gripper, conditions: HoldConditions, thickness: float | None = None
) -> list[ObjectHold]:
    """The holding analysis of every sampled disk and outline the first-contact check
    closed the gripper on (``checks``: :class:`shapecli.checks.grasp.ObjectCheck`;
    ``gripper``: the design's ``gripper`` section; ``thickness``: the plate's, task units,
    the simulated object a share of it; None: a tenth of the object's size)."""
    layout = gripper_layout(gripper)
    weight = gravity_loads(conditions.mass, conditions.gravity)
    in_plane = {k: w for k, w in weight.items() if not k.endswith("z")}
    out_of_plane = {k: w for k, w in weight.items() if k.endswith("z")}
    pushes = push_loads(conditions.push) if conditions.pushes else {}  # every object's
    names = [*in_plane, *out_of_plane, *pushes]
    out, todo = [], []
    for first, mate in _pairs(checks):
        if first.instance.shape.type not in ("disk", "outline"):
            continue
        c = object_contacts(mechanism, first, mate, layout, conditions)
        fingers = int(np.sum(c["finger"] >= 0))
        if len(c["points"]) < 2 or fingers == 0:
            holds = {n: Hold(n, False, 0.0, math.inf, math.inf) for n in names}
            eps = 0.0
        else:
            planar = Contacts(
                c["points"],
                c["normals"],
                c["friction"],
                centre=c["centre"],
                length=c["size"],
                planar=True,
                joints=_joints(c),
            )
            depth = OBJECT_THICKNESS * thickness if thickness else 0.1 * c["size"]
            todo.append((len(out), planar, {**in_plane, **pushes}))
            todo.append((len(out), _lifted(c, depth), out_of_plane))
            holds = {}
            eps = epsilon(
                Contacts(
                    c["points"],
                    c["normals"],
                    c["friction"],
                    centre=c["centre"],
                    length=c["size"],
                    planar=True,
                )
            )
        out.append(
            ObjectHold(
                first.instance.family,
                first.instance.target,
                c["size"],
                c["centre"],
                fingers,
                int(np.sum(c["finger"] < 0)),
                tuple(holds[n] for n in names) if holds else names,
                float(eps),
                first.instance.shape.describe(),
            )
        )
    # every object's loads in few LPs (HOLD_BATCH objects a HiGHS call: its setting up shared)
    solved: dict[int, dict] = {}
    for (k, _, _), result in zip(todo, hold_loads_many((c, l) for _, c, l in todo), strict=True):
        solved.setdefault(k, {}).update({h.load: h for h in result})
    return [
        replace(o, loads=tuple(solved[k][n] for n in o.loads)) if k in solved else o
        for k, o in enumerate(out)
    ]
