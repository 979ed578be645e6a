"""A gripper or the MLab Hand as a MuJoCo model file (MJCF, `shapecli export --mjcf`):
the model ``shapecli simulate`` builds, ready to build on: without an object, but for a
hand's first mesh object (the user's own, which a file cannot as easily be given by hand).

What it adds to simulate's model: gravity on, in a frame where the palm faces up (a
planar design's W turned so that its +y, from the palm towards the fingers' reach, is
MuJoCo's +z; the hand's palm already faces +z); the palm as the other exports have it (the
assembly's, as thick as the plate); and a comment at the top saying what is in the file,
how to drive the motor and how to add an object. Every geom has MuJoCo's default contact
bits; the palm and the fingers do not collide with each other by ``<contact><exclude>``
pairs, and each joint stops where the finger meets the palm or the other finger.
"""

from __future__ import annotations

import math
import textwrap

from shapecli.design.file import DesignFile, as_design_file
from shapecli.errors import PhysicsError
from shapecli.sim.hand import fingers_meet, hand_objects, hand_spec, hand_torque
from shapecli.sim.planar import PlanarGripper, gripper_spec, planar_objects, stall_torque
from shapecli.sim.world import SimSettings, metres_per_unit

__all__ = ["PLANAR_UP", "gripper_mjcf", "hand_mjcf"]

# W turned +90 deg about x: W's +y is MuJoCo's +z (the palm faces up), W's +z its -y
PLANAR_UP = (math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0)


def gripper_mjcf(
    design: DesignFile | dict, part_model, settings: SimSettings | None = None
) -> bytes:
    """The MJCF (XML) bytes of a planar gripper's design file: the motor's stall torque
    gives the settings' grip force at the first sampled object's planned contact (a
    disk's or an outline's)."""
    settings = settings or SimSettings()
    design = as_design_file(design)
    gripper = PlanarGripper.of(design, part_model, robot=True)
    disks = planar_objects(design)
    torque = stall_torque(gripper, disks[0] if disks else None, settings)
    spec = gripper_spec(gripper, None, settings, torque, quat=PLANAR_UP)
    fingers = 1 if gripper.mirror_x is None else 2
    revolute = gripper.mechanism.kind == "revolute"
    s = gripper.metres
    lo, hi = gripper.limits
    travel = gripper.mechanism.travel
    if gripper.palm is not None:
        (cx, cy), (hw, hh) = gripper.palm
        top = (cy + hh) * s
        palm = (
            f"palm: body 'palm', a box {2 * hw * s:.6g} x {2 * hh * s:.6g} x "
            f"{gripper.thickness * s:.6g} m (W's x, y, z) with its top face at W's y = "
            f"{top / s:.6g} {gripper.units}, i.e. the world's z = {top:.6g} m"
        )
        drop = (cx * s, -0.5 * gripper.thickness * s, top)
    else:
        palm = "palm: body 'palm', the fingers' mount (this design has no palm to hold objects)"
        drop = None
    frame = [
        "frames: the body 'palm' carries the design's workspace frame W in metres (task "
        f"units x {s:g}): the fingers move in W's x-y plane, the plate spans W's z from 0 "
        f"to {gripper.thickness * s:.6g} m; 'palm' is turned +90 deg about x, so W's +y "
        "(from the palm towards the fingers' reach) is the world's +z: world (x, y, z) = "
        "W (x, -z, y)"
    ]
    joints = _joint_lines(fingers, revolute, (lo, hi), travel, gripper.stop, s)
    motor = _motor_lines(settings, torque, revolute, fingers, geared=True)
    text = _comment(design.name, settings, palm, fingers, frame, joints, motor, drop)
    return _xml(spec, design.name, text, settings)


