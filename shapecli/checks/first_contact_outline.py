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

Cost: an outline of many edges is indexed once where it rests
(:class:`~shapecli.geometry.polygon.EdgeIndex`): at each configuration the few points
asked about are moved into its frame to find its near edges and vertices, and those are
measured moved into the effector frame (the numbers an every-edge measure gives); of the
points whose least gap is asked, only those the circumscribed circle's bound lets be the
least are measured; and the root finder's rounds re-measure only the outlines whose
configuration changed. A target's family is copies of one outline: what the check needs
of the shape (centroid, circles, run lengths, edge lines, a vertex tree) is computed once
per reference and mapped (:class:`~shapecli.checks.outline_shapes.Outlines`), and the
corners nearest the profile are looked up from the profile's vertices near the outline.
A round outline's check then costs about one run of sqrt(N) edges per point, and nothing
per object that grows with N but the copy's check, once.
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
from shapecli.checks.outline_shapes import Outlines, circle_inside, edge_gap, nearest_corners
from shapecli.geometry.polygon import LOCAL_EDGES, centroid
from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.mechanisms.base import Mechanism

__all__ = ["first_touch_polygons", "seated", "seated_many"]

# polygon vertices per object followed to the smooth curve (the nearest to the profile's
# polyline): a corner that touches first is among the few nearest the profile
_NEAREST_VERTICES = 4
# grid configurations screened per object and round of the forward walk, at most (the
# walk screens 1, 2, 4, ... at a time: the first is most often the touch)
_WALK_BLOCK = 16


def _least(lower: NDArray, group: NDArray, m: int, measure, slack: NDArray, ceiling=None):
    """Values (n,) and edges (n,) of n points in m groups, measured (``measure(idx)`` ->
    (values, edges)) only where a point can be its group's least: its lower bound
    ``lower`` (n,) not above the least measured so far (nor ``ceiling`` (m,), when given)
    by more than ``slack`` (n,); inf and -1 elsewhere (a point not finite too). Each
    group's point of least lower bound is measured first. The least of each group, and
    the first point that has it, are those of every point measured."""
    d = np.full(len(lower), np.inf)
    k = np.full(len(lower), -1, dtype=np.int64)
    idx = np.flatnonzero(np.isfinite(lower))
    if not idx.size:
        return d, k
    order = idx[np.lexsort((lower[idx], group[idx]))]
    lowest = order[np.r_[0, np.flatnonzero(np.diff(group[order])) + 1]]
    d[lowest], k[lowest] = measure(lowest)
    bound = np.full(m, np.inf) if ceiling is None else np.asarray(ceiling, dtype=float).copy()
    bound[group[lowest]] = np.minimum(bound[group[lowest]], d[lowest])
    keep = np.zeros(len(lower), dtype=bool)
    keep[idx] = lower[idx] <= bound[group[idx]] + slack[idx]
    keep[lowest] = False
    keep = np.flatnonzero(keep)
    if keep.size:
        d[keep], k[keep] = measure(keep)
    return d, k


def _circle_bound(outlines: Outlines, ids: NDArray, T: NDArray, x: NDArray) -> NDArray:
    """A lower bound (n,) of the signed distance of effector points x (n, 2) to polygons
    ``ids`` (n,) moved by ``T`` (n, 3, 3): the distance to their circumscribed circles
    about the centroid (outside it, the polygon is no nearer; inside, the boundary is
    met before the circle along the ray from the centre). Tight on round outlines."""
    c = apply(T, outlines.center[ids])
    return np.linalg.norm(x - c, axis=-1) - outlines.radius[ids]


