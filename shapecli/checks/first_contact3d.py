"""Spatial first contact: close a finger until its working surface touches a sphere
(docs/conventions.md §2 verification 2).

As in the plane, with the same bracketing
(:func:`shapecli.checks.first_contact.first_touch_configuration`): the spheres move in the
finger's frame by A(t)^-1; the gap is screened on ``FIRST_CONTACT_GRID`` configurations
against the surface's mesh vertices (a k-d tree for spheres; point clusters for the
lines of cylinders and for boxes), then bisected on the smooth surface x = F(y, z), whose
closest point to a centre (or an axis) is found by damped Newton from the nearest vertex.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.first_contact import first_touch_configuration
from shapecli.checks.screen import (
    PointClusters,
    boxes_reach,
    entry_screen,
    first_entries,
    line_distances,
    lines_reach,
    point_speed,
)
from shapecli.geometry.se2 import apply, inverse_pose

__all__ = ["BoxTouch", "SphereTouch", "first_touch_boxes", "first_touch_spheres"]


@dataclass(frozen=True)
class SphereTouch:
    """First touches of k spheres: t (k,) (NaN: never), workspace contact points and the
    surface's outward normals there (k, 3), the surface coordinates (y, z) of the contact
    (k, 2), and whether the open finger already overlaps the sphere."""

    t: NDArray[np.float64]
    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    yz: NDArray[np.float64]
    overlapping: NDArray[np.bool_]


def _closest(surface, q: NDArray, yz: NDArray, axes: NDArray | None = None) -> NDArray:
    """Newton for the point of x = F(y, z) closest to q (k, 3) -- or, with ``axes`` (k, 3),
    to the line through q along each axis -- from yz (k, 2).

    The Hessian of |P (X - q)|^2 / 2 is J^T P J + (P r)_x [[F_yy, F_yz], [F_yz, F_zz]] (X =
    (F, y, z) is linear in y, z but for F; P projects across the line, I for a point). The
    curvature term matters: where a cylinder's line is tangent to the surface, moving along
    it changes the distance only to second order and Gauss-Newton (J^T J alone) stalls 0.3
    deg from the contact. Where that Hessian is not positive definite, its eigenvalues are
    made absolute (:func:`_saddle_free`). A row stops once its residual lies along the
    surface's normal (to ``FIRST_CONTACT_3D_CONVERGED``), once a step is rejected with the
    residual within ``FIRST_CONTACT_3D_STALLED`` of it (float64's end: the distance no
    longer changes), or once its damping reaches ``LM_STALLED``; at most
    ``FIRST_CONTACT_3D_NEWTON_MAX`` steps."""
    yz = yz.copy()
    P = None if axes is None else np.eye(3) - np.einsum("ki,kj->kij", axes, axes)
    lam = np.full(len(yz), tol.LM_DAMPING)
    rows = np.arange(len(yz))
    for _ in range(tol.FIRST_CONTACT_3D_NEWTON_MAX):
        Pk = None if P is None else P[rows]
        yz[rows], lam_k, off, better = _newton_step(surface, q[rows], yz[rows], Pk, lam[rows])
        lam[rows] = lam_k
        going = (off > tol.FIRST_CONTACT_3D_CONVERGED) & (lam_k < tol.LM_STALLED)
        going &= better | (off > tol.FIRST_CONTACT_3D_STALLED)
        rows = rows[going]
        if not len(rows):
            break
    return yz


def _newton_step(surface, q: NDArray, yz: NDArray, P: NDArray | None, lam: NDArray):
    """One damped Newton step of :func:`_closest` for its rows: (yz, damping, how far (rad)
    the residual was from the surface's normal before the step, whether the step was
    taken). The 2 x 2 systems are solved in closed form, row-wise."""
    y, z = yz[:, 0], yz[:, 1]
    f, fy, fz, fyy, fyz, fzz = surface.jet(y, z)
    r = np.stack([f - q[:, 0], y - q[:, 1], z - q[:, 2]], -1)
    if P is None:  # J's columns (F_y, 1, 0) and (F_z, 0, 1)
        a, b, c = fy * fy + 1.0, fy * fz, fz * fz + 1.0
        gy, gz = fy * r[:, 0] + r[:, 1], fz * r[:, 0] + r[:, 2]
    else:
        r = np.einsum("kij,kj->ki", P, r)
        Jy = np.stack([fy, np.ones_like(fy), np.zeros_like(fy)], -1)
        Jz = np.stack([fz, np.zeros_like(fz), np.ones_like(fz)], -1)
        PJy, PJz = np.einsum("kij,kj->ki", P, Jy), np.einsum("kij,kj->ki", P, Jz)
        a, b, c = (np.sum(u * v, axis=1) for u, v in ((Jy, PJy), (Jy, PJz), (Jz, PJz)))
        gy, gz = np.sum(Jy * r, axis=1), np.sum(Jz * r, axis=1)
    rr = np.sum(r * r, axis=1)
    # the residual's angle from the normal: |J^T r| / (|r| |J|), 0 at the closest point
    off = np.hypot(gy, gz) / (np.sqrt(rr * (a + c)) + 1e-300)
    ha, hb, hc = _saddle_free(a + r[:, 0] * fyy, b + r[:, 0] * fyz, c + r[:, 0] * fzz)
    # Levenberg-Marquardt damping relative to trace(H): along a line contact the
    # distance is flat in one direction (J^T J singular), where an undamped step would
    # leap to the outline; a rejected step is retried 100x more damped (the knuckle's
    # curvature changes within a step), an accepted one relaxes it 10x
    damp = lam * (ha + hc + 1e-300)
    ha, hc = ha + damp, hc + damp
    det = ha * hc - hb * hb
    trial = np.stack(surface.clip(y - (hc * gy - hb * gz) / det, z - (ha * gz - hb * gy) / det), -1)
    better = _residual(surface, q, trial, P) < rr
    yz = np.where(better[:, None], trial, yz)
    lam = np.where(better, np.maximum(lam / 10.0, tol.LM_DAMPING), lam * 100.0)
    return yz, lam, off, better


def _saddle_free(a: NDArray, b: NDArray, c: NDArray):
    """The symmetric 2 x 2 matrices [[a, b], [b, c]] with their eigenvalues made absolute
    (|H| = V |L| V^T, row-wise, closed form). A Newton step with |H| goes downhill where H
    is indefinite -- away from a saddle of the distance at the speed its curvature allows
    -- where Gauss-Newton (J^T J) crawls: a sphere that nearly osculates a concave patch
    (the cradle, the knuckle) starts near such a saddle."""
    m, s = 0.5 * (a + c), np.hypot(0.5 * (a - c), b)
    lo, hi = m - s, m + s
    # |H| = (|hi| (H - lo I) - |lo| (H - hi I)) / (hi - lo); H itself where both are >= 0
    span = np.where(s > 0, 2.0 * s, 1.0)
    p, n = np.abs(hi) / span, np.abs(lo) / span
    keep, round_ = lo >= 0, s == 0  # H positive semi-definite, or a multiple of I
    fa = np.where(keep, a, np.where(round_, np.abs(m), p * (a - lo) - n * (a - hi)))
    fb = np.where(keep | round_, np.where(keep, b, 0.0), (p - n) * b)
    fc = np.where(keep, c, np.where(round_, np.abs(m), p * (c - lo) - n * (c - hi)))
    return fa, fb, fc


def _residual(surface, q, yz, P) -> NDArray:
    """|P (X(y, z) - q)|^2 for each row."""
    r = surface.point(yz[:, 0], yz[:, 1]) - q
    r = r if P is None else np.einsum("kij,kj->ki", P, r)
    return np.sum(r * r, axis=1)


def first_touch_spheres(
    mechanism,
    surface,
    centres: NDArray,
    radii: NDArray,
    mesh_shape=(41, 241),
    axes=None,
    grid_size: int = tol.FIRST_CONTACT_GRID,
) -> SphereTouch:
    """First touch of the closing finger's working surface with each sphere -- or, with
    ``axes`` (k, 3), with each (long) cylinder whose axis runs through ``centres`` --
    screened on ``grid_size`` configurations."""
    from scipy.spatial import cKDTree

    centres = np.asarray(centres, dtype=float)
    radii = np.asarray(radii, dtype=float)
    verts, _ = surface.grid(*mesh_shape)
    verts = verts.reshape(-1, 3)
    tree = cKDTree(verts)
    lo, hi = mechanism.travel
    grid = np.linspace(lo, hi, grid_size)

    axes = None if axes is None else np.asarray(axes, dtype=float)

    def moved(t: NDArray) -> NDArray:
        """The centres in the finger's frame at configurations t (k,) or (k, m)."""
        T = inverse_pose(mechanism.pose(t))
        c = centres.reshape((len(centres),) + (1,) * (t.ndim - 1) + (3,))
        return apply(T, c)

    def moved_axes(t: NDArray) -> NDArray:
        R = np.swapaxes(mechanism.pose(t)[..., :3, :3], -1, -2)
        a = axes.reshape((len(axes),) + (1,) * (t.ndim - 1) + (3,))
        return np.einsum("...ij,...j->...i", R, a)

    def smooth_gap(t: NDArray):
        q = moved(t)
        if axes is None:
            _, k = tree.query(q)
            yz = _closest(surface, q, verts[k][:, 1:])
            on = surface.point(yz[:, 0], yz[:, 1])
            return np.linalg.norm(on - q, axis=1) - radii, yz
        a = moved_axes(t)
        d = line_distances(coarse, q, a)
        yz = _closest(surface, q, coarse[np.argmin(d, axis=1)][:, 1:], a)
        on = surface.point(yz[:, 0], yz[:, 1]) - q
        perp = on - np.sum(on * a, axis=1, keepdims=True) * a
        return np.linalg.norm(perp, axis=1) - radii, yz

    if axes is None:
        q_grid = moved(np.broadcast_to(grid, (len(centres), grid.size)))
        bound = float(radii.max()) * 1.01

        def reach(t, todo):
            # only "is a vertex within r" matters while screening: bounding the search
            # keeps the k-d tree from walking the whole mesh for far-away centres
            d, _ = tree.query(q_grid[todo, index[t]], distance_upper_bound=bound)
            return d <= radii[todo], np.minimum(d, bound) - radii[todo]

        index = {t: j for j, t in enumerate(grid)}
        first = first_entries(grid, len(centres), reach, speed=point_speed(mechanism, verts))
        g = entry_screen(first, grid.size)
    else:
        coarse, _ = surface.grid(*tol.FIRST_CONTACT_3D_COARSE)
        coarse = coarse.reshape(-1, 3)
        clusters = PointClusters.of(coarse)

        def reach(t, todo):
            t_k = np.full(len(centres), t)
            return lines_reach(clusters, moved(t_k)[todo], moved_axes(t_k)[todo], radii[todo])

        first = first_entries(grid, len(centres), reach, speed=point_speed(mechanism, coarse))
        g = entry_screen(first, grid.size)
    t, found, overlapping = first_touch_configuration(grid, g, lambda t: smooth_gap(t)[0])
    _, yz = smooth_gap(t)
    A = mechanism.pose(t)
    point = apply(A, surface.point(yz[:, 0], yz[:, 1]))
    normal = np.einsum("kij,kj->ki", A[:, :3, :3], surface.normal(yz[:, 0], yz[:, 1]))
    nan = np.full_like(point, np.nan)
    return SphereTouch(
        t=np.where(found, t, np.nan),
        point=np.where(found[:, None], point, nan),
        normal=np.where(found[:, None], normal, nan),
        yz=yz,
        overlapping=overlapping,
    )


