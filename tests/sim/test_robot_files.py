"""The exported robot files (`shapecli export --mjcf --urdf`) as a user builds on them: an
object with MuJoCo's default collision bits lands on the palm under the file's own
gravity, the motor drives each joint into its stop and no further, a gripper's joint stops
where its finger first meets the palm or the other finger (a hand's file says where its
fingers meet), and the URDF agrees with the MJCF (limits, masses, frames) and with the
assembly's palm."""

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

# every test here needs an exported design (a hand's takes seconds)
pytestmark = pytest.mark.slow

mujoco = pytest.importorskip("mujoco")
yourdfpy = pytest.importorskip("yourdfpy")

from shapecli.cli import app  # noqa: E402
from shapecli.sim.world import SimSettings  # noqa: E402

GRIPPER, CAM, HAND = "scale_invariant_gripper", "climbing_cam", "mlab_hand.resolved"
# driven into its stop, a joint may run past it by at most this (MuJoCo's limits are soft)
OVERSHOOT = math.radians(0.5)
# two solids overlap when their intersection exceeds a cube of 10 um: the meshes' float32
# vertices (binary STL) are rounded to ~1e-9 m, their booleans' slivers far below it, and
# a finger turned 1e-3 rad past its first contact overlaps by 4e-11 m^3 or more
OVERLAP_M3 = 1e-15
BOX = mujoco.mjtGeom.mjGEOM_BOX


@pytest.fixture(scope="module")
def exported(shipped, tmp_path_factory):
    """name -> (design, folder): the shipped design exported once as MJCF and URDF."""
    cache: dict = {}

    def get(name: str):
        if name not in cache:
            design = shipped.outcome(name).design_dict
            out = tmp_path_factory.mktemp(name.replace(".", "-"))
            path = out / "design.json"
            path.write_text(json.dumps(design))
            result = CliRunner().invoke(app, ["export", str(path), "--mjcf", "--urdf"])
            assert result.exit_code == 0, result.output
            cache[name] = design, out
        return cache[name]

    return get


def _spec(exported, name: str):
    design, out = exported(name)
    return mujoco.MjSpec.from_file(str(out / f"{design['name']}.xml"))


def _open(model, data) -> None:
    """Every finger joint (and the motor's shaft) at the lower end of its range, the motor
    commanded to open."""
    for j in range(model.njnt):
        if model.jnt_type[j] in (mujoco.mjtJoint.mjJNT_HINGE, mujoco.mjtJoint.mjJNT_SLIDE):
            data.qpos[model.jnt_qposadr[j]] = model.jnt_range[j][0]
    data.ctrl[0] = model.actuator_ctrlrange[0][0]
    mujoco.mj_forward(model, data)


def _palm_top(model, data) -> tuple[np.ndarray, np.ndarray]:
    """The centre of the palm geom's top face and its outward normal, in the world: a
    planar gripper's box's +y side (W's +y), the hand's disk's +z face."""
    g = model.geom("palm").id
    up = data.geom_xmat[g].reshape(3, 3)[:, 1 if model.geom_type[g] == BOX else 2]
    return data.geom_xpos[g] + model.geom_size[g][1] * up, up


def _drop_ball(spec, where, radius: float = 0.01, seconds: float = 1.0):
    """A default sphere (no contact bits, no mass: MuJoCo's defaults) dropped from 2 cm
    above ``where`` onto the opened fingers' palm; the model, data and its body."""
    ball = spec.worldbody.add_body(name="ball", pos=[where[0], where[1], where[2] + 0.02])
    ball.add_freejoint()
    ball.add_geom(name="ball", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[radius])
    model = spec.compile()
    data = mujoco.MjData(model)
    _open(model, data)
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
    return model, data, model.body("ball").id