def _near_profile_gap(
    profile: TouchProfile,
    outlines: Outlines,
    ids: NDArray,
    A: NDArray,
    radius: NDArray,
    sign=False,
    convex=None,
):
    """Smallest signed distance of the profile vertices within ``radius`` of each
    polygon's centroid, polygons ``ids`` (m,) at poses ``A`` (m, 3, 3): (gap (m,), profile
    vertex (m,), nearest edge (m,)); inf, -1 where none is that near. ``sign``: the
    polygons are convex and only the gap's sign is asked (:func:`_edge_gap`; no edge is
    returned). ``convex`` (m,): which polygons are, for a cheaper exact answer on few
    edges (the exact distance only where the edge gap, its lower bound, is below the exact
    one at the edge gap's smallest); over ``LOCAL_EDGES`` edges the exact distance, near
    edges only, is cheaper still."""
    m = len(ids)
    T = inverse_pose(A)
    c = apply(T, outlines.center[ids])
    near = profile.tree.query_ball_point(c, radius)
    counts = np.fromiter((len(n) for n in near), dtype=np.int64, count=m)
    gap = np.full(m, np.inf)
    vertex = np.full(m, -1)
    edge = np.full(m, -1)
    if counts.sum() == 0:
        return gap, vertex, edge
    which = np.repeat(np.arange(m), counts)
    pts = np.fromiter((i for n in near for i in n), dtype=np.int64, count=int(counts.sum()))
    first = np.r_[0, np.cumsum(counts)[:-1]][counts > 0]
    q, poly, Tq = profile.points[pts], ids[which], T[which]
    few = outlines.vertices.shape[1] <= LOCAL_EDGES
    # (inside, a convex polygon's edge gap is the distance itself: equal to rounding)
    slack = 1e-12 * radius[which]

    def exact(i):
        return outlines.distance(q[i], poly[i], Tq[i])[:2]

    if sign:
        d, k = edge_gap(apply(A[which], q), outlines, poly), np.full(len(pts), -1)
    elif few and convex is not None and convex.all():
        d, k = _least(edge_gap(apply(A[which], q), outlines, poly), which, m, exact, slack)
    elif few:
        d, k, _ = outlines.distance(q, poly, Tq)
    else:
        d, k = _least(_circle_bound(outlines, poly, Tq, q), which, m, exact, slack)
    order = np.lexsort((d, which))  # by object, deepest first
    best = order[first]
    rows = which[best]
    gap[rows], vertex[rows], edge[rows] = d[best], pts[best], k[best]
    return gap, vertex, edge


def _inner_gap(profile: TouchProfile, outlines: Outlines, ids: NDArray, T: NDArray, below=None):
    """The polyline's gap (m,) to the disk inside each polygon ``ids`` (m,) about its
    centroid, the polygons moved by ``T`` (m, 3, 3) into the effector frame (inf where
    there is no such disk: a centroid outside).

    The centroid alone is moved (the moved vertices' centroid differs from it by rounding,
    ~1e-15 of the size). On up to ``LOCAL_EDGES`` edges, where every distance of the gap is
    measured on the moved vertices at a few products each, so is this one where its value
    counts: where it is the polygon's gap (negative, at or under ``below`` (m,), the gap
    found otherwise) or its sign is rounding (within ``OUTLINE_CENTROID_REL`` of zero)."""
    inner = outlines.inner[ids]
    gap = profile.polyline_disk_gap(apply(T, outlines.center[ids]), inner)
    if outlines.vertices.shape[1] <= LOCAL_EDGES:
        slack = tol.OUTLINE_CENTROID_REL * outlines.radius[ids]
        close = np.abs(gap) <= slack
        if below is not None:
            close |= (gap <= 0) & (gap <= below + slack)
        close = np.flatnonzero(close & (inner > 0))
        if close.size:
            c = centroid(apply(T[close][:, None], outlines.vertices[ids[close]]))
            gap[close] = profile.polyline_disk_gap(c, inner[close])
    return np.where(inner > 0, gap, np.inf)


def _smooth_gap(profile: TouchProfile, outlines: Outlines, ids: NDArray, t: NDArray) -> tuple:
    """Gap (m,) from polygons ``ids`` (m,) at configurations t (m,) to the smooth profile,
    with the piece and position (m,) of the curve point that sets it (see the module
    notes)."""
    m = len(ids)
    A, T = outlines.poses(t)
    radius, convex = outlines.radius[ids], outlines.convex[ids]

    def sd_of(rows, ceiling=None):
        """The gap of curve points, one per row ``rows`` (polygons ``ids[rows]``): exact
        where it can be its polygon's least (and below ``ceiling``), inf elsewhere --
        only the least is read."""
        poly, Tr = ids[rows], T[rows]
        slack = 1e-12 * radius[rows]  # rounding: the bound and the distance

        def gap_of(piece, u):
            x = profile._eval(piece, u)

            def exact(i):
                return outlines.distance(x[i], poly[i], Tr[i])[:2]

            lower = _circle_bound(outlines, poly, Tr, x)
            return _least(lower, rows, m, exact, slack, ceiling)[0]

        return gap_of

    # 1. corners: the polygon vertices nearest the polyline, to their closest curve points
    take = min(_NEAREST_VERTICES, outlines.vertices.shape[1])
    q, vertex = nearest_corners(profile, outlines, ids, T, take)
    q, objects = q.reshape(-1, 2), np.repeat(np.arange(m), take)
    piece, u = profile._start(vertex.ravel())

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
    deep = _inner_gap(profile, outlines, ids, T, below=gap)
    gap = np.where(deep <= 0, np.minimum(gap, deep), gap)
    # 3. the profile vertices inside the circle (widened by the gap found so far)
    reach = radius + np.clip(gap, 0.0, None)
    g3, pv, edge = _near_profile_gap(profile, outlines, ids, A, reach, convex=convex)
    has = (pv >= 0) & (deep > 0)
    if has.any():
        sel_has = np.flatnonzero(has)
        p3, u3 = profile._start(pv[has])
        better = g3[has] < gap[has]
        sel = sel_has[better]
        gap[sel], best_piece[sel], best_u[sel] = g3[has][better], p3[better], u3[better]
        # 2. edges: the curve's deepest point against the edge nearest its deepest vertex
        mo = outlines.index.normals(ids[sel_has], edge[has], T[sel_has])
        p2, u2 = profile._start(pv[has])

        def flat_edge(curve, sel2, uk):
            return np.sum(mo[sel2] * curve.d1(uk), -1), np.sum(mo[sel2] * curve.d2(uk), -1)

        g2, p2, u2 = profile._refine(p2, u2, flat_edge, sd_of(sel_has, gap))
        better = g2 < gap[has]
        sel = sel_has[better]
        gap[sel], best_piece[sel], best_u[sel] = g2[better], p2[better], u2[better]
    return gap, best_piece, best_u


