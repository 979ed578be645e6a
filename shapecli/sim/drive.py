"""The fingers on their joints and the one motor that drives them.

Geared rigidly (a tendon through every finger's joint, the joints held equal: the planar
gripper's mirrored fingers) or through a spring to each joint from the motor's own shaft
(thesis §7.2, eq. 16: each finger stops at its own first contact; the hand, and the
stability study). The joints are damped like a geared motor's: at full torque the fingers
cross the travel in ``CLOSING_SHARE`` of the closing time, and touch at that speed, not
slammed. A gripper's grasp starts the fingers just short of the object (:func:`approach`)
and closes them over that approach: the plan is quasi-static, and a finger that reaches
the object at the travel's full speed knocks it off its place.
"""

from __future__ import annotations

import numpy as np

from shapecli import tolerances as tol
from shapecli.sim.world import FINGER_RGBA, SimSettings, contact_params, limit_params

__all__ = [
    "APPROACH_SHARE",
    "add_finger_joint",
    "add_finger_piece",
    "add_geared_drive",
    "add_spring_drive",
    "approach",
    "close",
    "exclude_pairs",
    "motor_damping",
    "set_inertial",
    "solid_inertial",
]

CLOSING_SHARE = 0.5  # of the closing time, to cross the whole travel at full torque
ARMATURE = 1e-3  # s: the motor's reflected inertia against its damping (a time constant)
SERVO_LAG = 0.05  # of its stroke short of its target, a position servo gives its full force
# of the travel, how far short of the first configuration at which a finger touches the
# object a grasp's fingers start; they cross it at full torque in CLOSING_SHARE of the
# closing time, 20 times slower than the whole travel (at the travel's speed a disk
# touched below its equator is knocked a tenth of its radius away)
APPROACH_SHARE = 0.05
SHAFT_MASS, SHAFT_RADIUS = 1e-3, 1e-3  # kg, m: the motor's shaft, negligible beside a finger


def motor_damping(torque: float, span: float, settings: SimSettings) -> float:
    """The joints' damping that lets the stall ``torque`` cross ``span`` (the travel, rad
    or m) in ``CLOSING_SHARE`` of the closing time."""
    return abs(torque) / (span / (CLOSING_SHARE * settings.close_s))


def add_finger_joint(
    body, name: str, hinge: bool, axis, limits, damping: float, settings: SimSettings
) -> None:
    """A finger's hinge (or slide) on ``body``, limited to ``limits`` (stiffly:
    :func:`~shapecli.sim.world.limit_params`), damped."""
    import mujoco

    body.add_joint(
        name=name,
        type=mujoco.mjtJoint.mjJNT_HINGE if hinge else mujoco.mjtJoint.mjJNT_SLIDE,
        axis=list(axis),
        range=list(limits),
        limited=True,
        damping=damping,
        armature=ARMATURE * damping,
        **limit_params(settings),
    )


def add_finger_piece(
    spec, body, name: str, vertices, settings: SimSettings, torsion: float = 0.0
) -> None:
    """One convex piece of a finger (its vertices, body frame, m) as a mesh geom (MuJoCo's
    default contact bits: the palm and the other fingers are excluded by body). With
    ``torsion`` (m) its contacts resist twisting about their normal up to ``torsion`` x
    the normal force (MuJoCo's condim 4): a contact that is a line, not a point."""
    import mujoco

    spec.add_mesh(name=name, uservert=vertices.ravel().tolist())
    body.add_geom(
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=name,
        rgba=list(FINGER_RGBA),
        friction=[settings.friction, torsion if torsion > 0 else 0.005, 0.0001],
        condim=4 if torsion > 0 else 3,
        priority=1,  # a finger-object pair's friction is the finger's (the palm's: the palm's)
        **contact_params(settings),
        density=settings.density,
    )


def _motor(spec, target: str, tendon: bool, torque: float, servo: tuple | None) -> None:
    """The motor: a constant torque (its command, at most ``torque``), or with ``servo``
    (the transmission's (open, closed) lengths) a position servo commanded to the closed
    end, its force limited to ``torque`` and reached ``SERVO_LAG`` of the way short."""
    import mujoco

    motor = spec.add_actuator(name="motor", target=target)
    motor.trntype = mujoco.mjtTrn.mjTRN_TENDON if tendon else mujoco.mjtTrn.mjTRN_JOINT
    motor.ctrllimited = True
    if servo is None:
        motor.gainprm[0] = 1.0
        motor.ctrlrange = [-abs(torque), abs(torque)]
        return
    lo, hi = servo
    kp = abs(torque) / (SERVO_LAG * (hi - lo))
    motor.gainprm[0] = kp
    motor.biasprm[:3] = [0.0, -kp, 0.0]
    motor.ctrlrange = [lo, hi]
    motor.forcelimited = True
    motor.forcerange = [-abs(torque), abs(torque)]


def solid_inertial(vertices, faces, density: float) -> tuple[float, np.ndarray, np.ndarray]:
    """A closed solid's (vertices in m, triangles outwards) mass (kg), centre of mass and
    inertia about it (kg m^2, the vertices' axes) at ``density`` (kg/m^3)."""
    import trimesh

    solid = trimesh.Trimesh(vertices, faces, process=False)
    inertia = density * np.asarray(solid.moment_inertia)  # about the centre of mass
    return density * float(solid.volume), np.asarray(solid.center_mass), inertia


