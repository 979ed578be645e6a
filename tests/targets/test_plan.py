"""Grasp targets planned (targets/plan.py): contact families and object instances, the
shipped target tasks' objects each touched first where planned, and plans the solver or
the checks refuse, named by target and object."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapecli.app.pipeline import synthesize_design
from shapecli.config import load_task
from shapecli.targets import CHECK_DENSITY
from tests.helpers import ROOT

TARGET_TASKS = [
    "climbing_cam_targets",
    "scale_invariant_gripper",
    "pose_invariant_gripper",
    "pickup_tool",
    "mlab_planar_spheres",
]


@pytest.fixture
def designs(shipped):
    return {name: (shipped.task(name), shipped.design(name)) for name in TARGET_TASKS}


@pytest.mark.parametrize("name", TARGET_TASKS)
def test_every_object_gets_its_planned_first_contact(designs, name):
    """The quality bar: every object, sampled and between, first touched at its planned
    contact, normal within 0.05 deg and point within 1e-6 x the object's size."""
    task, design = designs[name]
    checks = design.first_contact
    assert len(checks) == sum(len(t.objects) for t in task.targets) > 0
    for fam in task.families:  # 4x denser than the samples, for every finger
        for finger in {c.instance.finger for c in checks}:
            mine = [c for c in checks if c.instance.family == fam.name]
            mine = [c for c in mine if c.instance.finger == finger]
            assert len(mine) == CHECK_DENSITY * (len(fam.l) - 1) + 1
    worst_normal = max(c.normal_error_deg for c in checks)
    worst_point = max(c.point_error / c.instance.shape.size for c in checks)
    assert all(c.ok for c in checks), [c.reason for c in checks if not c.ok][:3]
    assert worst_normal <= 0.05 and worst_point <= 1e-6
    assert design.passed


def test_scale_invariant_contact_angle_is_constant_in_simulation(designs):
    """The grasp geometry measured from the simulated contacts, not from the plan."""
    _, design = designs["scale_invariant_gripper"]
    angles = []
    for c in design.first_contact:
        if c.instance.finger == 0:
            d = c.point - c.instance.shape.center
            angles.append(math.degrees(math.atan2(d[1], d[0])))
    angles = np.array(angles)
    radii = [c.instance.shape.radius for c in design.first_contact]
    assert min(radii) == 15 and max(radii) == 30
    assert np.ptp(angles) <= 0.05 and abs(angles.mean() - 30.0) <= 0.05


def test_joint_on_the_palm_line_makes_the_distal_finger_hit_first(runner, tmp_path):
    from shapecli.cli import app

    text = (ROOT / "tasks" / "scale_invariant_gripper.yaml").read_text()
    bad = tmp_path / "g.yaml"
    bad.write_text(text.replace("center: [40, -15]", "center: [40, 0]"))
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert "target 'disks': infeasible for this finger: 314 of 314 objects" in result.stdout
    assert "disk r = 15 at (0, 15)" in result.stdout
    assert "first touched by another part of its own family 'disks'" in result.stdout


def test_fingers_that_cross_and_fingers_that_scrape_the_ground_fail(runner, tmp_path):
    from shapecli.cli import app

    text = (ROOT / "tasks" / "pickup_tool.yaml").read_text()
    for change, message in (
        (("lift: 15 ", "lift: 25 "), "the two fingers, closed on it, cross each other"),
        (
            ("contact_angle_deg: 215", "contact_angle_deg: 230"),
            "the finger reaches the palm",
        ),
    ):
        bad = tmp_path / "p.yaml"
        bad.write_text(text.replace(*change))
        result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
        assert result.exit_code == 1, result.output
        assert message in result.stdout


def test_non_monotonic_contacts_are_infeasible_naming_target_and_object(runner, tmp_path):
    """Enveloping contacts whose distance from the joint first falls then rises: the
    contact line touches a motion orbit, so one finger point would make several contacts."""
    from shapecli.cli import app

    text = (ROOT / "tasks" / "mlab_planar_spheres.yaml").read_text()
    bad = tmp_path / "m.yaml"
    bad.write_text(
        text.replace("center: [2, -0.5]", "center: [2, 0.25]").replace(
            "contact_angle_deg: 30, samples: 40", "contact_angle_deg: 20, samples: 40"
        )
    )
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "targets[0].enveloping: family 'spheres.enveloping', sample" in result.stderr
    assert "motion orbit" in result.stderr
    assert "(target 'spheres', object: disk r = 0." in result.stderr
    assert not (tmp_path / "o").exists()


def test_first_touch_past_the_chords_is_bracketed(runner, tmp_path):
    """Regression: at this start the polyline's chords touch a disk before the smooth
    profile does; the bracket must move past them, or the contact comes out 2e-5 mm
    (1.03e-6 x r) early and the check fails a correct finger."""
    text = (ROOT / "tasks" / "scale_invariant_gripper.yaml").read_text()
    task = tmp_path / "g.yaml"
    task.write_text(text.replace("    start_deg: 20 ", "    start_deg: 13.26530612244898 "))
    design = synthesize_design(load_task(task))
    assert design.first_contact_failed == 0
    assert max(c.point_error / c.instance.shape.size for c in design.first_contact) <= 1e-8
