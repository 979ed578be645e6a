"""`shapecli simulate` on shipped grippers: the settled contact against the plan, gravity in
six directions, the file contract."""

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from shapecli.cli import app  # noqa: E402
from shapecli.config import design_part_model  # noqa: E402
from shapecli.sim.planar import PlanarGripper, planar_objects, simulate_object  # noqa: E402
from shapecli.sim.world import SimSettings  # noqa: E402
from tests.helpers import TASKS  # noqa: E402


def _runs(shipped, name: str, every: int = 8):
    design = shipped.outcome(name).design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    disks = planar_objects(design)[::every]
    assert len(disks) >= 4
    return [(disk, simulate_object(gripper, disk, SimSettings())) for disk in disks]


@pytest.mark.slow
def test_the_scale_invariant_grasp_settles_on_the_planned_contacts_and_holds(shipped):
    """Every eighth sampled disk: the grasp settles under the motor's stall torque within 2 %
    of the disk's radius of the planned contacts, and holds under gravity in each of six
    directions and against 1.5 N pushes in the plane's four."""
    for disk, run in _runs(shipped, "scale_invariant_gripper"):
        assert run.closed, disk
        assert run.settled_contact_error <= 0.02, (disk, run.settled_contacts)
        assert run.success, (disk, run.gravity)


@pytest.mark.slow
def test_the_pose_invariant_fingers_centre_the_disk_and_hold_it(shipped):
    """Every eighth disk, placed off the centre line: the fingers push it to the centre
    line (settled contacts mirror images to 1 % of its radius, so not the planned
    off-centre ones, which are each finger's own first touch), where each touches it
    where the plan does, seen from the disk (30 deg above its equator: the pose-invariant
    grasp), within 2 % of its radius; held in all six directions."""
    for disk, run in _runs(shipped, "pose_invariant_gripper"):
        (x0, y0), (x1, y1) = run.settled_contacts
        assert abs(x0 + x1) <= 0.01 * disk["radius"] and abs(y0 - y1) <= 0.01 * disk["radius"]
        assert run.settled_contact_error_object <= 0.02, (disk, run.settled_contacts)
        assert run.success, (disk, run.gravity)


@pytest.mark.slow
def test_friction_held_fingertip_disks_settle_where_planned(shipped):
    """mlab_planar_spheres' three smallest fingertip disks, touched 15 deg below their
    equator (the squeeze pushes them away from the palm; friction holds them): the fingers
    approach them slowly, so they are not knocked off their place, and the noslip solver
    keeps them from creeping. Each settles within 2 % of its radius of the planned
    contacts, seen from the plan and from the disk, and is held under gravity in all six
    directions. (Closed from the open travel's full speed, without noslip: 5.7-16 % seen
    from the disk, and they slipped.)"""
    design = shipped.outcome("mlab_planar_spheres").design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    tips = [d for d in planar_objects(design) if d["center"][1] > 2.0]
    for disk in sorted(tips, key=lambda d: d["radius"])[:3]:
        run = simulate_object(gripper, disk, SimSettings())
        assert run.settled_contact_error <= 0.02, (disk["radius"], run.settled_contacts)
        assert run.settled_contact_error_object <= 0.02, (disk["radius"], run.settled_contacts)
        assert all(g["held"] for g in run.gravity.values()), (disk["radius"], run.gravity)


def test_the_fingers_start_just_short_of_the_object(shipped):
    """approach(): the fingers start where no finger touches the disk, and within the
    approach (APPROACH_SHARE of the travel) of where one does."""
    import mujoco

    from shapecli.sim.drive import APPROACH_SHARE, approach
    from shapecli.sim.planar import gripper_spec, stall_torque

    design = shipped.outcome("scale_invariant_gripper").design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    lo, hi = gripper.mechanism.travel
    for disk in planar_objects(design)[::10]:
        settings = SimSettings()
        spec = gripper_spec(gripper, disk, settings, stall_torque(gripper, disk, settings))
        model = spec.compile()
        data = mujoco.MjData(model)
        joints = [model.joint(f"finger{k}.joint").id for k in range(2)]
        geom = model.geom("object").id
        fingers = [model.body(f"finger{k}").id for k in range(2)]
        start = approach(model, data, joints, (lo, hi), 1.0, geom, fingers)
        assert lo < start and not _finger_touches(model, data, joints, start), disk
        assert _finger_touches(model, data, joints, start + APPROACH_SHARE * (hi - lo)), disk


