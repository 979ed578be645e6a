"""Closed planar polygons (an outline's vertices (N, 2), the closing edge implied): area,
centroid, outward normals, rays and signed distances, vectorised over points and over
polygons of one vertex count.

Edge i runs from vertex i to vertex i + 1 (mod N). Orientation is free (counter-clockwise
or clockwise); outward normals follow from the signed area.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.geometry.se2 import apply, inverse_pose

__all__ = [
    "EdgeIndex",
    "boundary_point",
    "centroid",
    "edge_index",
    "edge_normals",
    "indexed_signed_distance",
    "nearest_on_boundary",
    "ray_crossings",
    "signed_area",
    "signed_distance",
]

# points x edges evaluated at once in signed_distance (~8 arrays of this many float64s)
_CHUNK = 2_000_000
# polygons of more edges are measured on the edges near each point only (a KD-tree of
# their vertices): the same distances, at O(log N) a point instead of O(N)
LOCAL_EDGES = 64
# an EdgeIndex lifts polygon j's vertices to the plane z = j x lift, lift this many times
# the polygons' size (a power of two above it, so j x lift is exact): a query of polygon j
# from a point nearer than lift / 2 meets only polygon j's vertices
_LIFT_REL = 2.0**40


def _edges(v: NDArray) -> tuple[NDArray, NDArray]:
    return v, np.roll(v, -1, axis=-2)


def signed_area(v: ArrayLike) -> NDArray[np.float64]:
    """Signed area (positive counter-clockwise) of polygons (..., N, 2)."""
    a, b = _edges(np.asarray(v, dtype=float))
    return 0.5 * np.sum(a[..., 0] * b[..., 1] - b[..., 0] * a[..., 1], axis=-1)


def centroid(v: ArrayLike) -> NDArray[np.float64]:
    """Area centroid (..., 2) of polygons (..., N, 2) (shifted to the first vertex first,
    so far-off outlines keep their precision)."""
    v = np.asarray(v, dtype=float)
    o = v[..., :1, :]
    a, b = _edges(v - o)
    cross = a[..., 0] * b[..., 1] - b[..., 0] * a[..., 1]
    area = 0.5 * np.sum(cross, axis=-1)
    c = np.sum((a + b) * cross[..., None], axis=-2) / (6.0 * area[..., None])
    return c + o[..., 0, :]


def edge_normals(v: ArrayLike) -> NDArray[np.float64]:
    """Outward unit normals (..., N, 2) of each edge, whatever the orientation."""
    v = np.asarray(v, dtype=float)
    a, b = _edges(v)
    d = b - a
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    right = np.stack([d[..., 1], -d[..., 0]], axis=-1)  # outward for counter-clockwise
    sign = np.sign(signed_area(v))[..., None, None]
    return right * sign


def boundary_point(v: NDArray, edge: int, fraction: float) -> NDArray[np.float64]:
    """The point ``fraction`` of the way along edge ``edge``."""
    n = len(v)
    return v[edge] + fraction * (v[(edge + 1) % n] - v[edge])


def nearest_on_boundary(points: ArrayLike, v: ArrayLike):
    """Nearest boundary point of one polygon (N, 2) to points (m, 2): (distance (m,), edge
    index (m,), fraction along the edge (m,))."""
    p = np.atleast_2d(np.asarray(points, dtype=float))
    a, b = _edges(np.asarray(v, dtype=float))
    ab = b - a
    s = np.sum((p[:, None] - a[None]) * ab[None], -1) / np.sum(ab * ab, -1)[None]
    s = np.clip(s, 0.0, 1.0)
    d = np.linalg.norm(p[:, None] - (a[None] + s[..., None] * ab[None]), axis=-1)
    k = np.argmin(d, axis=1)
    rows = np.arange(len(p))
    return d[rows, k], k, s[rows, k]


def ray_crossings(v: ArrayLike, origin: ArrayLike, direction: ArrayLike):
    """Where the ray origin + s d (s > 0) crosses the polygon's edges: (s (c,), edge (c,),
    fraction along the edge (c,)), sorted by s. Edge ends count (a ray through a vertex
    lists both edges there)."""
    v = np.asarray(v, dtype=float)
    o = np.asarray(origin, dtype=float)
    d = np.asarray(direction, dtype=float)
    a, b = _edges(v)
    e = b - a
    w = a - o
    den = d[0] * e[:, 1] - d[1] * e[:, 0]
    ok = np.abs(den) > 0
    den = np.where(ok, den, 1.0)
    s = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]) / den
    f = (w[:, 0] * d[1] - w[:, 1] * d[0]) / den
    hit = ok & (s > 0) & (f >= 0) & (f <= 1)
    idx = np.flatnonzero(hit)
    order = np.argsort(s[idx], kind="stable")
    idx = idx[order]
    return s[idx], idx, f[idx]


def signed_distance(
    points: ArrayLike, polygons: ArrayLike, which: ArrayLike | None = None
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]]:
    """Signed distance of points to polygons (negative inside), with the nearest edge and
    the fraction along it.

    Parameters
    ----------
    points : (m, 2) float
    polygons : (N, 2) or (k, N, 2) float
        One polygon, or k of one vertex count.
    which : (m,) int, optional
        The polygon each point is measured to (default: polygon 0).

    Notes
    -----
    Inside is decided by the even-odd rule (crossings of a ray in +x), exact for simple
    polygons of either orientation.
    """
    p = np.atleast_2d(np.asarray(points, dtype=float))
    polys = np.asarray(polygons, dtype=float)
    if polys.ndim == 2:
        polys = polys[None]
    which = np.zeros(len(p), dtype=np.int64) if which is None else np.asarray(which)
    n_edges = polys.shape[1]
    if n_edges > LOCAL_EDGES and len(p):
        return _signed_distance_near(p, edge_index(polys), which)
    return _signed_distance_every(p, polys, which)


def _signed_distance_every(p: NDArray, polys: NDArray, which: NDArray):
    """:func:`signed_distance` over every edge of each point's polygon (m x N products)."""
    n_edges = polys.shape[1]
    out_d = np.empty(len(p))
    out_k = np.empty(len(p), dtype=np.int64)
    out_s = np.empty(len(p))
    step = max(1, _CHUNK // n_edges)
    for lo in range(0, len(p), step):
        sl = slice(lo, lo + step)
        q = p[sl][:, None, :]  # (c, 1, 2)
        a = polys[which[sl]]  # (c, N, 2)
        b = np.roll(a, -1, axis=1)
        ab = b - a
        aq = q - a
        s = np.clip(np.sum(aq * ab, -1) / np.sum(ab * ab, -1), 0.0, 1.0)
        d = np.linalg.norm(aq - s[..., None] * ab, axis=-1)
        k = np.argmin(d, axis=1)
        rows = np.arange(len(k))
        # even-odd: edges straddling the point's y whose crossing lies to its right
        ay, by = a[..., 1], b[..., 1]
        qy = q[..., 1]
        straddle = (ay > qy) != (by > qy)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = a[..., 0] + (qy - ay) * ab[..., 0] / (by - ay)
        inside = np.sum(straddle & (x > q[..., 0]), axis=1) % 2 == 1
        out_d[sl] = np.where(inside, -d[rows, k], d[rows, k])
        out_k[sl] = k
        out_s[sl] = s[rows, k]
    return out_d, out_k, out_s


@dataclass(frozen=True)
class EdgeIndex:
    """k polygons of one vertex count indexed once for many signed-distance queries
    (:func:`indexed_signed_distance`): a KD-tree of every polygon's vertices, polygon j's
    lifted to the plane z = j x ``lift`` (one tree for all k, each query meeting only its
    own polygon's vertices, at the same 2D distances: dz is 0), each polygon's half
    longest edge and orientation (the sign of its area)."""

    polygons: NDArray[np.float64]  # (k, N, 2)
    half: NDArray[np.float64]  # (k,)
    sign: NDArray[np.float64]  # (k,): +1 counter-clockwise, -1 clockwise
    lift: float
    tree: object  # scipy.spatial.cKDTree of the (k N, 3) lifted vertices

    def lifted(self, points: NDArray, which: NDArray) -> NDArray:
        """Points (m, 2) of polygons ``which`` (m,) lifted to those polygons' planes."""
        return np.column_stack([points, np.asarray(which) * self.lift])

    def normals(self, which: NDArray, edges: NDArray, pose: NDArray | None = None) -> NDArray:
        """Outward unit normals (m, 2) of edges ``edges`` of polygons ``which`` (m,), moved
        by ``pose`` (m, 3, 3) when given (as :func:`edge_normals` of the moved polygons)."""
        n = self.polygons.shape[1]
        a = _moved(pose, self.polygons[which, edges % n])
        b = _moved(pose, self.polygons[which, (edges + 1) % n])
        return _outward(a, b, self.sign[which])


def edge_index(polygons: ArrayLike) -> EdgeIndex:
    """The :class:`EdgeIndex` of polygons (N, 2) or (k, N, 2)."""
    from scipy.spatial import cKDTree

    polys = np.asarray(polygons, dtype=float)
    if polys.ndim == 2:
        polys = polys[None]
    k, n = polys.shape[:2]
    edges = np.roll(polys, -1, axis=1) - polys
    size = max(float(np.max(np.abs(polys))), float(np.max(np.ptp(polys, axis=1))), 1e-300)
    lift = float(2.0 ** np.ceil(np.log2(_LIFT_REL * size)))
    flat = polys.reshape(-1, 2)
    tree = cKDTree(np.column_stack([flat, np.repeat(np.arange(k), n) * lift]))
    half = 0.5 * np.max(np.linalg.norm(edges, axis=-1), axis=1)
    return EdgeIndex(polys, half, np.sign(signed_area(polys)), lift, tree)


def indexed_signed_distance(
    points: ArrayLike, index: EdgeIndex, which: ArrayLike, pose: ArrayLike | None = None
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]]:
    """:func:`signed_distance` of points (m, 2) to the indexed polygons ``which`` (m,),
    each moved by ``pose`` (m, 3, 3) when given (an SE(2) stack, one per point: from the
    polygon's frame to the points').

    The same numbers as :func:`signed_distance` of the points to the moved polygons (the
    same arithmetic on the same moved vertices): polygons of over ``LOCAL_EDGES`` edges
    are measured on the edges near each point, found in the tree with the point moved back
    (distance is invariant under the rigid motion), so a moving polygon's tree is built
    once; fewer on every edge. A point not finite gets NaN (and edge -1)."""
    p = np.atleast_2d(np.asarray(points, dtype=float))
    which = np.asarray(which, dtype=np.int64)
    pose = None if pose is None else np.asarray(pose, dtype=float)
    if index.polygons.shape[1] <= LOCAL_EDGES:
        polys = index.polygons[which]
        if pose is not None:
            polys = _moved(pose[:, None], polys)
        return _signed_distance_every(p, polys, np.arange(len(p)))
    d = np.full(len(p), np.nan)
    k = np.full(len(p), -1, dtype=np.int64)
    s = np.full(len(p), np.nan)
    ok = np.flatnonzero(np.all(np.isfinite(p), axis=1))
    if ok.size:
        moved = None if pose is None else pose[ok]
        d[ok], k[ok], s[ok] = _signed_distance_near(p[ok], index, which[ok], moved)
    return d, k, s