def hand_mjcf(design: DesignFile | dict, settings: SimSettings | None = None) -> bytes:
    """The MJCF bytes of a hand design: the palm disk, the three fingers on their joints,
    each driven from the motor's shaft through a spring (thesis §8: one motor, compliantly
    coupled); the stall torque gives the settings' grip force at the first sampled
    object's centre. A design with the user's own mesh objects (``type: mesh`` grasps)
    has the first mesh grasp's first sampled object in it, as simulate builds it (its
    convex pieces as mesh assets), and a keyframe 'open' that places it in the open
    hand."""

    settings = settings or SimSettings()
    design = as_design_file(design)
    objects = hand_objects(design, pieces=False)
    torque = hand_torque(design, objects[0] if objects else None, settings)
    mesh = next((o for o in objects if o["kind"] == "mesh"), None)
    if mesh is not None:  # the user's own object: its first sampled instance, in pieces
        mesh = next(o for o in hand_objects(design) if o["kind"] == "mesh")
    spec = hand_spec(design, mesh, settings, torque)
    hand, s = design.hand, metres_per_unit(design.units)
    fingers = hand.fingers
    r, th = hand.palm_radius * s, hand.part.palm_thickness * s
    palm = (
        f"palm: body 'palm', a disk of radius {r:.6g} m and {th:.6g} m thick, its top face "
        "at z = 0 (the fingers' roots pass through its rim: the assembly's palm, without "
        "the notches a built palm has there)"
    )
    frame = [
        f"frames: the world is the design's frame W in metres (task units x {s:g}), the "
        "palm's normal +z; finger k's joint is finger 0's turned 120k deg about z"
    ]
    travel = tuple(math.radians(v) for v in design.mechanism.travel_deg)
    joints = _joint_lines(fingers, True, travel, travel, None, s)
    meet = fingers_meet(design) if fingers > 1 else None
    if meet is not None and math.isfinite(meet.t):
        joints.insert(
            1,
            f"closed together the fingers first meet at {math.degrees(meet.t):.6g} deg; the "
            "joints do not stop there (the fingers are sprung apart: one held open by an "
            "object lets the others close on, as the pinch's finger 0 does), so closed on "
            "nothing they pass into each other and, further on, into the palm (their contacts "
            "are excluded below)",
        )
    motor = _motor_lines(settings, torque, True, fingers, geared=False)
    if mesh is not None:
        motor += _mesh_lines(mesh, settings, s)
        _open_key(spec, travel[0], fingers)
    text = _comment(
        design.name, settings, palm, fingers, frame, joints, motor, (0, 0, 0), geared=False
    )
    return _xml(spec, design.name, text, settings)


def _mesh_lines(obj: dict, settings: SimSettings, s: float) -> list[str]:
    """What the file says of the user's mesh object in it."""
    mesh = obj["mesh"]
    n = len(mesh["pieces"])
    names = ["'object'", *(f"'object.piece{k}'" for k in range(1, n))]
    names = names if n <= 3 else [names[0], f"{names[1]} .. {names[-1]}"]
    x, y, z = (v * s for v in obj["center"])
    return [
        f"object: body 'object' (a free joint), the mesh {mesh['file'] or 'object'} of "
        f"grasp family '{obj['family']}' at scale {mesh['scale']:.6g}, its first sampled "
        f"instance where the check put it (its centroid at {x:.6g} {y:.6g} {z:.6g} m, on "
        f"the palm): {n} convex piece{'s' if n > 1 else ''} (mesh geoms "
        f"{', '.join(names)}, each collided by its hull), its mass "
        f"{settings.object_mass:g} kg with the solid's own centre of mass and inertia",
        "keyframe 'open': the fingers and the motor's shaft at the travel's open end, the "
        "object where placed (mj_resetDataKeyframe(model, data, 0)); at qpos 0 the "
        "fingers may stand in the object",
    ]


def _open_key(spec, open_t: float, fingers: int) -> None:
    """A keyframe 'open': every joint at ``spec``'s qpos0 but the motor's and the
    fingers', at ``open_t`` (rad)."""
    model = spec.compile()
    qpos = model.qpos0.copy()
    for name in ["motor.joint", *(f"finger{k}.joint" for k in range(fingers))]:
        qpos[model.jnt_qposadr[model.joint(name).id]] = open_t
    spec.add_key(name="open", qpos=qpos.tolist())


