"""The 3MF export (export/threemf.py) opened as a maker's tools open it: by lib3mf (the 3MF
consortium's library: its unit and size as a slicer reads them), beside the STL as a slicer
reads it (millimetres); a gripper's parts named."""

import json

import numpy as np
import pytest
import trimesh

from shapecli.cli import app

lib3mf = pytest.importorskip("lib3mf")

# the shipped MLab finger's box in millimetres (2.1433 x 0.8 x 3.7673 in)
MLAB_FINGER_MM = (54.441, 20.32, 95.690)


def _export(runner, folder, out, *flags):
    result = runner.invoke(app, ["export", str(folder / "design.json"), "--out", str(out), *flags])
    assert result.exit_code == 0, result.output
    return result.stdout


def read_3mf(path):
    """(unit name, {object name: its vertices}) as lib3mf reads the file."""
    wrapper = lib3mf.get_wrapper()
    model = wrapper.CreateModel()
    reader = model.QueryReader("3mf")
    reader.ReadFromFile(str(path))
    assert reader.GetWarningCount() == 0
    objects = {}
    meshes = model.GetMeshObjects()
    while meshes.MoveNext():
        mesh = meshes.GetCurrentMeshObject()
        assert mesh.IsManifoldAndOriented()
        objects[mesh.GetName()] = np.array([v.Coordinates[0:3] for v in mesh.GetVertices()])
    return lib3mf.ModelUnit(model.GetUnit()).name, objects


def _box(vertices):
    return np.ptp(vertices, axis=0)


@pytest.mark.slow
def test_a_slicer_reads_the_inch_finger_in_millimetres(shipped, runner, tmp_path):
    folder, stdout = shipped.synth("mlab_hand.resolved")
    assert "mlab-hand.stl (mm)" in stdout and "mlab-hand.step (inches)" in stdout
    printed = _export(runner, folder, tmp_path, "--stl", "--3mf")
    assert "mlab-hand.3mf (mm)" in printed
    unit, objects = read_3mf(tmp_path / "mlab-hand.3mf")
    assert unit == "MilliMeter" and set(objects) == {"finger-0"}
    assert _box(objects["finger-0"]) == pytest.approx(MLAB_FINGER_MM, abs=0.01)
    stl = trimesh.load(tmp_path / "mlab-hand.stl")
    assert stl.extents == pytest.approx(MLAB_FINGER_MM, abs=0.01)
    unit, parts = read_3mf(tmp_path / "mlab-hand-assembly.3mf")
    assert unit == "MilliMeter" and set(parts) == {"finger-0", "finger-1", "finger-2", "palm"}
    assert np.allclose(parts["finger-0"], objects["finger-0"])


@pytest.mark.slow
def test_a_3mf_in_inches_says_so(shipped, runner, tmp_path):
    folder, _ = shipped.synth("mlab_hand.resolved")
    printed = _export(runner, folder, tmp_path, "--stl", "--3mf", "--units", "in")
    assert "mlab-hand.3mf (inches)" in printed and "mlab-hand.stl (inches)" in printed
    unit, objects = read_3mf(tmp_path / "mlab-hand.3mf")
    assert unit == "Inch"
    assert _box(objects["finger-0"]) * 25.4 == pytest.approx(MLAB_FINGER_MM, abs=0.01)


def test_the_gripper_3mf_names_its_parts_and_writes_the_same_bytes(shipped, runner, tmp_path):
    folder, _ = shipped.synth("scale_invariant_gripper")
    for out in (tmp_path / "a", tmp_path / "b"):
        _export(runner, folder, out, "--3mf")
    first = (tmp_path / "a" / "scale-invariant-gripper.3mf").read_bytes()
    assert first == (tmp_path / "b" / "scale-invariant-gripper.3mf").read_bytes()
    unit, parts = read_3mf(tmp_path / "a" / "scale-invariant-gripper-assembly.3mf")
    assert unit == "MilliMeter" and set(parts) == {"finger-0", "finger-1", "palm"}
    _, single = read_3mf(tmp_path / "a" / "scale-invariant-gripper.3mf")
    assert set(single) == {"finger-0"}
    assert np.allclose(single["finger-0"], parts["finger-0"])
    design = json.loads((folder / "design.json").read_text())
    thickness = design["export"]["part"]["thickness"]
    assert _box(parts["palm"])[2] == pytest.approx(thickness)


def test_a_one_part_3mf_is_named_for_the_design(shipped, runner, tmp_path):
    folder, _ = shipped.synth("climbing_cam")
    _export(runner, folder, tmp_path, "--3mf")
    unit, objects = read_3mf(tmp_path / "climbing-cam.3mf")
    assert unit == "MilliMeter" and set(objects) == {"climbing-cam"}
