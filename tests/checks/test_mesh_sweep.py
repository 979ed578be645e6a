"""The revolute finger's swept surface (checks/mesh_sweep.py), the faces' turn bounds
(checks/mesh_turns.py), the spline's Hessian bounds (HeightSurface.curvature_bounds) and
the fast path of first_touch_meshes (checks/mesh_lockstep.py), on the enveloping hand's
finger: against turns found by bisecting the x-gap in t, sampled derivatives and the
general path's touches."""

import math

import numpy as np
import pytest
import yaml

from shapecli.checks import first_contact_mesh as fcm
from shapecli.checks.mesh_gaps import pose, to_finger, x_gap
from shapecli.checks.mesh_sweep import corner_bounds, swept_surface
from shapecli.checks.mesh_turns import face_bounds, faces_between, placement_turns, refined
from shapecli.geometry.mesh import ObjectMesh
from tests.helpers import ENVELOPING_GRASP, ENVELOPING_HAND, upright_icosphere

trimesh = pytest.importorskip("trimesh")

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def finger():
    """The enveloping hand's joint and working surface (made for spheres r 0.75..1.5)."""
    from shapecli.config.load import load_text
    from shapecli.synth.hand import synthesize_hand

    grasp = {"type": "circular_enveloping", "radius": [0.75, 1.5], **ENVELOPING_GRASP}
    task = {"name": "sweep", **ENVELOPING_HAND}
    task["hand"] = {**task["hand"], "grasps": [grasp]}
    resolved = load_text(yaml.safe_dump(task, sort_keys=False))
    return resolved.mechanism, synthesize_hand(resolved).surface


def _true_turns(mechanism, surface, X, guess):
    """The turn at which each point lies on the surface (x-gap zero), by bisection in t
    from the bracket guess +- 0.2 rad (NaN where its x-gap has no sign change there: off
    the surface's footprint)."""
    a, b = guess - 0.2, guess + 0.2

    def gap(t):
        A = np.asarray(mechanism.pose(t))
        q = np.einsum("kj,kji->ki", X - A[:, :3, 3], A[:, :3, :3])
        return x_gap(surface, q)

    ga, gb = gap(a), gap(b)
    ok = np.isfinite(ga) & np.isfinite(gb) & (ga > 0) & (gb <= 0)
    for _ in range(40):
        m = 0.5 * (a + b)
        gm = gap(m)
        closed = np.isfinite(gm) & (gm <= 0)
        b, a = np.where(closed, m, b), np.where(closed, a, m)
    return np.where(ok, 0.5 * (a + b), np.nan)


def test_the_table_gives_sheet_points_their_turn(finger):
    """A point of the surface turned by t about the joint meets it after the turn t: the
    table's turn within its stated error there (bounded at 1e-4 rad: its second
    differences times the safety over cells of 1/256 of the outline)."""
    mechanism, surface = finger
    sweep = swept_surface(mechanism, surface)
    assert sweep is not None
    bounds = corner_bounds(sweep, 0.05)
    P, _ = surface.grid(21, 61)
    P = P.reshape(-1, 3)
    for t in (-0.5, 0.0, 0.7):
        A = pose(mechanism, t)
        Q = P @ A[:3, :3].T + A[:3, 3]
        r, theta, value, *_ = bounds.at(Q)
        turn = theta - value
        ok = np.isfinite(turn)
        assert ok.mean() > 0.8  # all but the rim's cells (a tenth of the grid's points)
        # the cell's own bound (each node's covers the cells round it)
        d = Q[ok] - sweep.centre
        i = np.rint((r[ok] - sweep.r0) / sweep.h).astype(int)
        j = np.rint((d @ sweep.axis - sweep.a0) / sweep.h).astype(int)
        error = sweep.error[i, j]
        assert np.all(np.abs(turn[ok] - t) <= error)
        assert float(error.max()) < 1e-4


def test_the_splines_hessian_bounds_hold(finger):
    """|F_yy|, |F_yz|, |F_zz| sampled over the outline never exceed their cell's bound."""
    _, surface = finger
    ey, ez, H = surface.curvature_bounds()
    rng = np.random.default_rng(1)
    y = rng.uniform(ey[0], ey[-1], 20000)
    z = rng.uniform(ez[0], ez[-1], 20000)
    _, _, _, fyy, fyz, fzz = surface.jet(y, z)
    i = np.clip(np.searchsorted(ey, y, side="right") - 1, 0, len(ey) - 2)
    j = np.clip(np.searchsorted(ez, z, side="right") - 1, 0, len(ez) - 2)
    sampled = np.abs(np.stack([fyy, fyz, fzz], -1))
    assert np.all(sampled <= H[i, j] * (1 + 1e-12) + 1e-12)


