"""The planar gripper's holding analysis against closed forms, and its place in design.json."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shapecli.checks.grasp import ObjectCheck
from shapecli.checks.hold import Contacts, Joints, load_margin
from shapecli.checks.hold_conditions import HoldConditions
from shapecli.checks.planar_hold import planar_holds
from shapecli.mechanisms.revolute import Revolute
from shapecli.targets.objects import Disk, ObjectInstance, mirror_direction, mirror_point
from tests.helpers import TASKS

R, LEVER, MU, GRIP, MASS, G = 10.0, 40.0, 0.5, 2.0, 0.05, 9.81


def _check(
    finger: int, disk: Disk, point, normal, t: float = 0.1, palm_t: float = math.nan
) -> ObjectCheck:
    point, normal = np.asarray(point, float), np.asarray(normal, float)
    inst = ObjectInstance("jaws", "grip", finger, disk, 0.0, True, point, normal)
    return ObjectCheck(inst, t, point, normal, "grip", 0.0, 0.0, palm_t, True, "")


def _jaws(centre=(0.0, 0.0)):
    """A disk of radius R between two jaws: finger 0 touches it at its left side, normal
    +x, turning about a centre LEVER above the contact (closing pushes +x); finger 1 the
    mirror image about x = 0."""
    disk = Disk(np.asarray(centre, float), R)
    p0 = disk.center + [-R, 0.0]
    mech = Revolute(center=(float(p0[0]), float(p0[1] + LEVER)), travel=(-1.0, 1.0))
    c0 = _check(0, disk, p0, [1.0, 0.0])
    c1 = _check(1, disk, mirror_point(p0, 0.0), mirror_direction(np.array([1.0, 0.0])))
    return mech, [c0, c1]


def _margins(holds) -> dict:
    return {h.load: h.margin for h in holds[0].loads}


def test_two_revolute_jaws_hold_a_pull_up_to_mu_t_over_l():
    """Springs from one motor: the jaws' torques share T = GRIP x LEVER, so the disk's
    normal forces sum to at most T / L and friction holds a pull along the jaws up to
    mu T / L (the friction passes through the joints' centres: no moment)."""
    mech, checks = _jaws()
    gripper = {"fingers": 2, "axis_x": 0.0}
    springs = HoldConditions(friction=MU, mass=MASS, grip_force=GRIP, geared=False)
    torque = GRIP * LEVER
    m = _margins(planar_holds(mech, checks, gripper, springs))
    assert m["gravity +y"] == pytest.approx(MU * torque / LEVER / (MASS * G), rel=1e-6)
    assert m["gravity -y"] == pytest.approx(m["gravity +y"], rel=1e-6)
    # geared rigidly (simulate's default) the tendon turns each joint with T: twice the pull
    geared = HoldConditions(friction=MU, mass=MASS, grip_force=GRIP, geared=True)
    m2 = _margins(planar_holds(mech, checks, gripper, geared))
    assert m2["gravity +y"] == pytest.approx(2 * m["gravity +y"], rel=1e-6)
    # out of the plane the two line contacts hold the same friction as in it
    assert m2["gravity +z"] == pytest.approx(m2["gravity +y"], rel=1e-6)
    # the section's stall torque (N m) in place of the grip: T / L in N, the lever in mm
    stall = HoldConditions(friction=MU, mass=MASS, stall_torque=0.2, geared=False)
    m3 = _margins(planar_holds(mech, checks, gripper, stall))
    assert m3["gravity +y"] == pytest.approx(MU * 0.2 / 1e-3 / LEVER / (MASS * G), rel=1e-6)


def test_a_disk_on_the_palm_with_one_finger():
    """One finger pushing +x on a disk resting on the palm: its weight toward the palm is
    the palm's (unbounded), toward the finger the finger's normal force up to T / L = GRIP,
    away from the finger nothing holds it (the palm's friction needs a normal force only
    the finger's friction could give)."""
    mech, checks = _jaws(centre=(0.0, R))
    gripper = {"fingers": 1, "axis_x": 0.0, "palm": {"height": 0.0, "thickness": 4.0}}
    conditions = HoldConditions(friction=MU, mass=MASS, grip_force=GRIP)
    holds = planar_holds(mech, checks[:1], gripper, conditions)
    assert holds[0].fingers == 1 and holds[0].palm_points == 1
    m = _margins(holds)
    assert math.isinf(m["gravity -y"])
    assert m["gravity -x"] == pytest.approx(GRIP / (MASS * G), rel=1e-6)
    assert m["gravity +x"] == pytest.approx(0.0, abs=1e-9)
    assert not holds[0].held_gravity


def test_a_finger_the_palm_stops_before_the_object_gives_no_contact():
    """The one-finger disk on the palm, the finger reaching the palm (t = 0.05) before the
    disk (t = 0.1): it never touches it, so the disk is not grasped (no load held);
    reaching the disk first (palm at t = 0.2), as above."""
    mech, checks = _jaws(centre=(0.0, R))
    gripper = {"fingers": 1, "axis_x": 0.0, "palm": {"height": 0.0, "thickness": 4.0}}
    conditions = HoldConditions(friction=MU, mass=MASS, grip_force=GRIP)
    c = checks[0]
    for palm_t, fingers in ((0.05, 0), (0.2, 1)):
        stopped = _check(0, c.instance.shape, c.point, c.normal, palm_t=palm_t)
        assert stopped.touches is bool(fingers)
        (hold,) = planar_holds(mech, [stopped], gripper, conditions)
        assert hold.fingers == fingers
        m = _margins([hold])
        if fingers == 0:
            assert not any(h.held for h in hold.loads) and max(m.values()) == 0.0
        else:
            assert math.isinf(m["gravity -y"])
            assert m["gravity -x"] == pytest.approx(GRIP / (MASS * G), rel=1e-6)


def test_jacobians_give_the_revolute_joints_moments():
    """A joint's contact velocities (the motion field) bound the forces as its axis does."""
    p = np.array([[-1.0, 0.0], [1.0, 0.0]])
    n = np.array([[1.0, 0.0], [-1.0, 0.0]])
    centres = np.array([[-1.0, 3.0, 0.0], [1.0, 3.0, 0.0]])
    axes = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])
    jac = np.array([[3.0, 0.0], [-3.0, 0.0]])  # a x (p - o)
    load = [0.0, 1.0, 0.0]
    by_axes = Joints(np.array([0, 1]), centres, axes, 6.0)
    by_jac = Joints(np.array([0, 1]), centres, axes, 6.0, jac)
    a = load_margin(Contacts(p, n, 0.5, planar=True, joints=by_axes), load)
    b = load_margin(Contacts(p, n, 0.5, planar=True, joints=by_jac), load)
    assert a == pytest.approx(b, rel=1e-9) and a == pytest.approx(0.5 * 2.0, rel=1e-6)


@pytest.mark.slow
def test_a_shipped_gripper_design_holds_each_sampled_object(tmp_path):
    from shapecli.config.load import load_task
    from shapecli.design.build import build_design
    from shapecli.synth import synthesize

    task = load_task(TASKS / "scale_invariant_gripper.yaml")
    design = json.loads(build_design(task, synthesize(task)).to_json())
    hold = design["checks"]["hold"]
    sampled = [o for t in design["targets"] for o in t["objects"] if o["sampled"]]
    sampled = [o for o in sampled if o["finger"] == 0]
    assert len(hold["objects"]) == len(sampled)
    assert [h["size"] for h in hold["objects"]] == [o["radius"] for o in sampled]
    assert hold["summary"][0]["objects"] == len(sampled)
    row = hold["objects"][0]
    assert row["fingers"] == 2 and len(row["loads"]) == 10
    assert {x["load"] for x in row["loads"]} >= {"gravity +z", "push -y"}