def _finger_touches(model, data, joints, t) -> bool:
    """Whether a finger overlaps the object with the joints at ``t``."""
    import mujoco

    for j in joints:
        data.qpos[model.jnt_qposadr[j]] = t
    mujoco.mj_forward(model, data)
    fingers = {model.body(f"finger{k}").id for k in range(len(joints))}
    geom = model.geom("object").id
    for c in data.contact[: data.ncon]:
        bodies = {int(model.geom_bodyid[c.geom1]), int(model.geom_bodyid[c.geom2])}
        if geom in (c.geom1, c.geom2) and bodies & fingers and c.dist < 0:
            return True
    return False


@pytest.mark.slow
def test_simulate_writes_its_report_and_refuses_a_linkage(shipped, tmp_path):
    """The command writes simulation.json (objects and summary as --json prints them);
    a linkage's design file is refused (exit 2), nothing written."""
    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
    for target in design["targets"]:  # two disks keep it short
        target["objects"] = [o for o in target["objects"] if o["sampled"]][:4]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["simulate", str(path), "--json"])
    assert result.exit_code == 0, result.output
    printed = json.loads(result.stdout)
    written = json.loads((tmp_path / "simulation.json").read_text())
    assert printed == written
    assert written["summary"]["objects"] == 2 == len(written["objects"])
    row = written["objects"][0]
    for key in ("target", "object", "finger", "success", "settled_contact_error", "radius"):
        assert key in row
    assert row["settled_contact_error_object"] <= 0.02  # the disk stays where placed
    assert set(row["gravity"]) == {"+x", "-x", "+y", "-y", "+z", "-z"}
    assert set(row["pushes"]) == {"+x", "-x", "+y", "-y"}
    assert (tmp_path / "simulation.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # two processes: the same rows, in the same order
    parallel = CliRunner().invoke(app, ["simulate", str(path), "--json", "--jobs", "2"])
    assert parallel.exit_code == 0, parallel.output
    assert json.loads(parallel.stdout)["objects"] == written["objects"]
    linkage = tmp_path / "linkage"
    linkage.mkdir()
    design["mechanism"] = {"type": "four_bar"}
    (linkage / "design.json").write_text(json.dumps(design))
    refused = CliRunner().invoke(app, ["simulate", str(linkage / "design.json")])
    assert refused.exit_code == 2
    assert "a four_bar mechanism is not simulated" in refused.output
    assert not (linkage / "simulation.json").exists()


@pytest.mark.slow
def test_the_mlab_hand_holds_its_pinched_prisms_and_enveloped_spheres(shipped):
    """The MLab Hand (sim/hand.py): the smallest and the largest sampled pinched prism
    (sides 0.25 to 1 in) and enveloped sphere (0.75 to 1.5 in) are held under gravity in
    all six directions, the spheres against the pushes too (a 1.5 N push along the pinch
    takes a prism out of it: reported, not asserted); finger 0 first touches a sphere
    within 10 % of its radius of the planned contact (the first contact step: noisy) and
    settles within 5 %."""
    from shapecli.sim.hand import hand_objects, simulate_hand_object

    design = shipped.outcome("mlab_hand.resolved").design_dict
    objects = hand_objects(design)
    picked = []
    for grasp in ("pinch", "circular_enveloping"):
        mine = [o for o in objects if o["target"] == grasp]
        picked += [mine[0], mine[-1]]
    for obj in picked:
        run = simulate_hand_object(design, obj, SimSettings())
        assert all(g["held"] for g in run.gravity.values()), (obj["radius"], run.gravity)
        assert len(run.gravity) == 6
        if obj["kind"] == "sphere":
            assert run.success, (obj["radius"], run.pushes)
            assert run.settled_contact_error <= 0.05, (obj["radius"], run.settled_contact_error)
            assert run.first_contact_error <= 0.1, (obj["radius"], run.first_contact_error)


@pytest.mark.slow
def test_a_lying_cylinder_reaches_past_every_fingers_contact_and_is_held(shipped):
    """A lying cylinder is as long as its plan needs: fingers 1 and 2 plan to meet it
    ~2.4 in along its axis, so a 3 in cylinder's ends caught them short of that and
    finger 0 never reached it. The largest (r = 1 in) is touched by all three fingers on
    its side and held in every test."""
    from shapecli.sim.hand import hand_objects, simulate_hand_object

    design = shipped.outcome("mlab_hand.resolved").design_dict
    lying = [o for o in hand_objects(design) if o["target"] == "prismatic_enveloping"]
    big = max(lying, key=lambda o: o["radius"])
    rows = [
        c
        for c in design["checks"]["first_contact"]
        if c["grasp"] == "prismatic_enveloping" and c["radius"] == big["radius"]
    ]
    assert len(rows) == 3  # fingers 0, 1 and 2
    for c in rows:
        along = np.subtract(c["planned_point"], c["center"]) @ np.asarray(c["axis"])
        assert abs(along) + 0.5 < big["half_length"], (c["family"], along)
    run = simulate_hand_object(design, big, SimSettings())
    assert all(p is not None for p in run.settled_contacts), run.settled_contacts
    # seen from above (the contacts' xy), along the axis from finger 0's, which meets the
    # cylinder's middle: on the side, well inside the ends
    centre, axis = np.asarray(run.settled_contacts[0])[:2], np.asarray(big["axis"])[:2]
    for p in run.settled_contacts:
        assert abs((np.asarray(p)[:2] - centre) @ axis) < big["half_length"] - 0.5
    assert run.success, (run.gravity, run.pushes)


@pytest.mark.slow
def test_an_object_placed_into_a_finger_is_reported_not_simulated(shipped):
    """A lying cylinder turned 20 deg (as long as its plan needs) overlaps finger 1 of the
    open hand where placed: its row names the finger and the depth and has no tests
    (MuJoCo would throw it out of the overlap); the report says so."""
    from shapecli.cli.tables import simulation_table
    from shapecli.sim.hand import hand_objects, simulate_hand_object
    from shapecli.sim.run import _summary

    design = shipped.outcome("mlab_hand.resolved").design_dict
    lying = next(o for o in hand_objects(design) if o["target"] == "prismatic_enveloping")
    run = simulate_hand_object(design, lying, SimSettings(turn_deg=20.0))
    row = run.to_dict()
    assert row["placed_overlap"]["body"] == "finger1"
    assert row["placed_overlap"]["depth"] > 0.02 * lying["radius"]
    assert not row["success"] and row["gravity"] == {}
    result = {"objects": [row], "summary": _summary([row], SimSettings(turn_deg=20.0))}
    assert "overlaps finger1 by" in simulation_table(result, "in")
    assert simulate_hand_object(design, lying, SimSettings()).placed_overlap is None


@pytest.mark.slow
def test_a_hand_of_one_finger_is_refused_with_its_reason(shipped, tmp_path):
    """tasks/spatial_revolute_example.yaml's one finger has nothing to oppose it: simulate
    says so (exit 2) and writes nothing."""
    design = shipped.outcome("spatial_revolute_example").design_dict
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["simulate", str(path)])
    assert result.exit_code == 2
    assert "a hand of one finger holds nothing" in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["design.json"]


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