def test_face_bounds_hold_the_faces_turns(finger):
    """An icosphere (subdivision 3, r 1.2) where the finger closes on it: every face near
    the first touch has its bounds (the corners', then the lattice's) round the true turns
    at 15 points on it (bisected in t)."""
    mechanism, surface = finger
    sweep = swept_surface(mechanism, surface)
    ico = upright_icosphere(3, 1.2)
    mesh = ObjectMesh(ico.vertices + np.array([0.0, 0.0, 1.4]), ico.faces)
    tri = mesh.triangles
    edge = np.linalg.norm(tri - np.roll(tri, -1, axis=1), axis=2).max(axis=1)
    vertex_edge = np.zeros(len(mesh.vertices))
    for k in range(3):
        np.maximum.at(vertex_edge, mesh.faces[:, k], edge)
    bounds = corner_bounds(sweep, float(edge.max()))
    fine = corner_bounds(sweep, float(edge.max()) / 4)
    lo, hi = mechanism.travel
    start = lo - 0.5 * (2 * math.pi - (hi - lo))
    d = mesh.vertices - sweep.centre
    frame = (d @ sweep.u, d @ sweep.w, d @ sweep.axis)
    turns = placement_turns(bounds, mesh, frame, edge, vertex_edge, start)
    first = float(np.nanmin(np.where(turns.lower >= lo, turns.lower, np.nan)))
    faces, low, up, close = face_bounds(
        turns, mesh, faces_between(turns, mesh, lo, first + 0.05), start
    )
    keep = (low >= lo) & (low <= first + 0.05)
    faces, low, up, close = faces[keep], low[keep], up[keep], close[keep]
    assert 5 <= len(faces)
    sharp, _ = refined(fine, mesh, mesh.vertices, faces, edge, low, close, 2)
    assert np.all(sharp >= low)
    w = np.array([(i, j, 4 - i - j) for i in range(5) for j in range(5 - i)]) / 4.0
    X = np.einsum("mk,fkd->fmd", w, mesh.vertices[mesh.faces[faces]]).reshape(-1, 3)
    guess = np.repeat(np.where(np.isfinite(close), close, low), len(w))
    true = _true_turns(mechanism, surface, X, guess).reshape(len(faces), -1)
    seen = np.isfinite(true)
    assert seen.sum() >= 50
    has = seen.any(axis=1)
    least = np.nanmin(true[has], axis=1)
    most = np.nanmax(true[has], axis=1)
    assert np.all(low[has] <= least) and np.all(sharp[has] <= least)
    assert np.all(up[has] >= most)


def test_the_fast_path_finds_the_general_paths_touches(finger, monkeypatch):
    """Icospheres at five scales and lifts (subdivision 4): the placements taken together
    on the swept surface are first touched as the general path finds them one by one (t
    within FIRST_CONTACT_TOL_REL of the travel, the same point to 1e-8 in), or earlier
    where the general path's touch is its grid fallback at the rim: a feature through the
    surface inside the outline that its screen missed (the fast path's touch checked
    there: its x-gap closes within the tolerance)."""
    mechanism, surface = finger
    ico = upright_icosphere(4, 1.0)
    mesh = ObjectMesh(ico.vertices, ico.faces)
    scales = np.linspace(0.8, 1.4, 5)
    offsets = np.stack([np.zeros(5), np.zeros(5), 0.9 * scales + 0.3], -1)
    fast = fcm.first_touch_meshes(mechanism, surface, mesh, scales, offsets)
    monkeypatch.setattr(fcm, "swept_touches", lambda *args: [None] * len(scales))
    general = fcm.first_touch_meshes(mechanism, surface, mesh, scales, offsets)
    lo, hi = mechanism.travel
    width = 1e-10 * (hi - lo)
    same = 0
    for f, g, s, o in zip(fast, general, scales, offsets, strict=True):
        assert math.isfinite(g.t) and math.isfinite(f.t)
        if abs(f.t - g.t) <= width:
            assert np.linalg.norm(f.point - g.point) <= 1e-8
            same += 1
            continue
        assert g.feature == "grid" and f.t < g.t
        assert f.feature == "vertex"  # checked directly: through the surface just after
        V = s * mesh.vertices[f.index] + o
        assert x_gap(surface, to_finger(pose(mechanism, f.t + width), V[None]))[0] <= 0
        assert x_gap(surface, to_finger(pose(mechanism, f.t - width), V[None]))[0] > 0
    assert same >= 3
