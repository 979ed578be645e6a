"""Local verification of a planar design (docs/conventions.md §2, "Verification" 1).

For every requested constraint (p, n) the verifier works from the produced profile alone
-- the polyline of the effector at t = 0 -- and the mechanism, never from the solver's
t(l):

1. it interpolates each profile segment by the profile curve of :mod:`shapecli.geometry.profile`
   (a spline in chord length);
2. it finds every configuration t at which the moved profile passes through p, i.e. every
   crossing of the constraint's locus A(t)^-1 p with the profile (coarse grid over the
   travel, then Newton on A(t) gamma(u) = p);
3. at each crossing it measures the *normal error*, the angle between the moved profile's
   outward normal and n, and the *position error*: the distance from p to the nearest point
   of the moved profile whose normal matches n (within the normal tolerance) -- where a
   wall through p with normal n would actually be touched. Both vanish for a correct
   design.

The crossing with the smallest normal error is the planned contact; further crossings mean
the effector passes through p more than once during its travel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.polyline import angle_between
from shapecli.geometry.profile import ProfileCurve
from shapecli.geometry.se2 import apply
from shapecli.mechanisms.base import Mechanism

__all__ = ["ConstraintCheck", "verify_local"]


@dataclass(frozen=True)
class ConstraintCheck:
    """Local verification of a set of constraints (one family).

    Attributes
    ----------
    t : (k,) float
        Configuration of the planned crossing (NaN where the profile never reaches p).
    crossings : (k,) int
        How many configurations in the travel put the profile through p.
    normal_error_deg : (k,) float
        Angle between the moved profile's normal and n at the planned crossing (NaN: none).
    position_error : (k,) float, task units
        Distance from p to where a wall through p with normal n is touched (NaN: none).
    closest_approach : (k,) float, task units
        Closest the locus comes to the profile (0 when it crosses it).
    """

    t: NDArray[np.float64]
    crossings: NDArray[np.int64]
    normal_error_deg: NDArray[np.float64]
    position_error: NDArray[np.float64]
    closest_approach: NDArray[np.float64]

    @property
    def missed(self) -> int:
        return int(np.sum(self.crossings == 0))


def verify_local(
    mechanism: Mechanism,
    profile: list[tuple[NDArray, NDArray]],
    points: NDArray,
    normals: NDArray,
    size: float,
) -> ConstraintCheck:
    """Check constraints (points, normals) against a profile made of one or more segments.

    Parameters
    ----------
    mechanism : Mechanism
    profile : list of ((n_i, 2) points, (n_i, 2) normals)
        The effector at t = 0, one polyline per segment (e.g. per family).
    points, normals : (k, 2) float
        The constraints to check.
    size : float, task units
        The task's size (Newton tolerances).

    Returns
    -------
    ConstraintCheck
    """
    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    k = len(points)
    curves = [ProfileCurve(p, n) for p, n in profile]
    span = mechanism.travel[1] - mechanism.travel[0]
    found = []  # per curve: (constraint index, t, u, normal error, position error)
    for curve in curves:
        seeds_k, seeds_u, seeds_t = _seeds(mechanism, curve, points)
        if seeds_k.size == 0:
            continue
        u, t, ok = _newton_crossing(mechanism, curve, points[seeds_k], seeds_u, seeds_t, size)
        kk, uu, tt = seeds_k[ok], u[ok], t[ok]
        if kk.size == 0:
            continue
        # Seeds from neighbouring grid intervals converge to one crossing: keep one each.
        order = np.lexsort((tt, kk))
        kk, uu, tt = kk[order], uu[order], tt[order]
        new = np.ones(kk.size, dtype=bool)
        new[1:] = (kk[1:] != kk[:-1]) | (np.diff(tt) > tol.CROSSING_DISTINCT_REL * span)
        kk, uu, tt = kk[new], uu[new], tt[new]
        R = mechanism.pose(tt)[:, :2, :2]
        moved_normal = np.einsum("kij,kj->ki", R, curve.normal(uu))
        err = np.degrees(angle_between(moved_normal, normals[kk]))
        pos = _wall_contact_error(mechanism, curve, points[kk], normals[kk], uu, tt, size)
        found.append((kk, tt, err, pos))
    best_t = np.full(k, np.nan)
    best_err = np.full(k, np.inf)
    best_pos = np.full(k, np.nan)
    count = np.zeros(k, dtype=np.int64)
    if found:
        kk, tt, err, pos = (np.concatenate(parts) for parts in zip(*found, strict=True))
        # one crossing met at a junction of two segments counts once
        order = np.lexsort((tt, kk))
        kk, tt, err, pos = kk[order], tt[order], err[order], pos[order]
        new = np.ones(kk.size, dtype=bool)
        new[1:] = (kk[1:] != kk[:-1]) | (np.diff(tt) > tol.CROSSING_DISTINCT_REL * span)
        count = np.bincount(kk[new], minlength=k).astype(np.int64)
        # the planned crossing of each constraint: the one with the smallest normal error
        order = np.lexsort((err, kk))
        first = np.ones(order.size, dtype=bool)
        first[1:] = kk[order][1:] != kk[order][:-1]
        pick = order[first]
        best_t[kk[pick]] = tt[pick]
        best_err[kk[pick]] = err[pick]
        best_pos[kk[pick]] = pos[pick]
    best_err[count == 0] = np.nan
    closest = np.zeros(k)
    if np.any(count == 0):
        closest[count == 0] = _closest_approach(mechanism, curves, points[count == 0])
    return ConstraintCheck(
        t=best_t,
        crossings=count,
        normal_error_deg=best_err,
        position_error=best_pos,
        closest_approach=closest,
    )


def _seeds(mechanism: Mechanism, curve: ProfileCurve, points: NDArray):
    """Initial (constraint, u, t) guesses for every crossing of a locus with the curve.

    A coarse grid of configurations is screened with the rule: if the locus crosses the
    profile between grid configurations t_g and t_g+1, then the nearer of the two locus
    points lies within half the arc between them plus half the vertex spacing of a profile
    vertex (triangle inequality). Each flagged interval is resampled finely and its
    configuration nearest the profile becomes a Newton seed (two crossings within one
    coarse interval, 1/``LOCUS_COARSE`` of the travel, count as one).
    """
    from scipy.spatial import cKDTree

    tree = cKDTree(curve.points)
    lo, hi = mechanism.travel
    grid = np.linspace(lo, hi, tol.LOCUS_COARSE)
    q = _locus_points(mechanism.pose(grid)[None], points[:, None, :])  # (k, g, 2)
    step = np.linalg.norm(np.diff(q, axis=1), axis=-1)
    # 1.2: margin for the arc being longer than its chord between grid configurations.
    reach = tol.SEED_REACH * (0.5 * step + 0.5 * curve.spacing)
    # Only locus points within the largest reach of the profile's bounding box can be
    # flagged; the k-d tree is asked about those alone, and stops searching beyond it.
    reach_max = float(reach.max())
    box_lo = curve.points.min(axis=0) - reach_max
    box_hi = curve.points.max(axis=0) + reach_max
    near = np.all((q >= box_lo) & (q <= box_hi), axis=-1)
    d = np.full(q.shape[:2], np.inf)
    d[near] = tree.query(q[near], distance_upper_bound=reach_max)[0]
    flagged = np.minimum(d[:, :-1], d[:, 1:]) <= reach
    kk, gg = np.nonzero(flagged)
    if kk.size == 0:
        return kk, np.empty(0), np.empty(0)
    sub = np.linspace(0.0, 1.0, tol.LOCUS_REFINE)
    fine_t = grid[gg][:, None] + sub[None, :] * (grid[1] - grid[0])  # (c, s)
    qf = _locus_points(mechanism.pose(fine_t), points[kk][:, None, :])  # (c, s, 2)
    df, idx = tree.query(qf.reshape(-1, 2))
    df = df.reshape(qf.shape[:2])
    idx = idx.reshape(qf.shape[:2])
    # One seed per flagged interval: its configuration nearest the profile. Neighbouring
    # intervals seed the same crossing; verify_local keeps one of each.
    si = np.argmin(df, axis=1)
    ci = np.arange(df.shape[0])
    return kk, curve.u[idx[ci, si]], fine_t[ci, si]


def _closest_approach(mechanism: Mechanism, curves: list[ProfileCurve], points: NDArray):
    """Closest distance (task units) each locus comes to any profile vertex over the travel."""
    from scipy.spatial import cKDTree

    grid = np.linspace(*mechanism.travel, tol.LOCUS_COARSE * tol.LOCUS_REFINE)
    q = _locus_points(mechanism.pose(grid)[None], points[:, None, :]).reshape(-1, 2)
    d = np.min([cKDTree(c.points).query(q)[0] for c in curves], axis=0)
    return d.reshape(len(points), -1).min(axis=1)


def _locus_points(A: NDArray, p: NDArray) -> NDArray[np.float64]:
    """A(t)^-1 p for broadcast stacks A (..., 3, 3) and p (..., 2) (thesis §4.2)."""
    R = A[..., :2, :2]
    return np.einsum("...ji,...j->...i", R, p - A[..., :2, 2])


def _newton_crossing(mechanism, curve: ProfileCurve, p, u, t, size):
    """Solve A(t) gamma(u) = p for (u, t) by Newton, vectorised over candidates."""
    lo, hi = mechanism.travel
    u = u.astype(float).copy()
    t = t.astype(float).copy()
    ok = np.zeros(u.shape, dtype=bool)
    for _ in range(tol.NEWTON_MAX_ITER):
        A = mechanism.pose(t)
        g = curve.spline(u)
        x = apply(A, g)
        F = x - p
        Ju = np.einsum("kij,kj->ki", A[:, :2, :2], curve.d1(u))
        Jt = mechanism.velocity(x, t)
        det = Ju[:, 0] * Jt[:, 1] - Ju[:, 1] * Jt[:, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            du = (F[:, 0] * Jt[:, 1] - F[:, 1] * Jt[:, 0]) / det
            dt = (Ju[:, 0] * F[:, 1] - Ju[:, 1] * F[:, 0]) / det
        u = np.clip(u - du, -curve.spacing, curve.length + curve.spacing)
        over = tol.NEWTON_OVERSHOOT_REL * (hi - lo)
        t = np.clip(t - dt, lo - over, hi + over)
        if np.all(~np.isfinite(du) | (np.abs(du) < tol.NEWTON_TOL_REL * size)):
            break
    A = mechanism.pose(t)
    resid = np.linalg.norm(apply(A, curve.spline(u)) - p, axis=-1)
    # Accept crossings on the profile (u within its ends) and inside the travel. The end
    # slack is the Newton tolerance: a family's end sample sits exactly at a profile end.
    slack = tol.NEWTON_ACCEPT_FACTOR * tol.NEWTON_TOL_REL * size
    ok = (
        np.isfinite(resid)
        & (resid <= tol.NEWTON_ACCEPT_FACTOR * tol.NEWTON_TOL_REL * size)
        & (u >= -slack)
        & (u <= curve.length + slack)
        & (t >= lo - tol.TRAVEL_INSIDE_REL * (hi - lo))
        & (t <= hi + tol.TRAVEL_INSIDE_REL * (hi - lo))
    )
    return u, t, ok


def _wall_contact_error(mechanism, curve: ProfileCurve, p, n, u, t, size):
    """Distance from p to where a wall through p with normal n touches the moved profile.

    Starting at the crossing u, Newton walks along the profile to the nearest point whose
    moved tangent is perpendicular to n (a critical point of the support function n . x).
    A point whose tangent is already perpendicular to n within ``WALL_TOUCH_DEG`` counts as
    touching -- this covers flat faces against a flat wall (Case III), where every point of
    the face touches. A flat stretch that is not aligned,
    or a walk off the profile, ends at the profile's end: the wall touches a corner there.
    """
    R = mechanism.pose(t)[:, :2, :2]
    touch = np.sin(np.radians(tol.WALL_TOUCH_DEG))
    w = u.copy()
    for _ in range(tol.NEWTON_MAX_ITER):
        d1 = curve.d1(w)
        f1 = np.einsum("ki,kij,kj->k", n, R, d1)
        f2 = np.einsum("ki,kij,kj->k", n, R, curve.d2(w))
        done = np.abs(f1) <= touch * np.linalg.norm(d1, axis=-1)
        if np.all(done):
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(np.abs(f2) > 0, f1 / f2, np.inf)
        new = np.where(np.isfinite(step), w - step, np.where(f1 > 0, curve.length, 0.0))
        w = np.where(done, w, np.clip(new, 0.0, curve.length))
    x = apply(mechanism.pose(t), curve.spline(w))
    return np.linalg.norm(x - p, axis=-1)
