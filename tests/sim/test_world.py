"""The simulator's physics with shapecli's settings (sim/world.py: elliptic cone, impratio
10, stiff contacts), against the closed forms of dry friction."""

import math

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from shapecli.sim.world import SimSettings, contact_params, new_spec  # noqa: E402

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