def set_inertial(body, mass: float, centre, inertia) -> None:
    """``body``'s own mass (kg), centre of mass (m, body frame) and inertia about it (3 x 3,
    kg m^2), in place of what MuJoCo would sum from its geoms (a finger's convex pieces
    overlap where their hulls meet, and fill the bore)."""
    i = np.asarray(inertia, dtype=float)
    body.explicitinertial = True
    body.mass = float(mass)
    body.ipos = [float(v) for v in centre]  # the MJCF writer leaves an inertial out without it
    body.fullinertia = [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]


def exclude_pairs(spec, bodies: list[str]) -> None:
    """No contacts between any two of ``bodies`` (the palm and the fingers: their solids
    meet at the joints and, on a hand, at the palm's rim), whatever their geoms' bits."""
    for k, a in enumerate(bodies):
        for b in bodies[k + 1 :]:
            spec.add_exclude(bodyname1=a, bodyname2=b)


def approach(
    model, data, joints: list[int], travel, scale: float, geom: int, fingers: list[int]
) -> float:
    """Put ``joints`` (the fingers', the motor's shaft) at ``APPROACH_SHARE`` of the travel
    (task units; ``scale``: the joints' units per task unit) short of the first
    configuration at which a finger (a body of ``fingers``) touches ``geom`` (scanned
    from the travel's start in steps of a quarter of that, and at the travel's end), at
    the travel's start at the earliest and where no finger ever touches it; returns
    it."""
    import mujoco

    lo, hi = travel
    back = APPROACH_SHARE * (hi - lo)
    obj = int(model.geom_bodyid[geom])

    def touching(t: float) -> bool:
        for j in joints:
            data.qpos[model.jnt_qposadr[j]] = t * scale
        mujoco.mj_kinematics(model, data)
        mujoco.mj_collision(model, data)  # the contacts alone: no constraints to make
        pairs = data.contact.geom[: data.ncon]
        of_object = model.geom_bodyid[pairs] == obj  # any of the object's geoms
        other = np.where(of_object[:, 0], pairs[:, 1], pairs[:, 0])
        finger = np.isin(model.geom_bodyid[other], fingers)
        mine = np.any(of_object, axis=1) & finger & (data.contact.dist[: data.ncon] < 0.0)
        return bool(mine.any())

    t = lo
    while t < hi and not touching(t):
        t += 0.25 * back
    # first touched between the last step and the travel's end, or at its very end (a
    # contact planned at the stop: looked for a hair past it, SIM_REACH_REL)
    if t >= hi and touching(hi + tol.SIM_REACH_REL * (hi - lo)):
        t = hi - tol.SIM_REACH_REL * (hi - lo)
    start = max(lo, t - back) if t < hi else lo
    touching(start)
    mujoco.mj_forward(model, data)
    return start


def close(model, data) -> None:
    """Command the motor to close: its full torque, or a servo's closed end (the top of
    its command's range either way)."""
    data.ctrl[0] = model.actuator_ctrlrange[0, 1]


def add_geared_drive(spec, fingers: int, torque: float, settings: SimSettings, travel) -> None:
    """One motor geared to every finger: its torque on each joint (a fixed tendon through
    them), the joints held equal to finger 0's by stiff joint equalities; a servo (the
    settings') drives the tendon to the ``travel``'s end."""
    import mujoco

    for k in range(1, fingers):
        spec.add_equality(
            type=mujoco.mjtEq.mjEQ_JOINT,
            name1=f"finger{k}.joint",
            name2="finger0.joint",
            data=[0.0, 1.0, 0.0, 0.0, 0.0] + [0.0] * 7,
            **contact_params(settings),  # one motor's gearing: rigid, not a spring
        )
    drive = spec.add_tendon(name="drive")
    for k in range(fingers):
        drive.wrap_joint(f"finger{k}.joint", 1.0)
    lo, hi = travel
    servo = (fingers * lo, fingers * hi) if settings.servo else None
    _motor(spec, "drive", True, torque, servo)


def add_spring_drive(
    spec, travel, fingers: int, torque, stiffness, damping: float, settings: SimSettings, root=None
) -> None:
    """The motor's shaft (a hinge of its own on ``root``, the world by default, driven by
    ``torque``; the settings' servo drives it to its range's end) and a spring of ``stiffness``
    from it to each finger's joint: a fixed tendon q_motor - q_finger of rest length 0.
    The shaft turns on past the travel's end by the springs' stretch at stall."""
    lo, hi = travel
    shaft = (spec.worldbody if root is None else root).add_body(name="motor")
    stroke = (lo, hi + fingers * abs(torque) / stiffness)
    add_finger_joint(shaft, "motor.joint", True, (0.0, 0.0, 1.0), stroke, damping, settings)
    # the shaft's own inertia, no geom: a sphere of 1 g and 1 mm radius (2/5 m r^2)
    set_inertial(shaft, SHAFT_MASS, np.zeros(3), np.eye(3) * 0.4 * SHAFT_MASS * SHAFT_RADIUS**2)
    for k in range(fingers):
        spring = spec.add_tendon(name=f"spring{k}", stiffness=stiffness, springlength=[0.0, 0.0])
        spring.wrap_joint("motor.joint", 1.0)
        spring.wrap_joint(f"finger{k}.joint", -1.0)
    _motor(spec, "motor.joint", False, torque, stroke if settings.servo else None)
