"""The GLB scene (export/glb.py): in glTF's frame with normals, a gripper's and a
hand's parts, closed on an object."""

import io
import json

import numpy as np
import pytest
import trimesh
from typer.testing import CliRunner

from shapecli.cli import app
from shapecli.export.glb import Y_UP_FROM_Z_UP
from shapecli.geometry.polygon import signed_distance
from tests.helpers import read_glb

pygltflib = pytest.importorskip("pygltflib")


def _export(runner, folder, out, *flags):
    result = runner.invoke(app, ["export", str(folder / "design.json"), "--out", str(out), *flags])
    assert result.exit_code == 0, result.output
    return {p.name: p.read_bytes() for p in out.iterdir()}


def test_a_gripper_scene_has_both_fingers_and_the_palm(shipped, runner, tmp_path):
    folder, _ = shipped.synth("scale_invariant_gripper")
    files = _export(runner, folder, tmp_path, "--glb")
    assert set(files) == {"scale-invariant-gripper.glb"}
    nodes = read_glb(files["scale-invariant-gripper.glb"])
    assert set(nodes) == {"finger-0", "finger-1", "palm"}
    (lo0, hi0), (lo1, hi1) = nodes["finger-0"], nodes["finger-1"]
    axis = json.loads((folder / "design.json").read_text())["gripper"]["axis_x"] * 1e-3
    # finger 1 is finger 0 mirrored about the gripper's axis
    assert lo1[0] == pytest.approx(2 * axis - hi0[0], abs=1e-9)
    assert np.allclose([lo1[1], hi1[1]], [lo0[1], hi0[1]], atol=1e-9)


def test_the_scene_closed_on_an_object_shows_the_finger_touching_it(shipped, runner, tmp_path):
    folder, _ = shipped.synth("scale_invariant_gripper")
    design = json.loads((folder / "design.json").read_text())
    k = 5
    files = _export(runner, folder, tmp_path, "--glb", "--closed-on", str(k))
    scene = trimesh.load(io.BytesIO(files["scale-invariant-gripper.glb"]), file_type="glb")
    assert set(scene.geometry) == {"finger-0", "finger-1", "palm", "object"}
    obj = [o for t in design["targets"] for o in t["objects"]][k]
    centre, r = np.asarray(obj["center"]) * 1e-3, obj["radius"] * 1e-3
    for name in ("finger-0", "finger-1"):  # both fingers touch the disk, neither enters it
        xy = scene.geometry[name].vertices[:, :2]
        gap = np.linalg.norm(xy - centre, axis=1) - r
        assert gap.min() >= -1e-7 and gap.min() <= 1e-5  # metres (float32 vertices)
    bad = runner.invoke(
        app, ["export", str(folder / "design.json"), "--glb", "--closed-on", "9999"]
    )
    assert bad.exit_code == 2 and "is not an object of this design" in bad.stderr


@pytest.mark.slow
def test_the_hand_scene_closed_on_a_sphere_has_every_finger_touching_it(shipped, runner, tmp_path):
    folder, _ = shipped.synth("mlab_hand.resolved")
    design = json.loads((folder / "design.json").read_text())
    checks = design["checks"]["first_contact"]
    k = next(i for i, c in enumerate(checks) if c["type"] == "sphere")
    files = _export(runner, folder, tmp_path, "--glb", "--closed-on", str(k))
    scene = trimesh.load(io.BytesIO(files["mlab-hand.glb"]), file_type="glb")
    centre = Y_UP_FROM_Z_UP @ np.asarray(checks[k]["center"]) * 0.0254  # glTF's Y-up
    r = checks[k]["radius"] * 0.0254
    for name in ("finger-0", "finger-1", "finger-2"):
        gap = np.linalg.norm(scene.geometry[name].vertices - centre, axis=1) - r
        assert -1e-7 <= gap.min() <= 1e-5  # metres: touching, not entering
    pinch = next(i for i, c in enumerate(checks) if c["type"] == "prism")
    args = ["export", str(folder / "design.json"), "--glb", "--closed-on", str(pinch)]
    refused = runner.invoke(app, args)
    assert refused.exit_code == 2 and "not on the hand's axis" in refused.stderr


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


# the GLB scene closed on an outline object: the user's outline extruded as the object


def test_the_scene_closed_on_a_nut_has_the_nut_extruded_as_its_object(shipped, tmp_path):
    """outline_gripper, closed on its object 20: the node ``object`` is the nut's hexagon
    (its design.json vertices, m) extruded through the part's thickness (z 0 .. 6 mm), its
    volume the hexagon's area x that; both fingers touch it, neither enters it."""
    folder, _ = shipped.synth("outline_gripper.resolved")
    design = json.loads((folder / "design.json").read_text())
    k = 20
    result = CliRunner().invoke(
        app,
        ["export", str(folder / "design.json"), "--out", str(tmp_path), "--glb"]
        + ["--closed-on", str(k)],
    )
    assert result.exit_code == 0, result.output
    glb = (tmp_path / "outline-gripper.glb").read_bytes()
    scene = trimesh.load(io.BytesIO(glb), file_type="glb")
    assert set(scene.geometry) == {"finger-0", "finger-1", "palm", "object"}
    obj = [o for t in design["targets"] for o in t["objects"]][k]
    hexagon = np.asarray(obj["vertices"]) * 1e-3
    mesh = scene.geometry["object"]
    xy, z = mesh.vertices[:, :2], mesh.vertices[:, 2]
    nearest = np.min(np.linalg.norm(xy[:, None] - hexagon[None], axis=2), axis=1)
    assert nearest.max() <= 1e-8  # every vertex a corner of the outline (float32)
    assert np.allclose(np.unique(np.round(z, 9)), [0.0, 6e-3])
    corners = {tuple(np.round(p, 8)) for p in xy}
    assert corners == {tuple(np.round(p, 8)) for p in hexagon}
    x, y = hexagon[:, 0], hexagon[:, 1]
    area = 0.5 * abs(x @ np.roll(y, -1) - y @ np.roll(x, -1))
    assert abs(mesh.volume) == pytest.approx(area * 6e-3, rel=1e-5)
    # the fingers at the object's first contact touch it (within float32), not enter it
    for name in ("finger-0", "finger-1"):
        gap, _, _ = signed_distance(scene.geometry[name].vertices[:, :2], hexagon)
        assert -1e-7 <= gap.min() <= 1e-5  # metres
