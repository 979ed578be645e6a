"""A planar gripper's grasps simulated in MuJoCo (issue "Physics check"; thesis §7.2).

The finger plate is the exported part (:func:`shapecli.design.part.part_for_design`), its
outline cut into convex pieces (:mod:`shapecli.geometry.convex`) and extruded to the
part's thickness: MuJoCo collides each mesh by its hull, so the pieces are the plate
exactly. Finger 0 turns (or slides) on its joint; a mirrored finger is its image, held to
the same configuration by a joint equality (one motor). The disk is a free cylinder as
thick as the plate. Fingers touch only objects; objects touch fingers and the palm.

Per object: the fingers close from the open end of the travel under the motor's stall
torque (or force) until the grasp settles; the settled contact is compared with the
planned one; then gravity is turned on in each of six directions, from the settled grasp.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from shapecli import tolerances as tol
from shapecli.design.part import design_mechanism_of, part_for_design
from shapecli.geometry.convex import convex_pieces
from shapecli.geometry.polyline import signed_area
from shapecli.sim.world import SimSettings, contact_params, metres_per_unit, new_spec

__all__ = [
    "GraspRun",
    "PlanarGripper",
    "finger_contacts",
    "gripper_spec",
    "planar_objects",
    "simulate_object",
    "stall_torque",
]

FINGER, OBJECT, PALM = 1, 2, 4  # contact bits: fingers and the palm touch objects only
DIRECTIONS = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0)}
DIRECTIONS |= {"+z": (0, 0, 1), "-z": (0, 0, -1)}
PUSH_SHARE = 0.1  # of a hold the push lasts (Fit2Form: 20 of 200 steps)
CLOSING_SHARE = 0.5  # of the closing time, to cross the whole travel at full torque
ARMATURE = 1e-3  # s: the motor's reflected inertia against its damping (a time constant)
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


@dataclass
class GraspRun:
    """One object's simulation: the settled contacts (task units) of each finger, their
    error from the plan over the object's radius, and per gravity direction whether the
    grasp held, the object's offset from the settled grasp (task units), its creep rate
    (task units/s over the hold's last half) and the deepest penetration (task units).
    ``friction_needed``: the friction that holds the object's weight across the plane
    (gravity along z: the fingers and palm hold it by friction alone, no grasp of a disk
    in the plane is force-closed there) -- its weight over the settled normal forces."""

    target: str
    radius: float
    settled_contacts: list
    settled_contact_error: float
    closed: bool
    friction_needed: float  # to hold the object's weight out of the plane by friction alone
    first_contact_error: float  # where fingers first touched it (still in place): the plan
    shape: str = "disk r"  # what the object is and what its size is
    settled_offset: float = math.nan  # its centre from the planned centre, over its radius
    gravity: dict = field(default_factory=dict)
    pushes: dict = field(default_factory=dict)

    @property
    def success(self) -> bool:
        tests = [*self.gravity.values(), *self.pushes.values()]
        return self.closed and all(g["held"] for g in tests)

    def to_dict(self) -> dict:
        g = self.gravity.values()
        return {
            "target": self.target,
            "object": f"{self.shape} = {self.radius:.4g}",
            "finger": 0,
            "success": self.success,
            "settled_contact_error": _finite(self.settled_contact_error),
            "first_contact_error": _finite(self.first_contact_error),
            "settled_offset": _finite(self.settled_offset),
            "settled_contacts": [None if c is None else list(c) for c in self.settled_contacts],
            "friction_needed": _finite(self.friction_needed),
            "final_offset": max((x["offset"] for x in g), default=None),
            "creep_rate": max((x["creep_rate"] for x in g), default=None),
            "penetration": max((x["penetration"] for x in g), default=None),
            "gravity": self.gravity,
            "pushes": self.pushes,
        }


def _finite(x):
    return x if x is not None and math.isfinite(x) else None


def _springs(spec, gripper: PlanarGripper, torque: float, stiffness: float, damping: float):
    """The motor's shaft (a hinge of its own, driven by ``torque``) and a spring of
    ``stiffness`` from it to each finger's joint: a fixed tendon q_motor - q_finger of rest
    length 0. The shaft turns on past the travel's end by the springs' stretch at stall."""
    import mujoco

    lo, hi = gripper.mechanism.travel
    shaft = spec.worldbody.add_body(name="motor")
    shaft.add_joint(
        name="motor.joint",
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=[0.0, 0.0, 1.0],
        range=[lo, hi + 2.0 * abs(torque) / stiffness],
        limited=True,
        damping=damping,
        armature=ARMATURE * damping,
    )
    inertia = {"size": [1e-3], "mass": 1e-3, "contype": 0, "conaffinity": 0}
    shaft.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, **inertia)
    for k in range(1 if gripper.mirror_x is None else 2):
        spring = spec.add_tendon(name=f"spring{k}", stiffness=stiffness, springlength=[0.0, 0.0])
        spring.wrap_joint("motor.joint", 1.0)
        spring.wrap_joint(f"finger{k}.joint", -1.0)
    motor = spec.add_actuator(name="motor", target="motor.joint")
    motor.trntype = mujoco.mjtTrn.mjTRN_JOINT
    motor.gainprm[0] = 1.0
    motor.ctrlrange = [-abs(torque), abs(torque)]
    motor.ctrllimited = True


def build_model(gripper: PlanarGripper, disk: dict, settings: SimSettings, torque: float):
    """The compiled MuJoCo model of the gripper and the disk at its centre."""
    return gripper_spec(gripper, disk, settings, torque).compile()


def gripper_spec(
    gripper: PlanarGripper,
    disk: dict | None,
    settings: SimSettings,
    torque: float,
    stiffness: float | None = None,
):
    """The MjSpec of the gripper (palm, fingers on their joints, one motor of stall
    ``torque``) and, with ``disk``, the disk free at its centre. With ``stiffness`` (N m
    per rad; a revolute joint) the motor drives each finger through a spring (thesis §7.2,
    eq. 16: each finger stops at its own first contact) instead of rigidly."""
    import mujoco

    s = gripper.metres
    spec = new_spec(settings)
    th = gripper.thickness * s
    mech = gripper.mechanism
    lo, hi = mech.travel
    # a geared motor's damping: at full torque the fingers cross the travel in about
    # ``CLOSING_SHARE`` of the closing time, and touch at that speed, not slammed
    span = (hi - lo) * (1.0 if mech.kind == "revolute" else s)
    damping = abs(torque) / (span / (CLOSING_SHARE * settings.close_s))
    if gripper.palm is not None:
        (cx, cy), (hw, hh) = gripper.palm
        spec.worldbody.add_geom(
            name="palm",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[cx * s, cy * s, 0.5 * th],
            size=[hw * s, hh * s, 1.5 * th],
            contype=PALM,
            conaffinity=OBJECT,
            friction=[settings.friction, 0.005, 0.0001],
            **contact_params(settings),
        )
    for k, sign in enumerate([1.0] if gripper.mirror_x is None else [1.0, -1.0]):
        name = f"finger{k}"
        if mech.kind == "revolute":
            c = np.asarray(mech.center, dtype=float)
            if sign < 0:
                c = np.array([2 * gripper.mirror_x - c[0], c[1]])
            body = spec.worldbody.add_body(name=name, pos=[c[0] * s, c[1] * s, 0.0])
            body.add_joint(
                name=f"{name}.joint",
                type=mujoco.mjtJoint.mjJNT_HINGE,
                axis=[0.0, 0.0, sign],
                range=[lo, hi],
                limited=True,
                damping=damping,
                armature=ARMATURE * damping,
            )
        else:
            c = np.zeros(2)
            d = np.asarray(mech.direction, dtype=float)
            axis = [d[0] * sign, d[1], 0.0]
            body = spec.worldbody.add_body(name=name, pos=[0.0, 0.0, 0.0])
            body.add_joint(
                name=f"{name}.joint",
                type=mujoco.mjtJoint.mjJNT_SLIDE,
                axis=axis,
                range=[lo * s, hi * s],
                limited=True,
                damping=damping,
                armature=ARMATURE * damping,
            )
        for j, piece in enumerate(gripper.pieces):
            xy = np.asarray(piece, dtype=float)
            if sign < 0:
                xy = np.stack([2 * gripper.mirror_x - xy[:, 0], xy[:, 1]], -1)
            xy = (xy - c) * s
            verts = np.concatenate([np.c_[xy, np.zeros(len(xy))], np.c_[xy, np.full(len(xy), th)]])
            spec.add_mesh(name=f"{name}.piece{j}", uservert=verts.ravel().tolist())
            body.add_geom(
                type=mujoco.mjtGeom.mjGEOM_MESH,
                meshname=f"{name}.piece{j}",
                contype=FINGER,
                conaffinity=OBJECT,
                friction=[settings.friction, 0.005, 0.0001],
                **contact_params(settings),
                density=settings.density,
            )
    if stiffness is not None:
        _springs(spec, gripper, torque, stiffness, damping)
        return _with_disk(spec, gripper, disk, settings)
    if gripper.mirror_x is not None:
        spec.add_equality(
            type=mujoco.mjtEq.mjEQ_JOINT,
            name1="finger1.joint",
            name2="finger0.joint",
            data=[0.0, 1.0, 0.0, 0.0, 0.0] + [0.0] * 7,
            **contact_params(settings),  # one motor's gearing: rigid, not a spring
        )
    # one motor: its torque on every finger's joint (a fixed tendon through them)
    drive = spec.add_tendon(name="drive")
    for k in range(1 if gripper.mirror_x is None else 2):
        drive.wrap_joint(f"finger{k}.joint", 1.0)
    motor = spec.add_actuator(name="motor", target="drive")
    motor.trntype = mujoco.mjtTrn.mjTRN_TENDON
    motor.gainprm[0] = 1.0
    motor.ctrlrange = [-abs(torque), abs(torque)]
    motor.ctrllimited = True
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
    grip force at ``disk``'s planned contact (at the part's extent without a disk)."""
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


def finger_contacts(model, data, body_ids: list[int], obj_geom: int):
    """Per finger body: the force-weighted mean contact point with the object (m, xy); the
    deepest penetration (m) and the sum of the object's contact normal forces (N)."""
    import mujoco

    sums = {b: [np.zeros(2), 0.0] for b in body_ids}
    deepest, total = 0.0, 0.0
    force = np.zeros(6)
    for i in range(data.ncon):
        con = data.contact[i]
        g1, g2 = int(con.geom1), int(con.geom2)
        if obj_geom not in (g1, g2):
            continue
        other = g2 if g1 == obj_geom else g1
        deepest = max(deepest, -float(con.dist))
        mujoco.mj_contactForce(model, data, i, force)
        total += abs(float(force[0]))
        body = int(model.geom_bodyid[other])
        if body not in sums:
            continue
        w = abs(float(force[0])) + 1e-12
        sums[body][0] += w * np.asarray(con.pos[:2], dtype=float)
        sums[body][1] += w
    points = {b: (v[0] / v[1] if v[1] > 1e-9 else None) for b, v in sums.items()}
    return points, deepest, total


def _first_touches(model, data, bodies: list[int], obj_geom: int, settings: SimSettings):
    """Step while the fingers close until each has touched the object (at most the
    closing time): where each first touched it (m, xy), None where it never did or did
    only once another finger had moved the object (``SIM_MOVED_REL`` of its size): a
    kinematic first contact is planned for the object where it was placed."""
    import mujoco

    obj = int(model.geom_bodyid[obj_geom])
    start = data.xpos[obj].copy()
    moved = tol.SIM_MOVED_REL * float(model.geom_size[obj_geom][0])
    out = {b: None for b in bodies}
    late = set()
    for _ in range(int(settings.close_s / settings.timestep)):
        mujoco.mj_step(model, data)
        if data.ncon == 0:
            continue
        pairs = data.contact.geom[: data.ncon]
        touching = np.any(pairs == obj_geom, axis=1)
        if not touching.any():
            continue
        shifted = float(np.linalg.norm(data.xpos[obj] - start)) > moved
        for b in [b for b in bodies if out[b] is None and b not in late]:
            mine = touching & np.any(model.geom_bodyid[pairs] == b, axis=1)
            if mine.any() and shifted:
                late.add(b)
            elif mine.any():
                out[b] = np.mean(data.contact.pos[: data.ncon][mine, :2], axis=0)
        if all(out[b] is not None or b in late for b in bodies):
            break
    return [out[b] for b in bodies]


def _settle(model, data, body: int, radius: float, settings: SimSettings) -> bool:
    """Step until the object rests (``SIM_SETTLED_REL`` of its radius per second and rad/s,
    looked at every ``SIM_SETTLE_CHUNK_S``) after at least the closing time, at most
    ``SIM_SETTLE_MAX`` times it; whether it did."""
    import mujoco

    chunk = max(1, int(tol.SIM_SETTLE_CHUNK_S / settings.timestep))
    least = int(settings.close_s / settings.timestep)
    steps = 0
    while steps < tol.SIM_SETTLE_MAX * least:
        for _ in range(chunk):
            mujoco.mj_step(model, data)
        steps += chunk
        adr = model.jnt_dofadr[model.body_jntadr[body]]
        v, w = data.qvel[adr : adr + 3], data.qvel[adr + 3 : adr + 6]
        if steps >= least and np.linalg.norm(v) < tol.SIM_SETTLED_REL * radius:
            if np.linalg.norm(w) < tol.SIM_SETTLED_REL:
                return True
    return False


def placed_object(obj: dict, settings: SimSettings) -> dict:
    """The object where the simulation puts it: its planned centre, moved along x by the
    settings' ``offset`` (a share of its radius: a placement error)."""
    if not settings.offset:
        return obj
    centre = np.asarray(obj["center"], dtype=float).copy()
    centre[0] += settings.offset * float(obj["radius"])
    return {**obj, "center": centre.tolist()}


def offset_from_plan(where, centre, radius: float) -> float:
    """How far (a share of its radius) the settled object's centre lies from its planned
    one, in the plane of the palm."""
    return (
        float(np.linalg.norm(np.asarray(where)[:2] - np.asarray(centre, dtype=float)[:2])) / radius
    )


def simulate_object(gripper: PlanarGripper, disk: dict, settings: SimSettings) -> GraspRun:
    """Close the gripper on one disk, compare the settled contacts with the plan, then
    hold it under gravity in six directions."""
    import mujoco

    s = gripper.metres
    torque = stall_torque(gripper, disk, settings)
    placed = placed_object(disk, settings)
    model = build_model(gripper, placed, settings, torque)
    data = mujoco.MjData(model)
    lo = gripper.mechanism.travel[0]
    joints = [
        model.joint(f"finger{k}.joint").id for k in range(1 if gripper.mirror_x is None else 2)
    ]
    for j in joints:
        data.qpos[model.jnt_qposadr[j]] = lo if gripper.mechanism.kind == "revolute" else lo * s
    mujoco.mj_forward(model, data)
    data.ctrl[0] = torque
    bodies = [model.body(f"finger{k}").id for k in range(len(joints))]
    obj_body, obj_geom = model.body("object").id, model.geom("object").id
    r = float(disk["radius"])
    first = _first_touches(model, data, bodies, obj_geom, settings)
    _settle(model, data, obj_body, r * s, settings)
    points, _, normal = finger_contacts(model, data, bodies, obj_geom)
    settled = [points[b] for b in bodies]

    def error(found, every=True):
        off = [
            float(np.linalg.norm(p / s - np.asarray(q, dtype=float))) / r
            for p, q in zip(found, disk["planned"], strict=False)
            if p is not None
        ]
        whole = all(p is not None for p in found) or not every
        return max(off) if off and whole else math.nan

    closed = all(p is not None for p in settled)
    run = GraspRun(
        disk["target"],
        r,
        [None if p is None else (p / s).tolist() for p in settled],
        error(settled),
        closed,
        settings.object_mass * settings.gravity / normal if normal > 0 else math.inf,
        error(first, every=False),
    )
    run.settled_offset = offset_from_plan(data.xpos[obj_body][:2] / s, disk["center"], r)
    if not closed:
        return run
    grasp = Grasp(model, data, bodies, obj_body, obj_geom, s, r)
    for label, direction in DIRECTIONS.items():
        gravity = settings.gravity * np.asarray(direction, dtype=float)
        run.gravity[label] = grasp.hold(gravity, np.zeros(3), settings.hold_s, settings)
    for label, direction in DIRECTIONS.items():
        if label[1] == "z":  # the pushes of Fit2Form's protocol: in the plane
            continue
        push = settings.push_force * np.asarray(direction, dtype=float)
        run.pushes[label] = grasp.hold(np.zeros(3), push, settings.hold_s, settings)
    return run


class Grasp:
    """A settled grasp to test from: each test starts from the same state."""

    def __init__(self, model, data, bodies, body: int, geom: int, metres: float, radius: float):
        self.model, self.data, self.bodies = model, data, bodies
        self.body, self.geom, self.metres, self.radius = body, geom, metres, radius
        self.state = (data.qpos.copy(), data.qvel.copy(), data.act.copy(), data.time)
        self.start = data.xpos[body].copy()

    def hold(self, gravity, push, seconds: float, settings: SimSettings) -> dict:
        """Gravity (m/s^2) for ``seconds``, and ``push`` (N) on the object over the first
        ``PUSH_SHARE`` of them: whether both fingers still touch it (over the last
        ``SIM_HELD_SHARE`` of the hold) and it moved less than half its radius; its offset
        and creep (task units, per s over the last half) and the deepest penetration
        (task units)."""
        import mujoco

        model, data, s = self.model, self.data, self.metres
        data.qpos[:], data.qvel[:], data.act[:] = self.state[0], self.state[1], self.state[2]
        data.time = self.state[3]
        model.opt.gravity[:] = gravity
        mujoco.mj_forward(model, data)
        steps = int(seconds / settings.timestep)
        deepest, half, touched = 0.0, None, set()
        for n in range(steps):
            data.xfrc_applied[self.body, :3] = push if n < PUSH_SHARE * steps else 0.0
            mujoco.mj_step(model, data)
            if n == steps // 2:
                half = (data.xpos[self.body].copy(), data.time)
            if n % 10 == 0:
                points, depth, _ = finger_contacts(model, data, self.bodies, self.geom)
                deepest = max(deepest, depth)
                if n >= (1.0 - tol.SIM_HELD_SHARE) * steps:  # a contact may flicker for a step
                    touched |= {b for b, p in points.items() if p is not None}
        data.xfrc_applied[self.body, :3] = 0.0
        model.opt.gravity[:] = 0.0
        offset = float(np.linalg.norm(data.xpos[self.body] - self.start)) / s
        creep = float(np.linalg.norm(data.xpos[self.body] - half[0])) / (data.time - half[1]) / s
        held = touched == set(self.bodies) and offset < 0.5 * self.radius
        return {
            "held": bool(held),
            "offset": offset,
            "creep_rate": creep,
            "penetration": deepest / s,
        }
