"""Closed planar polygons (an outline's vertices (N, 2), the closing edge implied): area,
centroid, outward normals, rays and signed distances, vectorised over points and over
polygons of one vertex count.

Edge i runs from vertex i to vertex i + 1 (mod N). Orientation is free (counter-clockwise
or clockwise); outward normals follow from the signed area.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "boundary_point",
    "centroid",
    "edge_normals",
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
        return _signed_distance_near(p, polys, which)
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


def _signed_distance_near(p: NDArray, polys: NDArray, which: NDArray):
    """:func:`signed_distance` on the edges near each point: an edge closer than the
    nearest vertex (distance d0) has an end within d0 + half the longest edge, so those
    vertices' edges hold the nearest one. Inside is the side of the nearest feature: an
    edge's outward normal, or at a vertex the sum of its two edges' (the 2D pseudo-normal),
    exact for a simple polygon off its boundary."""
    from scipy.spatial import cKDTree

    n = polys.shape[1]
    out_d = np.empty(len(p))
    out_k = np.empty(len(p), dtype=np.int64)
    out_s = np.empty(len(p))
    for j in np.unique(which):
        rows = np.flatnonzero(which == j)
        v = polys[j]
        ab = np.roll(v, -1, axis=0) - v
        normals = edge_normals(v)
        half = 0.5 * float(np.max(np.linalg.norm(ab, axis=1)))
        tree = cKDTree(v)
        q = p[rows]
        d0, _ = tree.query(q)
        near = tree.query_ball_point(q, d0 + half * (1.0 + 1e-9))  # the margin: rounding
        counts = np.array([len(c) for c in near])
        owner = np.repeat(np.arange(len(rows)), counts)
        verts = np.concatenate([np.asarray(c, dtype=np.int64) for c in near])
        # each near vertex's two edges, each (point, edge) pair once, edges in order
        edges = np.concatenate([verts, (verts - 1) % n])
        owner2 = np.concatenate([owner, owner])
        pair = np.unique(owner2 * n + edges)
        owner2, edges = pair // n, pair % n
        aq = q[owner2] - v[edges]
        e = ab[edges]
        s_ = np.clip(np.sum(aq * e, -1) / np.sum(e * e, -1), 0.0, 1.0)
        d = np.linalg.norm(aq - s_[:, None] * e, axis=-1)
        order = np.lexsort((edges, d, owner2))  # per point: nearest first, lower edge on ties
        first = order[np.r_[0, np.flatnonzero(np.diff(owner2[order])) + 1]]
        k, sk, dk = edges[first], s_[first], d[first]
        foot = v[k] + sk[:, None] * ab[k]
        # the nearest feature's outward direction: the edge's, or a vertex's pseudo-normal
        at_start, at_end = sk <= 0.0, sk >= 1.0
        side = normals[k].copy()
        side[at_start] = normals[k[at_start]] + normals[(k[at_start] - 1) % n]
        side[at_end] = normals[k[at_end]] + normals[(k[at_end] + 1) % n]
        inside = np.sum((q - foot) * side, -1) < 0.0
        out_d[rows] = np.where(inside, -dk, dk)
        out_k[rows] = k
        out_s[rows] = sk
    return out_d, out_k, out_s