def _area(p) -> float:
    x, y = np.asarray(p, dtype=float).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


@pytest.mark.slow
def test_the_hand_fingers_convex_pieces_cover_the_solid_and_keep_the_working_surface(shipped):
    """The hand's finger pieces (sim/hand.py): no cell's face lies in front of the working
    surface by more than the surface check's tolerance (so no piece fills the cradle), and
    the pieces' volumes sum to the solid's within 5 % (the web's hull overlaps the slab)."""
    import trimesh

    from shapecli import tolerances as tol
    from shapecli.geometry.finger_solid import finger_solid, to_trimesh
    from shapecli.geometry.surface import HeightSurface
    from shapecli.sim.hand import HAND_SIM_GRID, finger_pieces

    design = shipped.outcome("mlab_hand.resolved").design_dict
    surface = HeightSurface.from_dict(design["surface"])
    front, _ = surface.grid(*HAND_SIM_GRID)
    middle = 0.25 * (front[:-1, :-1] + front[1:, :-1] + front[:-1, 1:] + front[1:, 1:])
    on = surface.point(middle[..., 1], middle[..., 2])[..., 0]
    size = float(np.ptp(surface.outline[2:]))
    assert np.max(on - middle[..., 0]) <= tol.SURFACE_POSITION_REL * size  # -x: in front
    pieces = finger_pieces(design)
    total = sum(trimesh.convex.convex_hull(p).volume for p in pieces)
    solid = finger_solid(surface, design["mechanism"], design["hand"]["part"], tol.FINGER_MESH_GRID)
    assert 1.0 <= total / to_trimesh(solid).volume <= 1.05


