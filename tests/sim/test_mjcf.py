"""`shapecli export --mjcf` of a gripper (sim/mjcf.py): the model loads in MuJoCo and grasps
as simulate does."""

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from shapecli.cli import app  # noqa: E402
from shapecli.config import design_part_model  # noqa: E402
from shapecli.sim.planar import PlanarGripper, planar_objects  # noqa: E402


def test_the_mjcf_export_loads_and_grasps_as_simulate_does(shipped, tmp_path):
    """`shapecli export --mjcf`: the model loads in MuJoCo with the palm, both fingers on
    joints limited to the design's travel (ended where the fingers meet, short of its end)
    and one motor; with a disk added where the design plans one (W is the palm body's
    frame), the motor closes the fingers onto it (both touch it)."""
    import mujoco

    design = shipped.outcome("scale_invariant_gripper").design_dict
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["export", str(path), "--mjcf"])
    assert result.exit_code == 0, result.output
    xml = (tmp_path / f"{design['name']}.xml").read_text()
    model = mujoco.MjModel.from_xml_string(xml)
    assert model.njnt == 2 and model.nu == 1
    lo, hi = (math.radians(v) for v in design["mechanism"]["travel_deg"])
    stop = PlanarGripper.of(design, design_part_model(design)).limits[1]
    assert abs(model.jnt_range[0][0] - lo) < 1e-5 and abs(model.jnt_range[0][1] - stop) < 1e-5
    assert stop < hi
    spec = mujoco.MjSpec.from_string(xml)
    disk = planar_objects(design)[10]
    turn = np.zeros(9)  # the palm's body carries W: the disk placed in it, in the world
    mujoco.mju_quat2Mat(turn, model.body("palm").quat)
    where = turn.reshape(3, 3) @ [disk["center"][0] * 1e-3, disk["center"][1] * 1e-3, 4e-3]
    body = spec.worldbody.add_body(pos=where.tolist(), quat=model.body("palm").quat.tolist())
    body.add_freejoint()
    body.add_geom(
        name="disk",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[disk["radius"] * 1e-3, 3e-3],
        mass=0.05,
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[:2] = lo
    data.ctrl[0] = model.actuator_ctrlrange[0][1]
    for _ in range(2000):
        mujoco.mj_step(model, data)
    geom = model.geom("disk").id
    touching = {
        int(model.geom_bodyid[g]) for c in data.contact[: data.ncon] for g in c.geom if g != geom
    }
    assert {model.body("finger0").id, model.body("finger1").id} <= touching