def _moved(pose: NDArray | None, points: NDArray) -> NDArray:
    """Points moved by SE(2) poses, or as they are (no pose)."""
    return points if pose is None else apply(pose, points)


def _outward(a: NDArray, b: NDArray, sign: NDArray) -> NDArray:
    """Outward unit normals (m, 2) of edges a -> b (m, 2) of polygons of orientation
    ``sign`` (m,) (as :func:`edge_normals` computes them)."""
    d = b - a
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    return np.stack([d[..., 1], -d[..., 0]], axis=-1) * sign[:, None]


def _nearest_vertex_distance(x: NDArray, index: EdgeIndex, which: NDArray) -> NDArray:
    """Distance (m,) from each point (in its polygon's frame) to its polygon's nearest
    vertex: the tree's, except for a point lift / 2 or more from it (another polygon's
    vertex may be the tree's answer), measured to every vertex of its polygon."""
    d0, _ = index.tree.query(index.lifted(x, which))
    far = np.flatnonzero(~(d0 < 0.5 * index.lift))
    if far.size:
        v = index.polygons[which[far]]
        d0[far] = np.min(np.linalg.norm(v - x[far][:, None], axis=-1), axis=1)
    return d0


def _signed_distance_near(p: NDArray, index: EdgeIndex, which: NDArray, pose=None):
    """:func:`signed_distance` on the edges near each point: an edge closer than the
    nearest vertex (distance d0) has an end within d0 + half the longest edge, so those
    vertices' edges hold the nearest one. Inside is the side of the nearest feature: an
    edge's outward normal, or at a vertex the sum of its two edges' (the 2D pseudo-normal),
    exact for a simple polygon off its boundary. Vectorised over points and polygons (one
    tree walk for all); the near edges are found in the polygons' frame, their distances
    measured to them moved by ``pose``."""
    n = index.polygons.shape[1]
    x = p if pose is None else apply(inverse_pose(pose), p)  # in each polygon's frame
    d0 = _nearest_vertex_distance(x, index, which)
    radius = d0 + index.half[which] * (1.0 + 1e-9)  # the margin: rounding
    near = index.tree.query_ball_point(index.lifted(x, which), radius)
    counts = np.fromiter((len(c) for c in near), dtype=np.int64, count=len(near))
    owner = np.repeat(np.arange(len(p)), counts)
    verts = np.fromiter((i for c in near for i in c), dtype=np.int64, count=int(counts.sum()))
    mine = verts // n == which[owner]  # (a point far off may reach other polygons' planes)
    owner, verts = owner[mine], verts[mine] % n
    # each near vertex's two edges, each (point, edge) pair once, edges in order
    edges = np.concatenate([verts, (verts - 1) % n])
    owner2 = np.concatenate([owner, owner])
    pair = np.unique(owner2 * n + edges)
    owner2, edges = pair // n, pair % n

    def vertex(rows, i):  # vertex i (mod n) of row's polygon, moved
        at = None if pose is None else pose[rows]
        return _moved(at, index.polygons[which[rows], i % n])

    a, b = vertex(owner2, edges), vertex(owner2, edges + 1)
    e = b - a
    aq = p[owner2] - a
    s_ = np.clip(np.sum(aq * e, -1) / np.sum(e * e, -1), 0.0, 1.0)
    d = np.linalg.norm(aq - s_[:, None] * e, axis=-1)
    order = np.lexsort((edges, d, owner2))  # per point: nearest first, lower edge on ties
    first = order[np.r_[0, np.flatnonzero(np.diff(owner2[order])) + 1]]
    k, sk, dk = edges[first], s_[first], d[first]
    foot = a[first] + sk[:, None] * e[first]
    # the nearest feature's outward direction: the edge's, or a vertex's pseudo-normal
    sign = index.sign[which]
    side = _outward(a[first], b[first], sign)
    before = np.flatnonzero(sk <= 0.0)
    after = np.flatnonzero(sk >= 1.0)
    if before.size:
        prev = _outward(vertex(before, k[before] - 1), vertex(before, k[before]), sign[before])
        side[before] += prev
    if after.size:
        nxt = _outward(vertex(after, k[after] + 1), vertex(after, k[after] + 2), sign[after])
        side[after] += nxt
    inside = np.sum((p - foot) * side, -1) < 0.0
    return np.where(inside, -dk, dk), k, sk
