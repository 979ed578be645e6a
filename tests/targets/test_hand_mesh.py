"""A hand grasp of the user's own mesh planned as strips on finger 0: each finger's
contact is the object's support point along its closing direction (closed forms: a
sphere's r d, the strip straight over the scales), one strip for a mesh the hand's turn
leaves unchanged, one per finger for any other."""

import math

import numpy as np
import trimesh
import yaml

from shapecli.config import load_task
from shapecli.targets.hand_grasps import enveloping_spheres
from shapecli.targets.hand_objects import MeshObjects
from tests.helpers import ENVELOPING_HAND, upright_icosphere


def mesh_task(tmp_path, mesh: trimesh.Trimesh, **grasp):
    """A hand task with one mesh grasp of ``mesh`` (written as an STL beside it, in mm)."""
    mesh.export(tmp_path / "part.stl")
    g = {"type": "mesh", "name": "part", "object": {"mesh": "part.stl", "units": "mm"}}
    g.update({"scale": [0.75, 1.5], "samples": 10, "start_deg": 0}, **grasp)
    if "points" not in grasp:
        g.setdefault("elevation_deg", 20)
    hand = {**ENVELOPING_HAND["hand"], "grasps": [g]}
    data = {"name": "m", **ENVELOPING_HAND, "hand": hand}
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_task(str(path))


def _sphere_stl(radius_mm: float):
    """An icosphere of subdivision 4 the hand's 120 deg turn leaves unchanged."""
    return upright_icosphere(4, radius_mm)


def test_a_tessellated_sphere_plans_the_spheres_contacts(tmp_path):
    task = mesh_task(tmp_path, _sphere_stl(25.4), elevation_deg=26.0)
    (obj,) = task.hand.objects
    assert isinstance(obj, MeshObjects) and obj.family == "part"
    points, normals, centres = enveloping_spheres(obj.scales, 26.0)
    # the icosphere stands on its lowest vertex's smooth surface: centre (0, 0, r)
    assert np.abs(obj.planned_points - points).max() < 5e-6
    assert np.abs(obj.centres - centres).max() < 5e-6
    assert np.allclose(obj.planned_normals, normals, atol=1e-12)
    (family,) = task.families
    assert np.allclose(family.points[[0, -1]], points[[0, -1]], atol=5e-6)
    # a straight strip, in finger 0's plane (a centre-line strip)
    assert np.all(family.points[:, 1] == 0.0)
    assert obj.sampled.sum() == 10 and len(obj.scales) == 37


def test_a_lift_family_moves_the_contact_up(tmp_path):
    task = mesh_task(tmp_path, _sphere_stl(12.7), scale=1.0, lift=[0.0, 1.0])
    (obj,) = task.hand.objects
    rise = obj.planned_points[:, 2] - obj.planned_points[0, 2]
    assert np.allclose(rise, obj.lifts) and np.isclose(obj.lifts[-1], 1.0)
    assert np.allclose(obj.planned_points[:, 0], 0.5 * math.cos(math.radians(20)), atol=5e-6)


def test_a_mesh_the_turn_changes_gets_a_strip_per_finger(tmp_path):
    box = trimesh.creation.box((30.0, 20.0, 40.0))  # 2-fold about z, not 3-fold
    task = mesh_task(tmp_path, box, elevation_deg=0.0)
    names = [f.name for f in task.families]
    assert names == ["part.finger0", "part.finger1", "part.finger2"]
    fingers = [o.finger for o in task.hand.objects]
    assert fingers == [0, 1, 2]
    # finger 0 meets the +x face square on (the box's face middle, its normal -x)
    o0 = task.hand.objects[0]
    x_face = 15.0 / 25.4 * o0.scales
    assert np.allclose(o0.planned_points[:, 0], x_face)
    assert np.allclose(o0.planned_normals, [-1.0, 0.0, 0.0])
    # finger 1 (at 120 deg) meets a vertical edge or corner of the turned box
    assert not np.allclose(task.hand.objects[1].planned_points, o0.planned_points)


def test_a_given_point_takes_the_objects_normal(tmp_path):
    e = math.radians(26.0)
    on_ball = [25.4 * math.cos(e), 0.0, 25.4 * math.sin(e)]  # mm, the file's frame
    by_support = mesh_task(tmp_path, _sphere_stl(25.4), elevation_deg=26.0).hand.objects[0]
    (tmp_path / "given").mkdir()
    given = mesh_task(tmp_path / "given", _sphere_stl(25.4), points=[on_ball])
    (obj,) = given.hand.objects
    assert np.abs(obj.planned_points - by_support.planned_points).max() < 1e-4
    assert np.degrees(np.abs(obj.planned_normals - by_support.planned_normals).max()) < 0.01
    assert np.all(given.families[0].points[:, 1] == 0.0)  # still a centre-line strip


def test_a_given_point_off_the_object_or_facing_away_is_refused(tmp_path):
    import pytest

    from shapecli.errors import TaskError

    with pytest.raises(TaskError) as info:
        mesh_task(tmp_path, _sphere_stl(25.4), points=[[30.0, 0.0, 0.0]])
    assert "hand.grasps[0].points[0]" in str(info.value)
    assert "from the object's surface" in str(info.value)
    with pytest.raises(TaskError) as info:
        mesh_task(tmp_path, _sphere_stl(25.4), points=[[-25.4, 0.0, 0.0]])
    assert "faces away from finger 0" in str(info.value)
    with pytest.raises(TaskError) as info:
        box = trimesh.creation.box((30.0, 20.0, 40.0))
        mesh_task(tmp_path, box, points=[[15.0, 0.0, 0.0]])
    assert "1 point(s) for 3 strip(s): expected one per finger" in str(info.value)
