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