@pytest.mark.slow
def test_a_misplaced_disk_is_pushed_to_its_planned_centre(shipped, tmp_path):
    """--offset: disks placed a fifth of their radius off their plan along x are pushed
    back by the mirrored fingers: each settles within 1 % of its radius of its planned
    centre, and is held."""
    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
    for target in design["targets"]:
        target["objects"] = [o for o in target["objects"] if o["sampled"]][::16]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    result = CliRunner().invoke(app, ["simulate", str(path), "--offset", "0.2", "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)["summary"]
    assert summary["objects"] >= 2 and summary["offset"] == 0.2
    assert summary["max_settled_offset"] <= 0.01


def test_a_file_that_is_not_a_design_is_refused(tmp_path):
    """JSON that is not a design file: exit 2 naming the file, no traceback, nothing
    written."""
    path = tmp_path / "design.json"
    path.write_text(json.dumps({"a": 1}))
    result = CliRunner().invoke(app, ["simulate", str(path)])
    assert result.exit_code == 2
    assert f"{path}: not a shapecli design file" in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["design.json"]


@pytest.mark.slow
def test_the_pickup_tool_lifts_its_disk_off_the_ground_as_planned(shipped):
    """Thesis §6.2.3 (pickup_tool.yaml, its simulation section's 5 N grip): the disk lies
    on the ground under gravity, the fingers close under it and it rises along them to the
    planned lift (within 2 % of its radius), touched where the plan touches it (in the
    disk's frame) within 2 % of its radius all the way up; the lifted disk is a cradle's,
    held against its weight toward the ground."""
    from shapecli.sim.lift import lift_items, simulate_lift
    from shapecli.sim.world import settings_of

    design = shipped.outcome("pickup_tool").design_dict
    assert design["simulation"]["motor"]["grip"] == 5
    settings = settings_of(design["simulation"])
    (item,) = lift_items(design)
    run = simulate_lift(PlanarGripper.of(design, design_part_model(design)), item, settings)
    assert run.closed
    assert abs(run.lift["reached"] - run.lift["planned"]) <= 0.02 * item["radius"], run.lift
    assert run.lift["contact_error"] <= 0.02, run.lift
    assert run.settled_contact_error <= 0.02
    assert run.gravity["-y"]["held"]
    # 2 N: friction 0.5 jams the disk at the start of the lift (reported, not held)
    jammed = simulate_lift(PlanarGripper.of(design, design_part_model(design)), item, SimSettings())
    assert not jammed.closed and jammed.lift["reached"] < 0.2 * item["lift"] and not jammed.gravity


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


@pytest.mark.slow
def test_simulate_on_a_dask_cluster_gives_the_same_rows(shipped, tmp_path):
    """--scheduler: the objects simulated on a Dask cluster's workers give the rows one
    process gives, in order; an unreachable scheduler is an error naming it (exit 2)."""
    distributed = pytest.importorskip("distributed")
    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
    for target in design["targets"]:
        target["objects"] = [o for o in target["objects"] if o["sampled"]][:4]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    local = CliRunner().invoke(app, ["simulate", str(path), "--json"])
    assert local.exit_code == 0, local.output
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        remote = CliRunner().invoke(
            app, ["simulate", str(path), "--json", "--scheduler", cluster.scheduler_address]
        )
    assert remote.exit_code == 0, remote.output
    assert json.loads(remote.stdout)["objects"] == json.loads(local.stdout)["objects"]
    lost = CliRunner().invoke(app, ["simulate", str(path), "--scheduler", "tcp://127.0.0.1:9"])
    assert lost.exit_code == 2 and "tcp://127.0.0.1:9: cannot connect" in lost.output


@pytest.mark.slow
def test_video_shows_the_grasp_or_says_why_not(shipped, tmp_path):
    """--video (a fresh process: MuJoCo picks its OpenGL platform when imported): a GIF of
    the first disk's grasp, its frames drawn (the orange disk on them) and as many as the
    simulated time gives at 20 frames a second; where no offscreen OpenGL works, the
    simulation's files are still written and the message says what is missing."""
    import os
    import subprocess
    import sys

    from PIL import Image

    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
    for target in design["targets"]:
        target["objects"] = [o for o in target["objects"] if o["sampled"]][:2]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    done = subprocess.run(
        [sys.executable, "-m", "shapecli", "simulate", str(path), "--video", "-q"],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "simulation.json").exists()
    gif = tmp_path / f"{design['name']}-grasp.gif"
    if not gif.exists():
        assert "offscreen renderer cannot start here" in done.stderr, done.stderr
        pytest.skip("no offscreen OpenGL on this machine: " + done.stderr.strip())
    rows = json.loads((tmp_path / "simulation.json").read_text())["objects"]
    image = Image.open(gif)
    # closing and settling (>= 0.6 s) and ten tests of 0.5 s each, at 20 frames a second
    # (frames that repeat the one before are merged into it: a held grasp does not move)
    shown = 0
    for k in range(image.n_frames):
        image.seek(k)
        shown += image.info["duration"]
    assert shown >= 1000 * (0.6 + 10 * 0.5) - 100, (shown, image.n_frames)
    assert rows[0]["success"]
    image.seek(image.n_frames // 2)
    pixels = np.asarray(image.convert("RGB"), dtype=float)
    orange = (pixels[..., 0] > 180) & (pixels[..., 1] > 90) & (pixels[..., 2] < 90)
    assert orange.mean() > 0.01  # the disk is in view


@pytest.mark.slow
def test_a_turned_object_is_placed_turned_and_the_pinch_still_holds_it(shipped):
    """--turn (Fit2Form's robustness test): a spatial object placed turned about the
    palm's normal through its centre (a cylinder's axis and a prism's axes turned, its
    centre kept); the middle pinched prism turned by 20 deg is still held under gravity in
    all six directions."""
    from shapecli.sim.hand import hand_objects, simulate_hand_object
    from shapecli.sim.protocol import placed_object

    design = shipped.outcome("mlab_hand.resolved").design_dict
    objects = hand_objects(design)
    lying = next(o for o in objects if o["kind"] == "cylinder" and abs(o["axis"][2]) < 0.5)
    turned = placed_object(lying, SimSettings(turn_deg=20.0))
    assert turned["center"] == pytest.approx(lying["center"])
    cos = float(np.dot(turned["axis"], lying["axis"]))
    assert cos == pytest.approx(math.cos(math.radians(20.0)))
    assert np.cross(lying["axis"], turned["axis"])[2] > 0  # counter-clockwise seen from above
    prisms = [o for o in objects if o["kind"] == "prism"]
    prism = prisms[len(prisms) // 2]
    axes = np.asarray(placed_object(prism, SimSettings(turn_deg=20.0))["box_axes"])
    assert axes @ axes.T == pytest.approx(np.eye(3))
    run = simulate_hand_object(design, prism, SimSettings(turn_deg=20.0))
    assert run.closed and all(g["held"] for g in run.gravity.values()), run.gravity


@pytest.mark.slow
def test_a_fingertip_disk_held_below_its_centre_does_not_tip_out_of_the_plane(shipped):
    """mlab_planar_spheres' fingertip disks are touched 15 deg below their equator by two
    fingers alone: gravity across the plane pulls their centre off the line through the
    two contacts. The plate's edge meets the disk along a line across its thickness, which
    resists that twist (point contacts let the disk tip out within 0.1 s): the middle
    disk is held under gravity along +-z."""
    design = shipped.outcome("mlab_planar_spheres").design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    tips = [d for d in planar_objects(design) if d["center"][1] > 2.0]  # held 2.5 in up
    run = simulate_object(gripper, tips[len(tips) // 2], SimSettings())
    assert run.closed and run.gravity["+z"]["held"] and run.gravity["-z"]["held"], run.gravity


@pytest.mark.slow
def test_friction_needed_finds_the_least_friction_that_holds(shipped, tmp_path):
    """--friction-needed: without friction the scale-invariant grasp drops its disks when
    gravity is across the plane (they need about 0.08: their weight over the normal
    forces); simulated again with GraspIt!'s plastic-plastic 0.3 they hold, which each
    row and the target's summary say; the second round reports its progress."""
    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
    for target in design["targets"]:
        target["objects"] = [o for o in target["objects"] if o["sampled"]][:4]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    args = ["simulate", str(path), "--friction", "0", "--friction-needed"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 1, result.output  # not held without friction
    report = json.loads((tmp_path / "simulation.json").read_text())
    n = len(report["objects"])
    assert f"simulated {n} of {n} objects not held, again at friction 0.3" in result.stderr
    for row in report["objects"]:
        assert not row["gravity"]["+z"]["held"] and not row["gravity"]["-z"]["held"]
        assert 0.0 < row["friction_needed"] < 0.3
        assert row["friction_to_hold"] == 0.3
    assert report["summary"]["friction_to_hold"] == {"disks": 0.3}


@pytest.mark.slow
def test_the_thesis_objects_are_each_ranges_ends_and_middle(shipped):
    """--objects thesis: of each grasp's sampled objects the smallest, the largest (the
    ends of the range the thesis gives, e.g. enveloped spheres 0.75 and 1.5 in) and the
    middle one; three per grasp type."""
    from shapecli.sim import simulation_plan

    design = shipped.outcome("mlab_hand.resolved").design_dict
    _, _, sampled = simulation_plan(design, None, SimSettings(), "sampled")
    _, _, thesis = simulation_plan(design, None, SimSettings(), "thesis")
    targets = list(dict.fromkeys(o["target"] for o in sampled))
    assert len(thesis) == 3 * len(targets) == 15
    for target in targets:
        sizes = [o["radius"] for o in sampled if o["target"] == target]
        mine = [o["radius"] for o in thesis if o["target"] == target]
        assert {min(mine), max(mine)} == {min(sizes), max(sizes)}
    enveloping = [o["radius"] for o in thesis if o["target"] == "circular_enveloping"]
    assert enveloping[0] == pytest.approx(0.75) and enveloping[-1] == pytest.approx(1.5)


@pytest.mark.slow
def test_a_position_servo_closes_the_grasp_as_the_torque_motor_does(shipped):
    """simulation.motor.servo: the motor a position servo commanded to the travel's end,
    its force limited to the stall torque: the grasp it closes settles where the torque
    motor's does (within 1 % of the radius) and holds under gravity in six directions."""
    from shapecli.sim.world import settings_of

    design = shipped.outcome("scale_invariant_gripper").design_dict
    gripper = PlanarGripper.of(design, design_part_model(design))
    disk = planar_objects(design)[20]
    servo_settings = settings_of({"motor": {"servo": True}})
    from shapecli.sim.planar import gripper_spec

    model = gripper_spec(gripper, disk, servo_settings, 0.2).compile()
    lo, hi = (2 * math.radians(v) for v in design["mechanism"]["travel_deg"])  # two joints
    assert model.actuator_biasprm[0][1] < 0 and model.actuator_forcerange[0][1] == 0.2
    assert model.actuator_ctrlrange[0] == pytest.approx([lo, hi])
    servo = simulate_object(gripper, disk, servo_settings)
    torque = simulate_object(gripper, disk, SimSettings())
    assert servo.closed and all(g["held"] for g in servo.gravity.values()), servo.gravity
    for a, b in zip(servo.settled_contacts, torque.settled_contacts, strict=True):
        assert np.linalg.norm(np.subtract(a, b)) <= 0.01 * disk["radius"]


@pytest.mark.slow
def test_a_parallel_jaw_gripper_on_slides_holds_its_disks(tmp_path):
    """A prismatic gripper (jaws sliding towards the axis, disk_scale, contacts 20 deg
    above the equator): the thesis objects (smallest, middle, largest disk) settle within
    2 % of the radius of the plan and hold under gravity and pushes."""
    from shapecli.app.pipeline import run
    from tests.helpers import make_task

    task = make_task(
        {
            "name": "slides",
            "mechanism": {"type": "prismatic", "direction": [-1, 0], "travel": [-10, 60]},
            "targets": [
                {
                    "type": "disk_scale",
                    "name": "disks",
                    "radius": [10, 25],
                    "contact_angle_deg": 20,
                    "samples": 20,
                    "start": 45,
                }
            ],
            "gripper": {
                "fingers": 2,
                "axis_x": 0,
                "palm": {"height": 0, "half_width": 60, "thickness": 6},
            },
            "export": {"part": {"thickness": 8, "back_offset": 6, "flange_length": 12}},
        }
    )
    outcome = run(task)
    assert outcome.design.passed
    path = tmp_path / "design.json"
    path.write_bytes(outcome.files["design.json"])
    result = CliRunner().invoke(app, ["simulate", str(path), "--objects", "thesis", "--json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)["objects"]
    assert len(rows) == 3 and all(r["success"] for r in rows)
    assert max(r["settled_contact_error"] for r in rows) <= 0.02
