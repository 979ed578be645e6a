"""The MLab Hand in MuJoCo (sim/hand.py): its grasps closed, held and reported, its fingers'
collision pieces."""

import math

import numpy as np
import pytest

pytest.importorskip("mujoco")

from shapecli.sim.world import SimSettings  # noqa: E402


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
    """A lying cylinder turned 75 deg (as long as its plan needs, now nearly along x)
    overlaps finger 0 of the open hand where placed: its row names the finger and the depth
    and has no tests (MuJoCo would throw it out of the overlap); the report says so."""
    from shapecli.cli.tables import simulation_table
    from shapecli.sim.hand import hand_objects, simulate_hand_object
    from shapecli.sim.run import _summary

    design = shipped.outcome("mlab_hand.resolved").design_dict
    lying = next(o for o in hand_objects(design) if o["target"] == "prismatic_enveloping")
    run = simulate_hand_object(design, lying, SimSettings(turn_deg=75.0))
    row = run.to_dict()
    assert row["placed_overlap"]["body"] == "finger0"
    assert row["placed_overlap"]["depth"] > 0.02 * lying["radius"]
    assert not row["success"] and row["gravity"] == {}
    result = {"objects": [row], "summary": _summary([row], SimSettings(turn_deg=75.0))}
    assert "overlaps finger0 by" in simulation_table(result, "in")
    assert simulate_hand_object(design, lying, SimSettings()).placed_overlap is None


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


def _verdicts(run) -> list[bool]:
    return [g["held"] for g in (*run.gravity.values(), *run.pushes.values())]


@pytest.mark.slow
def test_an_icosphere_hand_simulates_as_its_sphere_hand(mesh_hands, tmp_path, monkeypatch):
    """A hand designed for an icosphere mesh (5120 faces, its vertices on the sphere,
    scaled 0.75 to 1.5) against the same hand for the spheres: each mesh object is one
    piece (convex: its hull), placed at its sphere's centre (1e-5 in), its size (the
    farthest vertex from its centroid) the sphere's radius (1e-6 in), named by its scale.
    Simulated (smallest and largest), the ten tests (gravity x 6, pushes x 4) give the
    same verdicts on each object but at most one, and finger 0 settles on the icosphere
    within 0.03 of the radius of where it settles on the sphere (a facet is 0.08 r across:
    the polyhedron touches at its corners; measured on all 40 of a 40-sample design: the
    same 400 verdicts, errors within 0.014 r of each other)."""
    from shapecli.sim.hand import hand_objects, simulate_hand_object

    monkeypatch.setenv("SHAPECLI_CACHE", str(tmp_path))
    spheres = hand_objects(mesh_hands("sphere"))
    icos = hand_objects(mesh_hands("ico"))
    assert len(icos) == len(spheres) == 20
    for ball, ico in zip(spheres, icos, strict=True):
        assert ico["kind"] == "mesh" and ico["mesh"]["method"] == "convex"
        assert len(ico["mesh"]["pieces"]) == 1
        assert np.allclose(ico["center"], ball["center"], atol=1e-5)
        assert abs(ico["radius"] - ball["radius"]) < 1e-6
        assert np.allclose(ico["planned"], ball["planned"], atol=1e-4)
    settings = SimSettings()
    ico_design, sphere_design = mesh_hands("ico"), mesh_hands("sphere")
    for k in (0, len(icos) - 1):
        mesh_run = simulate_hand_object(ico_design, icos[k], settings)
        ball_run = simulate_hand_object(sphere_design, spheres[k], settings)
        row = mesh_run.to_dict()
        assert row["object"] == f"mesh scale {icos[k]['mesh']['scale']:.4g}"
        assert row["mesh"]["pieces"] == 1 and row["mesh"]["file"] == "ico.stl"
        same = sum(a == b for a, b in zip(_verdicts(mesh_run), _verdicts(ball_run), strict=True))
        assert len(_verdicts(mesh_run)) == 10 and same >= 9, (k, mesh_run.gravity, ball_run.gravity)
        gap = abs(mesh_run.settled_contact_error - ball_run.settled_contact_error)
        assert gap <= 0.03, (k, mesh_run.settled_contact_error, ball_run.settled_contact_error)


