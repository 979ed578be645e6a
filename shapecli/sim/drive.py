"""The fingers on their joints and the one motor that drives them (issue "Physics check").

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

from shapecli.sim.world import FINGER, OBJECT, SimSettings, contact_params

__all__ = [
    "APPROACH_SHARE",
    "add_finger_joint",
    "add_finger_piece",
    "add_geared_drive",
    "add_spring_drive",
    "approach",
    "close",
    "motor_damping",
]

CLOSING_SHARE = 0.5  # of the closing time, to cross the whole travel at full torque
ARMATURE = 1e-3  # s: the motor's reflected inertia against its damping (a time constant)
SERVO_LAG = 0.05  # of its stroke short of its target, a position servo gives its full force
# of the travel, how far short of the first configuration at which a finger touches the
# object a grasp's fingers start; they cross it at full torque in CLOSING_SHARE of the
# closing time, 20 times slower than the whole travel (at the travel's speed a disk
# touched below its equator is knocked a tenth of its radius away)
APPROACH_SHARE = 0.05


def motor_damping(torque: float, span: float, settings: SimSettings) -> float:
    """The joints' damping that lets the stall ``torque`` cross ``span`` (the travel, rad
    or m) in ``CLOSING_SHARE`` of the closing time."""
    return abs(torque) / (span / (CLOSING_SHARE * settings.close_s))


def add_finger_joint(body, name: str, hinge: bool, axis, limits, damping: float) -> None:
    """A finger's hinge (or slide) on ``body``, limited to the travel, damped."""
    import mujoco

    body.add_joint(
        name=name,
        type=mujoco.mjtJoint.mjJNT_HINGE if hinge else mujoco.mjtJoint.mjJNT_SLIDE,
        axis=list(axis),
        range=list(limits),
        limited=True,
        damping=damping,
        armature=ARMATURE * damping,
    )


def add_finger_piece(
    spec, body, name: str, vertices, settings: SimSettings, torsion: float = 0.0
) -> None:
    """One convex piece of a finger (its vertices, body frame, m) as a mesh geom that
    touches objects only. With ``torsion`` (m) its contacts resist twisting about their
    normal up to ``torsion`` x the normal force (MuJoCo's condim 4): a contact that is a
    line, not a point."""
    import mujoco

    spec.add_mesh(name=name, uservert=vertices.ravel().tolist())
    body.add_geom(
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=name,
        contype=FINGER,
        conaffinity=OBJECT,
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


def approach(model, data, joints: list[int], travel, scale: float, geom: int) -> float:
    """Put ``joints`` (the fingers', the motor's shaft) at ``APPROACH_SHARE`` of the travel
    (task units; ``scale``: the joints' units per task unit) short of the first
    configuration at which a finger touches ``geom`` (scanned from the travel's start in
    steps of a quarter of that), at the travel's start at the earliest and where no
    finger ever touches it; returns it."""
    import mujoco

    lo, hi = travel
    back = APPROACH_SHARE * (hi - lo)

    def touching(t: float) -> bool:
        for j in joints:
            data.qpos[model.jnt_qposadr[j]] = t * scale
        mujoco.mj_kinematics(model, data)
        mujoco.mj_collision(model, data)  # the contacts alone: no constraints to make
        pairs = data.contact.geom[: data.ncon]
        other = np.where(pairs[:, 0] == geom, pairs[:, 1], pairs[:, 0])
        finger = (model.geom_contype[other] & FINGER) > 0
        mine = np.any(pairs == geom, axis=1) & finger & (data.contact.dist[: data.ncon] < 0.0)
        return bool(mine.any())

    t = lo
    while t < hi and not touching(t):
        t += 0.25 * back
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
    spec, travel, fingers: int, torque, stiffness, damping: float, servo: bool = False
) -> None:
    """The motor's shaft (a hinge of its own, driven by ``torque``; a ``servo`` drives it
    to its range's end) and a spring of ``stiffness`` from it to each finger's joint: a
    fixed tendon q_motor - q_finger of rest length 0. The shaft turns on past the travel's
    end by the springs' stretch at stall."""
    import mujoco

    lo, hi = travel
    shaft = spec.worldbody.add_body(name="motor")
    stroke = (lo, hi + fingers * abs(torque) / stiffness)
    add_finger_joint(shaft, "motor.joint", True, (0.0, 0.0, 1.0), stroke, damping)
    inertia = {"size": [1e-3], "mass": 1e-3, "contype": 0, "conaffinity": 0}
    shaft.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, **inertia)
    for k in range(fingers):
        spring = spec.add_tendon(name=f"spring{k}", stiffness=stiffness, springlength=[0.0, 0.0])
        spring.wrap_joint("motor.joint", 1.0)
        spring.wrap_joint(f"finger{k}.joint", -1.0)
    _motor(spec, "motor.joint", False, torque, stroke if servo else None)
