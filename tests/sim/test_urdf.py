"""`shapecli export --urdf` of a gripper (sim/urdf.py), read back by yourdfpy: joints,
masses, convex collision pieces."""

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from shapecli.cli import app  # noqa: E402
from shapecli.config import design_part_model  # noqa: E402
from shapecli.sim.planar import PlanarGripper  # noqa: E402
from shapecli.sim.world import SimSettings  # noqa: E402


@pytest.mark.slow
def test_the_urdf_export_loads_with_its_meshes_masses_and_convex_collision(shipped, tmp_path):
    """`shapecli export --urdf`, read back by yourdfpy: both finger joints limited to the
    travel (finger 1 mimics finger 0), each finger's mass PLA's density times its plate's
    volume (the part's area x thickness, in metres), its collision pieces convex and
    together exactly the plate's outline extruded (its bore, which no object reaches,
    filled)."""
    import trimesh
    import yourdfpy

    from shapecli.design.part import part_for_design

    design = shipped.outcome("scale_invariant_gripper").design_dict
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["export", str(path), "--urdf"])
    assert result.exit_code == 0, result.output
    robot = yourdfpy.URDF.load(str(tmp_path / f"{design['name']}.urdf"))
    joints = {j.name: j for j in robot.robot.joints if j.type != "fixed"}
    lo = math.radians(design["mechanism"]["travel_deg"][0])
    hi = PlanarGripper.of(design, design_part_model(design)).limits[1]  # the fingers meet
    for joint in joints.values():
        assert joint.limit.lower == pytest.approx(lo) and joint.limit.upper == pytest.approx(hi)
    assert joints["finger1.joint"].mimic.joint == "finger0.joint"
    part, _ = part_for_design(design, design_part_model(design))
    volume = part.area * part.thickness * 1e-9  # mm^3 -> m^3
    links = {link.name: link for link in robot.robot.links}
    for name in ("finger0", "finger1"):
        link = links[name]
        assert link.inertial.mass == pytest.approx(SimSettings().density * volume, rel=1e-6)
        pieces = [
            trimesh.load(tmp_path / c.geometry.mesh.filename, force="mesh") for c in link.collisions
        ]
        assert all(p.is_convex for p in pieces)
        outline = sum(max(_area(p), 0.0) for p in part.polygons)  # the bore is filled
        assert sum(p.volume for p in pieces) == pytest.approx(
            outline * part.thickness * 1e-9, rel=1e-6
        )


def _area(p) -> float:
    x, y = np.asarray(p, dtype=float).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
