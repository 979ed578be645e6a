"""The GLB scene closed on an outline object: the user's outline extruded as the object."""

import io
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from shapecli.cli import app
from shapecli.geometry.polygon import signed_distance

trimesh = pytest.importorskip("trimesh")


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