@dataclass(frozen=True)
class BoxTouch:
    """First touches of k boxes: t (k,) (NaN: never), workspace contact points and the
    surface's outward normals (k, 3), the surface coordinates (k, 2), which face of each
    box was touched (k,) (0-5: +-axis 0, +-axis 1, +-axis 2) and whether the open finger
    already overlaps it."""

    t: NDArray[np.float64]
    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    yz: NDArray[np.float64]
    face: NDArray[np.int64]
    overlapping: NDArray[np.bool_]


def _support_min(surface, m: NDArray, yz: NDArray) -> NDArray:
    """Damped Newton for the surface point minimising m . X(y, z) (k directions m (k, 3))
    from yz (k, 2): where the surface's normal is -m, the point of a face-on contact. A
    row stops once its normal is within ``FIRST_CONTACT_3D_CONVERGED`` of -m; at most
    ``FIRST_CONTACT_NEWTON_ITER`` steps."""
    yz = yz.copy()
    rows = np.arange(len(yz))
    for _ in range(tol.FIRST_CONTACT_NEWTON_ITER):
        y, z, mk = yz[rows, 0], yz[rows, 1], m[rows]
        f, fy, fz, fyy, fyz, fzz = surface.jet(y, z)
        gy, gz = mk[:, 0] * fy + mk[:, 1], mk[:, 0] * fz + mk[:, 2]
        a, b, c = mk[:, 0] * fyy, mk[:, 0] * fyz, mk[:, 0] * fzz
        # Levenberg-Marquardt-style damping keeps the step bounded where H is not positive
        damp = tol.LM_DAMPING * np.abs(a + c) + 1e-12
        a, c = a + damp, c + damp
        det = a * c - b * b
        trial = np.stack(surface.clip(y - (c * gy - b * gz) / det, z - (a * gz - b * gy) / det), -1)
        value = mk[:, 0] * f + mk[:, 1] * y + mk[:, 2] * z
        better = np.sum(surface.point(trial[:, 0], trial[:, 1]) * mk, axis=1) < value
        yz[rows] = np.where(better[:, None], trial, yz[rows])
        # the normal's angle from -m: |g| / (|m| |(1, F_y, F_z)|), 0 at the support point
        off = np.hypot(gy, gz) / (np.linalg.norm(mk, axis=1) * np.sqrt(1 + fy * fy + fz * fz))
        going = off > tol.FIRST_CONTACT_3D_CONVERGED
        rows = rows[going]
        if not len(rows):
            break
    return yz


