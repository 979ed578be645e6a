"""A disk lifted off the ground by fingers that close under it (thesis §6.2.3, Fig. 22:
the pick-up tool; a ``disk_lift`` target), simulated in MuJoCo.

The plan is one motion, not one grasp per object: the disk lies on the ground (the palm)
under gravity, the fingers close from the open end of their travel and, as they turn, it
slides up along them to the lift's last planned configuration, where the fingers stop.
The plan is quasi-static, so the fingers close ``LIFT_SLOWDOWN`` times slower than for a
grasp. Measured: where each finger touches the disk while it rises (in the disk's frame,
the plan's contact is the same all the way), and the lift reached; then the grasp's tests
(:mod:`shapecli.sim.protocol`) from the lifted disk.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from shapecli import tolerances as tol
from shapecli.design.file import DesignFile, as_design_file
from shapecli.sim.drive import close
from shapecli.sim.planar import PlanarGripper, gripper_spec, planned_error, stall_torque
from shapecli.sim.protocol import (
    Grasp,
    GraspRun,
    closing_gravity,
    finger_contacts,
    grasp_tests,
    object_frame_error,
    offset_from_plan,
    phase,
    settle,
    step,
)
from shapecli.sim.world import SimSettings, contact_params

__all__ = ["LIFT_SLOWDOWN", "lift_items", "simulate_lift"]

LIFT_SLOWDOWN = 5  # the lift's fingers close this many times slower than a grasp's
_TRACK_EVERY = 20  # steps between the looks at the rising disk's contacts
LIFT_STOP_SOLIMP = [0.9, 0.95, 0.001, 0.5, 2.0]  # MuJoCo's default: the end stop's impedance


def lift_items(design: DesignFile | dict) -> list[dict]:
    """One item per ``disk_lift`` target of a gripper's design file: the disk on the ground
    (its first object), finger 0's planned configurations (the last: where the fingers
    stop), the contact in the disk's frame, and the lifted disk's planned contacts (both
    fingers)."""
    design = as_design_file(design)
    families = {f.name: f for f in design.families}
    out = []
    for target in design.targets:
        if target.type != "disk_lift":
            continue
        objects = [o for o in target.objects if o.shape.type == "disk"]
        own = sorted((o for o in objects if o.finger == 0), key=lambda o: o.parameter)
        first, last = own[0], own[-1]
        mates = [
            o
            for o in objects
            if o.finger == 1 and np.array_equal(o.shape.center, last.shape.center)
        ]
        centre = first.shape.center
        out.append(
            {
                "target": target.name,
                "center": centre.tolist(),
                "radius": first.shape.radius,
                "t": families[target.families[0]].t.tolist(),
                "contact": (first.planned_point - centre).tolist(),
                "final_center": last.shape.center.tolist(),
                "planned": [p.planned_point.tolist() for p in [last, *mates[:1]]],
                "lift": last.parameter,
            }
        )
    return out


def simulate_lift(
    gripper: PlanarGripper, item: dict, settings: SimSettings, watch=None
) -> GraspRun:
    """Close the fingers under the disk with gravity toward the ground (unless the settings
    say otherwise), follow its contacts as it rises, then test the lifted grasp."""
    import mujoco

    s, r = gripper.metres, float(item["radius"])
    slow = replace(settings, close_s=LIFT_SLOWDOWN * settings.close_s)
    torque = stall_torque(gripper, item, settings)  # the grip at the lifted disk's contact
    spec = gripper_spec(gripper, item, slow, torque)
    lo, end = gripper.mechanism.travel[0], float(item["t"][-1])
    joints = ["finger0.joint"] + (["finger1.joint"] if gripper.mirror_x is not None else [])
    for name in joints:  # the fingers stop where the plan's lift ends
        joint = spec.joint(name)
        joint.range = [lo, end]
        # the stop shares the motor's torque with the lifted disk by their softness: as
        # soft as a contact, with MuJoCo's default impedance (the joints' stiffer stop,
        # world.limit_params, would take more of it: friction needed 0.24 -> 0.41)
        joint.solref_limit = contact_params(settings)["solref"]
        joint.solimp_limit = LIFT_STOP_SOLIMP
    model = spec.compile()
    data = mujoco.MjData(model)
    for name in joints:
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = lo
    model.opt.gravity[:] = closing_gravity(settings, auto="-y")  # the disk on the ground
    mujoco.mj_forward(model, data)
    close(model, data)
    bodies = [model.body(f"finger{k}").id for k in range(len(joints))]
    body, geom = model.body("object").id, model.geom("object").id
    planned = np.asarray(item["contact"], dtype=float)
    worst, steps = 0.0, int(slow.close_s / settings.timestep)
    phase(watch, "lifting")
    for n in range(steps):
        step(model, data, watch)
        if n % _TRACK_EVERY:
            continue
        points, _, _ = finger_contacts(model, data, bodies, geom)
        p0 = points[bodies[0]]
        if p0 is not None and all(points[b] is not None for b in bodies):
            off = np.linalg.norm(p0 / s - data.xpos[body][:2] / s - planned) / r
            worst = max(worst, float(off))
    settle(model, data, body, r * s, slow, watch)
    points, _, normal = finger_contacts(model, data, bodies, geom)
    settled = [points[b] for b in bodies]
    where = data.xpos[body][:2] / s
    lifted = float(where[1] - item["center"][1])
    reached = abs(lifted - item["lift"]) <= tol.SIM_LIFT_REACHED_REL * r
    closed = all(p is not None for p in settled) and reached
    run = GraspRun(
        item["target"],
        r,
        [None if p is None else (p / s).tolist() for p in settled],
        planned_error(settled, item["planned"], r, s),
        closed,
        settings.object_mass * settings.gravity / normal if normal > 0 else math.inf,
        math.nan,
    )
    run.settled_offset = offset_from_plan(where, item["final_center"], r)
    run.settled_contact_error_object = object_frame_error(
        [None if p is None else p / s for p in settled],
        where,
        item["planned"],
        item["final_center"],
        r,
    )
    run.lift = {"planned": item["lift"], "reached": lifted, "contact_error": worst}
    model.opt.gravity[:] = 0.0
    if closed:
        grasp_tests(run, Grasp(model, data, bodies, body, geom, s, r), settings, watch)
    return run