def _screen(profile: TouchProfile, outlines: Outlines, grid: NDArray) -> NDArray:
    """(k, grid) gaps for :func:`first_touch_configuration`: exact on the polyline at
    t_min and at the first touch, positive elsewhere (only those two are read)."""
    k = len(outlines.vertices)
    T = inverse_pose(outlines.mechanism.pose(grid))  # (g, 3, 3)
    c = apply(T[None], outlines.center[:, None])  # (k, g, 2)
    inside = circle_inside(profile, c, outlines.radius)
    screened = np.ones((k, len(grid)))
    objects = np.arange(k)

    def exact(obj, cols):
        A, T = outlines.poses(grid[cols])
        # the polyline inside the inner disk is inside the polygon: touched, no more asked
        inner = _inner_gap(profile, outlines, obj, T)
        gap = np.where(inner <= 0, inner, np.inf)
        rest = np.flatnonzero(inner > 0)
        convex = outlines.convex[obj][rest]
        for flag in (True, False):
            sel = rest[convex == flag]
            if sel.size:
                near = _near_profile_gap(
                    profile, outlines, obj[sel], A[sel], outlines.radius[obj][sel], flag
                )
                gap[sel] = near[0]
        return gap

    start = inside[:, 0]
    if start.any():
        screened[start, 0] = np.minimum(exact(objects[start], np.zeros(start.sum(), int)), 1.0)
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


def _last_gap(profile: TouchProfile, outlines: Outlines):
    """The smooth gap at one configuration per polygon, ``smooth(t)`` -> (gap, piece, u)
    (k,), measured only for the polygons whose t changed since the last call: the root
    finder asks every polygon each round, most of them at the t they were last asked (their
    bracket already closed), and a polygon's gap depends on its own t alone."""
    k = len(outlines.vertices)
    last_t = np.full(k, np.nan)
    gap, piece, u = np.zeros(k), np.zeros(k, dtype=np.int64), np.zeros(k)

    def smooth(t):
        t = np.asarray(t, dtype=float)
        ids = np.flatnonzero(~(t == last_t))
        if ids.size:
            gap[ids], piece[ids], u[ids] = _smooth_gap(profile, outlines, ids, t[ids])
            last_t[ids] = t[ids]
        return gap.copy(), piece.copy(), u.copy()

    return smooth


def _first_touch_group(mechanism, profile: TouchProfile, vertices: NDArray) -> Touch:
    outlines = Outlines(mechanism, vertices)
    grid = np.linspace(*mechanism.travel, tol.FIRST_CONTACT_GRID)
    screened = _screen(profile, outlines, grid)
    smooth = _last_gap(profile, outlines)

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
    ok, point, normal = seated_many(
        mechanism, profile, np.array([t]), np.asarray(planned)[None], np.array([size])
    )
    return (point[0], normal[0]) if ok[0] else None


def seated_many(
    mechanism: Mechanism, profile: TouchProfile, t: NDArray, planned: NDArray, size: NDArray
) -> tuple[NDArray, NDArray, NDArray]:
    """:func:`seated` for n first touches at once (t (n,), planned points (n, 2), sizes
    (n,)): (seated (n,), point (n, 2), normal (n, 2)), the point and normal meaningful
    where seated."""
    pose = mechanism.pose(np.asarray(t, dtype=float))
    q = apply(inverse_pose(pose), np.asarray(planned, dtype=float))
    gap, piece, u = profile.disk_gap(q, np.zeros(len(q)))
    ok = np.abs(gap) <= tol.OUTLINE_SEATED_REL * np.asarray(size, dtype=float)
    point = apply(pose, profile._eval(piece, u))
    normal = (profile._normal(piece, u)[:, None] @ np.swapaxes(pose[:, :2, :2], -1, -2))[:, 0]
    return ok, point, normal