@pytest.mark.parametrize("name", [GRIPPER, HAND])
def test_a_default_sphere_dropped_on_the_palm_rests_on_it(exported, name):
    """The file's gravity pulls a default sphere (contype = conaffinity = 1) onto the palm,
    where it rests after 1 s: its centre a radius above the palm's top face (within the
    contacts' give, 0.1 mm), still (under 1 mm/s), over the palm's centre."""
    spec = _spec(exported, name)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert model.opt.gravity == pytest.approx([0.0, 0.0, -9.81])
    top, up = _palm_top(model, data)
    assert up == pytest.approx([0.0, 0.0, 1.0], abs=1e-9)  # the palm faces up
    model, data, ball = _drop_ball(_spec(exported, name), top)
    centre = data.xpos[ball]
    assert centre[2] - top[2] == pytest.approx(0.01, abs=1e-4)
    assert centre[:2] == pytest.approx(top[:2], abs=1e-4)
    adr = model.jnt_dofadr[model.body_jntadr[ball]]
    assert np.linalg.norm(data.qvel[adr : adr + 3]) < 1e-3


def test_a_default_sphere_dropped_on_the_cam_lands_on_it(exported):
    """The cam has no palm: a default sphere dropped onto its lobe (above the axle, W's +y
    up) collides with it instead of falling through it."""
    spec = _spec(exported, CAM)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    lobe = model.body("finger0").id
    pieces = [g for g in range(model.ngeom) if model.geom_bodyid[g] == lobe]
    top = max(data.geom_xpos[g][2] + model.geom_rbound[g] for g in pieces)
    spec = _spec(exported, CAM)
    ball = spec.worldbody.add_body(name="ball", pos=[0.0, -0.003, top + 0.011])
    ball.add_freejoint()
    ball.add_geom(name="ball", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.01])
    model = spec.compile()
    data = mujoco.MjData(model)
    data.ctrl[0] = model.actuator_ctrlrange[0][1]  # the lobe held against its stop
    ball_geom, touched = model.geom("ball").id, False
    for _ in range(int(0.3 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        pairs = data.contact.geom[: data.ncon]
        mine = np.any(pairs == ball_geom, axis=1)
        touched |= bool(np.isin(model.geom_bodyid[pairs[mine]], [lobe]).any())
    assert touched


@pytest.mark.parametrize("name", [GRIPPER, CAM, HAND])
def test_the_motor_drives_each_joint_into_its_stop_and_no_further(exported, name):
    """From the open end, the motor at its full closing command for 1.5 s drives every
    finger joint to the top of its range, past it by at most 0.5 deg at any step; at its
    full opening command from there, back to the bottom, past it by at most 0.5 deg."""
    model = _spec(exported, name).compile()
    data = mujoco.MjData(model)
    fingers = [j for j in range(model.njnt) if model.joint(j).name.startswith("finger")]
    adr = model.jnt_qposadr[fingers]
    lo, hi = model.jnt_range[fingers].T
    _open(model, data)
    for command, end in ((1, hi), (0, lo)):
        data.ctrl[0] = model.actuator_ctrlrange[0][command]
        worst = -np.inf
        for _ in range(int(1.5 / model.opt.timestep)):
            mujoco.mj_step(model, data)
            past = (data.qpos[adr] - end) * (1 if command else -1)
            worst = max(worst, float(past.max()))
        assert worst <= OVERSHOOT, (name, command, math.degrees(worst))
        assert data.qpos[adr] == pytest.approx(end, abs=OVERSHOOT)  # it did reach it


def _robot(exported, name: str):
    design, out = exported(name)
    robot = yourdfpy.URDF.load(
        str(out / f"{design['name']}.urdf"),
        mesh_dir=str(out),
        build_collision_scene_graph=False,
        load_collision_meshes=False,
    )
    return design, out, robot


def _solid(robot, out, link: str, cfg: dict):
    """``link``'s visual (its STL mesh, or the palm's box or disk) placed at ``cfg``, in
    the URDF's root frame, as a manifold3d solid."""
    import manifold3d
    import trimesh

    robot.update_cfg(cfg)
    visual = next(x for x in robot.robot.links if x.name == link).visuals[0]
    shape = visual.geometry
    if shape.mesh is not None:
        mesh = trimesh.load(out / shape.mesh.filename, force="mesh")
    elif shape.box is not None:
        mesh = trimesh.creation.box(shape.box.size)
    else:
        mesh = trimesh.creation.cylinder(shape.cylinder.radius, shape.cylinder.length, sections=256)
    if visual.origin is not None:
        mesh.apply_transform(visual.origin)
    mesh.apply_transform(robot.get_transform(frame_to=link, frame_from="base"))
    return manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=np.asarray(mesh.vertices, np.float32),
            tri_verts=np.asarray(mesh.faces, np.uint32),
        )
    )


