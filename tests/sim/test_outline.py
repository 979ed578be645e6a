"""`shapecli simulate` on outline objects: a free body of convex mesh pieces at the
outline's centroid, compared with the plan in its own frame."""

import math

import numpy as np
import pytest

pytest.importorskip("mujoco")

from shapecli.config import design_part_model  # noqa: E402
from shapecli.sim.outline import object_rotation, outline_item  # noqa: E402
from shapecli.sim.planar import (  # noqa: E402
    PlanarGripper,
    gripper_spec,
    planar_objects,
    simulate_object,
)
from shapecli.sim.protocol import object_frame_error, placed_object  # noqa: E402
from shapecli.sim.world import SimSettings  # noqa: E402
from shapecli.targets.objects import Outline  # noqa: E402
from tests.helpers import simulate_thesis_objects  # noqa: E402


def _gripper(shipped, name: str):
    design = shipped.outcome(name).design_dict
    return design, PlanarGripper.of(design, design_part_model(design))


def _polygon_of(disk: dict, n: int) -> dict:
    """The disk's item as the n-gon inscribed in it (its vertices on the circle)."""
    a = 2 * np.pi * np.arange(n) / n
    verts = np.asarray(disk["center"]) + disk["radius"] * np.c_[np.cos(a), np.sin(a)]
    return outline_item(disk["target"], Outline(verts, f"{n}-gon"), disk["planned"])


@pytest.mark.slow
def test_a_256_gon_of_a_disk_is_held_like_the_disk(shipped):
    """scale_invariant_gripper's first, middle and last sampled disks (r 15, 22.7, 30 mm)
    and the 256-gons inscribed in them: the same verdict in every test (all held), the
    friction needed within 5 % of the disk's, and settled contact errors (seen from the
    plan and from the object) within pi / 256 of the radius of the disk's: a facet's half
    length, where on a flat the polygon's contact may sit (measured: the disk's 0.69, 0.04,
    0.56 %, the 256-gon's 1.09, 0.38, 0.71 % of the radius; differences <= 0.40 %)."""
    design, gripper = _gripper(shipped, "scale_invariant_gripper")
    disks = planar_objects(design)
    for disk in (disks[0], disks[len(disks) // 2], disks[-1]):
        a = simulate_object(gripper, disk, SimSettings())
        b = simulate_object(gripper, _polygon_of(disk, 256), SimSettings())
        assert a.success and b.success, (disk["radius"], b.gravity, b.pushes)
        for test in ("gravity", "pushes"):
            held = {k: v["held"] for k, v in getattr(a, test).items()}
            assert held == {k: v["held"] for k, v in getattr(b, test).items()}
        assert b.radius == pytest.approx(disk["radius"], rel=1e-12)
        facet = math.pi / 256
        assert abs(a.settled_contact_error - b.settled_contact_error) <= facet
        assert abs(a.settled_contact_error_object - b.settled_contact_error_object) <= facet
        assert b.friction_needed == pytest.approx(a.friction_needed, rel=0.05)
        assert b.shape.startswith("outline 256-gon")


def _l_shape(corner, arm: float, width: float) -> np.ndarray:
    """An L: two arms of ``arm`` x ``width`` (task units) from ``corner``, up and right."""
    x, y = corner
    return np.array(
        [
            [x, y],
            [x + arm, y],
            [x + arm, y + width],
            [x + width, y + width],
            [x + width, y + arm],
            [x, y + arm],
        ]
    )


@pytest.mark.slow
def test_an_outline_of_convex_pieces_is_one_body_of_the_extruded_polygon(shipped):
    """An L (two convex pieces): the geoms ``object`` and ``object.piece1`` of one free body
    at its centroid, with the extruded L's mass and inertia about z (its two rectangles')."""
    import mujoco

    design, gripper = _gripper(shipped, "outline_gripper.resolved")
    verts = _l_shape((-4.0, 0.5), 8.0, 3.0)
    item = outline_item("L", Outline(verts, "L"), [[4.0, 5.0], [-4.0, 5.0]])
    settings = SimSettings()
    model = gripper_spec(gripper, item, settings, 0.1).compile()
    body = model.body("object").id
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body]
    assert [model.geom(g).name for g in geoms] == ["object", "object.piece1"]
    assert model.body_mass[body] == pytest.approx(settings.object_mass, rel=1e-9)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    s = gripper.metres
    assert np.allclose(data.xipos[body][:2] / s, item["center"], atol=1e-9)
    # I_zz of the extruded L about its centroid: its two rectangles' (parallel axes)
    rects = [((-4.0, 0.5), (8.0, 3.0)), ((-4.0, 3.5), (3.0, 5.0))]
    area = sum(w * h for _, (w, h) in rects)
    izz = 0.0
    for (x, y), (w, h) in rects:
        m = settings.object_mass * w * h / area
        d = np.array([x + w / 2, y + h / 2]) - item["center"]
        izz += m * ((w * w + h * h) / 12 + d @ d) * s * s
    assert _izz_of(model, data, body) == pytest.approx(izz, rel=1e-5)


def _izz_of(model, data, body: int) -> float:
    """The body's inertia about the world's z through its centre of mass (kg m^2)."""
    rot = np.asarray(data.ximat[body]).reshape(3, 3)
    full = rot @ np.diag(model.body_inertia[body]) @ rot.T
    return float(full[2, 2])


@pytest.mark.slow
def test_an_l_dropped_on_the_palm_lands_level_as_one_body(shipped):
    """The L (its arms along the palm and up) dropped 0.5 mm onto the palm with the
    fingers open: it lands and rests level on its long arm's piece, moving as one body
    (its turn below 0.1 deg, every piece where the body puts it)."""
    import mujoco

    _, gripper = _gripper(shipped, "outline_gripper.resolved")
    verts = _l_shape((-4.0, 0.5), 8.0, 3.0)
    item = outline_item("L", Outline(verts, "L"), [[4.0, 5.0], [-4.0, 5.0]])
    settings = SimSettings()
    model = gripper_spec(gripper, item, settings, 0.1).compile()
    data = mujoco.MjData(model)
    for k in range(2):
        data.qpos[model.jnt_qposadr[model.joint(f"finger{k}.joint").id]] = gripper.limits[0]
    model.opt.gravity[:] = [0.0, -settings.gravity, 0.0]
    body = model.body("object").id
    pieces = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body]
    mujoco.mj_forward(model, data)
    start = [data.geom_xpos[g] - data.xpos[body] for g in pieces]
    for _ in range(int(0.4 / settings.timestep)):
        mujoco.mj_step(model, data)
    rot = np.asarray(data.xmat[body]).reshape(3, 3)
    for g, offset in zip(pieces, start, strict=True):
        assert np.allclose(rot.T @ (data.geom_xpos[g] - data.xpos[body]), offset, atol=1e-12)
    turn = object_rotation(data, body, item)
    assert abs(math.degrees(math.atan2(turn[1, 0], turn[0, 0]))) < 0.1
    # the body fell by the 0.5 mm gap to the palm's top (y = 0), to its contact's depth
    assert data.xpos[body][1] / gripper.metres == pytest.approx(item["center"][1] - 0.5, abs=0.02)
    touching = {
        model.geom(int(g)).name
        for pair in data.contact.geom[: data.ncon]
        for g in pair
        if model.geom_bodyid[g] == body
    }
    assert touching and touching <= {"object", "object.piece1"}


