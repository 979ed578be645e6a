"""Spatial strips and patches (docs/conventions.md §2 "Spatial families"), against independent
references: the planar closed form, surfaces made up front, the constraints themselves."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from shapecli.cli import app
from shapecli.geometry.se2 import apply
from shapecli.mechanisms.revolute3d import Revolute3D
from shapecli.synth.spatial import solve_patch, solve_strip
from shapecli.targets.family import ContactFamily
from tests.helpers import ROOT

BETA = math.radians(13.5)


def test_strip_in_a_plane_is_the_climbing_cams_log_spiral():
    """A revolute3d about +z through the origin, the cam's contact line in z = 0: the
    strip is Case I's logarithmic spiral (thesis §6.1.1)."""
    mech = Revolute3D((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (math.radians(-10), math.radians(140)))
    n = [-math.sin(BETA), math.cos(BETA), 0.0]
    fam = ContactFamily.from_polyline("wall", [[0, 15, 0], [0, 26, 0]], [n, n], 200)
    strip = solve_strip(mech, fam, 0.0, 26.0)
    r = np.linalg.norm(strip.shape[:, :2], axis=1)
    assert np.allclose(strip.shape[:, 2], 0.0, atol=1e-14)
    # Case I: r = C exp(theta tan beta) along the contact line, r(t) = 15 exp(t tan beta)
    assert np.allclose(r, 15.0 * np.exp(strip.t * math.tan(BETA)), rtol=1e-10)
    assert strip.normal_error_deg.max() <= 1e-6


@pytest.mark.slow
def test_mlab_enveloping_strip_is_exact():
    """Spheres r in [0.75, 1.5] in on the palm, touched 20 deg above the equator in finger
    0's plane (docs/conventions.md §6), finger on a rim joint 0.5 in below the palm (at DESIGN's
    0.25 in above it the strip has a cusp: tests/test_mlab_hand.py): normal error
    <= 1e-6 deg (the bar)."""
    finger = Revolute3D((2.0, 0.0, -0.5), (0.0, -1.0, 0.0), (math.radians(-60), math.radians(90)))
    psi = math.radians(20)
    u = np.array([math.cos(psi), 0.0, math.sin(psi)])
    pts = [r * u + [0, 0, r] for r in (0.75, 1.5)]
    fam = ContactFamily.from_polyline("enveloping", pts, [-u, -u], 100)
    strip = solve_strip(finger, fam, 0.0, 2.0)
    assert strip.normal_error_deg.max() <= 1e-6
    # each shape point, moved to its configuration, is the requested contact
    moved = np.stack([apply(finger.pose(t), a) for t, a in zip(strip.t, strip.shape, strict=True)])
    assert np.allclose(moved, fam.points, atol=1e-12)


def _made_patch(mech, t_field):
    """Contacts produced by a known surface at a known configuration field: compatible."""
    lam = np.linspace(0.0, 1.0, 21)
    mu = np.linspace(0.0, 1.0, 17)
    L, M = np.meshgrid(lam, mu, indexing="ij")
    # a bumpy surface in front of the joint, outward normal towards -x
    S = np.stack([1.2 + 0.1 * np.sin(2 * L) * M, 0.4 * M - 0.2, 1.0 + 1.5 * L], -1)
    S_l = np.stack([0.2 * np.cos(2 * L) * M, 0 * L, 1.5 + 0 * L], -1)
    S_m = np.stack([0.1 * np.sin(2 * L), 0.4 + 0 * L, 0 * L], -1)
    n0 = np.cross(S_m, S_l)
    n0 /= np.linalg.norm(n0, axis=-1, keepdims=True)
    T = t_field(L, M)
    A = mech.pose(T)
    P = apply(A, S)
    N = np.einsum("...ij,...j->...i", A[..., :3, :3], n0)
    return S, n0, T, P, N


def test_compatible_patch_recovers_its_configuration_field():
    mech = Revolute3D((2.0, 0.0, 0.25), (0.0, -1.0, 0.0), (-1.0, 1.5))
    # t must make n . v > 0: the surface faces -x, the joint turns it towards -x
    S, n0, T, P, N = _made_patch(mech, lambda L, M: 0.3 * L - 0.2 * M + 0.1 * L * M)
    if np.any(np.sum(N * mech.velocity(P.reshape(-1, 3), T.ravel()).reshape(P.shape), -1) <= 0):
        N = -N
    sol = solve_patch("made", mech, P, N, float(T[0, 0]))
    # second-order differences on a 21 x 17 grid: errors of order h^2 ~ 3e-3 of the field's
    # curvature, far below the incompatible patch's below
    assert np.max(np.abs(sol.t - T)) <= 2e-4
    assert sol.gradient_residual <= 1e-5
    assert np.max(sol.normal_error_deg) <= 0.05


def test_incompatible_patch_is_measured():
    """A cylinder's line contact with a fixed normal (docs/conventions.md §6, prismatic fingertip),
    as a (r, z) patch: t_r = -1 / (z - 0.25) depends on z, so no configuration field fits;
    worse, every mapped point stays in the finger's plane y = 0, so the patch is a planar
    region whose normal (+-y) is 90 deg from the requested in-plane normals."""
    mech = Revolute3D((2.0, 0.0, 0.25), (0.0, -1.0, 0.0), (-1.0, 1.5))
    r = np.linspace(0.125, 0.5, 9)
    z = np.linspace(2.0, 3.5, 9)
    R, Z = np.meshgrid(r, z, indexing="ij")
    P = np.stack([R, 0 * R, Z], -1)
    N = np.broadcast_to([-1.0, 0.0, 0.0], P.shape).copy()
    sol = solve_patch("cylinders", mech, P, N, 0.0, (0.125, 0.5), (2.0, 3.5))
    assert sol.gradient_residual > 1e-3
    assert np.max(sol.normal_error_deg) == pytest.approx(90.0, abs=1e-6)
    # a thin band (z within 0.1 in of 3 in, the default) is nearly compatible
    Zb = np.linspace(2.9, 3.1, 9)
    R2, Z2 = np.meshgrid(r, Zb, indexing="ij")
    band = solve_patch(
        "band", mech, np.stack([R2, 0 * R2, Z2], -1), N, 0.0, (0.125, 0.5), (2.9, 3.1)
    )
    assert band.gradient_residual < sol.gradient_residual / 5


def test_patch_with_wrong_side_normals_is_infeasible():
    from shapecli.errors import InfeasibleFamily

    mech = Revolute3D((2.0, 0.0, 0.25), (0.0, -1.0, 0.0), (-1.0, 1.5))
    R, Z = np.meshgrid(np.linspace(0.1, 0.5, 5), np.linspace(2, 3, 5), indexing="ij")
    P = np.stack([R, 0 * R, Z], -1)
    N = np.broadcast_to([1.0, 0.0, 0.0], P.shape).copy()
    with pytest.raises(InfeasibleFamily, match=r"n \. v <= 0 at grid point \(0, 0\)"):
        solve_patch("wrong", mech, P, N, 0.0)


@pytest.mark.slow
def test_centre_line_strips_are_solved_and_bridged_as_the_planar_finger(tmp_path):
    """The hand's strips lie in finger 0's joint plane: their chosen start and bridge are
    those of the same problem posed as a planar task (a revolute at (2, -0.5) in x-z).
    The hand is tasks/mlab_hand.resolved.yaml's with the spheres alone, the fingertip's start left
    to the bridge (the planar task's grasps)."""
    from shapecli.config import load_task, parse_task, resolve
    from shapecli.synth import synthesize
    from shapecli.synth.centre_line import in_joint_plane, solve_centre_line
    from tests.helpers import ROOT

    shipped = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    cylinders = shipped.index("    - type: prismatic_fingertip")
    spheres = shipped.index("    - type: circular_fingertip")
    pinch = shipped.index("    - type: pinch")
    fingertip = re.sub(r"      start_deg: [^\n]*\n", "", shipped[spheres:pinch], count=1)
    text = shipped[:cylinders] + fingertip
    text = text.replace("      height: 3.0\n", "      height: 2.2\n")
    (tmp_path / "spheres.yaml").write_text(text)
    hand = load_task(tmp_path / "spheres.yaml")
    elevation = hand.hand_spec.grasps[0].elevation_deg  # the searched one
    assert len(hand.families) == 2
    assert all(in_joint_plane(hand.mechanism, f, hand.size) for f in hand.families)
    centre = solve_centre_line(hand.mechanism, hand.families, hand.starts, hand.size)
    text = (
        (ROOT / "tasks" / "mlab_planar_spheres.yaml")
        .read_text()
        .replace("contact_angle_deg: 30,", f"contact_angle_deg: {elevation!r},")
        .replace("height: 2.5, contact_angle_deg: -15", "height: 2.2, contact_angle_deg: -15")
        .replace("travel_deg: [-90, 120]", "travel_deg: [-60, 90]")  # the start search's grid
    )
    model, lines = parse_task(text, "planar")
    planar = synthesize(resolve(model, "planar", lines))
    assert centre.starts[0] == 0.0
    # the same to the start search's tolerance (BRIDGE_START_XTOL x the travel, 2.6e-8 rad):
    # the planar problem here is posed about (0, 0), there about (2, -0.5)
    assert centre.starts[1] == pytest.approx(planar.starts[1], abs=1e-6)
    (bridge,) = centre.bridges
    pb = planar.bridges[0]
    assert bridge.points[:, 1] == pytest.approx(0.0, abs=1e-15)
    assert np.allclose(bridge.points[:, [0, 2]], pb.points, atol=1e-6)
    assert np.allclose(bridge.normals[:, [0, 2]], pb.normals, atol=1e-5)
    # a strip off the plane is not bridged
    from shapecli.targets.family import ContactFamily

    fam = hand.families[0]
    moved = ContactFamily.from_polyline("off", fam.points + [0.0, 0.1, 0.0], fam.normals, 10)
    assert not in_joint_plane(hand.mechanism, moved, hand.size)


def test_clustered_line_screen_equals_measuring_every_point():
    """The body check's cylinders (first_contact3d.lines_reach): clusters skipped by their
    bounding radius, the rest measured -- the same verdict as every point's distance, for
    lines that miss, graze and cut a cloud, at several cluster sizes."""
    from shapecli.checks.screen import PointClusters, line_distances, lines_reach

    rng = np.random.default_rng(7)
    points = rng.normal(size=(4000, 3)) * [1.0, 0.5, 2.0]
    q = rng.uniform(-2.0, 2.0, size=(300, 3))
    a = rng.normal(size=(300, 3))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    nearest = line_distances(points, q, a).min(axis=1)
    # radii just below and above each line's nearest point, and some far misses
    radii = nearest * rng.choice([0.999, 1.001, 0.5], size=300)
    expected = nearest <= radii
    assert 50 < expected.sum() < 250
    for h in (0.05, 0.3, 1.0):
        clusters = PointClusters.of(points, h)
        assert len(clusters.groups.centres) < len(clusters.centres) <= len(points)
        inside, clearance = lines_reach(clusters, q, a, radii)
        assert np.array_equal(inside, expected)
        # the clearance bounds the true one from below, and is exact where measured
        assert np.all(clearance <= nearest - radii + 1e-12)
        assert np.all(clearance[inside] <= 0.0)


def test_clustered_box_screen_equals_measuring_every_point():
    """The body check's prisms (first_contact3d.boxes_reach): the same verdict as every
    point's signed box distance, for turned boxes that miss, graze and hold points."""
    from shapecli.checks.screen import PointClusters, box_distances, boxes_reach

    rng = np.random.default_rng(11)
    points = rng.normal(size=(3000, 3)) * [1.0, 0.5, 2.0]
    k = 200
    centres = rng.uniform(-2.0, 2.0, size=(k, 3))
    axes = np.linalg.qr(rng.normal(size=(k, 3, 3)))[0]  # random rotations (columns)
    half = rng.uniform(0.02, 0.3, size=(k, 3))
    # grazing boxes: grown by their gap to the nearest point, give or take 1e-6 of it
    gap = box_distances(points, centres, axes, half).min(axis=1)
    graze = rng.choice([1.0 - 1e-6, 1.0 + 1e-6, 0.0], size=k)
    half = half + np.maximum(gap, 0.0)[:, None] * graze[:, None]
    expected = box_distances(points, centres, axes, half).min(axis=1) <= 0.0
    assert 30 < expected.sum() < 170, expected.sum()
    gap = box_distances(points, centres, axes, half).min(axis=1)
    for h in (0.05, 0.3, 1.0):
        clusters = PointClusters.of(points, h)
        inside, clearance = boxes_reach(clusters, centres, axes, half)
        assert np.array_equal(inside, expected)
        assert np.all(clearance <= np.maximum(gap, 0.0) + 1e-12)


def test_first_entries_finds_each_objects_first_configuration_before_its_limit():
    """The screening loop shared by the box and cylinder first contact and the body check:
    the first grid configuration at which each object is reached, none past its limit."""
    from shapecli.checks.screen import first_entries

    grid = np.linspace(0.0, 1.0, 11)
    enter = np.array([0.0, 0.35, 0.7, 2.0, 0.5])  # object 3 is never reached
    calls = []

    def reach(t, todo):
        calls.append(todo.copy())
        return t >= enter[todo] - 1e-12, enter[todo] - t

    assert first_entries(grid, 5, reach).tolist() == [0, 4, 7, -1, 5]
    # entered objects leave the loop: object 0 is asked once
    assert sum(0 in c for c in calls) == 1
    asked = sum(len(c) for c in calls)
    limit = np.array([1.0, 0.3, 1.0, 1.0, 0.55])  # only t < limit counts
    assert first_entries(grid, 5, reach, limit).tolist() == [0, -1, 7, -1, 5]
    # with the points' speed (clearance enter - t closes at 1 per unit of t) an object
    # skips the configurations its clearance rules out: the same entries, fewer questions
    calls.clear()
    assert first_entries(grid, 5, reach, speed=1.0).tolist() == [0, 4, 7, -1, 5]
    assert sum(3 in c for c in calls) == 1  # 2 away: never asked again
    assert sum(len(c) for c in calls) < asked / 2


@pytest.mark.slow
def test_the_lead_joins_the_lowest_strip_g2_and_recedes_from_the_palm():
    """Below the enveloping strip (the shipped finger's outline reaches z = 0.3 in) the
    centre line follows the lead: it meets the strip's start with the same point, tangent
    and curvature (G2), reaches the outline's bottom, turns lead_deg from the strip's
    tangent there, and stays behind the strip's tangent line (away from the palm)."""
    import math

    from shapecli.config import load_task
    from shapecli.geometry.profile import ProfileCurve
    from shapecli.synth.bridge import end_jet
    from shapecli.synth.centre_line import joint_plane, lead_in
    from shapecli.synth.spatial import solve_strip

    task = load_task(ROOT / "tasks" / "mlab_hand.resolved.yaml")
    k = [f.name for f in task.families].index("enveloping")
    strip = solve_strip(task.mechanism, task.families[k], math.radians(0.0), task.size)
    lead = lead_in(
        task.mechanism, "enveloping", strip.shape, strip.shape_normals, 0.3, math.radians(10)
    )
    origin, e1, e2 = joint_plane(task.mechanism)
    E = np.stack([e1, e2], 1)
    pl, nl = (lead.points - origin) @ E, lead.normals @ E
    ps, ns = (strip.shape - origin) @ E, strip.shape_normals @ E
    # both jets estimated from the sampled polylines (splines through them): the quintic's
    # exact G2 junction shows to 2e-5 rad in the tangent and 1 % in the curvature
    a, b = end_jet(pl, nl, at_end=True), end_jet(ps, ns, at_end=False)
    assert np.allclose(a.point, b.point, atol=1e-12)
    assert math.acos(min(1.0, float(a.tangent @ b.tangent))) <= 1e-4
    assert a.curvature == pytest.approx(b.curvature, rel=2e-2)
    # osculating the 0.75 in sphere (to 1 %: the strip starts at the smallest sphere)
    assert b.curvature == pytest.approx(1 / 0.75, rel=1e-2)
    assert lead.points[0, 2] == pytest.approx(0.3) and np.all(lead.points[:, 1] == 0.0)
    start = end_jet(pl, nl, at_end=False)
    assert math.degrees(math.acos(float(start.tangent @ b.tangent))) == pytest.approx(
        10.0, abs=1e-2
    )
    # behind the tangent line of the strip's start: the outward normal points at the palm
    away = -b.side * np.array([-b.tangent[1], b.tangent[0]])
    assert np.min((pl - b.point) @ away) >= -1e-3 and np.max((pl - b.point) @ away) > 0.1
    assert ProfileCurve(pl, nl).length == pytest.approx(lead.length, rel=1e-3)


@pytest.mark.slow
def test_explicit_strip_and_patch_are_solved_and_fitted(runner, tmp_path):
    """tasks/spatial_contacts_example.yaml: the patch was built from a known surface
    x = 0.55 + 0.12 (z - 1.2) + 0.15 y^2 met row by row at t = 0.25 (z - 1.2): the
    least-squares configuration field and the fitted surface give both back."""
    out = tmp_path / "o"
    task = ROOT / "tasks" / "spatial_contacts_example.yaml"
    result = runner.invoke(app, ["synth", str(task), "--out", str(out), "--no-export"])
    assert result.exit_code == 0, result.output
    design = json.loads((out / "design.json").read_text())
    assert design["checks"]["passed"] is True
    (patch,) = design["patches"]
    t = np.radians(np.asarray(patch["t_deg"]))
    z = np.linspace(1.2, 1.8, 5)
    # the contacts are rounded to 1e-6 in the file: t back to ~2e-5 rad
    assert np.abs(t - 0.25 * (z - 1.2)[:, None]).max() <= 5e-5
    assert patch["gradient_residual"] <= 1e-4 and patch["mapped_normal_error_deg"] <= 0.05
    shape = np.asarray(patch["shape"]).reshape(-1, 3)
    known = 0.55 + 0.12 * (shape[:, 2] - 1.2) + 0.15 * shape[:, 1] ** 2
    assert np.abs(shape[:, 0] - known).max() <= 1e-4  # the t error x ~2.3 in from the joint
    assert "patch side" in result.stdout and "no objects to close" in result.stdout


@pytest.mark.slow
def test_an_incompatible_patch_is_reported(runner, tmp_path):
    """The prismatic-fingertip line contact swept over cylinder sizes (docs/conventions.md §6
    item 3) as an explicit patch: every mapped contact stays in the finger's plane, so the
    patch's own surface is ~90 deg off its normals and the fitted finger cannot hold them."""
    rows = []
    normals = []
    for r in np.linspace(0.125, 0.5, 4):
        rows.append([[float(r), 0.0, float(z)] for z in (1.9, 2.0, 2.1)])
        normals.append([[-1.0, 0.0, 0.0]] * 3)
    text = (
        (ROOT / "tasks" / "spatial_contacts_example.yaml").read_text().split("  contacts:")[0]
        + "  contacts:\n    - name: line\n      start_deg: 0\n      grid:\n"
        + f"        points: {json.dumps(rows)}\n        normals: {json.dumps(normals)}\n"
    )
    task = tmp_path / "line.yaml"
    task.write_text(text)
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(task), "--out", str(out), "--no-export"])
    assert result.exit_code == 1, result.output
    design = json.loads((out / "design.json").read_text())
    (patch,) = design["patches"]
    assert patch["mapped_normal_error_deg"] >= 60.0
    assert design["checks"]["passed"] is False
