"""Mesh files read into the task's units (config/mesh_file.py): STL, OBJ and PLY round trips,
units, repairs, and refusals located at the task file's element."""

import numpy as np
import pytest

from shapecli.config.mesh_file import read_mesh
from shapecli.errors import TaskError

trimesh = pytest.importorskip("trimesh")

WHERE = "hand.grasps[2].object.mesh"


@pytest.mark.parametrize("suffix", [".stl", ".obj", ".ply"])
def test_round_trip(tmp_path, suffix):
    torus = trimesh.creation.torus(10.0, 3.0)
    path = tmp_path / f"torus{suffix}"
    torus.export(path)
    mesh = read_mesh(path, None, "mm", WHERE)
    assert mesh.repairs == ()
    assert len(mesh.faces) == len(torus.faces)
    # STL stores float32: the volume to its precision
    assert mesh.volume == pytest.approx(torus.volume, rel=1e-6)
    assert np.allclose(mesh.centroid, torus.center_mass, atol=1e-5)


@pytest.mark.parametrize("suffix", [".stl", ".obj", ".ply"])
def test_a_cube_of_25_4_mm_is_1_in(tmp_path, suffix):
    path = tmp_path / f"cube{suffix}"
    trimesh.creation.box((25.4, 25.4, 25.4)).export(path)
    mesh = read_mesh(path, "mm", "in", WHERE)
    assert mesh.volume == pytest.approx(1.0, rel=1e-6)
    assert np.allclose(np.ptp(mesh.vertices, axis=0), 1.0, rtol=1e-6)
    # no units given: an STL's numbers are the task's
    assert read_mesh(path, None, "mm", WHERE).volume == pytest.approx(25.4**3, rel=1e-6)
    assert read_mesh(tmp_path / f"cube{suffix}", "in", "mm", WHERE).volume == pytest.approx(
        (25.4**3) ** 2, rel=1e-6
    )


def test_a_hole_is_filled_and_said(tmp_path):
    sphere = trimesh.creation.icosphere(subdivisions=2)
    holed = trimesh.Trimesh(sphere.vertices, sphere.faces[1:], process=False)
    assert not holed.is_watertight
    path = tmp_path / "holed.ply"
    holed.export(path)
    mesh = read_mesh(path, None, "mm", WHERE)
    assert any("filled holes" in r for r in mesh.repairs)
    assert mesh.volume == pytest.approx(sphere.volume, rel=1e-6)  # PLY: float32


def test_inward_faces_are_turned_and_said(tmp_path):
    box = trimesh.creation.box((1.0, 2.0, 3.0))
    inward = trimesh.Trimesh(box.vertices, box.faces[:, ::-1], process=False)
    path = tmp_path / "inward.obj"
    inward.export(path)
    mesh = read_mesh(path, None, "mm", WHERE)
    assert mesh.volume == pytest.approx(6.0)
    assert any("outward" in r for r in mesh.repairs)


def _refusal(path, units=None, task_units="mm") -> str:
    with pytest.raises(TaskError) as info:
        read_mesh(path, units, task_units, WHERE, source="task.yaml")
    (issue,) = info.value.issues
    assert issue.path == WHERE
    assert str(path) in issue.message
    # rendered as every task error is: FILE: PATH: message
    assert str(info.value).startswith(f"task.yaml: {WHERE}: mesh file '{path}': ")
    return issue.message


def test_an_open_sheet_is_refused(tmp_path):
    path = tmp_path / "sheet.stl"
    trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], process=False).export(path)
    message = _refusal(path)
    assert "not a closed surface" in message


def test_a_missing_file_and_unknown_units_are_refused(tmp_path):
    assert "no such file" in _refusal(tmp_path / "nothing.stl")
    path = tmp_path / "cube.stl"
    trimesh.creation.box((1.0, 1.0, 1.0)).export(path)
    assert "unknown units 'cm'" in _refusal(path, units="cm")
    assert "unknown task units 'ft'" in _refusal(path, task_units="ft")


def test_not_a_mesh_and_no_volume_are_refused(tmp_path):
    text = tmp_path / "notes.stl"
    text.write_text("solid nothing\nendsolid nothing\n")
    assert "holds no triangles" in _refusal(text)
    other = tmp_path / "cube.step"
    other.write_text("ISO-10303-21;")
    assert "not a mesh format" in _refusal(other)
    # a closed but flat "solid": a tetrahedron with its four corners in one plane
    flat = trimesh.Trimesh(
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]],
        [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]],
        process=False,
    )
    assert flat.is_watertight
    path = tmp_path / "flat.ply"
    flat.export(path)
    assert "encloses no volume" in _refusal(path)