def first_touch_boxes(
    mechanism, surface, centres, half_sizes, box_axes, grid_size: int = tol.FIRST_CONTACT_GRID
) -> BoxTouch:
    """First touch of the closing finger's working surface with each box (e.g. a prism
    pinched between two fingers; docs/conventions.md §6 item 5).

    Screening: whether a vertex of the surface's coarse grid lies in each box at every
    grid configuration (:func:`boxes_reach`). Smooth gap: the largest, over the box's six
    faces, of the surface's separation from the face's plane (min over the surface of
    m . X, by damped Newton from the best vertex, minus the face's offset) -- the
    separating-axis test on the face normals: exact for a face touched by the surface,
    conservative (an earlier touch) where an edge would touch first, which the
    planned-contact check then reports.
    """
    centres = np.asarray(centres, dtype=float)
    half = np.asarray(half_sizes, dtype=float)
    box_axes = np.asarray(box_axes, dtype=float)
    coarse, _ = surface.grid(*tol.FIRST_CONTACT_3D_COARSE)
    coarse = coarse.reshape(-1, 3)
    lo, hi = mechanism.travel
    grid = np.linspace(lo, hi, grid_size)

    def moved(t: NDArray):
        """Centres and axes in the finger's frame at configurations t (k,)."""
        A = mechanism.pose(t)
        R_t = np.swapaxes(A[..., :3, :3], -1, -2)
        c = np.einsum("kij,kj->ki", R_t, centres - A[:, :3, 3])
        return c, np.einsum("kij,kjl->kil", R_t, box_axes)

    clusters = PointClusters.of(coarse)

    def reach(t, todo):
        c, ax = moved(np.full(len(centres), t))
        return boxes_reach(clusters, c[todo], ax[todo], half[todo])

    first = first_entries(grid, len(centres), reach, speed=point_speed(mechanism, coarse))
    g = entry_screen(first, grid.size)

    def faces(t: NDArray):
        c, ax = moved(t)
        # the six faces' outward normals m (6, k, 3) and offsets: +-axis 0, 1, 2
        m = np.stack([sign * ax[:, :, axis] for axis in range(3) for sign in (1.0, -1.0)])
        offset = np.sum(m * c, axis=2) + np.repeat(half.T, 2, axis=0)
        yz = coarse[np.argmin(np.einsum("nj,fkj->fkn", coarse, m), axis=2)][..., 1:]
        # only a face looking at the working side (m_x > 0: the surface faces -x) can
        # be touched face-on; for the others the vertices' bound is enough (they only
        # ever separate, and a lower separation is the conservative side); every face's
        # Newton in one batch
        facing = m[..., 0] > tol.SURFACE_MIN_FACING
        if facing.any():
            yz[facing] = _support_min(surface, m[facing], yz[facing])
        gap = np.sum(surface.point(yz[..., 0], yz[..., 1]) * m, axis=2) - offset
        gap = np.where(np.isnan(gap), -np.inf, gap)  # a NaN face never is the largest
        which = np.argmax(gap, axis=0)  # the first of equal gaps
        rows = np.arange(len(c))
        return gap[which, rows], yz[which, rows], which

    t, found, overlapping = first_touch_configuration(grid, g, lambda t: faces(t)[0])
    _, yz, face = faces(t)
    A = mechanism.pose(t)
    point = apply(A, surface.point(yz[:, 0], yz[:, 1]))
    normal = np.einsum("kij,kj->ki", A[:, :3, :3], surface.normal(yz[:, 0], yz[:, 1]))
    nan = np.full_like(point, np.nan)
    return BoxTouch(
        t=np.where(found, t, np.nan),
        point=np.where(found[:, None], point, nan),
        normal=np.where(found[:, None], normal, nan),
        yz=yz,
        face=face,
        overlapping=overlapping,
    )