def test_an_outline_is_placed_off_its_plan_by_its_size_and_turned_about_its_centroid():
    """placed_object: an outline moved ``offset`` x its size along x and its vertices turned
    ``turn_deg`` about its centroid; the turn is recorded for its own frame."""
    verts = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]])
    item = outline_item("box", Outline(verts), [[4.0, 1.0], [0.0, 1.0]])
    placed = placed_object(item, SimSettings(offset=0.1, turn_deg=90.0))
    size = math.hypot(2.0, 1.0)
    assert placed["center"] == pytest.approx([2.0 + 0.1 * size, 1.0])
    assert np.allclose(
        np.asarray(placed["vertices"]) - placed["center"], [[1, -2], [1, 2], [-1, 2], [-1, -2]]
    )
    assert placed["turn_deg"] == 90.0 and item.get("turn_deg") is None
    # found in the turned object's frame, the plan's contact is where it was planned
    turn = np.array([[0.0, -1.0], [1.0, 0.0]])
    found = [
        np.asarray(placed["center"]) + turn @ (np.asarray(p) - item["center"])
        for p in item["planned"]
    ]
    err = object_frame_error(
        found, placed["center"], item["planned"], item["center"], size, turn=turn
    )
    assert err == pytest.approx(0.0, abs=1e-12)
    assert object_frame_error(found, placed["center"], item["planned"], item["center"], size) > 1.0


@pytest.mark.slow
def test_the_nut_gripper_holds_every_nut(shipped, tmp_path):
    """tasks/outline_gripper.resolved.yaml, the thesis's picks (M6, M13, M20 nuts):
    `shapecli simulate` exits 0, each nut held in every test, settled within 2 % of its
    size of the plan, needing friction under 0.1 across the plane. (The search keeps the
    smallest nut's first contact 10 deg or more before the travel ends: met at the
    travel's end, as a start at its end put it, the joint's stop took the motor's torque
    and gravity along x pulled the M6 nut off one finger.)"""
    result, simulation = simulate_thesis_objects(shipped, "outline_gripper.resolved", tmp_path)
    assert result.exit_code == 0, result.output
    rows = simulation["objects"]
    assert [r["object"].split(",")[0] for r in rows] == [
        "outline hex-nut.dxf x 1",
        "outline hex-nut.dxf x 2.02564",
        "outline hex-nut.dxf x 3",
    ]
    for row in rows:
        assert row["success"], row
        assert row["settled_contact_error"] <= 0.02
        assert row["settled_contact_error_object"] <= 0.02
        assert row["friction_needed"] < 0.1
