"""Thesis §7.2 in MuJoCo: designed against straight fingers, on a displaced disk.

The motor drives each finger through a spring (eq. 16: the task's stall torque tau_m and
finger stiffness k_f, their ratio kept; each finger stops at its own first contact), the
palm and the fingers are frictionless (the study's quasi-static model: only the fingers'
normal forces move the disk). Two measurements, for the designed fingers and for straight
fingers on the same joint (:func:`shapecli.checks.stability.straight_finger`):

- the restoring force: the disk held at x, the fingers closed on it until they rest; the
  lateral force they put on it, in units of tau_m per study length. Eq. 16 predicts it as
  -dU/dx (the energy curve's slope), which the simulation checks independently;
- recentring: from that grasp the disk let go for ``hold_s``; the share of x it loses.

The study is dimensionless (lengths in palm radii): one unit is simulated as
``STUDY_METRES``, a size at which the contacts' stiffness suits the disk.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from shapecli.checks.stability import straight_finger
from shapecli.checks.stability import study as energy_study
from shapecli.design.part import part_for_design
from shapecli.errors import PhysicsError
from shapecli.geometry.convex import convex_pieces
from shapecli.geometry.part import build_part
from shapecli.geometry.polyline import signed_area
from shapecli.sim.drive import close
from shapecli.sim.planar import PlanarGripper, gripper_spec
from shapecli.sim.protocol import finger_contacts
from shapecli.sim.world import SimSettings

__all__ = ["STUDY_METRES", "SWEEP_X", "displaced_disk", "displaced_sweep"]

STUDY_METRES = 0.05  # one unit of the study (the palm radius), in metres
JOINTS = ("motor.joint", "finger0.joint", "finger1.joint")
SWEEP_X = (0.05, 0.1, 0.15, 0.2)  # the displacements simulated (x = 0.1: the thesis's)


def displaced_sweep(task, design, xs=SWEEP_X, settings: SimSettings | None = None) -> list:
    """:func:`displaced_disk` at each displacement of ``xs`` within the study's range."""
    reach = float(task.stability.displacement)
    return [displaced_disk(task, design, x, settings) for x in xs if abs(x) <= reach]


def displaced_disk(task, design, x0: float = 0.1, settings: SimSettings | None = None) -> dict:
    """The disk displaced by ``x0`` (study units): for ``designed`` and ``straight``
    fingers the restoring force (tau_m per unit, towards the centre positive), the energy
    curve's prediction of it, and after ``hold_s`` let go the disk's offset and the share
    of x0 removed (recentring)."""
    if task.mechanism.kind != "revolute":
        raise PhysicsError(
            f"the §7.2 simulation drives revolute fingers; a {task.mechanism.kind} "
            "finger (a linkage) is not simulated"
        )
    settings = replace(settings or SimSettings(), friction=0.0)
    energy = energy_study(task, design)
    out = {"x0": x0, "units_in_metres": STUDY_METRES}
    for label, part, curve in (
        ("designed", _designed_part(task, design), energy.designed),
        ("straight", _straight_part(task, design), energy.straight),
    ):
        gripper = _gripper(task, design, part)
        force, state = _held(task, gripper, x0, settings)
        slope = float(np.interp(x0, curve.x, np.gradient(curve.energy, curve.x)))
        final = _released(task, gripper, x0, settings, state)
        out[label] = {
            "restoring_force": force,
            "predicted_force": slope,
            "final_offset": final,
            "recentring": 1.0 - abs(final) / abs(x0),
        }
    return out


def _designed_part(task, design):
    return part_for_design(design.to_dict(), task.export.part)[0]


def _straight_part(task, design):
    line = straight_finger(design)
    tangent = np.gradient(line, axis=0)
    normals = np.stack([tangent[:, 1], -tangent[:, 0]], -1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    if np.mean(normals @ design.profile_normals.mean(axis=0)) < 0:
        normals = -normals  # facing the disk, as the designed finger does
    joint = np.asarray(task.mechanism.center, dtype=float)
    return build_part(line, normals, task.export.part, joint, _size(design))


def _size(design) -> float:
    return float(np.max(np.ptp(design.profile_points, axis=0)))


def _gripper(task, design, part) -> PlanarGripper:
    outer = [p for p in part.polygons if signed_area(p) > 0]
    th = float(part.thickness)
    palm = ((0.0, -0.5 * th), (float(task.stability.palm_half_width), 0.5 * th))
    pieces = convex_pieces(outer)
    return PlanarGripper(
        pieces, th, task.mechanism, 0.0, palm, design.units, _size(design), STUDY_METRES
    )


def _drive(task, gripper, settings) -> tuple[float, float]:
    """The stall torque (the settings' grip at a lever of the joint's distance from the
    disk's centre) and the springs' stiffness (the task's tau_m / k_f kept)."""
    model = task.stability
    joint = np.asarray(task.mechanism.center, dtype=float)
    lever = float(np.hypot(*(np.array([0.0, model.disk_radius]) - joint))) * gripper.metres
    torque = settings.grip_force * lever
    return torque, torque / (float(model.stall_torque) / float(model.finger_stiffness))


def _model(task, gripper, x0, settings, free: bool):
    import mujoco

    torque, stiffness = _drive(task, gripper, settings)
    r = float(task.stability.disk_radius)
    spec = gripper_spec(gripper, {"center": [x0, r], "radius": r}, settings, torque, stiffness)
    if not free:  # held where it was put
        for joint in [j for j in spec.joints if j.parent.name == "object"]:
            spec.delete(joint)
    model = spec.compile()
    return model, mujoco.MjData(model), torque


def _held(task, gripper, x0, settings) -> tuple[float, dict]:
    """The fingers closed on the disk held at x0 until at rest: the lateral force on it
    towards the centre (tau_m per study unit) and the joints' state."""
    import mujoco

    model, data, torque = _model(task, gripper, x0, settings, free=False)
    for name in JOINTS:
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = task.mechanism.travel[0]
    close(model, data)
    for _ in range(int(SETTLE_S / settings.timestep)):
        mujoco.mj_step(model, data)
    geom = model.geom("object").id
    bodies = [model.body(f"finger{k}").id for k in range(2)]
    lateral, force = 0.0, np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        if geom not in (contact.geom1, contact.geom2):
            continue
        other = contact.geom2 if contact.geom1 == geom else contact.geom1
        if int(model.geom_bodyid[other]) not in bodies:
            continue
        mujoco.mj_contactForce(model, data, i, force)
        world = contact.frame.reshape(3, 3).T @ force[:3]  # on geom2, from geom1
        lateral += world[0] if contact.geom2 == geom else -world[0]
    state = {n: float(data.qpos[model.jnt_qposadr[model.joint(n).id]]) for n in JOINTS}
    touching = finger_contacts(model, data, bodies, geom)[0]
    if any(p is None for p in touching.values()):
        raise PhysicsError("the §7.2 simulation: a finger does not reach the held disk")
    return -np.sign(x0) * lateral * gripper.metres / torque, state


def _released(task, gripper, x0, settings, state) -> float:
    """From the held grasp, the disk let go for ``hold_s``: its offset (study units)."""
    import mujoco

    model, data, torque = _model(task, gripper, x0, settings, free=True)
    for name, q in state.items():
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = q
    close(model, data)
    body = model.body("object").id
    for _ in range(int(settings.hold_s / settings.timestep)):
        mujoco.mj_step(model, data)
    return float(data.xpos[body][0]) / gripper.metres


SETTLE_S = 1.5  # s: the spring-driven fingers come to rest on the held disk