@pytest.mark.slow
def test_a_non_convex_mesh_object_is_closed_on_as_its_convex_pieces(
    mesh_hands, tmp_path, monkeypatch
):
    """A peanut (two balls' union, not convex at its waist) is cut by CoACD into pieces
    (measured: 2, its lobes); the object is one free body of them (mesh geoms 'object',
    'object.piece1'), of the settings' mass with the solid's inertia (not the pieces'
    hulls'), where the check put it (its lowest point on the palm: not overlapping it or a
    finger). The largest is held under gravity in all six directions, finger 0 settles
    within 5 % of its size of the plan, and the report names it by its scale; sunk into the
    palm it is reported (the palm, the depth), not simulated."""
    import mujoco
    import trimesh

    from shapecli.cli.tables import simulation_table
    from shapecli.design.file import as_design_file
    from shapecli.plot.simulation import simulation_figure
    from shapecli.sim.hand import hand_objects, hand_spec, hand_torque, simulate_hand_object
    from shapecli.sim.run import _summary

    monkeypatch.setenv("SHAPECLI_CACHE", str(tmp_path))
    design = as_design_file(mesh_hands("peanut"))
    big = hand_objects(design)[-1]
    mesh = big["mesh"]
    assert mesh["method"] == "coacd" and len(mesh["pieces"]) >= 2, len(mesh["pieces"])
    assert abs(mesh["scale"] - 1.2) < 1e-9
    assert abs(big["radius"] - 1.2 * 1.2) < 1e-6  # the farthest vertex: a pole
    settings = SimSettings()
    spec = hand_spec(design, big, settings, hand_torque(design, big, settings))
    model = spec.compile()
    body = model.body("object").id
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body]
    assert len(geoms) == len(mesh["pieces"])
    assert all(model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH for g in geoms)
    assert abs(model.body_mass[body] - settings.object_mass) < 1e-12
    solid = trimesh.Trimesh(mesh["vertices"] * 0.0254, mesh["faces"], process=False)
    inertia = np.linalg.eigvalsh(solid.moment_inertia) * settings.object_mass / solid.volume
    assert np.allclose(np.sort(model.body_inertia[body]), inertia, rtol=1e-6)
    run = simulate_hand_object(design, big, settings)
    assert run.placed_overlap is None
    assert all(g["held"] for g in run.gravity.values()) and len(run.gravity) == 6, run.gravity
    assert run.settled_contact_error <= 0.05, run.settled_contact_error
    row = run.to_dict()
    assert row["object"] == "mesh scale 1.2"
    assert row["mesh"] == {
        "file": "peanut.stl",
        "scale": mesh["scale"],
        "lift": 0.0,
        "pieces": len(mesh["pieces"]),
        "method": "coacd",
    }
    result = {"objects": [row], "summary": _summary([row], settings)}
    table = simulation_table(result, "in")
    assert "mesh scale 1.2" in table and "of the size" in table
    assert simulation_figure(result, "in").startswith(b"\x89PNG")
    # sunk 0.1 in into the palm (past 2 % of its size): reported, not simulated
    sunk = dict(big, center=[*big["center"][:2], big["center"][2] - 0.1])
    run = simulate_hand_object(design, sunk, settings)
    body, depth = run.placed_overlap
    assert body == "palm" and abs(depth - 0.1) < 1e-3, run.placed_overlap
    assert run.to_dict()["object"] == "mesh scale 1.2" and not run.gravity


@pytest.mark.slow
def test_the_egg_hand_holds_its_largest_egg(shipped, tmp_path, monkeypatch):
    """tasks/egg_hand.resolved.yaml (the user's own mesh, tasks/parts/egg.stl): the largest
    sampled egg (1.2 x 57 x 44 mm) is held under gravity in all six directions and against
    the four pushes at friction 0.5, settled within 1 % of its size of the planned contact
    (measured over all 20: every egg held, settled within 0.13 %)."""
    from shapecli.sim.hand import hand_objects, simulate_hand_object

    monkeypatch.setenv("SHAPECLI_CACHE", str(tmp_path))  # the egg is convex: no CoACD
    design = shipped.outcome("egg_hand.resolved").design_dict
    eggs = hand_objects(design)
    assert len(eggs) == 20 and {o["kind"] for o in eggs} == {"mesh"}
    for obj in eggs[-1:]:
        run = simulate_hand_object(design, obj, SimSettings())
        assert run.success, (obj["mesh"], run.gravity, run.pushes)
        assert len(run.gravity) == 6 and len(run.pushes) == 4
        assert run.settled_contact_error <= 0.01, run.settled_contact_error
