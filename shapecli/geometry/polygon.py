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

from shapecli.geometry.polygon_copies import Copies, find_copies, no_copies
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
# polygons of more edges are measured on the edges near each point only (runs of edges
# bounded by their ends, see EdgeIndex): the same distances, at O(sqrt N) a point near the
# boundary instead of O(N)
LOCAL_EDGES = 64
# the bounds that rule runs of edges out are widened by this share of the polygon's extent
# (half its reference's box diagonal, scaled): they are computed in the polygon's own
# frame, the distances on the moved vertices, which differ by ~1e-15 of the extent; and
# the arc lengths summed (1e-9 is far above both, and rules out no run that can matter)
_RUN_MARGIN_REL = 1e-9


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
        return indexed_signed_distance(p, edge_index(polys), which)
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
    """k polygons of one vertex count cut into runs of ``width`` edges, for many distance
    queries (:func:`indexed_signed_distance`): run j starts at vertex j x width (its
    sample) and is ``lengths[:, j]`` long along the boundary.

    Distance to the boundary changes by at most the arc length along it, so a run of
    length L whose end samples are d1 and d2 from a point is nowhere nearer it than
    (d1 + d2 - L) / 2: only the runs that bound leaves below a distance need be measured
    edge by edge (a point near the boundary: a few runs of sqrt(N) edges)."""

    polygons: NDArray[np.float64]  # (k, N, 2)
    width: int
    lengths: NDArray[np.float64]  # (k, runs)
    extent: NDArray[np.float64]  # (k,): half the diagonal of its reference's box, scaled
    sign: NDArray[np.float64]  # (k,): +1 counter-clockwise, -1 clockwise
    copies: Copies  # which polygons are copies of which

    @property
    def samples(self) -> NDArray[np.int64]:
        """Each run's first vertex (runs,)."""
        return np.arange(0, self.polygons.shape[1], self.width)

    def runs_within(self, which: NDArray, d: NDArray, ceiling: NDArray):
        """The runs (rows (c,), runs (c,)) that may hold a boundary point (or a vertex)
        within ``ceiling`` (m,) of a point, for points of polygons ``which`` (m,) whose
        distances to the samples are ``d`` (m, runs) (any 1-Lipschitz function of the
        boundary point will do for the distance)."""
        slack = _RUN_MARGIN_REL * self.extent[which]
        return np.nonzero(self.run_bounds(which, d) <= (ceiling + slack)[:, None])

    def run_bounds(self, which: NDArray, d: NDArray) -> NDArray:
        """Lower bounds (m, runs) of the distance from points of polygons ``which`` (m,)
        whose distances to the samples are ``d`` (m, runs) to each run's boundary."""
        return 0.5 * (d + np.roll(d, -1, axis=1) - self.lengths[which])

    def run_vertices(self, runs: NDArray) -> tuple[NDArray, NDArray]:
        """The vertices (c, width + 1) of runs ``runs`` (c,), first to last (mod N), and
        which edges (c, width) of them are the polygon's (the last run may be shorter)."""
        n = self.polygons.shape[1]
        i = runs[:, None] * self.width + np.arange(self.width + 1)
        return i % n, i[:, 1:] <= n

    def normals(self, which: NDArray, edges: NDArray, pose: NDArray | None = None) -> NDArray:
        """Outward unit normals (m, 2) of edges ``edges`` of polygons ``which`` (m,), moved
        by ``pose`` (m, 3, 3) when given (as :func:`edge_normals` of the moved polygons)."""
        n = self.polygons.shape[1]
        a = _moved(pose, self.polygons[which, edges % n])
        b = _moved(pose, self.polygons[which, (edges + 1) % n])
        return _outward(a, b, self.sign[which])


