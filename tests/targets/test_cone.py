"""A contact given as a cone (thesis §9.2): the normal turned by the offset within it, the
search's range the cone's, the offsets that leave it refused, and the shipped cone gripper
whose stated normal fails where the cone's chosen one passes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapecli.app.pipeline import synthesize_design
from shapecli.cli.search import _at_end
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


def _turn_deg(stated, n) -> float:
    """The angle (deg, counter-clockwise) from the stated normal to ``n``."""
    return math.degrees(math.atan2(stated[0] * n[1] - stated[1] * n[0], stated @ n))


@pytest.mark.parametrize("kind", ["disk_scale", "disk_pose"])
def test_a_listed_offset_turns_each_disk_by_its_place_along_the_family(kind):
    """``normal_offset_deg: [-7, 5]``: the first disk's normal turned -7 deg, the last's 5,
    each one between by its share of the radius (or position) range; the family runs
    through every checked disk's contact, which is where it touches that disk."""
    base = {
        "disk_scale": DISK,
        "disk_pose": {**DISK, "type": "disk_pose", "radius": 20, "position": [-5, 5]},
    }[kind]
    angle = 30.0
    task = task_of(
        {**base, "contact_angle_deg": angle, "friction": 0.3, "normal_offset_deg": [-7, 5]}
    )
    (target,), (family,) = task.targets, task.families
    stated = -np.array([math.cos(math.radians(angle)), math.sin(math.radians(angle))])
    lo, hi = base["radius"] if kind == "disk_scale" else base["position"]
    mine = [o for o in target.objects if o.finger == 0]
    assert len(mine) == 4 * (base["samples"] - 1) + 1
    for o in mine:
        want = -7.0 + 12.0 * (o.parameter - lo) / (hi - lo)
        assert _turn_deg(stated, o.planned_normal) == pytest.approx(want, abs=1e-9)
        psi = math.radians(angle + want)  # the contact on the disk at the turned angle
        u = np.array([math.cos(psi), math.sin(psi)])
        assert np.allclose(o.planned_point, o.shape.center + o.shape.radius * u, atol=1e-12)
    assert _turn_deg(stated, family.normals[0]) == pytest.approx(-7.0, abs=1e-9)
    assert _turn_deg(stated, family.normals[-1]) == pytest.approx(5.0, abs=1e-9)
    # sample k of the family is the contact on the k-th sampled disk (the curvature check
    # and the messages pair them)
    sampled = [o for o in mine if o.sampled]
    assert len(sampled) == len(family.points)
    assert np.allclose(family.points, [o.planned_point for o in sampled], atol=1e-12)
    assert np.allclose(family.normals, [o.planned_normal for o in sampled], atol=1e-12)
    assert target.cone["normal_offset_deg"] == [-7.0, 5.0]


def test_search_auto_searches_the_cone(tmp_path):
    """``{search: auto}`` for a normal offset searches its cone, one value or each entry of
    a list along the family (the shipped cone gripper's: its smallest and largest disk)."""
    task = tmp_path / "t.yaml"
    text = (TASKS / "cone_gripper.yaml").read_text()
    task.write_text(text)
    first, last = load_search_space(task).parameters
    half = math.degrees(math.atan(0.5))
    assert (first.lo, first.hi, last.lo, last.hi) == pytest.approx((-half, half, -half, half))
    assert (first.name, last.name) == (
        "targets[0].normal_offset_deg[0]",
        "targets[0].normal_offset_deg[1]",
    )
    listed = "normal_offset_deg: [{search: auto}, {search: auto}]"
    assert listed in text
    task.write_text(
        text.replace("friction: 0.5 ", "normal_tolerance_deg: 12 ").replace(
            listed, "normal_offset_deg: [{search: auto}, 3, {search: auto}]"
        )
    )
    first, last = load_search_space(task).parameters
    assert (first.lo, first.hi, last.lo, last.hi) == (-12.0, 12.0, -12.0, 12.0)
    assert last.name == "targets[0].normal_offset_deg[2]"
    task.write_text(text.replace(listed, "normal_offset_deg: {search: auto}"))
    (one,) = load_search_space(task).parameters
    assert (one.lo, one.hi) == pytest.approx((-half, half))
    # a range searched in the cone: at its edge the report asks for a wider cone, not a
    # wider range (past the cone the task is invalid); a range of its own is a range
    assert one.cone
    line = _at_end(one, half)
    assert "at the cone's upper edge: a wider cone (more friction" in line
    task.write_text(text.replace(listed, "normal_offset_deg: {search: [-10, 10]}"))
    (own,) = load_search_space(task).parameters
    assert not own.cone and "at its upper end: the range stopped" in _at_end(own, 10.0)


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
    assert len(offset) == 2 and all(0.0 < abs(v) <= half + 1e-9 for v in offset)
    chosen = synthesize_design(resolved)
    assert chosen.passed and chosen.margin.value > 0
    assert chosen.holds and all(h.held_gravity for h in chosen.holds)
    written = f"normal_offset_deg: [{offset[0]!r}, {offset[1]!r}]"
    assert written in text
    stated = tmp_path / "stated.yaml"
    stated.write_text(text.replace(written, "normal_offset_deg: 0"))
    design = synthesize_design(load_task(stated))
    assert not design.passed and design.first_contact_failed > 0
    # one offset for every disk (the best a search of one finds): it passes, with a smaller margin
    # (the search's best single offset, 16.2 deg, gives 0.285 against the list's 0.316)
    one = tmp_path / "one.yaml"
    one.write_text(text.replace(written, "normal_offset_deg: 16.241526533697492"))
    single = synthesize_design(load_task(one))
    assert single.passed and single.margin.value < chosen.margin.value - 0.02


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


@pytest.mark.parametrize("kind", ["circular_enveloping", "circular_fingertip"])
def test_a_listed_offset_raises_each_sphere_by_its_radius(kind):
    """A sphere grasp's ``normal_offset_deg: [6, -4]``: the smallest sphere touched 6 deg
    above the stated elevation, the largest 4 deg below, each between by its radius; the
    strip a curve through every checked sphere's contact."""
    base = {"type": kind, "name": "balls", "radius": [0.75, 1.5], "samples": 10}
    base |= {"start_deg": 0} | ({"height": 3.0} if kind == "circular_fingertip" else {})
    task = _hand_task(
        {**base, "elevation_deg": 20.0, "friction": 0.5, "normal_offset_deg": [6, -4]}
    )
    (objects,), (family,) = task.hand.objects, task.hand.families
    r = objects.radii
    want = 20.0 + 6.0 - 10.0 * (r - 0.75) / 0.75
    n = -objects.planned_normals  # -u: u = (cos e, 0, sin e) in finger 0's plane
    assert np.allclose(np.degrees(np.arctan2(n[:, 2], n[:, 0])), want, atol=1e-9)
    assert np.allclose(np.linalg.norm(objects.planned_points - objects.centres, axis=1), r)
    # sample k of the strip is the contact on the k-th sampled sphere
    sampled = objects.sampled
    assert np.allclose(family.points, objects.planned_points[sampled], atol=1e-12)
    assert np.allclose(family.normals, objects.planned_normals[sampled], atol=1e-12)
    raised = _hand_task({**base, "elevation_deg": 26.0 if r[0] < r[-1] else 16.0})
    assert np.allclose(family.normals[0], raised.hand.families[0].normals[0], atol=1e-12)
