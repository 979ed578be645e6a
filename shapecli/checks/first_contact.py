"""First-contact simulation: close the mechanism until the effector touches an object.

docs/conventions.md §2, verification 2 ("global"). From t_min the
mechanism closes towards t_max; the first configuration at which the moved profile touches
an obstacle is found in two stages, vectorised over the obstacles:

1. *screening* on ``FIRST_CONTACT_GRID`` configurations with the profile's polyline (exact
   for the polyline: nearest vertex and its segments for a disk; the support function of the
   polyline's convex hull for a half-plane), which brackets the first touch;
2. *refinement* of that bracket on t to ``FIRST_CONTACT_TOL_REL`` of the travel
   (Chandrupatla's bracketing root finder: interpolation where the gap is smooth, bisection
   where not), where the gap is measured to the smooth profile curve
   (:mod:`shapecli.geometry.profile`, the curve every consumer of the design uses): Newton on
   the closest point, started at the nearest vertex.

The simulation works in the effector's frame at t = 0: there the profile is fixed and each
obstacle moves by A(t)^-1 (its locus). Obstacles: disks, half-planes (crack walls) and the
palm (a half-plane over the palm's width, screened on the polyline alone: it only has to
tell whether the palm is hit before the object).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.errors import FirstContactError
from shapecli.geometry.profile import ProfileCurve
from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.mechanisms.base import Mechanism

__all__ = [
    "DiskContact",
    "Touch",
    "TouchProfile",
    "first_contact_disk",
    "first_contact_disks",
    "first_touch_disks",
    "first_touch_half_planes",
    "first_touch_configuration",
    "first_touch_palm",
    "point_to_polyline",
]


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


@dataclass(frozen=True)
class Touch:
    """First touches of k obstacles (arrays over the obstacles).

    Attributes
    ----------
    t : (k,) float
        First-contact configuration; NaN where the effector never touches the obstacle
        within the travel.
    point, normal : (k, 2) float
        Contact point in the workspace at t and the effector's outward normal there (the
        profile curve's; for a smooth touch it points into the obstacle).
    piece : (k,) int
        Which piece of the profile touches (index into ``TouchProfile.pieces``).
    u : (k,) float, task units
        Where along that piece (arc length from its start).
    overlapping : (k,) bool
        The obstacle already overlaps the open effector at t_min.
    """

    t: NDArray[np.float64]
    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    piece: NDArray[np.int64]
    u: NDArray[np.float64]
    overlapping: NDArray[np.bool_]


class TouchProfile:
    """The effector's profile as the simulation uses it: a polyline for screening and one
    smooth curve per piece (families and bridges) for refinement.

    Parameters
    ----------
    pieces : list of ((n_i, 2) points, (n_i, 2) normals)
        Consecutive pieces share their junction point.
    """

    def __init__(self, pieces) -> None:
        from scipy.spatial import ConvexHull, QhullError, cKDTree

        self.curves = [ProfileCurve(p, n) for p, n in pieces]
        owner, local = [], []
        for k, (p, _) in enumerate(pieces):
            first = 0 if k == 0 else 1  # the junction point belongs to the earlier piece
            owner += [k] * (len(p) - first)
            local += list(range(first, len(p)))
        self.points = np.concatenate([pieces[0][0]] + [p[1:] for p, _ in pieces[1:]])
        self.owner = np.asarray(owner)
        self.local = np.asarray(local)
        self.tree = cKDTree(self.points)
        self.hull = self.points  # a straight profile (a flat jaw): every point
        if len(self.points) >= 3 and np.linalg.matrix_rank(self.points - self.points[0]) == 2:
            try:
                self.hull = self.points[ConvexHull(self.points).vertices]
            except QhullError:  # straight to roundoff: rank 2 by a hair
                pass

    # -- screening on the polyline ------------------------------------------------------
    def polyline_disk_gap(self, q: NDArray, r: NDArray) -> NDArray:
        return point_to_polyline(q.reshape(-1, 2), self.points, self.tree)[0].reshape(
            q.shape[:-1]
        ) - np.broadcast_to(r, q.shape[:-1])

    def polyline_plane_gap(self, w: NDArray, m: NDArray) -> NDArray:
        """min over the polyline of m . (x - w) (the support function, on the hull)."""
        return np.min(m @ self.hull.T, axis=-1) - np.sum(m * w, -1)

    # -- refinement on the smooth curves --------------------------------------------------
    def _start(self, vertex: NDArray) -> tuple[NDArray, NDArray]:
        piece = self.owner[vertex]
        u = np.array([self.curves[k].u[i] for k, i in zip(piece, self.local[vertex], strict=True)])
        return piece, u

    def _newton(self, piece, u, residual) -> NDArray:
        """Closest-point Newton on each obstacle's piece; ``residual(curve, idx, u)`` gives
        (g, g') of the stationarity condition."""
        u = u.copy()
        for k in np.unique(piece[piece >= 0]):
            idx = np.flatnonzero(piece == k)
            curve = self.curves[k]
            uk = u[idx]
            for _ in range(tol.FIRST_CONTACT_NEWTON_ITER):
                g, dg = residual(curve, idx, uk)
                step = np.where(dg > 0, g / np.where(dg > 0, dg, 1.0), 0.0)
                uk = np.clip(uk - step, 0.0, curve.length)
            u[idx] = uk
        return u

    def _normal(self, piece, u) -> NDArray:
        """The profile curve's outward unit normal at (piece, u), effector frame."""
        out = np.full((len(u), 2), np.nan)
        for k in np.unique(piece[piece >= 0]):
            idx = np.flatnonzero(piece == k)
            out[idx] = self.curves[k].normal(u[idx])
        return out

    def _eval(self, piece, u) -> NDArray:
        out = np.full((len(u), 2), np.nan)
        for k in np.unique(piece[piece >= 0]):
            idx = np.flatnonzero(piece == k)
            out[idx] = self.curves[k].spline(u[idx])
        return out

    def disk_gap(self, q: NDArray, r: NDArray):
        """Gap from disks (centres q (k, 2) in the effector frame) to the smooth profile,
        with the closest piece and position."""
        _, vertex = self.tree.query(q)
        piece, u = self._start(vertex)

        def residual(curve, idx, uk):
            d = curve.spline(uk) - q[idx]
            d1, d2 = curve.d1(uk), curve.d2(uk)
            return np.sum(d * d1, -1), np.sum(d1 * d1, -1) + np.sum(d * d2, -1)

        def gap_of(piece, u):
            return np.linalg.norm(self._eval(piece, u) - q, axis=1) - r

        return self._refine(piece, u, residual, gap_of)

    def plane_gap(self, w: NDArray, m: NDArray):
        """Gap from half-planes (point w, outward normal m, (k, 2) in the effector frame)."""
        vertex = np.argmin(m @ self.points.T, axis=1)
        piece, u = self._start(vertex)

        def residual(curve, idx, uk):
            return np.sum(m[idx] * curve.d1(uk), -1), np.sum(m[idx] * curve.d2(uk), -1)

        def gap_of(piece, u):
            return np.sum(m * (self._eval(piece, u) - w), -1)

        return self._refine(piece, u, residual, gap_of)

    def _refine(self, piece, u, residual, gap_of):
        """Newton on the start piece; where it stops at a junction, also on the piece across
        it (the closest point can lie just past the nearest vertex's piece). Returns the
        gap, piece and position of the closer result."""
        u = self._newton(piece, u, residual)
        gap = gap_of(piece, u)
        lengths = np.array([c.length for c in self.curves])
        at_end = np.abs(u - lengths[piece]) <= tol.PIECE_END_REL * lengths[piece]
        at_start = u <= tol.PIECE_END_REL * lengths[piece]
        for cross, step in (
            (at_end & (piece < len(self.curves) - 1), 1),
            (at_start & (piece > 0), -1),
        ):
            if not cross.any():
                continue
            other = np.where(cross, piece + step, -1)  # -1: not refined again
            u2 = np.where(step > 0, 0.0, lengths[np.maximum(other, 0)])
            u2 = self._newton(other, np.where(cross, u2, 0.0), residual)
            g2 = np.where(cross, gap_of(other, u2), np.inf)
            better = g2 < gap
            gap = np.where(better, g2, gap)
            piece = np.where(better, other, piece)
            u = np.where(better, u2, u)
        return gap, piece, u


def point_to_polyline(q: NDArray, polyline: NDArray, tree=None) -> tuple[NDArray, NDArray]:
    """Distances (m,) from points q (m, 2) to a polyline (n, 2) and the nearest points (m, 2).

    The nearest vertex (k-d tree) and its two segments are searched: exact whenever the
    nearest point of the polyline lies on a segment next to its nearest vertex, which holds
    for the dense, smooth profiles shapecli makes when the point is farther from the
    profile than a few vertex spacings or nearer than its radius of curvature.
    """
    from scipy.spatial import cKDTree

    n = len(polyline)
    _, k = (tree or cKDTree(polyline)).query(q)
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


def first_touch_configuration(grid: NDArray, screened: NDArray, smooth_gap):
    """The first configuration at which each of k obstacles touches: (t, found, overlapping).

    ``screened`` (k, grid) is the gap on the discretised effector (polyline or mesh
    vertices) at every grid configuration; ``smooth_gap(t)`` (k,) is the gap to the smooth
    effector at one configuration per obstacle. The first grid touch brackets the smooth
    one, the bracket moved back while the smooth effector bulges past its vertices and on
    while it stays outside their first touch, then shrunk (:func:`_squeeze`) to
    ``FIRST_CONTACT_TOL_REL`` of the travel. ``found`` is False where there is no touch or
    the obstacle already overlaps the open effector (``overlapping``).
    """
    lo, hi = grid[0], grid[-1]
    step = grid[1] - grid[0]
    overlapping = screened[:, 0] <= 0
    touched = screened <= 0
    found = touched.any(axis=1) & ~overlapping
    first = np.argmax(touched, axis=1)
    a = grid[np.maximum(first - 1, 0)]
    b = grid[first]
    ga = gb = None  # the gap at a and at b, once measured there
    for _ in range(len(grid)):  # the smooth effector may bulge past its vertices
        ga = smooth_gap(a)
        closed = found & (ga <= 0) & (a > lo)
        if not closed.any():
            break
        b, gb = np.where(closed, a, b), None
        a, ga = np.where(closed, np.maximum(a - step, lo), a), None
    for _ in range(len(grid)):  # ... or stay outside their first touch
        gb = smooth_gap(b)
        still_open = found & (gb > 0) & (b < hi)
        if not still_open.any():
            break
        a, ga = np.where(still_open, b, a), None
        b, gb = np.where(still_open, np.minimum(b + step, hi), b), None
    width = tol.FIRST_CONTACT_TOL_REL * (hi - lo)
    return _squeeze(a, b, found, smooth_gap, width, ga, gb), found, overlapping


def _squeeze(a, b, found, smooth_gap, width: float, ga=None, gb=None):
    """Shrink brackets [a, b] (open at a, touching at b) to ``width`` round the first
    touch, and return their middles (``ga``, ``gb``: the gap there, where measured).

    Chandrupatla's method, row-wise (one probe per obstacle and round): inverse quadratic
    interpolation through the bracket's ends and the last point dropped from it where the
    gap is smooth enough for it, bisection where not (a kink where the nearest point
    jumps), the probe kept ``width`` / 2 inside the bracket so that the round which finds
    the touch also closes the bracket; the third probe in a row on the same side of the
    touch bisects. The
    first probe is the secant's root. The bracket
    only ever moves by the gap's sign, as bisection's (T. R. Chandrupatla, Adv. Eng.
    Software 28, 1997)."""
    ga = smooth_gap(a) if ga is None else ga
    gb = smooth_gap(b) if gb is None else gb
    # x1: the latest probe, x2: the bracket's other end, x3: the point last dropped
    x1, f1, x2, f2 = a, ga, b, gb
    x3, f3 = b, gb
    denom = ga - gb
    t = np.where(denom > 0, ga / np.where(denom > 0, denom, 1.0), 0.5)
    t = np.where(np.isfinite(t), t, 0.5)
    kept = np.zeros(a.shape, dtype=np.int64)  # rounds in a row the far end stayed
    while True:
        dx = np.where(found, np.abs(x2 - x1), 0.0)
        active = dx > width
        if not active.any():
            return 0.5 * (x1 + x2)
        # probes that keep landing on the same side (a gap flat at the touch) bisect
        t = np.where(kept >= 2, 0.5, t)
        tl = 0.5 * width / np.where(active, dx, 1.0)
        x = x1 + np.clip(t, tl, 1.0 - tl) * (x2 - x1)
        x = np.where(active, x, x1)
        g = smooth_gap(x)
        same = active & ((g > 0) == (f1 > 0))
        other = active & ~same
        kept = np.where(same, kept + 1, 0)
        x3 = np.where(same, x1, np.where(other, x2, x3))
        f3 = np.where(same, f1, np.where(other, f2, f3))
        x2, f2 = np.where(other, x1, x2), np.where(other, f1, f2)
        x1, f1 = np.where(active, x, x1), np.where(active, g, f1)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = (x1 - x2) / (x3 - x2)
            phi = (f1 - f2) / (f3 - f2)
            alpha = (x3 - x1) / (x2 - x1)
            quadratic = ((1.0 - np.sqrt(1.0 - xi)) < phi) & (phi < np.sqrt(xi))
            t_q = f1 / (f1 - f2) * f3 / (f3 - f2) - alpha * f1 / (f3 - f1) * f2 / (f2 - f3)
        t = np.where(quadratic & np.isfinite(t_q), t_q, 0.5)


def _first_touch(mechanism, profile, locus, polyline_gap, smooth_gap, contact) -> Touch:
    """Screen, bracket and bisect the first touch of k obstacles (see the module notes).

    ``locus(t)`` gives the obstacles' parameters in the effector frame at configurations t
    (k,) or (k, grid); ``polyline_gap`` and ``smooth_gap`` measure the gap there;
    ``contact(t, piece, u)`` gives the workspace contact point and normal.
    """
    grid = np.linspace(*mechanism.travel, tol.FIRST_CONTACT_GRID)
    g = polyline_gap(*locus(np.broadcast_to(grid, (locus.count, grid.size))))  # (k, grid)
    t, found, overlapping = first_touch_configuration(grid, g, lambda t: smooth_gap(*locus(t))[0])
    _, piece, u = smooth_gap(*locus(t))
    point, normal = contact(t, piece, u)
    nan = np.full_like(point, np.nan)
    return Touch(
        t=np.where(found, t, np.nan),
        point=np.where(found[:, None], point, nan),
        normal=np.where(found[:, None], normal, nan),
        piece=piece,
        u=u,
        overlapping=overlapping,
    )


class _Locus:
    """Obstacle parameters moved into the effector frame: A(t)^-1 applied."""

    def __init__(self, mechanism, points, directions=None, extra=None) -> None:
        self.mechanism, self.points, self.directions, self.extra = (
            mechanism,
            points,
            directions,
            extra,
        )
        self.count = len(points)

    def __call__(self, t):
        T = inverse_pose(self.mechanism.pose(t))
        p = self.points.reshape(self.points.shape[:1] + (1,) * (t.ndim - 1) + (2,))
        moved = apply(T, p)
        if self.directions is None:
            return moved, self.extra.reshape(self.extra.shape + (1,) * (t.ndim - 1))
        d = self.directions.reshape(p.shape)
        return moved, np.einsum("...ij,...j->...i", T[..., :2, :2], d)


def _effector_contact(mechanism, profile: TouchProfile, t, piece, u):
    """The contact point and the effector's outward normal there, in the workspace: the
    normal is the profile curve's, not the obstacle's, so a touch by an edge or a corner
    shows up as a normal error."""
    A = mechanism.pose(t)
    point = apply(A, profile._eval(piece, u))
    normal = np.einsum("kij,kj->ki", A[:, :2, :2], profile._normal(piece, u))
    return point, normal


def first_touch_disks(
    mechanism: Mechanism, profile: TouchProfile, centers: NDArray, radii: NDArray
) -> Touch:
    """First touch of the closing profile with each disk (centres (k, 2), radii (k,))."""
    centers = np.asarray(centers, dtype=float)
    radii = np.broadcast_to(np.asarray(radii, dtype=float), len(centers)).copy()
    locus = _Locus(mechanism, centers, extra=radii)

    contact = partial(_effector_contact, mechanism, profile)
    return _first_touch(
        mechanism,
        profile,
        locus,
        profile.polyline_disk_gap,
        lambda q, r: profile.disk_gap(q, r),
        contact,
    )


def first_touch_half_planes(
    mechanism: Mechanism, profile: TouchProfile, points: NDArray, normals: NDArray
) -> Touch:
    """First touch with half-planes {x : m . (x - w) < 0} (w: ``points`` (k, 2) on their
    boundary, m: ``normals`` (k, 2) pointing out of them, into free space)."""
    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    locus = _Locus(mechanism, points, directions=normals)

    contact = partial(_effector_contact, mechanism, profile)
    return _first_touch(
        mechanism,
        profile,
        locus,
        profile.polyline_plane_gap,
        lambda w, m: profile.plane_gap(w, m),
        contact,
    )


def first_touch_palm(
    mechanism: Mechanism, profile: TouchProfile, height: float, x_range: tuple[float, float]
) -> float:
    """First configuration at which a profile vertex enters the palm (y < height with x in
    ``x_range``), bisected on the polyline; NaN if never within the travel, t_min if the
    open effector already reaches into it."""
    lo, hi = mechanism.travel
    grid = np.linspace(lo, hi, tol.FIRST_CONTACT_GRID)

    def depth(t: NDArray) -> NDArray:
        X = apply(mechanism.pose(t)[:, None], profile.points[None])  # (m, n, 2)
        inside = (X[..., 0] >= x_range[0]) & (X[..., 0] <= x_range[1])
        return np.min(np.where(inside, X[..., 1] - height, np.inf), axis=1)

    d = depth(grid)
    below = np.flatnonzero(d < 0)
    if below.size == 0:
        return float("nan")
    k = int(below[0])
    if k == 0:
        return float(lo)
    a, b = grid[k - 1], grid[k]
    while b - a > tol.FIRST_CONTACT_TOL_REL * (hi - lo):
        m = 0.5 * (a + b)
        if depth(np.array([m]))[0] < 0:
            b = m
        else:
            a = m
    return float(0.5 * (a + b))


def first_contact_disks(
    mechanism: Mechanism, profile, centers: NDArray, radius: float
) -> list[DiskContact]:
    """First contact of the closing profile with each of several disks of one radius.

    ``profile`` is a :class:`TouchProfile`, or an (n, 2) polyline (then the smooth curve is
    its spline). Raises :class:`FirstContactError` if the open effector (t = t_min) already
    overlaps a disk.
    """
    if not isinstance(profile, TouchProfile):
        pts = np.asarray(profile, dtype=float)
        profile = TouchProfile([(pts, np.zeros_like(pts))])
    centers = np.atleast_2d(np.asarray(centers, dtype=float))
    touch = first_touch_disks(mechanism, profile, centers, np.full(len(centers), radius))
    if touch.overlapping.any():
        bad = centers[np.flatnonzero(touch.overlapping)[0]]
        raise FirstContactError(
            f"the open effector (t = t_min) already overlaps the disk at {bad.tolist()}"
        )
    return [
        DiskContact(float(touch.t[i]), touch.point[i], touch.normal[i]) for i in range(len(centers))
    ]


def first_contact_disk(
    mechanism: Mechanism, profile, center: NDArray, radius: float
) -> DiskContact:
    """First contact of the closing profile with one disk; see :func:`first_contact_disks`."""
    (hit,) = first_contact_disks(mechanism, profile, np.atleast_2d(center), radius)
    return hit