def _overlaps(robot, out, q: float) -> dict:
    """How much finger 0 overlaps finger 1 and the palm (m^3) with finger 0's joint (and
    those that mimic it) at ``q``."""
    cfg = {"finger0.joint": q}
    f0 = _solid(robot, out, "finger0", cfg)
    others = {"finger": _solid(robot, out, "finger1", cfg), "palm": _solid(robot, out, "palm", cfg)}
    return {k: (f0 ^ v).volume() for k, v in others.items()}


def test_the_grippers_range_ends_where_its_finger_first_meets_the_palm_or_the_other(exported):
    """Measured on the URDF's own meshes, placed by yourdfpy: 1e-3 rad short of the range's
    end finger 0 overlaps neither the palm nor finger 1, 1e-3 rad past it finger 1; the
    fingers meet at 22.6 deg, before the finger would enter the palm (25.2 deg: it does by
    26 deg), well inside the task's travel (to 90 deg)."""
    design, out, robot = _robot(exported, GRIPPER)
    joint = next(j for j in robot.robot.joints if j.name == "finger0.joint")
    hi = joint.limit.upper
    assert math.degrees(hi) == pytest.approx(22.64, abs=0.01)
    assert hi < math.radians(design["mechanism"]["travel_deg"][1])
    short, past = _overlaps(robot, out, hi - 1e-3), _overlaps(robot, out, hi + 1e-3)
    assert short["finger"] <= OVERLAP_M3 and short["palm"] <= OVERLAP_M3
    assert past["finger"] > OVERLAP_M3
    assert _overlaps(robot, out, math.radians(25.0))["palm"] <= OVERLAP_M3
    assert _overlaps(robot, out, math.radians(26.0))["palm"] > OVERLAP_M3


def test_the_hands_comment_says_where_its_fingers_meet(exported):
    """The hand's joints keep the task's travel (its fingers are sprung apart); its MJCF
    says where the three, closed together, first meet, and the URDF's meshes agree (no
    overlap 1e-3 rad short of it, an overlap 1e-3 rad past it). The fingers' roots cross
    the palm disk's rim at every configuration, so the palm stops nothing."""
    import re

    design, out, robot = _robot(exported, HAND)
    joint = next(j for j in robot.robot.joints if j.name == "finger0.joint")
    assert joint.limit.upper == pytest.approx(math.radians(design["mechanism"]["travel_deg"][1]))
    text = (out / f"{design['name']}.xml").read_text()
    meet = math.radians(float(re.search(r"fingers\s+first\s+meet\s+at\s+([0-9.]+)\s+deg", text)[1]))
    # the comment's 6 digits: 1e-5 deg
    assert _overlaps(robot, out, meet - 1e-3)["finger"] <= OVERLAP_M3
    assert _overlaps(robot, out, meet + 1e-3)["finger"] > OVERLAP_M3
    assert _overlaps(robot, out, joint.limit.lower)["palm"] > OVERLAP_M3


