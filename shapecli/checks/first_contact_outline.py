"""First contact with polygon outlines (docs/conventions.md §2, verification 2): the disk's
two stages (:mod:`shapecli.checks.first_contact`) for an object of any simple outline.

The gap between the profile and a polygon P is min over the profile of the signed distance
to P (negative inside), as a disk's is min |x - c| - r.

1. *screening* on the polyline: the profile vertices' signed distance to P, only where
   the profile enters P's circumscribed circle (a cheap disk screening first, the exact
   one walked forward from there), which brackets the first touch;
2. *refinement* of the bracket on t, where the gap is the smallest signed distance of
   three kinds of point on the smooth profile curve: the closest points to P's vertices
   nearest the profile (a corner's touch, Newton as for a disk's centre), the point where
   the curve's tangent is parallel to the edge nearest its deepest vertex (an edge's touch,
   Newton as for a half-plane) and the profile vertices inside the circle. Each is a point
   of the curve measured exactly, so the gap is never below the true one, and equals it at
   a touch by a corner or an edge.

The reported normal is the effector's (the profile curve's), as for a disk.
"""

from __future__ import annotations

from functools import partial

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.first_contact import (
    Touch,
    TouchProfile,
    _effector_contact,
    first_touch_configuration,
)
from shapecli.geometry.polygon import centroid, edge_normals, signed_distance
from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.mechanisms.base import Mechanism

__all__ = ["first_touch_polygons", "seated"]

# polygon vertices per object followed to the smooth curve (the nearest to the profile's
# polyline): a corner that touches first is among the few nearest the profile
_NEAREST_VERTICES = 4
# points x edges at once in a convex screening's products
_CHUNK_POINTS = 2_000_000
# grid configurations screened per object and round of the forward walk, at most (the
# walk screens 1, 2, 4, ... at a time: the first is most often the touch)
_WALK_BLOCK = 16


class _Polygons:
    """k polygons of one vertex count moved into the effector frame: A(t)^-1 applied."""

    def __init__(self, mechanism: Mechanism, vertices: NDArray) -> None:
        self.mechanism = mechanism
        self.vertices = vertices  # (k, N, 2)
        self.center = centroid(vertices)  # (k, 2)
        self.radius = np.max(np.linalg.norm(vertices - self.center[:, None], axis=-1), axis=1)
        # the disk about the centroid inside the polygon (none where the centroid is outside)
        depth = signed_distance(self.center, vertices, np.arange(len(vertices)))[0]
        self.inner = np.clip(-depth, 0.0, None)
        e = np.roll(vertices, -1, axis=1) - vertices
        turn = (
            e[..., 0] * np.roll(e, -1, axis=1)[..., 1] - e[..., 1] * np.roll(e, -1, axis=1)[..., 0]
        )
        self.convex = np.all(turn >= 0, axis=1) | np.all(turn <= 0, axis=1)

    def at(self, objects: NDArray, t: NDArray) -> NDArray:
        """Vertices (m, N, 2) of polygons ``objects`` (m,) at configurations t (m,)."""
        T = inverse_pose(self.mechanism.pose(np.asarray(t, dtype=float)))
        return apply(T[:, None], self.vertices[objects])