def edge_index(polygons: ArrayLike) -> EdgeIndex:
    """The :class:`EdgeIndex` of polygons (N, 2) or (k, N, 2): runs of about sqrt(N)
    edges (sqrt(N) samples, then a few runs of sqrt(N) edges, a point). The run lengths,
    extents and orientations are measured on each reference of the polygons' copies
    (:func:`~shapecli.geometry.polygon_copies.find_copies`) and mapped (a copy's lengths
    scaled, plus twice its vertices' distance from the reference's image an edge); on up
    to ``LOCAL_EDGES`` edges (measured on every edge) each polygon is its own."""
    polys = np.asarray(polygons, dtype=float)
    if polys.ndim == 2:
        polys = polys[None]
    n = polys.shape[1]
    width = max(1, int(np.ceil(np.sqrt(n))))
    copies = find_copies(polys) if n > LOCAL_EDGES else no_copies(len(polys))
    refs = copies.references
    ref = np.searchsorted(refs, copies.ref)  # each polygon's row among the references
    v = polys[refs]
    length = np.linalg.norm(np.roll(v, -1, axis=1) - v, axis=-1)  # (r, N)
    runs = np.add.reduceat(length, np.arange(0, n, width), axis=1)
    runs = copies.scale[:, None] * runs[ref] + (2 * width * copies.dev)[:, None]
    extent = 0.5 * np.linalg.norm(np.ptp(v, axis=1), axis=-1)[ref] * copies.scale
    sign = np.sign(signed_area(v))[ref] * np.where(copies.mirrored, -1.0, 1.0)
    return EdgeIndex(polys, width, runs, extent, sign, copies)


