"""The simulator's settings (sim/world.py): its physics (elliptic cone, impratio 10, stiff
contacts) against the closed forms of dry friction, and a task's `simulation:` section."""

import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from typer.testing import CliRunner  # noqa: E402

from shapecli.cli import app  # noqa: E402
from shapecli.config import design_part_model  # noqa: E402
from shapecli.sim.planar import PlanarGripper, planar_objects  # noqa: E402
from shapecli.sim.world import SimSettings, contact_params, new_spec  # noqa: E402
from tests.helpers import TASKS  # noqa: E402

SETTINGS = SimSettings()


def _box_slide(theta_deg: float, mu: float, seconds: float = 1.0) -> float:
    """How far (m) a 5 cm box on a plane tilted by theta slides in ``seconds``."""
    spec = new_spec(SETTINGS)
    th = math.radians(theta_deg)
    spec.option.gravity = [-9.81 * math.sin(th), 0.0, -9.81 * math.cos(th)]  # the plane tilted
    friction = [mu, 0.005, 0.0001]
    box = mujoco.mjtGeom.mjGEOM_BOX
    ground = dict(type=box, size=[1, 1, 0.05], pos=[0, 0, -0.05], friction=friction)
    spec.worldbody.add_geom(**ground, **contact_params(SETTINGS))
    body = spec.worldbody.add_body(pos=[0, 0, 0.025])
    body.add_freejoint()
    cube = dict(type=box, size=[0.025] * 3, mass=0.1, friction=friction)
    body.add_geom(**cube, **contact_params(SETTINGS))
    model = spec.compile()
    data = mujoco.MjData(model)
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return abs(float(data.qpos[0]))


@pytest.mark.parametrize("mu", [0.3, 0.8])
def test_a_box_slips_exactly_when_the_slope_exceeds_friction(mu):
    """tan(theta) > mu: the box slides (at (sin - mu cos) g it covers decimetres in a
    second); 2 deg below it stays (its creep under a millimetre)."""
    critical = math.degrees(math.atan(mu))
    assert _box_slide(critical - 2.0, mu) < 1e-3
    assert _box_slide(critical + 2.0, mu) > 0.05


def _pulled_disk(pull: float, squeeze: float, mu: float) -> float:
    """How far (m) a disk squeezed between two flat jaws (each pressed with ``squeeze``
    N) moves in 0.5 s pulled along the jaws with ``pull`` N (no gravity)."""
    spec = new_spec(SETTINGS)
    friction = [mu, 0.005, 0.0001]
    r = 0.03
    for side in (-1.0, 1.0):
        jaw = spec.worldbody.add_body(name=f"jaw{side:+.0f}", pos=[side * (r + 0.02), 0, 0])
        jaw.add_joint(
            name=f"slide{side:+.0f}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[-side, 0, 0]
        )
        plate = dict(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.01, 0.05, 0.05], mass=0.2)
        jaw.add_geom(**plate, friction=friction, **contact_params(SETTINGS))
        push = spec.add_actuator(target=f"slide{side:+.0f}", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        push.gainprm[0] = 1.0
    disk = spec.worldbody.add_body(name="disk")
    disk.add_freejoint()
    turn = [math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0]  # its axis along y
    shape = dict(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[r, 0.02], quat=turn, mass=0.05)
    disk.add_geom(**shape, friction=friction, **contact_params(SETTINGS))
    model = spec.compile()
    data = mujoco.MjData(model)
    data.ctrl[:] = squeeze
    body = model.body("disk").id
    for _ in range(int(0.2 / model.opt.timestep)):  # squeezed first
        mujoco.mj_step(model, data)
    start = data.xpos[body].copy()
    data.xfrc_applied[body, :3] = [0.0, 0.0, pull]
    for _ in range(int(0.5 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return float(np.linalg.norm(data.xpos[body] - start))


def test_a_squeezed_disk_holds_below_twice_mu_times_the_squeeze():
    """Two flat jaws pressing a disk with F each hold it against a pull below 2 mu F and
    let it go above (10 % either side)."""
    mu, force = 0.5, 10.0
    limit = 2 * mu * force
    assert _pulled_disk(0.9 * limit, force, mu) < 1e-3
    assert _pulled_disk(1.1 * limit, force, mu) > 0.05


def test_the_simulation_section_sets_what_simulate_does(shipped, tmp_path):
    """A task's `simulation` section travels in design.json and sets the settings (the
    command's options override it; a torque given one way replaces the other); the
    palm's friction is the palm-object pair's (MuJoCo's geom priority), a spring per
    finger with a stiffness; a task without the section writes no such key."""
    from shapecli.sim.planar import gripper_spec
    from shapecli.sim.world import settings_of

    assert "simulation" not in shipped.outcome("scale_invariant_gripper").design_dict
    section = {"friction": 0.8, "palm_friction": 0.3, "motor": {"stall_torque": 0.2}, "push": 2}
    settings = settings_of(section)
    assert (settings.friction, settings.palm, settings.stall_torque) == (0.8, 0.3, 0.2)
    assert settings.push_force == 2 and settings.grip_force == SimSettings.grip_force
    overridden = settings_of(section, grip_force=3.0, friction=0.4, palm_friction=0.4)
    assert math.isnan(overridden.stall_torque) and overridden.grip_force == 3.0
    assert overridden.palm == 0.4
    design = shipped.outcome("scale_invariant_gripper").design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    disk = planar_objects(design)[0]
    model = gripper_spec(gripper, disk, settings, 0.2).compile()
    palm, obj = model.geom("palm").id, model.geom("object").id
    assert model.geom_priority[palm] > model.geom_priority[obj]
    assert model.geom_friction[palm][0] == 0.3 and model.geom_friction[obj][0] == 0.8
    sprung = gripper_spec(gripper, disk, settings, 0.2, stiffness=1.0).compile()
    assert sprung.ntendon == 2 and sprung.njnt == 4  # two springs from the motor's shaft
    # the section in a task file: design.json keeps it, a bad value is the file's error
    text = (TASKS / "scale_invariant_gripper.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text + "simulation:\n  motor: {grip: 2, stall_torque: 1}\n")
    result = CliRunner().invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2
    assert f"{bad}:" in result.stderr and "simulation.motor" in result.stderr
    assert "grip or stall_torque" in result.stderr
