"""A planar gripper's grasps simulated in MuJoCo (thesis §7.2).

The finger plate is the exported part (:func:`shapecli.design.part.part_for_design`), its
outline cut into convex pieces (:mod:`shapecli.geometry.convex`) and extruded to the
part's thickness: MuJoCo collides each mesh by its hull, so the pieces are the plate
exactly. Finger 0 turns (or slides) on its joint; a mirrored finger is its image, held to
the same configuration by a joint equality (one motor); each finger's mass and inertia
are its part's solid's, its joint stops where the part meets the palm or the other finger
(:mod:`shapecli.checks.stops`). The disk is a free cylinder as thick as the plate. Every
geom has MuJoCo's default contact bits: fingers and the palm touch objects, not each
other (excluded body pairs).

Per object: the fingers close from the open end of the travel under the motor's stall
torque (or force) until the grasp settles; the settled contact is compared with the
planned one; then the tests of :mod:`shapecli.sim.protocol` (gravity, pushes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.stops import TravelStop, planar_stop
from shapecli.design.file import DesignFile, as_design_file
from shapecli.design.part import design_mechanism_of, finger_extent, part_for_design
from shapecli.errors import PhysicsError
from shapecli.geometry.convex import convex_pieces
from shapecli.geometry.polyline import signed_area
from shapecli.geometry.sweep import assembly_palm
from shapecli.sim.drive import (
    APPROACH_SHARE,
    add_finger_joint,
    add_finger_piece,
    add_geared_drive,
    add_spring_drive,
    approach,
    close,
    exclude_pairs,
    motor_damping,
    set_inertial,
    solid_inertial,
)
from shapecli.sim.outline import add_outline_object, object_rotation, outline_item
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
    OBJECT_RGBA,
    PALM_RGBA,
    SimSettings,
    contact_params,
    metres_per_unit,
    new_spec,
)

__all__ = [
    "PlanarGripper",
    "finger_origin",
    "gripper_spec",
    "planar_objects",
    "planned_error",
    "simulate_object",
    "stall_torque",
]

# the joints a planar gripper's model has (a linkage's finger is not modelled)
MODELLED_JOINTS = ("revolute", "prismatic")

# the disk is this share of the plate's thickness, centred on it: it meets the plate's
# sides, never their edges (whose tilted normals squeeze a disk out of the plane)
OBJECT_THICKNESS = 0.9


@dataclass(frozen=True)
class PlanarGripper:
    """What the simulation needs of a planar gripper's design file: the finger's convex
    pieces (task units, in W at t = 0), the part's thickness, the mechanism, the mirror
    axis (None: one finger), the palm box (centre, half sizes) and the units; the part's
    solid (vertices, task units, W at t = 0, and triangles; None: the pieces' mass) and
    where its travel stops (:func:`~shapecli.checks.stops.planar_stop`; None: the
    travel's end)."""

    pieces: list
    thickness: float
    mechanism: object
    mirror_x: float | None
    palm: tuple | None
    units: str
    size: float
    metres: float  # one task unit in metres
    # the palm box's extent across the plane, in plate thicknesses from the plate's face
    # z = 0: simulate's reaches a thickness either side (a disk tipped out of the plane
    # stays on it); the robot files' is the assembly's palm, as thick as the plate
    palm_z: tuple = (-1.0, 2.0)
    solid: tuple | None = None
    stop: TravelStop | None = None

    @classmethod
    def of(cls, design: DesignFile | dict, part_model, robot: bool = False) -> PlanarGripper:
        """The gripper of a design file; ``robot``: with the palm of the assembly (the
        robot files'), not simulate's (an unbounded palm 10 x the size wide, a thickness
        deeper than the plate either side)."""
        design = as_design_file(design)
        if design.mechanism.type not in MODELLED_JOINTS:
            raise PhysicsError(
                f"the {design.mechanism.type} mechanism is not modelled in MuJoCo or URDF; "
                "expected a revolute or prismatic joint"
            )
        part, _ = part_for_design(design, part_model)
        outer = [p for p in part.polygons if signed_area(p) > 0]  # the bore is never reached
        gripper = design.gripper
        mirror = gripper.axis_x if gripper is not None and gripper.mirrored else None
        palm = None if gripper is None else gripper.palm
        points = design.profile.points
        size = float(np.max(np.ptp(points, axis=0)))  # the profile's extent
        box, depth = None, (-1.0, 2.0)
        if robot:
            rect = assembly_palm(gripper, part.polygons)
            if rect is not None:
                lo, hi = rect.min(axis=0), rect.max(axis=0)
                box, depth = (tuple(0.5 * (lo + hi)), tuple(0.5 * (hi - lo))), (0.0, 1.0)
        elif palm is not None:
            wide = 10.0 * size  # an unbounded palm line
            h, th = palm.height, palm.thickness
            w = wide if palm.half_width is None else palm.half_width
            box = ((gripper.axis_x, h - 0.5 * th), (w, 0.5 * th))
        mechanism = design_mechanism_of(design)
        mesh = part.solid().to_mesh()
        solid = (
            np.asarray(mesh.vert_properties[:, :3], dtype=float),
            np.asarray(mesh.tri_verts, dtype=np.int64),
        )
        return cls(
            _without_slivers(convex_pieces(outer), size),
            float(part.thickness),
            mechanism,
            None if mirror is None else float(mirror),
            box,
            design.units,
            size,
            metres_per_unit(design.units),
            depth,
            solid,
            planar_stop(mechanism, part.polygons, gripper, finger_extent(design)),
        )

    @property
    def limits(self) -> tuple[float, float]:
        """The joint's range (rad, or task units on a slide): the travel, ended where the
        part meets the palm or the other finger."""
        lo, hi = (float(v) for v in self.mechanism.travel)
        if self.stop is not None and math.isfinite(self.stop.t):
            hi = min(hi, self.stop.t)
        return lo, hi

    def finger_solid(self, sign: float, origin) -> tuple[np.ndarray, np.ndarray]:
        """The part's solid for the finger of ``sign`` (-1: the mirror image, its faces
        turned back outwards) in its body's frame (``origin``, task units, at the body's
        origin), in metres."""
        verts, faces = self.solid[0].copy(), self.solid[1].copy()
        if sign < 0:
            verts[:, 0] = 2 * self.mirror_x - verts[:, 0]
            faces = faces[:, ::-1]
        verts[:, :2] -= origin
        return verts * self.metres, faces


def _without_slivers(pieces: list, size: float) -> list:
    """The convex pieces but the slivers (``SIM_PIECE_AREA_REL`` of ``size`` squared)."""
    keep = tol.SIM_PIECE_AREA_REL * size**2
    return [p for p in pieces if abs(signed_area(np.asarray(p, dtype=float))) >= keep]


def planar_objects(design: DesignFile | dict, which: str = "sampled") -> list[dict]:
    """The design's disks and outlines to simulate, one per object (finger 0's record,
    with finger 1's planned contact beside it): ``sampled`` or ``all``. An outline's item
    is :func:`~shapecli.sim.outline.outline_item`'s."""

    def key(o):
        if o.shape.type == "outline":
            return "outline", o.shape.vertices.tobytes()
        return tuple(o.shape.center.tolist()), o.shape.radius

    out = []
    for target in as_design_file(design).targets:
        rows = [o for o in target.objects if o.shape.type in ("disk", "outline")]
        mates = {key(o): o for o in rows if o.finger == 1}
        for o in rows:
            if o.finger != 0 or (which == "sampled" and not o.sampled):
                continue
            mate = mates.get(key(o))
            planned = [o.planned_point] + ([mate.planned_point] if mate else [])
            if o.shape.type == "outline":
                out.append(outline_item(target.name, o.shape, planned))
                continue
            out.append(
                {
                    "target": target.name,
                    "center": o.shape.center.tolist(),
                    "radius": o.shape.radius,
                    "planned": [p.tolist() for p in planned],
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
    quat=(1.0, 0.0, 0.0, 0.0),
):
    """The MjSpec of the gripper (palm, fingers on their joints, one motor of stall
    ``torque``) and, with ``disk``, the disk free at its centre. With ``stiffness`` (N m
    per rad; a revolute joint) the motor drives each finger through a spring (thesis §7.2,
    eq. 16: each finger stops at its own first contact) instead of rigidly. ``closing``:
    the share of the travel the fingers cross at full torque in
    :data:`~shapecli.sim.drive.CLOSING_SHARE` of the closing time (a grasp's approach).
    The palm and the fingers are one tree: a body ``palm`` (the palm box's, in W, turned
    by ``quat`` in the world) and the fingers on their joints in it."""
    import mujoco

    s = gripper.metres
    spec = new_spec(settings)
    th = gripper.thickness * s
    mech = gripper.mechanism
    lo, hi = mech.travel
    span = closing * (hi - lo) * (1.0 if mech.kind == "revolute" else s)
    damping = motor_damping(torque, span, settings)
    root = spec.worldbody.add_body(name="palm", quat=list(quat))
    if gripper.palm is not None:
        (cx, cy), (hw, hh) = gripper.palm
        z0, z1 = gripper.palm_z
        root.add_geom(
            name="palm",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[cx * s, cy * s, 0.5 * (z0 + z1) * th],
            size=[hw * s, hh * s, 0.5 * (z1 - z0) * th],
            rgba=list(PALM_RGBA),
            friction=[settings.palm, 0.005, 0.0001],
            priority=1,
            **contact_params(settings),
        )
    # the plate's edge meets the disk along a line across its thickness, which resists a
    # twist about the contact normal up to friction x N x a quarter of its length (a disk
    # held by two point contacts tips out of the plane about the line through them)
    torsion = settings.friction * OBJECT_THICKNESS * th / 4
    signs = [1.0] if gripper.mirror_x is None else [1.0, -1.0]
    limits = np.asarray(gripper.limits) * (1.0 if mech.kind == "revolute" else s)
    for k, sign in enumerate(signs):
        name = f"finger{k}"
        c = finger_origin(gripper, sign)
        body = root.add_body(name=name, pos=[c[0] * s, c[1] * s, 0.0])
        if mech.kind == "revolute":
            axis = (0.0, 0.0, sign)
        else:
            d = np.asarray(mech.direction, dtype=float)
            axis = (d[0] * sign, d[1], 0.0)
        hinge = mech.kind == "revolute"
        add_finger_joint(body, f"{name}.joint", hinge, axis, limits, damping, settings)
        if gripper.solid is not None:
            set_inertial(body, *solid_inertial(*gripper.finger_solid(sign, c), settings.density))
        for j, piece in enumerate(gripper.pieces):
            xy = np.asarray(piece, dtype=float)
            if sign < 0:
                xy = np.stack([2 * gripper.mirror_x - xy[:, 0], xy[:, 1]], -1)
            xy = (xy - c) * s
            verts = np.concatenate([np.c_[xy, np.zeros(len(xy))], np.c_[xy, np.full(len(xy), th)]])
            add_finger_piece(spec, body, f"{name}.piece{j}", verts, settings, torsion)
    exclude_pairs(spec, ["palm", *(f"finger{k}" for k in range(len(signs)))])
    if stiffness is not None:
        add_spring_drive(spec, mech.travel, len(signs), torque, stiffness, damping, settings, root)
    else:
        scale = 1.0 if mech.kind == "revolute" else s
        add_geared_drive(spec, len(signs), torque, settings, (lo * scale, hi * scale))
    return _with_disk(spec, gripper, disk, settings)


def finger_origin(gripper: PlanarGripper, sign: float) -> np.ndarray:
    """Where the finger of ``sign`` (-1: the mirror image) has its body's origin (task
    units, W): its joint's centre on a revolute joint, W's origin on a slide."""
    if gripper.mechanism.kind != "revolute":
        return np.zeros(2)
    c = np.asarray(gripper.mechanism.center, dtype=float)
    return c if sign > 0 else np.array([2 * gripper.mirror_x - c[0], c[1]])


def _with_disk(spec, gripper: PlanarGripper, disk: dict | None, settings: SimSettings):
    """``spec`` with the disk free at its centre (as thick as ``OBJECT_THICKNESS`` of the
    plate, centred on it), or an outline (``vertices``:
    :func:`~shapecli.sim.outline.add_outline_object`) free at its centroid."""
    import mujoco

    if disk is None:
        return spec
    s, th = gripper.metres, gripper.thickness * gripper.metres
    if disk.get("vertices") is not None:
        return add_outline_object(spec, disk, s, th, OBJECT_THICKNESS, settings)
    cx, cy = (float(v) for v in disk["center"])
    obj = spec.worldbody.add_body(name="object", pos=[cx * s, cy * s, 0.5 * th])
    obj.add_freejoint()
    obj.add_geom(
        name="object",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[float(disk["radius"]) * s, 0.5 * OBJECT_THICKNESS * th],
        mass=settings.object_mass,
        rgba=list(OBJECT_RGBA),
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
    """Close the gripper on one disk (or outline), compare the settled contacts with the
    plan (an outline's in its own frame, however it turned), then hold it under gravity
    in six directions and push it (``watch``: told every step, a video)."""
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
    bodies = [model.body(f"finger{k}").id for k in range(1 if gripper.mirror_x is None else 2)]
    approach(model, data, joints, gripper.mechanism.travel, scale, obj_geom, bodies)
    model.opt.gravity[:] = closing_gravity(settings)
    close(model, data)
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
    outline = disk.get("vertices") is not None
    turn = object_rotation(data, obj_body, placed) if outline else None
    run.settled_contact_error_object = object_frame_error(
        found, centre, disk["planned"], disk["center"], r, turn=turn
    )
    if outline:
        run.shape = f"outline {disk.get('label') or 'polygon'}, size"
        run.outline = {"vertices": disk["vertices"], "planned": disk["planned"]}
    if not closed:
        return run
    model.opt.gravity[:] = 0.0
    grasp_tests(run, Grasp(model, data, bodies, obj_body, obj_geom, s, r), settings, watch)
    return run
