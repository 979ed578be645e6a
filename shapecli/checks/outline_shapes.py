"""The outlines the planar first-contact check measures
(:mod:`shapecli.checks.first_contact_outline`), and the searches that scale with their
edge count: each outline's shape computed once per reference of its copies, the corners
nearest the profile, and the circle screening over the grid.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from shapecli.checks.first_contact import TouchProfile
from shapecli.geometry.polygon import (
    LOCAL_EDGES,
    centroid,
    edge_index,
    edge_normals,
    indexed_signed_distance,
)
from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.mechanisms.base import Mechanism

__all__ = ["Outlines", "circle_inside", "edge_gap", "nearest_corners"]

# points x edges at once in a convex screening's products
_CHUNK_POINTS = 2_000_000
# the bound on the distance of an outline's nearest vertices to the profile is widened by
# this share of its size: it is measured in its reference's frame and mapped, and its
# annulus mapped from the reference's (rounding, ~1e-15 of the size; the copy's own
# distance from the reference's image is added)
_ANNULUS_MARGIN_REL = 1e-9
# the circle screening measures the nearest profile vertex at every this-th grid
# configuration, and the polyline's gap only where that leaves its sign open; the bounds
# are widened by _SCREEN_MARGIN_REL of the outline's size (rounding, ~1e-15 of it)
_SCREEN_STRIDE = 8
_SCREEN_MARGIN_REL = 1e-9
# profile vertices whose nearest outline vertices bound the nearest ones' distance: on a
# finger that hugs a round outline (tens of its vertices within a few edges of it), 16
# bound it to ~1.1 x the true distance (4: ~4 x, twice the profile vertices looked up)
_SEEDS = 16
# outlines whose edges are shorter than this many profile segments find their vertices
# nearest the profile from the profile's vertices (fewer of them lie along a touch)
_TREE_SPACING = 2.0


class Outlines:
    """k polygons of one vertex count where they rest (the workspace), indexed once.

    At configuration t a polygon stands at A(t)^-1 in the effector frame. Its near vertices
    and edges are found here, in its own frame, from the few effector points moved there by
    A(t) (distance is invariant under the rigid motion), so the polygons' trees are built
    once; distances are measured to those edges moved into the effector frame. What the
    check needs of each shape (centroid, circumscribed and inner circles, convexity, edge
    lines, a tree of its vertices) is computed on the references of the polygons' copies
    (:class:`~shapecli.geometry.polygon_copies.Copies`) and mapped onto each copy, the
    circles widened (narrowed) by the copy's distance from the reference's image.
    """

    def __init__(self, mechanism: Mechanism, vertices: NDArray) -> None:
        from scipy.spatial import cKDTree

        self.mechanism = mechanism
        self.vertices = vertices  # (k, N, 2)
        self.index = edge_index(vertices)
        copies = self.copies = self.index.copies
        refs = copies.references
        self.ref = np.searchsorted(refs, copies.ref)  # (k,): each polygon's reference row
        v = vertices[refs]  # (r, N, 2)
        center = centroid(v)
        self.center = apply(copies.from_ref, center[self.ref])  # (k, 2)
        far = np.linalg.norm(v - center[:, None], axis=-1)  # (r, N)
        s, dev = copies.scale, copies.dev
        perimeter = np.sum(np.linalg.norm(np.roll(v, -1, axis=1) - v, axis=-1), axis=1)
        self.edge = s * perimeter[self.ref] / v.shape[1]  # (k,): the mean edge's length
        self.radius = s * np.max(far, axis=1)[self.ref] + dev
        self.nearest = np.clip(s * np.min(far, axis=1)[self.ref] - dev, 0.0, None)
        # the disk about the centroid inside the polygon (none where the centroid is outside)
        depth = indexed_signed_distance(center, self.index, refs)[0]
        self.inner = np.clip(s * np.clip(-depth, 0.0, None)[self.ref] - dev, 0.0, None)
        e = np.roll(v, -1, axis=1) - v
        turn = (
            e[..., 0] * np.roll(e, -1, axis=1)[..., 1] - e[..., 1] * np.roll(e, -1, axis=1)[..., 0]
        )
        self.convex = (np.all(turn >= 0, axis=1) | np.all(turn <= 0, axis=1))[self.ref]
        self.normals = edge_normals(v)  # (r, N, 2), the references'
        self.offset = np.sum(self.normals * v, axis=-1)  # (r, N): m . a
        self.trees = [cKDTree(p) for p in v]

    def poses(self, t: NDArray) -> tuple[NDArray, NDArray]:
        """A(t) and A(t)^-1 (m, 3, 3): effector to workspace and back."""
        A = self.mechanism.pose(np.asarray(t, dtype=float))
        return A, inverse_pose(A)

    def distance(self, points: NDArray, which: NDArray, T: NDArray):
        """Signed distance, nearest edge and fraction of effector-frame points (m, 2) to
        polygons ``which`` (m,) moved by ``T`` (m, 3, 3) = A(t)^-1 into that frame."""
        return indexed_signed_distance(points, self.index, which, T)


def edge_gap(points: NDArray, outlines: Outlines, which: NDArray) -> NDArray:
    """max over a convex polygon's edges of m . (x - a): its signed distance inside, a
    positive lower bound of it outside (enough for a sign), at N products a point (points
    in the polygons' frame; measured in their references' and scaled)."""
    m, b = outlines.normals, outlines.offset
    ref, copies = outlines.ref, outlines.copies
    out = np.empty(len(points))
    step = max(1, _CHUNK_POINTS // m.shape[1])
    for lo in range(0, len(points), step):
        sl = slice(lo, lo + step)
        w = which[sl]
        x = apply(copies.to_ref[w], points[sl])
        mw, bw = m[ref[w]], b[ref[w]]
        gap = np.max(mw[..., 0] * x[:, :1] + mw[..., 1] * x[:, 1:] - bw, axis=1)
        out[sl] = copies.scale[w] * gap
    return out


def nearest_corners(profile: TouchProfile, outlines: Outlines, ids, T, take: int):
    """The ``take`` vertices of each polygon ``ids`` (m,) nearest the profile's vertices,
    nearest first, in the effector frame (m, take, 2), with the nearest profile vertex of
    each (m, take).

    On over ``LOCAL_EDGES`` edges not every vertex is measured: outlines of edges shorter
    than ``_TREE_SPACING`` profile segments look up the profile's vertices in their own
    vertex tree (:func:`_corners_by_tree`), the others their own vertices in the profile's
    tree (:func:`_corners_by_runs`), whichever measures fewer (the same vertices)."""
    m, n = len(ids), outlines.vertices.shape[1]
    if n <= LOCAL_EDGES:  # every vertex
        q = apply(T[:, None], outlines.vertices[ids])
        dist, vertex = profile.tree.query(q.reshape(-1, 2))
        pick = np.argsort(dist.reshape(m, n), axis=1)[:, :take]
        return np.take_along_axis(q, pick[..., None], 1), np.take_along_axis(
            vertex.reshape(m, n), pick, 1
        )
    segment = np.mean(np.linalg.norm(np.diff(profile.points, axis=0), axis=1))
    by_tree = outlines.edge[ids] <= _TREE_SPACING * segment
    q, vertex = np.empty((m, take, 2)), np.empty((m, take), dtype=np.int64)
    for how, rows in ((_corners_by_tree, by_tree), (_corners_by_runs, ~by_tree)):
        if rows.any():
            q[rows], vertex[rows] = how(profile, outlines, ids[rows], T[rows], take)
    return q, vertex


def _corners_by_runs(profile: TouchProfile, outlines: Outlines, ids, T, take: int):
    """:func:`nearest_corners` by the outline's vertices: the vertices about the run
    sample nearest the profile bound the distance of the ``take`` nearest, and only the
    runs that bound can reach (the distance to the profile changes by at most the arc
    along the boundary: :class:`~shapecli.geometry.polygon.EdgeIndex`) are measured."""
    m, n = len(ids), outlines.vertices.shape[1]
    index = outlines.index
    samples = index.samples
    qs = apply(T[:, None], outlines.vertices[ids[:, None], samples[None]])  # (m, runs, 2)
    ds = profile.tree.query(qs.reshape(-1, 2))[0].reshape(m, -1)
    best = samples[np.argmin(ds, axis=1)]
    around = (best[:, None] + np.arange(-take, take + 1)) % n  # (m, 2 take + 1)
    qa = apply(T[:, None], outlines.vertices[ids[:, None], around])
    da = profile.tree.query(qa.reshape(-1, 2))[0].reshape(m, -1)
    bound = np.partition(da, take - 1, axis=1)[:, take - 1]
    owner, runs = index.runs_within(ids, ds, bound)
    inside, _ = index.run_vertices(runs)  # (c, width + 1)
    key = np.unique(
        np.r_[
            (np.arange(m)[:, None] * n + around).ravel(),
            (owner[:, None] * n + inside).ravel(),
        ]
    )  # each (object, vertex) once, by object
    rows, verts = key // n, key % n
    q = apply(T[rows], outlines.vertices[ids[rows], verts])
    dist, vertex = profile.tree.query(q)
    order = np.lexsort((dist, rows))
    start = np.searchsorted(rows[order], np.arange(m))
    pick = order[start[:, None] + np.arange(take)]
    return q[pick], vertex[pick]


def _corners_by_tree(profile: TouchProfile, outlines: Outlines, ids, T, take: int):
    """:func:`nearest_corners` by the profile's vertices. The outline's vertices lie in
    an annulus about its centroid, which bounds each profile vertex's distance to them
    from below; the ``take`` nearest vertices of the few profile vertices of least bound
    bound the distance of the ``take`` nearest from above. A vertex among those is among
    the ``take`` nearest its own nearest profile vertex, whose lower bound is within that
    bound: only such profile vertices are looked up in the reference's vertex tree (moved
    into the reference's frame, where the order of distances is the copy's, scaled)."""
    m = len(ids)
    copies = outlines.copies
    r = np.linalg.norm(profile.points[None] - apply(T, outlines.center[ids])[:, None], axis=-1)
    low = np.maximum(r - outlines.radius[ids, None], outlines.nearest[ids, None] - r)  # (m, P)
    to_ref = copies.to_ref[ids] @ np.linalg.inv(T)  # effector frame -> reference frame
    s = copies.scale[ids]

    near = take + 2  # two spare: a vertex tied with another to rounding keeps its place

    def lookup(rows, pts, upper=np.inf):
        """The ``near`` nearest vertices (c, near) of profile vertices ``pts`` (c,) in
        polygons ``ids[rows]`` and their distances in the copy's units (inf beyond
        ``upper``, the copy's units)."""
        x = apply(to_ref[rows], profile.points[pts])
        dist, found = np.full((len(rows), near), np.inf), np.zeros((len(rows), near), np.int64)
        ref = outlines.ref[ids[rows]]
        for one in np.unique(ref):
            sel = np.flatnonzero(ref == one)
            reach = float(np.max(upper / s[rows[sel]])) if np.ndim(upper) else upper
            dist[sel], found[sel] = outlines.trees[one].query(
                x[sel], k=near, distance_upper_bound=reach
            )
        return found, dist * s[rows, None]

    # the seeds: the few profile vertices of least lower bound, whose nearest vertices
    # bound the take-th nearest's distance (rounding and the copy's distance added)
    few = min(_SEEDS, low.shape[1])
    seeds = np.argpartition(low, few - 1, axis=1)[:, :few]  # (m, few)
    rows = np.repeat(np.arange(m), few)
    found, dist = lookup(rows, seeds.ravel())
    slack = _ANNULUS_MARGIN_REL * outlines.radius[ids] + 2 * copies.dev[ids]
    bound = _distinct_least(found.reshape(m, -1), dist.reshape(m, -1), take) + 2 * slack
    more = low <= bound[:, None]
    more[np.arange(m)[:, None], seeds] = False
    extra, p_extra = np.nonzero(more)
    found2, dist2 = lookup(extra, p_extra, bound[extra])
    # only the pairs within the bound can be among the take nearest
    rows = np.r_[rows, extra]
    pts = np.r_[seeds.ravel(), p_extra]
    found, dist = np.concatenate([found, found2]), np.concatenate([dist, dist2])
    i, j = np.nonzero(dist <= bound[rows, None])
    verts, vertex, _ = _take_distinct(rows[i], pts[i], found[i, j], dist[i, j], m, take)
    q = apply(T[:, None], outlines.vertices[ids[:, None], verts])
    return q, vertex


