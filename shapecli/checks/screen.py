"""Screening a closing finger's points against objects: whether any point lies within a line's
radius or inside a box, the points grouped in two levels of clusters so that most are never
measured, and the first configuration of a grid at which each object is entered, skipping those
its clearance cannot close (conservative advancement). Shared by the working surface's first
touches (:mod:`shapecli.checks.first_contact3d`) and the body check
(:mod:`shapecli.checks.body`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol

__all__ = [
    "PointClusters",
    "box_distances",
    "boxes_reach",
    "entry_screen",
    "first_entries",
    "line_distances",
    "lines_reach",
    "point_speed",
]


def line_distances(points: NDArray, q: NDArray, a: NDArray) -> NDArray:
    """Distances (k, n) from points (n, 3) to the lines through q (k, 3) along a (k, 3)."""
    d = points[None, :, :] - q[:, None, :]
    along = np.einsum("knj,kj->kn", d, a)
    return np.sqrt(np.maximum(np.einsum("knj,knj->kn", d, d) - along**2, 0.0))


@dataclass(frozen=True)
class PointClusters:
    """Points (n, 3) grouped in cubes of side ``h``: each cluster's centroid and radius
    (the farthest member's distance), its members contiguous in ``order``; ``groups``: the
    clusters grouped again in cubes ``POINT_CLUSTER_SPLIT`` times larger (their centres as
    points, each radius grown to hold its members' balls), None at the top."""

    points: NDArray[np.float64]
    centres: NDArray[np.float64]
    radius: NDArray[np.float64]
    order: NDArray[np.int64]
    starts: NDArray[np.int64]  # (m + 1,): members of cluster j are order[starts[j]:starts[j+1]]
    groups: PointClusters | None = None

    @classmethod
    def of(cls, points: NDArray, h: float | None = None) -> PointClusters:
        """Cubes of side h / ``POINT_CLUSTER_SPLIT`` grouped in cubes of side h (None:
        ``POINT_CLUSTER_REL`` x the points' extent)."""
        points = np.asarray(points, dtype=float)
        if h is None:
            h = tol.POINT_CLUSTER_REL * float(np.ptp(points, axis=0).max())
        fine = cls._cubes(points, h / tol.POINT_CLUSTER_SPLIT, np.zeros(len(points)))
        top = cls._cubes(fine.centres, h, fine.radius)
        return cls(fine.points, fine.centres, fine.radius, fine.order, fine.starts, top)

    @classmethod
    def _cubes(cls, points: NDArray, h: float, reach: NDArray) -> PointClusters:
        """One level: ``points`` with balls of radius ``reach`` (n,) in cubes of side h."""
        cells = np.floor(points / h).astype(np.int64)
        cells -= cells.min(axis=0)
        span = cells.max(axis=0) + 1
        if float(np.prod(span.astype(float))) < 2.0**62:
            # one key per cube, ordered as its (i, j, k) rows are: np.unique's labels of
            # the rows, without its slow row-wise sort
            key = (cells[:, 0] * span[1] + cells[:, 1]) * span[2] + cells[:, 2]
            _, label = np.unique(key, return_inverse=True)
        else:
            _, label = np.unique(cells, axis=0, return_inverse=True)
        label = label.ravel()
        m = int(label.max()) + 1
        count = np.bincount(label, minlength=m)
        centres = np.stack([np.bincount(label, points[:, i], m) for i in range(3)], -1)
        centres /= count[:, None]
        radius = np.zeros(m)
        np.maximum.at(radius, label, np.linalg.norm(points - centres[label], axis=1) + reach)
        order = np.argsort(label, kind="stable")
        return cls(points, centres, radius, order, np.concatenate([[0], np.cumsum(count)]))


def _members(clusters: PointClusters, obj: NDArray, cl: NDArray) -> tuple[NDArray, NDArray]:
    """For (object, cluster) pairs (p,): every (object, member) pair, flat: the owners and
    the members' indices in ``clusters.points``."""
    lo, hi = clusters.starts[cl], clusters.starts[cl + 1]
    sizes = hi - lo
    # members of every candidate cluster: lo_j, lo_j + 1, ..., hi_j - 1 for each pair
    offsets = np.arange(sizes.sum()) - np.repeat(np.cumsum(sizes) - sizes, sizes)
    return np.repeat(obj, sizes), clusters.order[np.repeat(lo, sizes) + offsets]


def _near(clusters: PointClusters, count: int, bound):
    """The (object, cluster) pairs, flat, of ``clusters``' level that ``bound(owner,
    centres, radius)`` (a lower bound of the clearance from a ball) does not rule out
    (<= 0), coarse levels first; and each object's least bound over the pairs ruled out."""
    if clusters.groups is None:
        m = len(clusters.centres)
        obj, cl, far = np.repeat(np.arange(count), m), np.tile(np.arange(m), count), None
    else:
        obj, cl, far = _near(clusters.groups, count, bound)
        obj, cl = _members(clusters.groups, obj, cl)
    far = np.full(count, np.inf) if far is None else far
    b = bound(obj, clusters.centres[cl], clusters.radius[cl])
    keep = b <= 0.0
    np.minimum.at(far, obj[~keep], b[~keep])
    return obj[keep], cl[keep], far


def _any_per_object(count: int, owner: NDArray, inside: NDArray) -> NDArray:
    """(count,) bool: whether any measured pair of each object was inside."""
    out = np.zeros(count, dtype=bool)
    out[owner[inside]] = True
    return out


def lines_reach(clusters: PointClusters, q: NDArray, a: NDArray, radii: NDArray):
    """Whether any point lies within radii (k,) of the line through q (k, 3) along a (k, 3),
    exactly: clusters farther than radius + their own radius are skipped, coarse first,
    the members of the others measured (the body check's cylinders: ~300x fewer distances
    than every point); and a lower bound of each line's clearance (its points' least
    distance minus radius)."""

    def square(o, x):
        d = x - q[o]
        along = np.sum(d * a[o], axis=1)
        return np.sum(d * d, axis=1) - along**2

    def bound(o, x, rho):
        return np.sqrt(np.maximum(square(o, x), 0.0)) - rho - radii[o]

    obj, cl, far = _near(clusters, len(q), bound)
    owner, members = _members(clusters, obj, cl)
    sq = square(owner, clusters.points[members])
    inside = sq <= radii[owner] ** 2
    np.minimum.at(far, owner, np.sqrt(np.maximum(sq, 0.0)) - radii[owner])
    return _any_per_object(len(q), owner, inside), far


def boxes_reach(clusters: PointClusters, centres: NDArray, axes: NDArray, half: NDArray):
    """Whether any point lies in each of k boxes (centres (k, 3), axes (k, 3, 3) as columns,
    half sizes (k, 3)), exactly, skipping the clusters that lie a radius clear of the box,
    coarse first (a tall prism's circumscribed ball holds most of the finger: a k-d tree
    ball query then measures nearly every point); and a lower bound of each box's
    clearance."""

    def outside(o, x):
        local = np.einsum("pj,pji->pi", x - centres[o], axes[o])
        return np.abs(local) - half[o]

    def bound(o, x, rho):  # the signed distance to the box, less the ball's radius
        out = outside(o, x)
        return np.linalg.norm(np.maximum(out, 0.0), axis=1) + np.minimum(out.max(axis=1), 0.0) - rho

    obj, cl, far = _near(clusters, len(centres), bound)
    owner, members = _members(clusters, obj, cl)
    out = outside(owner, clusters.points[members])
    inside = np.all(out <= 0.0, axis=1)
    np.minimum.at(far, owner, np.linalg.norm(np.maximum(out, 0.0), axis=1))
    return _any_per_object(len(centres), owner, inside), far


def point_speed(mechanism, points: NDArray) -> float | None:
    """The largest speed (per unit of t) of ``points`` (finger frame) relative to a fixed
    object, over the whole travel, where the mechanism bounds it (a revolute joint: the
    points' largest distance from its axis); None otherwise."""
    if getattr(mechanism, "kind", "") != "revolute3d":
        return None
    a = np.asarray(mechanism.axis, dtype=float)
    u = np.asarray(points, dtype=float) - np.asarray(mechanism.point, dtype=float)
    return float(np.sqrt(np.max(np.sum(u * u, axis=1) - (u @ a) ** 2, initial=0.0)))


def first_entries(
    grid: NDArray, count: int, reach, limit: NDArray | None = None, speed: float | None = None
) -> NDArray:
    """For each of ``count`` objects, the index of the first configuration of ``grid`` at
    which ``reach(t, todo)`` -> (inside, clearance), per object index in ``todo``, says it
    is inside; -1 if none does; with ``limit`` (count,), only configurations t < limit[k]
    are tried. Objects leave the loop once entered: past that the question is settled.
    With ``speed`` (:func:`point_speed`), an object whose clearance (a lower bound) is d
    skips the configurations within d / speed: it cannot be reached there (conservative
    advancement; the same indices as trying every configuration)."""
    first = np.full(count, -1)
    stop = np.full(count, np.inf) if limit is None else np.asarray(limit, dtype=float)
    due = np.zeros(count, dtype=np.int64)  # the next configuration each object needs
    step = abs(float(grid[1] - grid[0])) if len(grid) > 1 else 0.0
    for j, t in enumerate(grid):
        todo = np.flatnonzero((first < 0) & (t < stop) & (due <= j))
        if todo.size == 0:
            if t >= stop.max() or (first >= 0).all():
                break
            continue
        inside, clearance = reach(t, todo)
        first[todo[inside]] = j
        if speed and step > 0.0:
            skip = np.floor(tol.ADVANCE_SAFETY * clearance / (speed * step))
            due[todo] = j + np.maximum(np.nan_to_num(skip, posinf=len(grid)), 1).astype(np.int64)
    return first


def entry_screen(first: NDArray, size: int) -> NDArray:
    """The screening gap's sign (k, size) for first_touch_configuration, which uses only
    "<= 0": -1 from each object's first entry on, +1 before it (and where it never enters)."""
    columns = np.arange(size)[None, :]
    return np.where((first[:, None] >= 0) & (columns >= first[:, None]), -1.0, 1.0)


def box_distances(verts: NDArray, centres: NDArray, axes: NDArray, half: NDArray) -> NDArray:
    """Signed distances (k, n) of points (n, 3) to k boxes (centres (k, 3), axes (k, 3, 3)
    as columns, half sizes (k, 3)): negative inside."""
    # V A - c A (matmul, not einsum: 3x faster on the screening's (k, n, 3) arrays)
    local = np.matmul(verts[None, :, :], axes) - np.matmul(centres[:, None, :], axes)
    q = np.abs(local, out=local)
    q -= half[:, None, :]
    inside = np.minimum(q.max(axis=2), 0.0)
    np.maximum(q, 0.0, out=q)
    return np.sqrt(np.sum(q * q, axis=2)) + inside
