"""Joints and motor (sim/drive.py): the approach short of the object, the position servo."""

import math

import numpy as np
import pytest

pytest.importorskip("mujoco")

from shapecli.config import design_part_model  # noqa: E402
from shapecli.sim.planar import PlanarGripper, planar_objects, simulate_object  # noqa: E402
from shapecli.sim.world import SimSettings  # noqa: E402


def test_the_fingers_start_just_short_of_the_object(shipped):
    """approach(): the fingers start where no finger touches the disk, and within the
    approach (APPROACH_SHARE of the travel) of where one does."""
    import mujoco

    from shapecli.sim.drive import APPROACH_SHARE, approach
    from shapecli.sim.planar import gripper_spec, stall_torque

    design = shipped.outcome("scale_invariant_gripper").design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    lo, hi = gripper.mechanism.travel
    for disk in planar_objects(design)[::10]:
        settings = SimSettings()
        spec = gripper_spec(gripper, disk, settings, stall_torque(gripper, disk, settings))
        model = spec.compile()
        data = mujoco.MjData(model)
        joints = [model.joint(f"finger{k}.joint").id for k in range(2)]
        geom = model.geom("object").id
        fingers = [model.body(f"finger{k}").id for k in range(2)]
        start = approach(model, data, joints, (lo, hi), 1.0, geom, fingers)
        assert lo < start and not _finger_touches(model, data, joints, start), disk
        assert _finger_touches(model, data, joints, start + APPROACH_SHARE * (hi - lo)), disk


def _finger_touches(model, data, joints, t) -> bool:
    """Whether a finger overlaps the object with the joints at ``t``."""
    import mujoco

    for j in joints:
        data.qpos[model.jnt_qposadr[j]] = t
    mujoco.mj_forward(model, data)
    fingers = {model.body(f"finger{k}").id for k in range(len(joints))}
    geom = model.geom("object").id
    for c in data.contact[: data.ncon]:
        bodies = {int(model.geom_bodyid[c.geom1]), int(model.geom_bodyid[c.geom2])}
        if geom in (c.geom1, c.geom2) and bodies & fingers and c.dist < 0:
            return True
    return False


@pytest.mark.slow
def test_a_position_servo_closes_the_grasp_as_the_torque_motor_does(shipped):
    """simulation.motor.servo: the motor a position servo commanded to the travel's end,
    its force limited to the stall torque: the grasp it closes settles where the torque
    motor's does (within 1 % of the radius) and holds under gravity in six directions."""
    from shapecli.sim.world import settings_of

    design = shipped.outcome("scale_invariant_gripper").design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    disk = planar_objects(design)[20]
    servo_settings = settings_of({"motor": {"servo": True}})
    from shapecli.sim.planar import gripper_spec

    model = gripper_spec(gripper, disk, servo_settings, 0.2).compile()
    lo, hi = (2 * math.radians(v) for v in design["mechanism"]["travel_deg"])  # two joints
    assert model.actuator_biasprm[0][1] < 0 and model.actuator_forcerange[0][1] == 0.2
    assert model.actuator_ctrlrange[0] == pytest.approx([lo, hi])
    servo = simulate_object(gripper, disk, servo_settings)
    torque = simulate_object(gripper, disk, SimSettings())
    assert servo.closed and all(g["held"] for g in servo.gravity.values()), servo.gravity
    for a, b in zip(servo.settled_contacts, torque.settled_contacts, strict=True):
        assert np.linalg.norm(np.subtract(a, b)) <= 0.01 * disk["radius"]