def _distinct_least(verts: NDArray, dist: NDArray, take: int) -> NDArray:
    """Each row's ``take``-th least distance (m,) over distinct vertices, of vertices and
    distances (m, w) (each vertex at its least)."""
    order = np.argsort(dist, axis=1, kind="stable")
    d, v = np.take_along_axis(dist, order, 1), np.take_along_axis(verts, order, 1)
    order = np.argsort(v, axis=1, kind="stable")  # by vertex, the least distance first
    d, v = np.take_along_axis(d, order, 1), np.take_along_axis(v, order, 1)
    first = np.ones(v.shape, dtype=bool)
    first[:, 1:] = v[:, 1:] != v[:, :-1]
    return np.partition(np.where(first, d, np.inf), take - 1, axis=1)[:, take - 1]


def _take_distinct(rows, pts, verts, dist, m: int, take: int):
    """Of (row, profile vertex, vertex, distance) pairs, each row's ``take`` vertices of
    least distance (each vertex at its least, the lower vertex first on ties): vertices,
    their profile vertices and distances (m, take)."""
    n = int(verts.max()) + 1
    key = rows * n + verts
    order = np.lexsort((dist, key))
    key, dist, pts = key[order], dist[order], pts[order]
    first = np.r_[0, np.flatnonzero(np.diff(key)) + 1]  # each (row, vertex) at its least
    key, dist, pts = key[first], dist[first], pts[first]
    rows = key // n
    order = np.lexsort((dist, rows))  # (stable: the lower vertex first on ties)
    start = np.searchsorted(rows[order], np.arange(m))
    pick = order[start[:, None] + np.arange(take)]
    return key[pick] % n, pts[pick], dist[pick]


