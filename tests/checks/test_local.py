"""Local verification (checks/local.py): every shipped design meets its contacts, and a wrong
one is caught."""

import math

import numpy as np
import pytest

from shapecli.checks.local import verify_local
from shapecli.mechanisms import Revolute
from shapecli.synth import synthesize
from tests.helpers import SHIPPED, revolute_task

CAM_NORMAL = [-math.sin(math.radians(13.5)), math.cos(math.radians(13.5))]


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_tasks_meet_the_quality_bar(path, shipped):
    task = shipped.task(path.stem)
    design = shipped.design(path.stem)
    assert design.missed == 0
    assert design.max_normal_error_deg <= 1e-6
    assert design.max_position_error <= 1e-9 * task.size
    assert design.passed
    # the pick-up tool lifts its disk: the fingers, both below its equator, hold it against
    # its weight pressing it onto them alone (the holding analysis and MuJoCo agree)
    lifting = path.stem == "pickup_tool"
    assert [w for w in design.warnings if not (lifting and w.startswith("holding analysis"))] == []


def _cam():
    task = revolute_task([[0, 20], [0, 26]], CAM_NORMAL, travel_deg=(-30, 120))
    fam = synthesize(task).families[0]
    return task, fam


def test_straight_profile_for_the_cam_is_reported_with_a_large_error():
    task, fam = _cam()
    straight = np.linspace(fam.shape[0], fam.shape[-1], 200)
    d = straight[-1] - straight[0]
    n = np.array([-d[1], d[0]]) / np.linalg.norm(d)
    n = n if n @ fam.shape_normals[0] > 0 else -n
    check = verify_local(
        task.mechanism, [(straight, np.repeat(n[None], 200, 0))], fam.points, fam.normals, task.size
    )
    # a chord of a 62-degree spiral arc is off by up to tens of degrees
    assert np.nanmax(check.normal_error_deg) > 10.0
    assert np.nanmax(check.position_error) > 1.0


def test_small_bump_in_the_profile_is_located():
    task, fam = _cam()
    l = np.linspace(0, 1, 200)
    bump = 1e-3 * np.exp(-(((l - 0.5) / 0.05) ** 2))  # 1 micrometre on a 26 mm cam
    bumped = fam.shape + bump[:, None] * fam.shape_normals
    check = verify_local(
        task.mechanism, [(bumped, fam.shape_normals)], fam.points, fam.normals, task.size
    )
    worst = int(np.nanargmax(check.normal_error_deg))
    assert 1e-3 < check.normal_error_deg[worst] < 1.0
    assert abs(worst - 100) < 30  # on the flank of the bump, not somewhere else
    assert check.normal_error_deg[0] < 1e-6 and check.normal_error_deg[-1] < 1e-6


def test_profile_turned_about_the_joint_is_detected_by_the_configuration():
    """Turning a revolute finger's profile about its joint keeps every normal right but
    makes each contact at another configuration: the verifier's t shows it."""
    task, fam = _cam()
    turn = math.radians(5.0)
    R = np.array([[math.cos(turn), -math.sin(turn)], [math.sin(turn), math.cos(turn)]])
    check = verify_local(
        task.mechanism,
        [(fam.shape @ R.T, fam.shape_normals @ R.T)],
        fam.points,
        fam.normals,
        task.size,
    )
    inside = check.crossings > 0
    assert inside.sum() > 150
    assert np.allclose(check.t[inside] - fam.t[inside], -turn, atol=1e-9)


def test_profile_that_never_reaches_the_contact_is_a_miss():
    task, fam = _cam()
    far = fam.shape * 2.0  # radii 40..52: never through r = 20..26
    check = verify_local(
        task.mechanism, [(far, fam.shape_normals)], fam.points, fam.normals, task.size
    )
    assert check.missed == len(fam.points)
    assert np.all(check.closest_approach > 10.0)


def test_contact_passed_twice_is_counted():
    """Two profile segments crossing the contact's circle pass through p at two t."""
    mech = Revolute(center=(0.0, 0.0), travel=(-math.pi, math.pi))
    r = np.linspace(10, 30, 200)
    theta = 0.6 * np.sin((r - 10) / 20 * 2 * np.pi)
    shape = np.stack([r * np.cos(theta), r * np.sin(theta)], -1)
    d = np.gradient(shape, axis=0)
    normals = np.stack([d[:, 1], -d[:, 0]], -1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    p = np.array([[0.0, 20.0]])
    check = verify_local(mech, [(shape, normals)], p, np.array([[0.0, 1.0]]), 30.0)
    assert check.crossings[0] == 1  # r is monotonic: each circle is crossed once
    mirrored = (shape * [-1, 1], normals * [1, -1])  # a second segment: the mirror image
    check2 = verify_local(mech, [(shape, normals), mirrored], p, np.array([[0.0, 1.0]]), 30.0)
    assert check2.crossings[0] == 2