@pytest.mark.parametrize("name", [GRIPPER, CAM, HAND])
def test_the_urdf_agrees_with_the_mjcf(exported, name):
    """The URDF (read by yourdfpy with its meshes) and the MJCF have the same joint
    ranges (MuJoCo writes 6 digits), the same finger masses and principal inertias (0.1 %),
    each finger's joint at the same place in the world at q = 0, and the palm turned the
    same way (the MJCF's world is the URDF's root link)."""
    design, out, robot = _robot(exported, name)
    model = mujoco.MjModel.from_xml_path(str(out / f"{design['name']}.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    links = {x.name: x for x in robot.robot.links}
    robot.update_cfg({})
    for joint in (j for j in robot.robot.joints if j.type != "fixed"):
        k = model.joint(joint.name).id
        assert model.jnt_range[k] == pytest.approx([joint.limit.lower, joint.limit.upper], abs=5e-6)
        body = joint.child
        b = model.body(body).id
        inertial = links[body].inertial
        assert model.body_mass[b] == pytest.approx(inertial.mass, rel=1e-3)
        principal = np.linalg.eigvalsh(inertial.inertia)
        assert np.sort(model.body_inertia[b]) == pytest.approx(principal, rel=1e-3)
        frame = robot.get_transform(frame_to=body, frame_from="base")
        assert data.xpos[b] == pytest.approx(frame[:3, 3], abs=1e-6)
        assert data.xmat[b].reshape(3, 3) == pytest.approx(frame[:3, :3], abs=1e-6)
    palm = robot.get_transform(frame_to="palm", frame_from="base")
    assert data.xmat[model.body("palm").id].reshape(3, 3) == pytest.approx(palm[:3, :3], abs=1e-9)


def _assembly_palm(out, name: str, design: dict, part_model):
    """The palm body of the assembly STL ``shapecli export --stl`` writes (the one whose
    extent across the plane, or about the palm's axis, is largest), its bounds in m."""
    import trimesh

    from shapecli.export import export_files

    files = export_files(design, part_model, ["stl"])
    stl = files[f"{design['name']}-assembly.stl"]
    mesh = trimesh.load(trimesh.util.wrap_as_stream(stl), file_type="stl")
    bodies = mesh.split(only_watertight=False)
    palm = max(bodies, key=lambda b: float(np.ptp(b.vertices[:, 0])))
    return palm.bounds * 1e-3  # mesh files are in millimetres


@pytest.mark.parametrize("name", [GRIPPER, HAND])
def test_the_robot_files_palm_is_the_assemblys(exported, name):
    """The MJCF's palm geom and the URDF's palm have the assembly STL's palm's extent in
    every direction (the plate's thickness deep on the gripper, not three times it)."""
    from shapecli.config import design_part_model

    design, out, robot = _robot(exported, name)
    part_model = None if name == HAND else design_part_model(design)
    lo, hi = _assembly_palm(out, name, design, part_model)
    model = mujoco.MjModel.from_xml_path(str(out / f"{design['name']}.xml"))
    g = model.geom("palm").id
    shape = next(x for x in robot.robot.links if x.name == "palm").visuals[0].geometry
    if name == GRIPPER:
        assert 2 * model.geom_size[g] == pytest.approx(hi - lo, rel=1e-6)
        assert shape.box.size == pytest.approx(hi - lo, rel=1e-6)
        assert model.geom_pos[g] == pytest.approx(0.5 * (lo + hi), abs=1e-9)
    else:
        radius, thick = 0.5 * (hi[0] - lo[0]), hi[2] - lo[2]
        assert model.geom_size[g][:2] == pytest.approx([radius, 0.5 * thick], rel=1e-6)
        assert [shape.cylinder.radius, shape.cylinder.length] == pytest.approx(
            [radius, thick], rel=1e-6
        )


@pytest.mark.slow
def test_the_hand_exports_as_mjcf_and_urdf(shipped, tmp_path):
    """`shapecli export --mjcf --urdf` of the MLab Hand: the MJCF loads in MuJoCo (three
    finger joints limited to the travel, the motor's shaft, one actuator) and, with the
    largest enveloped sphere added where the checks put it, the motor closes all three
    fingers onto it; the URDF, read back by yourdfpy, has the fingers on joints at 0, 120
    and 240 deg about the palm's axis (fingers 1 and 2 mimic finger 0), each finger's mass
    PLA's density times its solid's volume, its collision pieces convex."""
    import mujoco
    import trimesh
    import yourdfpy

    from shapecli import tolerances as tol
    from shapecli.geometry.finger_solid import finger_solid
    from shapecli.geometry.surface import HeightSurface
    from shapecli.sim.hand import hand_objects

    design = shipped.outcome("mlab_hand.resolved").design_dict
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["export", str(path), "--mjcf", "--urdf"])
    assert result.exit_code == 0, result.output
    assert "binary STL meshes" in result.output  # the mesh folder: one line
    name, inch = design["name"], 0.0254
    lo, hi = (math.radians(v) for v in design["mechanism"]["travel_deg"])
    spec = mujoco.MjSpec.from_file(str(tmp_path / f"{name}.xml"))
    model = spec.compile()
    assert model.njnt == 4 and model.nu == 1
    for k in range(3):
        # MuJoCo writes 6 significant digits
        assert model.jnt_range[model.joint(f"finger{k}.joint").id] == pytest.approx(
            [lo, hi], abs=1e-5
        )
    sphere = max(
        (o for o in hand_objects(design) if o["target"] == "circular_enveloping"),
        key=lambda o: o["radius"],
    )
    body = spec.worldbody.add_body(pos=[c * inch for c in sphere["center"]])
    body.add_freejoint()
    body.add_geom(
        name="ball",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[sphere["radius"] * inch],
        mass=0.05,
    )
    model = spec.compile()
    data = mujoco.MjData(model)
    for joint in ("motor.joint", "finger0.joint", "finger1.joint", "finger2.joint"):
        data.qpos[model.jnt_qposadr[model.joint(joint).id]] = lo
    data.ctrl[0] = model.actuator_ctrlrange[0][1]
    model.opt.gravity[:] = 0.0
    for _ in range(1500):
        mujoco.mj_step(model, data)
    ball = model.geom("ball").id
    touching = {
        int(model.geom_bodyid[g]) for c in data.contact[: data.ncon] for g in c.geom if g != ball
    }
    assert {model.body(f"finger{k}").id for k in range(3)} <= touching

    robot = yourdfpy.URDF.load(
        str(tmp_path / f"{name}.urdf"), mesh_dir=str(tmp_path), build_collision_scene_graph=False
    )
    joints = {j.name: j for j in robot.robot.joints if j.type != "fixed"}
    point = np.asarray(design["mechanism"]["point"]) * inch
    for k in range(3):
        joint = joints[f"finger{k}.joint"]
        assert joint.limit.lower == pytest.approx(lo) and joint.limit.upper == pytest.approx(hi)
        phi = 2 * math.pi * k / 3
        turned = [point[0] * math.cos(phi), point[0] * math.sin(phi), point[2]]
        assert joint.origin[:3, 3] == pytest.approx(turned, abs=1e-9)
        assert (joint.mimic is not None) == (k > 0)
    surface = HeightSurface.from_dict(design["surface"])
    solid = finger_solid(surface, design["mechanism"], design["hand"]["part"], tol.FINGER_MESH_GRID)
    links = {link.name: link for link in robot.robot.links}
    for k in range(3):
        link = links[f"finger{k}"]
        mass = SimSettings().density * solid.volume() * inch**3
        assert link.inertial.mass == pytest.approx(mass, rel=1e-6)
        for c in link.collisions[::97]:
            assert trimesh.load(tmp_path / c.geometry.mesh.filename, force="mesh").is_convex