def _edge_gap(points: NDArray, polys: NDArray, which: NDArray) -> NDArray:
    """max over a convex polygon's edges of m . (x - a): its signed distance inside, a
    positive lower bound of it outside (enough for a sign), at N products a point."""
    m = edge_normals(polys)  # (k, N, 2)
    b = np.sum(m * polys, axis=-1)  # (k, N)
    out = np.empty(len(points))
    step = max(1, _CHUNK_POINTS // polys.shape[1])
    for lo in range(0, len(points), step):
        sl = slice(lo, lo + step)
        w = which[sl]
        mw, x = m[w], points[sl]
        out[sl] = np.max(mw[..., 0] * x[:, :1] + mw[..., 1] * x[:, 1:] - b[w], axis=1)
    return out


def _near_profile_gap(
    profile: TouchProfile, polys: NDArray, radius: NDArray, sign=False, convex=None
):
    """Smallest signed distance of the profile vertices within ``radius`` of each
    polygon's centroid: (gap (m,), profile vertex (m,), nearest edge (m,)); inf, -1 where
    none is that near. ``sign``: the polygons are convex and only the gap's sign is asked
    (:func:`_edge_gap`; no edge is returned). ``convex`` (m,): which polygons are, for a
    cheaper exact answer (the exact distance only where the edge gap, its lower bound, is
    below the exact one at the edge gap's smallest)."""
    m = len(polys)
    c = centroid(polys)
    near = profile.tree.query_ball_point(c, radius)
    counts = np.array([len(n) for n in near])
    gap = np.full(m, np.inf)
    vertex = np.full(m, -1)
    edge = np.full(m, -1)
    if counts.sum() == 0:
        return gap, vertex, edge
    which = np.repeat(np.arange(m), counts)
    pts = np.concatenate([np.asarray(n, dtype=np.int64) for n in near if len(n)])
    first = np.r_[0, np.cumsum(counts)[:-1]][counts > 0]
    if sign:
        d, k = _edge_gap(profile.points[pts], polys, which), np.full(len(pts), -1)
    elif convex is not None and convex.all():
        e = _edge_gap(profile.points[pts], polys, which)
        lowest = np.lexsort((e, which))[first]  # each object's smallest edge gap
        bound = np.full(m, np.inf)
        bound[which[lowest]] = signed_distance(profile.points[pts[lowest]], polys, which[lowest])[0]
        # (inside, the edge gap is the distance itself: equal to rounding)
        slack = 1e-12 * radius[which]
        keep = e <= bound[which] + slack
        keep[lowest] = True
        keep = np.flatnonzero(keep)
        d, k = np.full(len(pts), np.inf), np.full(len(pts), -1)
        d[keep], k[keep], _ = signed_distance(profile.points[pts[keep]], polys, which[keep])
    else:
        d, k, _ = signed_distance(profile.points[pts], polys, which)
    order = np.lexsort((d, which))  # by object, deepest first
    best = order[first]
    rows = which[best]
    gap[rows], vertex[rows], edge[rows] = d[best], pts[best], k[best]
    return gap, vertex, edge


def _smooth_gap(profile: TouchProfile, polys: NDArray, radius, inner, convex) -> tuple:
    """Gap (m,) from polygons (m, N, 2) in the effector frame to the smooth profile, with
    the piece and position (m,) of the curve point that sets it (see the module notes;
    ``radius`` and ``inner``: the circles about the centroids round and inside them)."""
    m, n_v = polys.shape[:2]
    flat = polys.reshape(-1, 2)
    owner = np.repeat(np.arange(m), n_v)

    def sd_of(objects):
        def gap_of(piece, u):
            return signed_distance(profile._eval(piece, u), polys, objects)[0]

        return gap_of

    # 1. corners: the polygon vertices nearest the polyline, to their closest curve points
    dist, vertex = profile.tree.query(flat)
    take = min(_NEAREST_VERTICES, n_v)
    pick = np.argsort(dist.reshape(m, n_v), axis=1)[:, :take]
    idx = (pick + np.arange(m)[:, None] * n_v).ravel()
    q, objects = flat[idx], owner[idx]
    piece, u = profile._start(vertex[idx])

    def corner(curve, sel, uk):
        d = curve.spline(uk) - q[sel]
        d1, d2 = curve.d1(uk), curve.d2(uk)
        return np.sum(d * d1, -1), np.sum(d1 * d1, -1) + np.sum(d * d2, -1)

    g, piece, u = profile._refine(piece, u, corner, sd_of(objects))
    g, piece, u = g.reshape(m, take), piece.reshape(m, take), u.reshape(m, take)
    k = np.argmin(g, axis=1)
    rows = np.arange(m)
    gap, best_piece, best_u = g[rows, k], piece[rows, k], u[rows, k]
    # deep inside (the polyline in the inner disk): a negative gap is all that is asked
    deep = profile.polyline_disk_gap(centroid(polys), inner)
    deep = np.where(inner > 0, deep, np.inf)  # no inner disk: a centroid outside
    gap = np.where(deep <= 0, np.minimum(gap, deep), gap)
    # 3. the profile vertices inside the circle (widened by the gap found so far)
    reach = radius + np.clip(gap, 0.0, None)
    g3, pv, edge = _near_profile_gap(profile, polys, reach, convex=convex)
    has = (pv >= 0) & (deep > 0)
    if has.any():
        p3, u3 = profile._start(pv[has])
        better = g3[has] < gap[has]
        sel = np.flatnonzero(has)[better]
        gap[sel], best_piece[sel], best_u[sel] = g3[has][better], p3[better], u3[better]
        # 2. edges: the curve's deepest point against the edge nearest its deepest vertex
        mo = edge_normals(polys)[np.flatnonzero(has), edge[has]]
        p2, u2 = profile._start(pv[has])

        def flat_edge(curve, sel2, uk):
            return np.sum(mo[sel2] * curve.d1(uk), -1), np.sum(mo[sel2] * curve.d2(uk), -1)

        g2, p2, u2 = profile._refine(p2, u2, flat_edge, sd_of(np.flatnonzero(has)))
        better = g2 < gap[has]
        sel = np.flatnonzero(has)[better]
        gap[sel], best_piece[sel], best_u[sel] = g2[better], p2[better], u2[better]
    return gap, best_piece, best_u


def _screen(profile: TouchProfile, polygons: _Polygons, grid: NDArray) -> NDArray:
    """(k, grid) gaps for :func:`first_touch_configuration`: exact on the polyline at
    t_min and at the first touch, positive elsewhere (only those two are read)."""
    k = len(polygons.vertices)
    T = inverse_pose(polygons.mechanism.pose(grid))  # (g, 3, 3)
    c = apply(T[None], polygons.center[:, None])  # (k, g, 2)
    circle = profile.polyline_disk_gap(c, polygons.radius[:, None])
    screened = np.ones((k, len(grid)))
    objects = np.arange(k)

    def exact(obj, cols):
        polys = polygons.at(obj, grid[cols])
        # the polyline inside the inner disk is inside the polygon: touched, no more asked
        inner = profile.polyline_disk_gap(centroid(polys), polygons.inner[obj])
        inner = np.where(polygons.inner[obj] > 0, inner, np.inf)  # a centroid outside
        gap = np.where(inner <= 0, inner, np.inf)
        rest = np.flatnonzero(inner > 0)
        convex = polygons.convex[obj][rest]
        for flag in (True, False):
            sel = rest[convex == flag]
            if sel.size:
                near = _near_profile_gap(profile, polys[sel], polygons.radius[obj][sel], flag)
                gap[sel] = near[0]
        return gap

    start = circle[:, 0] <= 0
    if start.any():
        screened[start, 0] = np.minimum(exact(objects[start], np.zeros(start.sum(), int)), 1.0)
    inside = circle <= 0
    inside[:, 0] = False
    cols = [np.flatnonzero(row) for row in inside]
    cursor = np.zeros(k, dtype=np.int64)
    size = np.ones(k, dtype=np.int64)  # columns per round: 1, 2, 4, ... _WALK_BLOCK
    active = np.array([len(c) > 0 for c in cols]) & ~(screened[:, 0] <= 0)
    while active.any():
        obj, col = [], []
        for i in np.flatnonzero(active):
            block = cols[i][cursor[i] : cursor[i] + size[i]]
            obj += [i] * len(block)
            col += block.tolist()
        obj, col = np.asarray(obj), np.asarray(col)
        gap = exact(obj, col)
        for i in np.flatnonzero(active):
            mine = obj == i
            hit = np.flatnonzero(gap[mine] <= 0)
            if hit.size:
                screened[i, col[mine][hit[0]]] = gap[mine][hit[0]]
                active[i] = False
            else:
                cursor[i] += size[i]
                size[i] = min(2 * size[i], _WALK_BLOCK)
                active[i] = cursor[i] < len(cols[i])
    return screened


def _first_touch_group(mechanism, profile: TouchProfile, vertices: NDArray) -> Touch:
    polygons = _Polygons(mechanism, vertices)
    grid = np.linspace(*mechanism.travel, tol.FIRST_CONTACT_GRID)
    screened = _screen(profile, polygons, grid)
    objects = np.arange(len(vertices))

    def smooth(t):
        return _smooth_gap(
            profile, polygons.at(objects, t), polygons.radius, polygons.inner, polygons.convex
        )

    t, found, overlapping = first_touch_configuration(grid, screened, lambda t: smooth(t)[0])
    _, piece, u = smooth(t)
    point, normal = partial(_effector_contact, mechanism, profile)(t, piece, u)
    nan = np.full_like(point, np.nan)
    return Touch(
        t=np.where(found, t, np.nan),
        point=np.where(found[:, None], point, nan),
        normal=np.where(found[:, None], normal, nan),
        piece=piece,
        u=u,
        overlapping=overlapping,
    )


def first_touch_polygons(mechanism: Mechanism, profile: TouchProfile, polygons) -> Touch:
    """First touch of the closing profile with each of k simple polygons (a list of
    (N_i, 2) vertex arrays, workspace, either orientation), grouped by vertex count."""
    polygons = [np.asarray(p, dtype=float) for p in polygons]
    k = len(polygons)
    t = np.full(k, np.nan)
    point, normal = np.full((k, 2), np.nan), np.full((k, 2), np.nan)
    piece, u = np.zeros(k, dtype=np.int64), np.zeros(k)
    overlapping = np.zeros(k, dtype=bool)
    for count in sorted({len(p) for p in polygons}):
        idx = np.flatnonzero([len(p) == count for p in polygons])
        touch = _first_touch_group(mechanism, profile, np.stack([polygons[i] for i in idx]))
        t[idx], point[idx], normal[idx] = touch.t, touch.point, touch.normal
        piece[idx], u[idx], overlapping[idx] = touch.piece, touch.u, touch.overlapping
    return Touch(t, point, normal, piece, u, overlapping)


def seated(
    mechanism: Mechanism, profile: TouchProfile, t: float, planned: NDArray, size: float
) -> tuple[NDArray, NDArray] | None:
    """The contact at the planned point when a first touch off it still seats the outline
    as planned (None when it does not): at that configuration the planned point is within
    ``OUTLINE_SEATED_REL`` x size of the finger. A finger slightly concave across the
    planned edge touches the edge's ends (or the next corner) first, and the object rests
    on them and, to that gap, on the planned point. Returns the finger's point closest to
    the planned one and its outward normal there, in the workspace at ``t``."""
    pose = mechanism.pose(np.array([t]))
    q = apply(inverse_pose(pose), np.asarray(planned)[None])
    gap, piece, u = profile.disk_gap(q, np.zeros(1))
    if not abs(gap[0]) <= tol.OUTLINE_SEATED_REL * size:
        return None
    point = apply(pose, profile._eval(piece, u))[0]
    normal = profile._normal(piece, u)[0] @ np.asarray(pose)[0, :2, :2].T
    return point, normal
