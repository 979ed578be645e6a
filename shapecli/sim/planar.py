"""A planar gripper's grasps simulated in MuJoCo (issue "Physics check"; thesis §7.2).

The finger plate is the exported part (:func:`shapecli.design.part.part_for_design`), its
outline cut into convex pieces (:mod:`shapecli.geometry.convex`) and extruded to the
part's thickness: MuJoCo collides each mesh by its hull, so the pieces are the plate
exactly. Finger 0 turns (or slides) on its joint; a mirrored finger is its image, held to
the same configuration by a joint equality (one motor). The disk is a free cylinder as
thick as the plate. Fingers touch only objects; objects touch fingers and the palm.

Per object: the fingers close from the open end of the travel under the motor's stall
torque (or force) until the grasp settles; the settled contact is compared with the
planned one; then the tests of :mod:`shapecli.sim.protocol` (gravity, pushes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapecli.design.part import design_mechanism_of, part_for_design
from shapecli.geometry.convex import convex_pieces
from shapecli.geometry.polyline import signed_area
from shapecli.sim.drive import (
    APPROACH_SHARE,
    add_finger_joint,
    add_finger_piece,
    add_geared_drive,
    add_spring_drive,
    approach,
    close,
    motor_damping,
)
from shapecli.sim.protocol import (
    Grasp,
    GraspRun,
    closing_gravity,
    finger_contacts,
    first_touches,
    grasp_tests,
    object_frame_error,
    offset_from_plan,
    phase,
    placed_object,
    settle,
)
from shapecli.sim.world import (
    FINGER,
    OBJECT,
    PALM,
    SimSettings,
    contact_params,
    metres_per_unit,
    new_spec,
)

__all__ = [
    "PlanarGripper",
    "gripper_spec",
    "planar_objects",
    "planned_error",
    "simulate_object",
    "stall_torque",
]

# the disk is this share of the plate's thickness, centred on it: it meets the plate's
# sides, never their edges (whose tilted normals squeeze a disk out of the plane)
OBJECT_THICKNESS = 0.9


@dataclass(frozen=True)
class PlanarGripper:
    """What the simulation needs of a planar gripper's design file: the finger's convex
    pieces (task units, in W at t = 0), the part's thickness, the mechanism, the mirror
    axis (None: one finger), the palm box (centre, half sizes) and the units."""

    pieces: list
    thickness: float
    mechanism: object
    mirror_x: float | None
    palm: tuple | None
    units: str
    size: float
    metres: float  # one task unit in metres

    @classmethod
    def of(cls, design: dict, part_model) -> PlanarGripper:
        part, _ = part_for_design(design, part_model)
        outer = [p for p in part.polygons if signed_area(p) > 0]  # the bore is never reached
        gripper = design.get("gripper") or {}
        mirror = gripper.get("axis_x") if gripper.get("fingers", 1) == 2 else None
        palm = gripper.get("palm")
        box = None
        if palm:
            points = np.asarray(design["profile"]["points"], dtype=float)
            wide = 10.0 * float(np.max(np.ptp(points, axis=0)))  # an unbounded palm line
            h, th = float(palm["height"]), float(palm["thickness"])
            w = wide if palm.get("half_width") is None else float(palm["half_width"])
            box = ((float(gripper.get("axis_x", 0.0)), h - 0.5 * th), (w, 0.5 * th))
        points = np.asarray(design["profile"]["points"], dtype=float)
        return cls(
            convex_pieces(outer),
            float(part.thickness),
            design_mechanism_of(design),
            None if mirror is None else float(mirror),
            box,
            design["units"],
            float(np.max(np.ptp(points, axis=0))),
            metres_per_unit(design["units"]),
        )


def planar_objects(design: dict, which: str = "sampled") -> list[dict]:
    """The design's disks to simulate, one per object (finger 0's record, with finger 1's
    planned contact beside it): ``sampled`` or ``all``."""
    out = []
    for target in design.get("targets", []):
        rows = [o for o in target["objects"] if o.get("type") == "disk"]
        mates = {}
        for o in rows:
            if o.get("finger", 0) == 1:
                mates[(tuple(o["center"]), o["radius"])] = o
        for o in rows:
            if o.get("finger", 0) != 0 or (which == "sampled" and not o.get("sampled")):
                continue
            mate = mates.get((tuple(o["center"]), o["radius"]))
            out.append(
                {
                    "target": target["name"],
                    "center": o["center"],
                    "radius": o["radius"],
                    "planned": [o["planned_point"]] + ([mate["planned_point"]] if mate else []),
                }
            )
    return out


def gripper_spec(
    gripper: PlanarGripper,
    disk: dict | None,
    settings: SimSettings,
    torque: float,
    stiffness: float | None = None,
    closing: float = 1.0,
):
    """The MjSpec of the gripper (palm, fingers on their joints, one motor of stall
    ``torque``) and, with ``disk``, the disk free at its centre. With ``stiffness`` (N m
    per rad; a revolute joint) the motor drives each finger through a spring (thesis §7.2,
    eq. 16: each finger stops at its own first contact) instead of rigidly. ``closing``:
    the share of the travel the fingers cross at full torque in
    :data:`~shapecli.sim.drive.CLOSING_SHARE` of the closing time (a grasp's approach)."""
    import mujoco

    s = gripper.metres
    spec = new_spec(settings)
    th = gripper.thickness * s
    mech = gripper.mechanism
    lo, hi = mech.travel
    span = closing * (hi - lo) * (1.0 if mech.kind == "revolute" else s)
    damping = motor_damping(torque, span, settings)
    if gripper.palm is not None:
        (cx, cy), (hw, hh) = gripper.palm
        spec.worldbody.add_geom(
            name="palm",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[cx * s, cy * s, 0.5 * th],
            size=[hw * s, hh * s, 1.5 * th],
            contype=PALM,
            conaffinity=OBJECT,
            friction=[settings.palm, 0.005, 0.0001],
            priority=1,
            **contact_params(settings),
        )
    # the plate's edge meets the disk along a line across its thickness, which resists a
    # twist about the contact normal up to friction x N x a quarter of its length (a disk
    # held by two point contacts tips out of the plane about the line through them)
    torsion = settings.friction * OBJECT_THICKNESS * th / 4
    signs = [1.0] if gripper.mirror_x is None else [1.0, -1.0]
    for k, sign in enumerate(signs):
        name = f"finger{k}"
        if mech.kind == "revolute":
            c = np.asarray(mech.center, dtype=float)
            if sign < 0:
                c = np.array([2 * gripper.mirror_x - c[0], c[1]])
            body = spec.worldbody.add_body(name=name, pos=[c[0] * s, c[1] * s, 0.0])
            add_finger_joint(body, f"{name}.joint", True, (0.0, 0.0, sign), (lo, hi), damping)
        else:
            c = np.zeros(2)
            d = np.asarray(mech.direction, dtype=float)
            body = spec.worldbody.add_body(name=name, pos=[0.0, 0.0, 0.0])
            axis = (d[0] * sign, d[1], 0.0)
            add_finger_joint(body, f"{name}.joint", False, axis, (lo * s, hi * s), damping)
        for j, piece in enumerate(gripper.pieces):
            xy = np.asarray(piece, dtype=float)
            if sign < 0:
                xy = np.stack([2 * gripper.mirror_x - xy[:, 0], xy[:, 1]], -1)
            xy = (xy - c) * s
            verts = np.concatenate([np.c_[xy, np.zeros(len(xy))], np.c_[xy, np.full(len(xy), th)]])
            add_finger_piece(spec, body, f"{name}.piece{j}", verts, settings, torsion)
    if stiffness is not None:
        add_spring_drive(spec, mech.travel, len(signs), torque, stiffness, damping, settings.servo)
    else:
        scale = 1.0 if mech.kind == "revolute" else s
        add_geared_drive(spec, len(signs), torque, settings, (lo * scale, hi * scale))
    return _with_disk(spec, gripper, disk, settings)


def _with_disk(spec, gripper: PlanarGripper, disk: dict | None, settings: SimSettings):
    """``spec`` with the disk free at its centre (as thick as ``OBJECT_THICKNESS`` of the
    plate, centred on it)."""
    import mujoco

    if disk is None:
        return spec
    s, th = gripper.metres, gripper.thickness * gripper.metres
    cx, cy = (float(v) for v in disk["center"])
    obj = spec.worldbody.add_body(name="object", pos=[cx * s, cy * s, 0.5 * th])
    obj.add_freejoint()
    obj.add_geom(
        name="object",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[float(disk["radius"]) * s, 0.5 * OBJECT_THICKNESS * th],
        mass=settings.object_mass,
        contype=OBJECT,
        conaffinity=FINGER | PALM,
        friction=[settings.friction, 0.005, 0.0001],
        **contact_params(settings),
    )
    return spec


def stall_torque(gripper: PlanarGripper, disk: dict | None, settings: SimSettings) -> float:
    """The motor's stall torque (N m; a prismatic joint's force, N) that gives the settings'
    grip force at ``disk``'s planned contact (at the part's extent without a disk), or the
    settings' own stall torque."""
    if math.isfinite(settings.stall_torque):
        return settings.stall_torque
    if disk is None:
        lever = 1.0 if gripper.mechanism.kind != "revolute" else gripper.size
        return settings.grip_force * lever * (1.0 if lever == 1.0 else gripper.metres)
    return settings.grip_force * _lever(gripper, disk)


def _lever(gripper: PlanarGripper, disk: dict) -> float:
    """The planned contact's distance from the joint (m): the stall torque that gives the
    settings' grip force there (1 for a prismatic joint: the force itself)."""
    if gripper.mechanism.kind != "revolute":
        return 1.0
    c = np.asarray(gripper.mechanism.center, dtype=float)
    p = np.asarray(disk["planned"][0], dtype=float)
    return float(np.linalg.norm(p - c)) * gripper.metres


def planned_error(found, planned, radius: float, metres: float, every: bool = True) -> float:
    """The largest distance (a share of ``radius``) of a finger's contact (``found``, m;
    None: no touch) from its planned one (task units); NaN with no touch, or, with
    ``every``, when a finger does not touch."""
    off = [
        float(np.linalg.norm(p / metres - np.asarray(q, dtype=float))) / radius
        for p, q in zip(found, planned, strict=False)
        if p is not None
    ]
    whole = all(p is not None for p in found) or not every
    return max(off) if off and whole else math.nan


def simulate_object(
    gripper: PlanarGripper, disk: dict, settings: SimSettings, watch=None
) -> GraspRun:
    """Close the gripper on one disk, compare the settled contacts with the plan, then
    hold it under gravity in six directions (``watch``: told every step, a video)."""
    import mujoco

    s = gripper.metres
    torque = stall_torque(gripper, disk, settings)
    placed = placed_object(disk, settings)
    stiffness = settings.stiffness if math.isfinite(settings.stiffness) else None
    spec = gripper_spec(gripper, placed, settings, torque, stiffness, APPROACH_SHARE)
    model = spec.compile()
    data = mujoco.MjData(model)
    joints = [
        model.joint(f"finger{k}.joint").id for k in range(1 if gripper.mirror_x is None else 2)
    ]
    if stiffness is not None:
        joints.append(model.joint("motor.joint").id)  # the motor's shaft, open as the fingers
    obj_body, obj_geom = model.body("object").id, model.geom("object").id
    scale = 1.0 if gripper.mechanism.kind == "revolute" else s
    approach(model, data, joints, gripper.mechanism.travel, scale, obj_geom)
    model.opt.gravity[:] = closing_gravity(settings)
    close(model, data)
    bodies = [model.body(f"finger{k}").id for k in range(1 if gripper.mirror_x is None else 2)]
    r = float(disk["radius"])
    phase(watch, "closing")
    first = first_touches(model, data, bodies, obj_geom, settings, watch)
    settle(model, data, obj_body, r * s, settings, watch)
    points, _, normal = finger_contacts(model, data, bodies, obj_geom)
    settled = [points[b] for b in bodies]

    closed = all(p is not None for p in settled)
    run = GraspRun(
        disk["target"],
        r,
        [None if p is None else (p / s).tolist() for p in settled],
        planned_error(settled, disk["planned"], r, s),
        closed,
        settings.object_mass * settings.gravity / normal if normal > 0 else math.inf,
        planned_error(first, disk["planned"], r, s, every=False),
    )
    centre = data.xpos[obj_body][:2] / s
    run.settled_offset = offset_from_plan(centre, disk["center"], r)
    found = [None if p is None else p / s for p in settled]
    run.settled_contact_error_object = object_frame_error(
        found, centre, disk["planned"], disk["center"], r
    )
    if not closed:
        return run
    model.opt.gravity[:] = 0.0
    grasp_tests(run, Grasp(model, data, bodies, obj_body, obj_geom, s, r), settings, watch)
    return run
