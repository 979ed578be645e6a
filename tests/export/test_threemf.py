"""Mesh exports opened as a maker's tools open them: the 3MF by lib3mf (the 3MF
consortium's library: its unit and size as a slicer reads them), the STL as a slicer reads it
(millimetres), the GLB by pygltflib (glTF's +Y up, metres, normals, a material per part)."""

import io
import json

import numpy as np
import pytest
import trimesh

from shapecli.cli import app

lib3mf = pytest.importorskip("lib3mf")
pygltflib = pytest.importorskip("pygltflib")

# the shipped MLab finger's box in millimetres (2.0837 x 0.8 x 3.5078 in)
MLAB_FINGER_MM = (52.926, 20.32, 89.097)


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


def _gltf_meshes(data: bytes):
    """{node name: (positions, normals, material name)} as pygltflib reads the GLB."""
    gltf = pygltflib.GLTF2.load_from_bytes(data)
    blob = gltf.binary_blob()

    def array(index):
        accessor = gltf.accessors[index]
        view = gltf.bufferViews[accessor.bufferView]
        start = (view.byteOffset or 0) + (accessor.byteOffset or 0)
        assert accessor.componentType == pygltflib.FLOAT and accessor.type == "VEC3"
        return np.frombuffer(blob, np.float32, 3 * accessor.count, start).reshape(-1, 3)

    out = {}
    for node in gltf.nodes:
        if node.mesh is None:
            continue
        (primitive,) = gltf.meshes[node.mesh].primitives
        assert primitive.attributes.NORMAL is not None, node.name
        material = gltf.materials[primitive.material]
        out[node.name] = (
            array(primitive.attributes.POSITION),
            array(primitive.attributes.NORMAL),
            material.name,
        )
    return out


def _upward_faces(points, normals):
    """The vertices on the palm's upper face: the highest y, and their normals."""
    top = points[:, 1] >= points[:, 1].max() - 1e-6
    return normals[top]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["mlab_hand.resolved", "scale_invariant_gripper"])
def test_the_glb_stands_in_gltf_frame_with_normals(name, shipped, runner, tmp_path):
    folder, _ = shipped.synth(name)
    _export(runner, folder, tmp_path, "--glb")
    design = json.loads((folder / "design.json").read_text())
    meshes = _gltf_meshes((tmp_path / f"{design['name']}.glb").read_bytes())
    palm, palm_normals, material = meshes["palm"]
    assert material == "palm"
    up = _upward_faces(palm, palm_normals) @ [0.0, 1.0, 0.0]
    # the palm's upper face faces +Y: its vertices are there once with the face's normal
    # and once more for each side face they belong to (split along the creases)
    assert np.sum(up > 1 - 1e-6) >= 3 and np.all(up > -1e-6)
    for label, (points, normals, material) in meshes.items():
        assert np.allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-5), label
        if label.startswith("finger"):
            assert material == "finger"
            # every finger rises above the palm's face
            assert points[:, 1].max() > palm[:, 1].max() + 0.01
    # each vertex normal points out of the solid: for a closed finger, the mean of
    # position . normal (from the centroid) is positive
    points, normals, _ = meshes["finger-0"]
    assert np.mean(np.einsum("ij,ij->i", points - points.mean(0), normals)) > 0


@pytest.mark.slow
def test_the_hand_glb_is_the_stl_turned_to_y_up(shipped, runner, tmp_path):
    folder, _ = shipped.synth("mlab_hand.resolved")
    _export(runner, folder, tmp_path, "--glb", "--stl")
    points = _gltf_meshes((tmp_path / "mlab-hand.glb").read_bytes())["finger-0"][0]
    stl = trimesh.load(io.BytesIO((tmp_path / "mlab-hand.stl").read_bytes()), file_type="stl")
    lo, hi = stl.bounds * 1e-3  # mm -> m; W's (x, y, z) is glTF's (x, -z, y)
    assert points.min(0) == pytest.approx([lo[0], lo[2], -hi[1]], abs=1e-7)
    assert points.max(0) == pytest.approx([hi[0], hi[2], -lo[1]], abs=1e-7)


def test_every_registered_planar_format_has_a_writer():
    from shapecli.export import EXPORTERS, PLANAR_FORMATS
    from shapecli.formats import FORMATS, file_units

    assert set(EXPORTERS) | {"glb"} == set(PLANAR_FORMATS)  # the scene: export_files's
    assert file_units("a.stl", "in") == "mm" and file_units("a.stl", "in", "in") == "in"
    assert file_units("a.step", "in") == "in" and file_units("a.glb", "in", "mm") == "m"
    assert file_units("a-meshes/finger0.stl", "mm") == "m" and file_units("a.png", "mm") is None
    assert {f.units for f in FORMATS.values()} == {"mesh", "design", "metres"}
