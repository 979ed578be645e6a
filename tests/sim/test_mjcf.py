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


@pytest.mark.slow
def test_a_hands_mesh_object_is_in_its_mjcf_as_its_convex_pieces(mesh_hands, tmp_path, monkeypatch):
    """`shapecli export --mjcf` of a hand designed for the user's mesh (a peanut: not
    convex, cut by CoACD) writes its first sampled object as simulate builds it: a free
    body 'object' of mesh geoms (its pieces, written into the file as mesh assets), of the
    object's mass, where the check put it. MuJoCo loads the file alone; from its keyframe
    'open' (the fingers open) nothing overlaps, the object rests on the palm, and the motor
    closes the fingers onto it."""
    import mujoco

    from shapecli.sim.hand import hand_objects

    monkeypatch.setenv("SHAPECLI_CACHE", str(tmp_path / "cache"))
    design = mesh_hands("peanut")
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["export", str(path), "--mjcf"])
    assert result.exit_code == 0, result.output
    xml = (tmp_path / f"{design['name']}.xml").read_text()
    assert "body 'object'" in xml and "convex pieces" in xml
    model = mujoco.MjModel.from_xml_string(xml)
    first = next(o for o in hand_objects(design) if o["kind"] == "mesh")
    body = model.body("object").id
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body]
    assert len(geoms) == len(first["mesh"]["pieces"]) >= 2
    assert all(model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH for g in geoms)
    assert abs(model.body_mass[body] - 0.05) < 1e-12 and model.nkey == 1
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    assert np.allclose(data.xpos[body], np.asarray(first["center"]) * 0.0254, atol=1e-9)
    assert all(c.dist > -1e-5 for c in data.contact[: data.ncon])
    data.ctrl[0] = model.actuator_ctrlrange[0][1]
    for _ in range(1500):
        mujoco.mj_step(model, data)
    touching = {
        int(model.geom_bodyid[g])
        for c in data.contact[: data.ncon]
        for g in c.geom
        if g not in geoms
    }
    assert {model.body(f"finger{k}").id for k in range(3)} <= touching, touching
    assert data.xpos[body][2] > 0.0  # still on the palm
