"""The finger's first contact with a mesh (checks/first_contact_mesh.py) on the shipped MLab
finger, against the closed-form objects' checks: an icosphere against first_touch_spheres, a
box mesh against first_touch_boxes, a torus (not convex) against the balls along its core
circle, an L-shaped union against its two boxes and its convex hull."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from shapecli.checks.first_contact3d import first_touch_boxes, first_touch_spheres
from shapecli.checks.first_contact_mesh import first_touch_mesh
from shapecli.geometry.mesh import ObjectMesh
from shapecli.geometry.se3 import axis_rotation

trimesh = pytest.importorskip("trimesh")

pytestmark = pytest.mark.slow

T_BAR = 1e-3  # rad (0.057 deg)


@pytest.fixture(scope="module")
def hand():
    """Finger 0's joint, its working surface and the grasps' objects (the pinch's prisms
    derived) of the shipped MLab Hand, synthesised once."""
    from shapecli.app.pipeline import Options, run
    from shapecli.config import load_task
    from shapecli.design.derive import derived_task
    from tests.helpers import TASKS

    task = load_task(TASKS / "mlab_hand.resolved.yaml")
    design = run(task, Options(export=False)).design
    return task.mechanism, design.surface, derived_task(task).hand.objects


def _spheres(objects, family):
    (obj,) = [o for o in objects if o.family == family]
    return obj


def _icosphere(centre, radius, subdivisions: int = 4) -> ObjectMesh:
    ico = trimesh.creation.icosphere(subdivisions=subdivisions)
    return ObjectMesh(ico.vertices * radius + centre, ico.faces)


def _edge(mesh: ObjectMesh) -> float:
    e = mesh.edges
    return float(np.linalg.norm(mesh.vertices[e[:, 0]] - mesh.vertices[e[:, 1]], axis=1).max())


@pytest.mark.parametrize("subdivisions", [4, 5])
@pytest.mark.parametrize("family", ["enveloping", "fingertip"])
def test_an_icosphere_is_touched_when_its_sphere_is(hand, family, subdivisions):
    """The icosphere (subdivision 4: 5120 faces, 5: 20480; its vertices on the sphere) is
    inscribed in the sphere: it is touched no earlier, and later by at most its faces'
    depth below the sphere over the finger's speed (measured, subdivision 4: 1.7e-4 rad at
    most; 5: 3.7e-5). Its contact point is where one of its faces, edges or vertices meets
    the finger: within an edge length of the sphere's (measured: up to 0.043 r and 0.015
    r), not 1e-3 of the size as a smooth sphere would give -- a polyhedron touches at its
    corners, and where the finger nearly conforms to the sphere (the enveloping cradle) a
    small change of shape moves the touch far along it."""
    mechanism, surface, objects = hand
    obj = _spheres(objects, family)
    for i in (0, len(obj.radii) // 2, len(obj.radii) - 1):
        c, r = obj.centres[i], float(obj.radii[i])
        sphere = first_touch_spheres(mechanism, surface, c[None], np.array([r]))
        mesh = _icosphere(c, r, subdivisions)
        touch = first_touch_mesh(mechanism, surface, mesh)
        # ("grid": the finger's rim against a face, where the sphere is touched at the
        # surface's very tip: the shipped fingertip spheres' smallest)
        assert touch.feature in ("vertex", "edge", "face", "grid")
        dt = touch.t - float(sphere.t[0])
        assert -1e-9 <= dt <= T_BAR, (family, i, dt)
        assert math.degrees(dt) <= math.degrees(T_BAR)
        assert np.linalg.norm(touch.point - sphere.point[0]) <= _edge(mesh)
        # the point is on the finger's surface and on the object (to the bisection's width)
        assert abs(np.linalg.norm(touch.point - c) - r) <= 1e-3 * r
        assert np.degrees(np.arccos(np.clip(touch.normal @ sphere.normal[0], -1, 1))) < 5.0


def test_a_box_mesh_is_touched_when_its_box_is(hand):
    """A pinched prism as a 12-triangle mesh against first_touch_boxes (exact face-on):
    the same t within 1e-3 rad (measured: 1e-8) and the same point within 1e-3 of its
    side (measured: 1.6e-4 in on a 1 in prism)."""
    mechanism, surface, objects = hand
    prisms = [o for o in objects if hasattr(o, "box_axes")]
    assert prisms
    for obj in prisms:
        for i in (0, len(obj.centres) // 2, len(obj.centres) - 1):
            c, half, axes = obj.centres[i], obj.half_sizes[i], obj.box_axes[i]
            boxes = first_touch_boxes(mechanism, surface, c[None], half[None], axes[None])
            T = np.eye(4)
            T[:3, :3], T[:3, 3] = axes, c
            box = trimesh.creation.box(extents=2 * half, transform=T)
            touch = first_touch_mesh(mechanism, surface, ObjectMesh(box.vertices, box.faces))
            assert abs(touch.t - float(boxes.t[0])) <= T_BAR
            side = float(obj.sides[i])
            assert np.linalg.norm(touch.point - boxes.point[0]) <= 1e-3 * side


def test_a_torus_is_touched_when_the_first_ball_along_its_core_is(hand):
    """A torus lying on the palm round the hand's axis is the union of the balls of its
    tube's radius centred on its core circle, so it is first touched when the first of
    them is: first_touch_spheres on 720 of them (their union lies inside the torus, by
    (pi R / 720)^2 / 2a ~ 1e-6 in) against the mesh (48 x 24 sections, inscribed: later by
    at most its faces' depth). And not before its convex hull (which holds it)."""
    mechanism, surface, _ = hand
    R, a = 0.5, 0.75
    torus = trimesh.creation.torus(R, a, major_sections=96, minor_sections=48)
    torus.apply_translation((0.0, 0.0, a))
    mesh = ObjectMesh(torus.vertices, torus.faces)
    touch = first_touch_mesh(mechanism, surface, mesh)
    phi = np.linspace(0.0, 2 * np.pi, 720, endpoint=False)
    core = np.stack([R * np.cos(phi), R * np.sin(phi), np.full_like(phi, a)], -1)
    balls = first_touch_spheres(mechanism, surface, core, np.full(len(phi), a))
    t_balls = float(np.nanmin(balls.t))
    assert 0.0 <= touch.t - t_balls <= T_BAR
    hull = torus.convex_hull
    t_hull = first_touch_mesh(mechanism, surface, ObjectMesh(hull.vertices, hull.faces)).t
    assert t_hull <= touch.t + 1e-9


def _swept(mechanism, surface, points, around: float, half: float, n: int) -> float:
    """Brute force: the first of n configurations in around +- half at which any of the
    points (on the object) lies on or behind the finger's surface within its outline."""
    for t in np.linspace(around - half, around + half, n):
        A = mechanism.pose(np.asarray(t))
        q = (points - A[:3, 3]) @ A[:3, :3]
        on = surface.inside(q[:, 1], q[:, 2])
        if on.any() and (surface.point(q[on, 1], q[on, 2])[:, 0] - q[on, 0]).min() <= 0:
            return float(t)
    return math.nan


def test_an_l_shaped_union_is_touched_when_its_first_part_is(hand):
    """Touching a union is touching one of its parts: the L made of two boxes (manifold3d's
    union, non-convex) is first touched at the earlier of its boxes' first touches; a
    brute-force sweep of points every 0.01 in on its faces (touched no earlier than the
    solid, later by at most a sweep step and their spacing's sag) agrees; and its convex
    hull (which holds it) is touched no later. (first_touch_boxes is no reference here: it
    is exact face-on only, and conservative where an edge touches first, as the post's
    top edge does: 0.022 rad early.)"""
    mechanism, surface, _ = hand
    turn = axis_rotation((0.0, 0.0, 1.0), 0.3)
    parts = []
    for centre, half in (
        ((0.3, 0.0, 0.25), (0.6, 0.4, 0.25)),
        ((0.75, 0.0, 1.0), (0.15, 0.4, 1.0)),
    ):
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = turn, turn @ np.asarray(centre)
        parts.append(trimesh.creation.box(extents=2 * np.asarray(half), transform=T))
    ell = parts[0].union(parts[1])
    assert ell.is_watertight and ell.volume < ell.convex_hull.volume - 1e-3
    mesh = ObjectMesh(ell.vertices, ell.faces)
    touch = first_touch_mesh(mechanism, surface, mesh)
    each = [first_touch_mesh(mechanism, surface, ObjectMesh(p.vertices, p.faces)).t for p in parts]
    assert np.isfinite(touch.t)
    # manifold3d's union moves the corners to float32 (3e-8 in): the same t to 1e-6 rad
    assert abs(touch.t - float(np.nanmin(each))) <= 1e-6
    step = 2e-4
    swept = _swept(mechanism, surface, mesh.samples(0.01)[0], touch.t, 0.01, 101)
    assert touch.t - 1e-9 <= swept <= touch.t + step + 1e-4
    hull = ell.convex_hull
    t_hull = first_touch_mesh(mechanism, surface, ObjectMesh(hull.vertices, hull.faces)).t
    assert t_hull <= touch.t + 1e-9


def test_a_thin_plate_met_edge_on_is_found_on_any_grid(hand):
    """A plate 0.02 in thick (half the default grid's spacing across the finger), edge-on
    to the closing finger and longer than its outline, so that no corner of it is ever
    over the finger: its samples find it on the default grid and on a finer one, at the
    same t (its long edge, by Newton on the pieces inside the outline), and a brute-force
    sweep of points every 0.02 in on its end face agrees (later by at most a step of the
    sweep and the samples' spacing's sag)."""
    mechanism, surface, _ = hand
    box = trimesh.creation.box(extents=(2.0, 0.02, 6.0))
    box.apply_translation((0.3, 0.013, 2.0))
    mesh = ObjectMesh(box.vertices, box.faces)
    coarse = first_touch_mesh(mechanism, surface, mesh)
    fine = first_touch_mesh(mechanism, surface, mesh, grid=(41, 241))
    assert coarse.feature == "edge" and np.isfinite(coarse.t)
    assert abs(coarse.t - fine.t) <= 1e-9
    assert coarse.point[0] == pytest.approx(1.3, abs=1e-6)  # on the end face's edge
    end = mesh.samples(0.02)[0]
    end = end[end[:, 0] > 1.3 - 1e-9]
    step = 1e-4
    swept = _swept(mechanism, surface, end, coarse.t + 0.0029, 0.003, 61)
    assert coarse.t - 1e-9 <= swept <= coarse.t + step + 1e-4


def test_a_mechanism_without_a_speed_bound_finds_the_same_touch(hand):
    """A mechanism known only by its poses (no bound on its points' speed: no
    configuration skipped, the depth and pruning from sampled speeds) finds the same first
    touch."""
    mechanism, surface, objects = hand
    obj = _spheres(objects, "fingertip")
    mesh = _icosphere(obj.centres[0], float(obj.radii[0]))
    plain = SimpleNamespace(pose=mechanism.pose, travel=mechanism.travel)
    exact = first_touch_mesh(mechanism, surface, mesh)
    sampled = first_touch_mesh(plain, surface, mesh)
    assert abs(sampled.t - exact.t) <= 1e-9
    assert np.allclose(sampled.point, exact.point, atol=1e-6)


def test_overlapping_and_never(hand):
    """An object already through the open finger is reported overlapping (t NaN); one
    out of its reach, never touched."""
    mechanism, surface, _ = hand
    at = surface.point(0.0, 1.0)  # on the working surface at t = 0 ...
    A = mechanism.pose(np.asarray(mechanism.travel[0]))
    inside = A[:3, :3] @ at + A[:3, 3]  # ... where it is at t_min
    ball = _icosphere(inside, 0.2)
    touch = first_touch_mesh(mechanism, surface, ball)
    assert touch.overlapping and math.isnan(touch.t)
    far = first_touch_mesh(mechanism, surface, _icosphere(np.array([0.0, 20.0, 1.0]), 0.5))
    assert not far.overlapping and math.isnan(far.t) and far.feature == ""
