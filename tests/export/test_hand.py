"""A hand's exports (export/hand.py): the finger and the assembly are solids; the GLB
scene closed on a user's mesh has every finger at its first contact and the mesh's instance
as its object."""

from __future__ import annotations

import io

import numpy as np
import pytest

from shapecli.cli import app
from shapecli.design.file import read_design
from shapecli.export.glb import Y_UP_FROM_Z_UP
from tests.helpers import small_mesh_hand_design

pygltflib = pytest.importorskip("pygltflib")


@pytest.mark.slow
def test_finger_and_hand_meshes_are_solids(mlab_synth):
    import trimesh

    out, _ = mlab_synth
    finger = trimesh.load(out / "mlab-hand.stl")
    assert finger.is_watertight and finger.is_winding_consistent and finger.volume > 0
    hand = trimesh.load(out / "mlab-hand-assembly.stl")
    bodies = hand.split(only_watertight=False)
    assert len(bodies) == 4  # three fingers and the palm
    palm = np.pi * 2.0**2 * 0.25 * 25.4**3  # a 2 in disk 0.25 in thick; meshes in mm
    assert hand.volume == pytest.approx(3 * finger.volume + palm, rel=2e-3)
    for fam in ("enveloping", "cylinders", "fingertip", "pinch", "lying"):
        assert (out / f"mlab-hand-{fam}.png").read_bytes()[:4] == b"\x89PNG"


@pytest.fixture(scope="module")
def mesh_hand(tmp_path_factory):
    """A small hand design enveloping the user's mesh
    (:func:`tests.helpers.small_mesh_hand_design`),
    synthesised once for this module."""
    return small_mesh_hand_design(tmp_path_factory.mktemp("mesh-hand"))


def _node_points(gltf, node) -> np.ndarray:
    """A glTF node's vertex positions (its one primitive's), read from the binary chunk and
    moved by the node's own transform (matrix, or translation, rotation and scale)."""
    (primitive,) = gltf.meshes[node.mesh].primitives
    accessor = gltf.accessors[primitive.attributes.POSITION]
    view = gltf.bufferViews[accessor.bufferView]
    start = (view.byteOffset or 0) + (accessor.byteOffset or 0)
    assert accessor.componentType == pygltflib.FLOAT and accessor.type == "VEC3"
    points = np.frombuffer(gltf.binary_blob(), np.float32, 3 * accessor.count, start)
    points = points.reshape(-1, 3).astype(float)
    if node.matrix:
        M = np.asarray(node.matrix, dtype=float).reshape(4, 4).T  # column-major
        return points @ M[:3, :3].T + M[:3, 3]
    if node.scale:
        points = points * np.asarray(node.scale)
    if node.rotation:
        x, y, z, w = node.rotation
        R = np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )
        points = points @ R.T
    if node.translation:
        points = points + np.asarray(node.translation)
    return points


@pytest.mark.slow
def test_the_hand_scene_closed_on_a_mesh_has_its_instance_and_every_finger_on_it(
    mesh_hand, runner, tmp_path
):
    """``--closed-on K`` of a mesh row (the sampled first, middle and last): the node
    ``object`` (its own mesh and material) is the row's instance (design.json's mesh at its
    scale and lift, in W) in metres, turned to glTF's +Y up: its vertices (count, bounds,
    each one) as pygltflib reads them; in trimesh's reading every finger touches it at its
    first contact (within the finger mesh's facets) and none enters it."""
    import trimesh

    _, _, path = mesh_hand
    design = read_design(path)
    sampled = [c for c in design.contacts if c.kind == "mesh" and c.sampled]
    for row in (sampled[0], sampled[len(sampled) // 2], sampled[-1]):
        out = tmp_path / str(row.index)
        args = ["export", str(path), "--glb", "--closed-on", str(row.index), "--out", str(out)]
        result = runner.invoke(app, args)
        assert result.exit_code == 0, result.output
        data = (out / "mesh-hand.glb").read_bytes()
        instance = design.mesh_object(row)
        expected = instance.vertices * 0.0254 @ Y_UP_FROM_Z_UP.T  # inches -> m, Y up

        gltf = pygltflib.GLTF2.load_from_bytes(data)
        nodes = {n.name: n for n in gltf.nodes if n.mesh is not None}
        assert set(nodes) == {"finger-0", "finger-1", "finger-2", "palm", "object"}
        node = nodes["object"]
        (primitive,) = gltf.meshes[node.mesh].primitives
        assert gltf.materials[primitive.material].name == "object"
        assert primitive.attributes.NORMAL is not None
        points = _node_points(gltf, node)
        assert len(points) == len(instance.vertices)  # a smooth ball: no crease split
        assert points.min(0) == pytest.approx(expected.min(0), abs=1e-7)
        assert points.max(0) == pytest.approx(expected.max(0), abs=1e-7)
        nearest = np.min(np.linalg.norm(points[:, None] - expected[None], axis=2), axis=1)
        assert nearest.max() <= 1e-7  # every vertex one of the instance's (float32)

        scene = trimesh.load(io.BytesIO(data), file_type="glb")
        obj = scene.geometry["object"]
        assert len(obj.vertices) == len(instance.vertices)
        assert obj.volume == pytest.approx(instance.volume * 0.0254**3, rel=1e-5)
        for name in ("finger-0", "finger-1", "finger-2"):
            depth = trimesh.proximity.signed_distance(obj, scene.geometry[name].vertices)
            # inside is positive: no vertex enters; the nearest within the finger's facets
            assert depth.max() <= 1e-6, (row.index, name, depth.max())
            assert depth.max() >= -5e-5, (row.index, name, depth.max())