def _joint_lines(fingers, revolute, limits, travel, stop, s) -> list[str]:
    unit = "rad" if revolute else "m"
    scale = 1.0 if revolute else s
    lo, hi = (v * scale for v in limits)
    names = ", ".join(f"'finger{k}.joint'" for k in range(fingers))
    lines = [
        f"joints: {names} ({'hinge' if revolute else 'slide'}s, qpos = the design's "
        f"configuration t{'' if revolute else ' in metres'}), range {lo:.6g} .. {hi:.6g} "
        f"{unit}; qpos 0 is t = 0, where the design's parts are drawn"
    ]
    if stop is not None and math.isfinite(stop.t) and stop.t < travel[1]:
        end = f"{math.degrees(travel[1]):.6g} deg" if revolute else f"{travel[1] * s:.6g} m"
        lines.append(
            f"the range ends at {stop.describe(revolute)} (the task's travel runs to "
            f"{end}): those contacts are excluded below, so the stop stands for them"
        )
    lines.append(
        "the limits are stiff (solreflimit: two timesteps): driven into its stop by the "
        "motor, a joint runs past it by well under half a degree"
    )
    return lines


def _motor_lines(settings, torque, revolute, fingers, geared) -> list[str]:
    what = "N m" if revolute else "N"
    if geared:
        target = (
            "tendon 'drive' (the sum of the finger joints: each finger gets the motor's "
            "torque"
            + (", and the joints are held equal by a joint equality)" if fingers > 1 else ")")
        )
    else:
        target = (
            "'motor.joint', the motor's shaft; each finger follows it through a spring (the "
            "tendons 'springK', q_motor - q_fingerK): each stops at its own contact"
        )
    if settings.servo:
        command = (
            f"ctrl is a position servo's target (its force limited to the stall torque "
            f"{abs(torque):.6g} {what}); the top of ctrlrange closes"
        )
    else:
        command = (
            f"ctrl is the torque ({what}), in [-{abs(torque):.6g}, {abs(torque):.6g}] (the "
            "stall torque that gives the task's grip force at the first sampled object, or "
            "at the part's extent without one): "
            "positive closes, negative opens, 0 leaves the fingers to hang under gravity"
        )
    return [f"motor: actuator 'motor' on {target}", command]


def _comment(name, settings, palm, fingers, frame, joints, motor, drop, geared=True) -> str:
    lines = [
        f"{name}: exported by shapecli (a shape-for-contact design)",
        "",
        "units: SI (metres, kilograms, seconds, radians)",
        palm,
        f"fingers: {', '.join(f'body {chr(39)}finger{k}{chr(39)}' for k in range(fingers))}"
        ", each its convex collision pieces (mesh geoms, the working surface's concavity "
        "kept) and the solid's own mass and inertia (<inertial>) at "
        f"{settings.density:g} kg/m^3",
        *frame,
        *joints,
        *motor,
        f"gravity: {settings.gravity:g} m/s^2 along the world's -z (towards the palm)",
        "options: shapecli simulate's (timestep, implicitfast integrator, elliptic friction "
        "cone, impratio and noslip passes: a friction-held object does not creep)",
        "collisions: every geom keeps MuJoCo's default contype = conaffinity = 1, so an "
        "object with the default bits collides with the palm and the fingers; the palm and "
        "the fingers do not collide with each other (<contact><exclude> pairs below)",
    ]
    if drop is not None:
        x, y, z = drop
        lines += [
            "",
            "to add an object, put a free body in <worldbody>, e.g. a sphere resting on the "
            "palm once dropped:",
            f'  <body name="ball" pos="{x:.6g} {y:.6g} {z + 0.02:.6g}">',
            '    <freejoint/><geom type="sphere" size="0.01"/>',
            "  </body>",
            "(open the fingers first to drop it between them: qpos of the finger joints"
            + ("" if geared else " and 'motor.joint'")
            + " at the range's lower end, ctrl at its lower end)",
        ]
    wrapped = [textwrap.fill(line, 92, subsequent_indent="  ") if line else "" for line in lines]
    return "\n".join(wrapped) + "\n"


def _xml(spec, name: str, comment: str, settings: SimSettings) -> bytes:
    spec.modelname = name
    spec.comment = "\n" + comment.replace("--", "- -")  # an XML comment has no "--"
    spec.option.gravity = [0.0, 0.0, -settings.gravity]
    try:
        spec.compile()  # refuse a model MuJoCo would not load
    except ValueError as e:
        raise PhysicsError(
            f"MuJoCo refuses the model: {str(e).splitlines()[0]} (a part too small or thin "
            "for MuJoCo's least mass and inertia, 1e-15 in SI units: is the task in its "
            "true units?)"
        ) from None
    return spec.to_xml().encode()
