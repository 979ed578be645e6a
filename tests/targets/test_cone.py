"""A contact given as a cone (thesis §9.2): the normal turned by the offset within it, the
search's range the cone's, the offsets that leave it refused, and the shipped cone gripper
whose stated normal fails where the cone's chosen one passes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapecli.app.pipeline import synthesize_design
from shapecli.config import load_task
from shapecli.config.search import load_search_space
from shapecli.errors import TaskError
from tests.helpers import TASKS
from tests.targets.test_outline import hexagon, outline_target, task_of

DISK = {"type": "disk_scale", "name": "d", "radius": [15, 30], "samples": 9, "start_deg": 20}


@pytest.mark.parametrize("kind", ["disk_scale", "disk_pose", "disk_lift"])
def test_an_offset_turns_the_disk_contact_as_the_angle_would(kind):
    base = {
        "disk_scale": DISK,
        "disk_pose": {**DISK, "type": "disk_pose", "radius": 20, "position": [-5, 5]},
        "disk_lift": {**DISK, "type": "disk_lift", "radius": 20, "lift": 10},
    }[kind]
    angle = base.get("contact_angle_deg", 30.0 if kind != "disk_lift" else -40.0)
    coned = task_of({**base, "contact_angle_deg": angle, "friction": 0.3, "normal_offset_deg": -7})
    turned = task_of({**base, "contact_angle_deg": angle - 7})
    (a,), (b,) = coned.families, turned.families
    assert np.allclose(a.points, b.points, atol=1e-12)
    assert np.allclose(a.normals, b.normals, atol=1e-12)
    # the normal -u(psi) has turned by the offset from the stated one
    stated = -np.array([math.cos(math.radians(angle)), math.sin(math.radians(angle))])
    n = a.normals[0]
    turn = math.degrees(math.atan2(stated[0] * n[1] - stated[1] * n[0], stated @ n))
    assert turn == pytest.approx(-7.0, abs=1e-9)
    assert coned.targets[0].cone == {
        "half_angle_deg": pytest.approx(math.degrees(math.atan(0.3))),
        "normal_offset_deg": -7.0,
    }
    assert turned.targets[0].cone is None


def test_search_auto_searches_the_cone(tmp_path):
    task = tmp_path / "t.yaml"
    text = (TASKS / "cone_gripper.yaml").read_text()
    task.write_text(text)
    (p,) = load_search_space(task).parameters
    assert (p.lo, p.hi) == pytest.approx((-math.degrees(math.atan(0.5)), 26.56505117707799))
    task.write_text(text.replace("friction: 0.5 ", "normal_tolerance_deg: 12 "))
    (p,) = load_search_space(task).parameters
    assert (p.lo, p.hi) == (-12.0, 12.0)


def test_a_vertex_contact_turns_its_normal_in_the_corner_and_an_edge_refuses():
    corner = hexagon()[0].tolist()  # the corner between normals at -30 and 30 deg
    base = {"object": {"polygon": hexagon().tolist()}, "scale": [1, 2], "friction": 0.5}
    task = task_of(
        outline_target(contact={"point": corner, "normal": [1, 0]}, normal_offset_deg=20, **base)
    )
    turned = -np.array([math.cos(math.radians(20)), math.sin(math.radians(20))])
    assert np.allclose(task.families[0].normals, turned, atol=1e-12)
    # a turn of 40 deg is within a 45 deg cone but past the corner's edge normal at 30 deg
    wide = {**base, "friction": None, "normal_tolerance_deg": 45}
    with pytest.raises(TaskError, match="no outward normal of the corner"):
        task_of(
            outline_target(
                contact={"point": corner, "normal": [1, 0]}, normal_offset_deg=40, **wide
            )
        )
    with pytest.raises(TaskError, match=r"targets\[0\]\.normal_offset_deg: 5: .* on an edge"):
        task_of(outline_target(contact={"point": [0, -5]}, normal_offset_deg=5, **base))
    with pytest.raises(TaskError, match=r"normal_offset_deg: 5: a support_deg contact"):
        task_of(outline_target(contact={"support_deg": 30}, normal_offset_deg=5, **base))


@pytest.mark.slow
def test_the_cone_gripper_fails_at_its_stated_normal_and_passes_at_the_chosen_one(tmp_path):
    text = (TASKS / "cone_gripper.resolved.yaml").read_text()
    resolved = load_task(TASKS / "cone_gripper.resolved.yaml")
    (target,) = resolved.targets
    half, offset = target.cone["half_angle_deg"], target.cone["normal_offset_deg"]
    assert half == pytest.approx(math.degrees(math.atan(0.5)))
    assert 0.0 < abs(offset) < half
    chosen = synthesize_design(resolved)
    assert chosen.passed and chosen.margin.value > 0
    assert chosen.holds and all(h.held_gravity for h in chosen.holds)
    stated = tmp_path / "stated.yaml"
    stated.write_text(text.replace(f"normal_offset_deg: {offset!r}", "normal_offset_deg: 0"))
    assert stated.read_text() != text
    design = synthesize_design(load_task(stated))
    assert not design.passed and design.first_contact_failed > 0


def _hand_task(grasp: dict):
    from tests.helpers import ENVELOPING_HAND, make_task

    task = {"name": "h", **ENVELOPING_HAND}
    task["hand"] = {**task["hand"], "grasps": [grasp]}
    return make_task(task)


def test_a_sphere_grasps_cone_raises_its_contact_as_the_elevation_would():
    """A hand's sphere grasp given as a cone: the offset raises the contact up each sphere's
    meridian, the strip the one of the stated elevation plus the offset."""
    base = {"type": "circular_enveloping", "name": "balls", "radius": [0.75, 1.5]}
    base |= {"samples": 10, "start_deg": 0}
    coned = _hand_task({**base, "elevation_deg": 20.0, "friction": 0.5, "normal_offset_deg": 6})
    turned = _hand_task({**base, "elevation_deg": 26.0})
    (a,), (b,) = coned.hand.families, turned.hand.families
    assert np.allclose(a.points, b.points, atol=1e-12)
    assert np.allclose(a.normals, b.normals, atol=1e-12)
    with pytest.raises(TaskError, match=r"hand\.grasps\[0\]\.normal_offset_deg: 30: outside"):
        _hand_task({**base, "elevation_deg": 20.0, "friction": 0.5, "normal_offset_deg": 30})
    cylinders = {"type": "prismatic_fingertip", "radius": [0.2, 0.5], "height": 2.0}
    with pytest.raises(TaskError, match=r"grasps\[0\]\.friction: cylinders are touched square"):
        _hand_task({**cylinders, "friction": 0.5, "samples": 10, "start_deg": 0})