def circle_inside(profile: TouchProfile, c: NDArray, radius: NDArray) -> NDArray:
    """Where (k, g) the polyline's gap to the circles of ``radius`` (k,) about centres c
    (k, g, 2) (an outline's locus over the grid) is at most 0, measured only where its
    sign is not settled by its nearest vertex's distance at every ``_SCREEN_STRIDE``-th
    configuration: the nearest vertex's distance changes by at most the centre's move
    (above it is the gap's, below it by at most half the longest segment)."""
    k, g = c.shape[:2]
    coarse = np.arange(0, g, _SCREEN_STRIDE)
    d = profile.tree.query(c[:, coarse].reshape(-1, 2))[0].reshape(k, -1)
    near = np.clip((np.arange(g) + _SCREEN_STRIDE // 2) // _SCREEN_STRIDE, 0, len(coarse) - 1)
    move = np.linalg.norm(c - c[:, coarse[near]], axis=-1)  # (k, g)
    seg = np.max(np.linalg.norm(np.diff(profile.points, axis=0), axis=1), initial=0.0)
    margin = _SCREEN_MARGIN_REL * radius[:, None]
    r = radius[:, None]
    inside = d[:, near] + move <= r - margin  # the nearest vertex within the circle
    unsettled = ~inside & (d[:, near] - move - 0.5 * seg <= r + margin)
    rows, cols = np.nonzero(unsettled)
    if rows.size:
        gap = profile.polyline_disk_gap(c[rows, cols], radius[rows])
        inside[rows, cols] = gap <= 0
    return inside
