"""First-contact simulation: close the mechanism until the effector touches an object.

DESIGN.md §2, verification 2 ("global"): from t_min the mechanism closes towards t_max;
the first configuration at which the moved profile touches the object is found on a grid
over the travel and refined by bisection to ``FIRST_CONTACT_TOL_REL`` of the travel. The
profile is the design's polyline (the exact curve's points), independent of any solver.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.errors import SimulationError
from shapecli.mechanisms.base import Mechanism, apply, inverse_pose

__all__ = ["DiskContact", "first_contact_disk", "first_contact_disks", "point_to_polyline"]


@dataclass(frozen=True)
class DiskContact:
    """Where and when a closing effector first touches a disk.

    Attributes
    ----------
    t : float
        First-contact configuration (NaN: never within the travel).
    point : (2,) float
        Contact point in the workspace at t.
    normal : (2,) float
        Unit normal of the contact, from the effector towards the disk's centre.
    """

    t: float
    point: NDArray[np.float64]
    normal: NDArray[np.float64]


def point_to_polyline(q: NDArray, polyline: NDArray) -> tuple[NDArray, NDArray]:
    """Distances (m,) from points q (m, 2) to a polyline (n, 2) and the nearest points (m, 2).

    The nearest vertex (k-d tree) and its two segments are searched: exact whenever the
    nearest point of the polyline lies on a segment next to its nearest vertex, which holds
    for the dense, smooth profiles shapecli makes when the point is farther from the
    profile than a few vertex spacings or nearer than its radius of curvature.
    """
    from scipy.spatial import cKDTree

    n = len(polyline)
    _, k = cKDTree(polyline).query(q)
    best_d = np.full(len(q), np.inf)
    best_p = np.zeros_like(q)
    for seg in (np.maximum(k - 1, 0), np.minimum(k, n - 2)):
        a, b = polyline[seg], polyline[seg + 1]
        ab = b - a
        s = np.clip(np.sum((q - a) * ab, axis=1) / np.sum(ab * ab, axis=1), 0.0, 1.0)
        p = a + s[:, None] * ab
        d = np.linalg.norm(q - p, axis=1)
        better = d < best_d
        best_d = np.where(better, d, best_d)
        best_p = np.where(better[:, None], p, best_p)
    return best_d, best_p


def first_contact_disk(
    mechanism: Mechanism, profile: NDArray, center: NDArray, radius: float
) -> DiskContact:
    """First contact of the closing profile with one disk; see :func:`first_contact_disks`."""
    (hit,) = first_contact_disks(mechanism, profile, np.atleast_2d(center), radius)
    return hit


def first_contact_disks(
    mechanism: Mechanism, profile: NDArray, centers: NDArray, radius: float
) -> list[DiskContact]:
    """First contact of the closing profile with each of several disks (DESIGN.md §2).

    Vectorised over the disks: the gaps are screened on ``FIRST_CONTACT_GRID``
    configurations, then every disk's first touch is bisected at once.

    Parameters
    ----------
    mechanism : Mechanism
    profile : (n, 2) float
        The effector's profile at t = 0.
    centers : (k, 2) float
    radius : float

    Raises
    ------
    SimulationError
        If the profile already overlaps a disk at t_min (the object is inside the open
        effector).
    """
    centers = np.asarray(centers, dtype=float)
    lo, hi = mechanism.travel
    grid = np.linspace(lo, hi, tol.FIRST_CONTACT_GRID)

    def gaps(t: NDArray, c: NDArray) -> NDArray:
        # each disk centre seen from the effector (its locus) against the static profile
        q = apply(inverse_pose(mechanism.pose(t)), c)
        return point_to_polyline(q.reshape(-1, 2), profile)[0].reshape(q.shape[:-1]) - radius

    g = gaps(grid[None, :], centers[:, None, :])  # (k, grid)
    if np.any(g[:, 0] <= 0):
        bad = centers[np.flatnonzero(g[:, 0] <= 0)[0]]
        raise SimulationError(
            f"the open effector (t = t_min) already overlaps the disk at {bad.tolist()}"
        )
    touched = g <= 0
    found = touched.any(axis=1)
    first = np.argmax(touched, axis=1)
    a = grid[np.maximum(first - 1, 0)]
    b = grid[first]
    while np.max(b - a) > tol.FIRST_CONTACT_TOL_REL * (hi - lo):
        m = 0.5 * (a + b)
        open_ = gaps(m, centers) > 0
        a = np.where(open_, m, a)
        b = np.where(open_, b, m)
    t = 0.5 * (a + b)
    A = mechanism.pose(t)
    q = apply(inverse_pose(A), centers)
    _, nearest = point_to_polyline(q, profile)
    points = apply(A, nearest)
    normals = centers - points
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    nan = np.full(2, np.nan)
    return [
        DiskContact(float(t[i]), points[i], normals[i])
        if found[i]
        else DiskContact(np.nan, nan, nan)
        for i in range(len(centers))
    ]