def indexed_signed_distance(
    points: ArrayLike, index: EdgeIndex, which: ArrayLike, pose: ArrayLike | None = None
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.float64]]:
    """:func:`signed_distance` of points (m, 2) to the indexed polygons ``which`` (m,),
    each moved by ``pose`` (m, 3, 3) when given (an SE(2) stack, one per point: from the
    polygon's frame to the points').

    The same numbers as :func:`signed_distance` of the points to the moved polygons (the
    same arithmetic on the same moved vertices): polygons of over ``LOCAL_EDGES`` edges
    are measured on the runs of edges near each point (:class:`EdgeIndex`), found with the
    point moved back into the polygon's frame (distance is invariant under the rigid
    motion), so nothing is built per pose; fewer on every edge. A point not finite gets
    NaN (on over ``LOCAL_EDGES`` edges, edge -1)."""
    p = np.atleast_2d(np.asarray(points, dtype=float))
    which = np.asarray(which, dtype=np.int64)
    pose = None if pose is None else np.asarray(pose, dtype=float)
    n = index.polygons.shape[1]
    d = np.full(len(p), np.nan)
    k = np.full(len(p), -1, dtype=np.int64)
    s = np.full(len(p), np.nan)
    if n <= LOCAL_EDGES:
        rows, near = np.arange(len(p)), _signed_distance_moved
    else:
        rows, near = np.flatnonzero(np.all(np.isfinite(p), axis=1)), _signed_distance_runs
    step = max(1, _CHUNK // n)
    for lo in range(0, len(rows), step):
        r = rows[lo : lo + step]
        at = None if pose is None else pose[r]
        d[r], k[r], s[r] = near(p[r], index, which[r], at)
    return d, k, s


def _signed_distance_moved(p: NDArray, index: EdgeIndex, which: NDArray, pose):
    """:func:`signed_distance` on every edge of each point's polygon, moved."""
    polys = index.polygons[which]
    if pose is not None:
        polys = apply(pose[:, None], polys)
    return _signed_distance_every(p, polys, np.arange(len(p)))


def _moved(pose: NDArray | None, points: NDArray) -> NDArray:
    """Points moved by SE(2) poses, or as they are (no pose)."""
    return points if pose is None else apply(pose, points)


def _outward(a: NDArray, b: NDArray, sign: NDArray) -> NDArray:
    """Outward unit normals (m, 2) of edges a -> b (m, 2) of polygons of orientation
    ``sign`` (m,) (as :func:`edge_normals` computes them)."""
    d = b - a
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    return np.stack([d[..., 1], -d[..., 0]], axis=-1) * sign[:, None]


def _nearest_in_runs(p: NDArray, index: EdgeIndex, which: NDArray, pose, owner, runs):
    """The nearest edge of each run ``runs`` (c,) to point ``owner`` (c,) (the first of
    equals: the lower edge), its edges moved by ``pose``: (edge, distance, fraction, the
    edge's ends a and b (c, 2) and b - a)."""
    verts, real = index.run_vertices(runs)  # (c, width + 1), (c, width)
    at = None if pose is None else pose[owner][:, None]
    v = _moved(at, index.polygons[which[owner][:, None], verts])
    a, b = v[:, :-1], v[:, 1:]
    e = b - a
    aq = p[owner][:, None] - a
    s_ = np.clip(np.sum(aq * e, -1) / np.sum(e * e, -1), 0.0, 1.0)
    dist = np.where(real, np.linalg.norm(aq - s_[..., None] * e, axis=-1), np.inf)
    j = np.argmin(dist, axis=1)
    c = np.arange(len(runs))
    return verts[c, j], dist[c, j], s_[c, j], a[c, j], b[c, j], e[c, j]


def _signed_distance_runs(p: NDArray, index: EdgeIndex, which: NDArray, pose=None):
    """:func:`signed_distance` on the runs of edges near each point: those the runs'
    bounds (:meth:`EdgeIndex.runs_within`) do not put beyond its nearest sample, which
    hold its nearest edges; the run of least bound is measured first, and of the others
    only those its nearest edge does not rule out. Inside is the side of the nearest
    feature: an edge's outward normal, or at a vertex the sum of its two edges' (the 2D
    pseudo-normal), exact for a simple polygon off its boundary. The bounds are taken in
    the polygons' frame, the distances measured on the edges moved by ``pose``. A point far
    from the boundary, most of whose runs are kept, is measured on every edge (as many
    products, without the runs' bookkeeping)."""
    x = p if pose is None else apply(inverse_pose(pose), p)  # in each polygon's frame
    samples = index.polygons[which[:, None], index.samples[None]]  # (m, runs, 2)
    ds = np.linalg.norm(x[:, None] - samples, axis=-1)
    owner, runs = index.runs_within(which, ds, np.min(ds, axis=1))
    wide = np.bincount(owner, minlength=len(p)) * 2 > ds.shape[1]
    d, k, s = np.empty(len(p)), np.empty(len(p), dtype=np.int64), np.empty(len(p))
    if wide.any():
        at = None if pose is None else pose[wide]
        d[wide], k[wide], s[wide] = _signed_distance_moved(p[wide], index, which[wide], at)
        keep = ~wide[owner]
        owner, runs = owner[keep], runs[keep]
    if not len(owner):
        return d, k, s
    # the run of least bound (among those kept: its bound is at most the nearest sample's
    # distance) first; then the kept runs whose bound its nearest edge leaves open
    low = index.run_bounds(which, ds)
    asked = np.unique(owner)
    best = np.argmin(low[asked], axis=1)
    one = _nearest_in_runs(p, index, which, pose, asked, best)
    ceiling = np.full(len(p), np.inf)
    ceiling[asked] = one[1]
    first = np.zeros(len(p), dtype=np.int64)
    first[asked] = best
    slack = _RUN_MARGIN_REL * index.extent[which[owner]]
    more = (low[owner, runs] <= ceiling[owner] + slack) & (runs != first[owner])
    rest = _nearest_in_runs(p, index, which, pose, owner[more], runs[more])
    owner = np.r_[asked, owner[more]]
    edges, dist, s_, a, b, e = (np.concatenate([u, w]) for u, w in zip(one, rest, strict=True))
    order = np.lexsort((edges, dist, owner))  # nearest first, lower edge on ties
    first = order[np.r_[0, np.flatnonzero(np.diff(owner[order])) + 1]]
    pts = owner[first]
    kk, sk, dk = edges[first], s_[first], dist[first]
    a, b, e = a[first], b[first], e[first]
    foot = a + sk[:, None] * e
    # the nearest feature's outward direction: the edge's, or a vertex's pseudo-normal
    sign = index.sign[which[pts]]
    side = _outward(a, b, sign)
    for ends, step in ((np.flatnonzero(sk <= 0.0), -1), (np.flatnonzero(sk >= 1.0), 1)):
        if ends.size:
            at = None if pose is None else pose[pts[ends]]
            side[ends] += index.normals(which[pts[ends]], kk[ends] + step, at)
    inside = np.sum((p[pts] - foot) * side, -1) < 0.0
    d[pts], k[pts], s[pts] = np.where(inside, -dk, dk), kk, sk
    return d, k, s
