"""Small planar geometry helpers on polylines (vectorised)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["signed_area", "segment_crossings", "segment_parameters", "angle_between"]


def angle_between(a: NDArray, b: NDArray) -> NDArray[np.float64]:
    """Unsigned angle (rad) between direction stacks a and b, (..., 2) or (..., 3), robust
    near 0 and pi (atan2 of |a x b| and a . b)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape[-1] == 3:
        cross = np.linalg.norm(np.cross(a, b), axis=-1)
    else:
        cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = np.sum(a * b, axis=-1)
    return np.abs(np.arctan2(cross, dot))


def segment_parameters(p: NDArray, r: NDArray, q: NDArray, s: NDArray):
    """Where segments p + u r and q + w s (stacks (k, 2)) meet: (u, w, r x s).

    u and w are in [0, 1] on both segments when they cross; r x s = 0 for parallel ones
    (u and w are then inf or nan).
    """
    rxs = r[:, 0] * s[:, 1] - r[:, 1] * s[:, 0]
    qp = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (qp[:, 0] * s[:, 1] - qp[:, 1] * s[:, 0]) / rxs
        w = (qp[:, 0] * r[:, 1] - qp[:, 1] * r[:, 0]) / rxs
    return u, w, rxs


def segment_crossings(
    a: NDArray, b: NDArray | None = None, tol: float = 0.0
) -> list[tuple[int, int, NDArray]]:
    """Where polyline ``a`` crosses polyline ``b`` (or itself when ``b`` is None).

    Parameters
    ----------
    a, b : (n, 2), (m, 2) float
        Polyline vertices.
    tol : float, same units
        Segments whose closest approach is below ``tol`` count as touching.

    Returns
    -------
    list of (i, j, point)
        Segment i of ``a`` (vertices i, i+1) meets segment j of ``b`` at ``point``. For a
        self-test, neighbouring segments (|i - j| <= 1) are skipped.

    Notes
    -----
    Candidate pairs of ordinary segments come from a k-d tree on segment midpoints (radius:
    the longest ordinary segment), so the cost is O(n log n) rather than O(n m). Segments
    longer than 4x the median length are few; they are screened against every segment of
    the other polyline by bounding boxes, in chunks, so one long segment cannot make the
    k-d tree's radius (and its candidate lists) span the whole profile.
    """
    from scipy.spatial import cKDTree

    same = b is None
    b = a if b is None else b
    if len(a) < 2 or len(b) < 2:
        return []
    a0, a1 = a[:-1], a[1:]
    b0, b1 = b[:-1], b[1:]
    la = np.linalg.norm(a1 - a0, axis=1)
    lb = np.linalg.norm(b1 - b0, axis=1)
    cut = 4.0 * np.median(np.concatenate([la, lb]))
    long_a, long_b = la > cut, lb > cut
    ia, ib = np.flatnonzero(~long_a), np.flatnonzero(~long_b)
    ii_parts, jj_parts = [], []
    if ia.size and ib.size:
        radius = 0.5 * (la[ia].max() + lb[ib].max()) + tol
        tree_a = cKDTree(0.5 * (a0[ia] + a1[ia]))
        tree_b = tree_a if same else cKDTree(0.5 * (b0[ib] + b1[ib]))
        pairs = tree_a.query_ball_tree(tree_b, r=radius)
        ii_parts.append(ia[np.array([i for i, js in enumerate(pairs) for _ in js], dtype=int)])
        jj_parts.append(ib[np.array([j for js in pairs for j in js], dtype=int)])
    lo_b = np.minimum(b0, b1) - tol
    hi_b = np.maximum(b0, b1) + tol
    lo_a = np.minimum(a0, a1) - tol
    hi_a = np.maximum(a0, a1) + tol
    for rows, lo_r, hi_r, lo_c, hi_c, swap in (
        (np.flatnonzero(long_a), lo_a, hi_a, lo_b, hi_b, False),
        (np.flatnonzero(long_b), lo_b, hi_b, lo_a, hi_a, True),
    ):
        for start in range(0, rows.size, 256):
            r = rows[start : start + 256]
            overlap = np.all(
                (lo_r[r][:, None, :] <= hi_c[None]) & (hi_r[r][:, None, :] >= lo_c[None]), axis=-1
            )
            ri, ci = np.nonzero(overlap)
            i_r, i_c = r[ri], ci
            ii_parts.append(i_c if swap else i_r)
            jj_parts.append(i_r if swap else i_c)
    ii = np.concatenate(ii_parts) if ii_parts else np.empty(0, dtype=int)
    jj = np.concatenate(jj_parts) if jj_parts else np.empty(0, dtype=int)
    if same:
        lo, hi = np.minimum(ii, jj), np.maximum(ii, jj)
        keep = hi > lo + 1
        pairs_unique = np.unique(np.stack([lo[keep], hi[keep]], -1), axis=0)
        ii, jj = pairs_unique[:, 0], pairs_unique[:, 1]
    else:
        pairs_unique = np.unique(np.stack([ii, jj], -1), axis=0)
        ii, jj = pairs_unique[:, 0], pairs_unique[:, 1]
    if ii.size == 0:
        return []
    p, r = a0[ii], a1[ii] - a0[ii]
    q, s = b0[jj], b1[jj] - b0[jj]
    u_a, u_b, rxs = segment_parameters(p, r, q, s)
    scale_a = tol / np.maximum(la[ii], 1e-300)
    scale_b = tol / np.maximum(lb[jj], 1e-300)
    hit = (
        (np.abs(rxs) > 0)
        & (u_a >= -scale_a)
        & (u_a <= 1 + scale_a)
        & (u_b >= -scale_b)
        & (u_b <= 1 + scale_b)
    )
    return [
        (int(ii[k]), int(jj[k]), p[k] + np.clip(u_a[k], 0, 1) * r[k]) for k in np.flatnonzero(hit)
    ]


def signed_area(poly: NDArray) -> float:
    """Shoelace area of a closed polygon (n, 2): positive when counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
