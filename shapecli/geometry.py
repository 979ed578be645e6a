"""Small planar geometry helpers on polylines (vectorised)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["segment_crossings", "angle_between"]


def angle_between(a: NDArray, b: NDArray) -> NDArray[np.float64]:
    """Unsigned angle (rad) between direction stacks a and b (..., 2), robust near 0 and pi."""
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = np.sum(a * b, axis=-1)
    return np.abs(np.arctan2(cross, dot))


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
    Candidate pairs come from a k-d tree on segment midpoints (radius: the longest
    segment), so the cost is O(n log n) rather than O(n m).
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
    radius = 0.5 * (la.max() + lb.max()) + tol
    tree_a = cKDTree(0.5 * (a0 + a1))
    tree_b = tree_a if same else cKDTree(0.5 * (b0 + b1))
    pairs = tree_a.query_ball_tree(tree_b, r=radius)
    ii = np.array([i for i, js in enumerate(pairs) for _ in js], dtype=int)
    jj = np.array([j for js in pairs for j in js], dtype=int)
    if same:
        keep = jj > ii + 1
        ii, jj = ii[keep], jj[keep]
    if ii.size == 0:
        return []
    p, r = a0[ii], a1[ii] - a0[ii]
    q, s = b0[jj], b1[jj] - b0[jj]
    rxs = r[:, 0] * s[:, 1] - r[:, 1] * s[:, 0]
    qp = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        u_a = (qp[:, 0] * s[:, 1] - qp[:, 1] * s[:, 0]) / rxs
        u_b = (qp[:, 0] * r[:, 1] - qp[:, 1] * r[:, 0]) / rxs
    scale_a = tol / np.maximum(la[ii], 1e-300)
    scale_b = tol / np.maximum(lb[jj], 1e-300)
    hit = (
        (np.abs(rxs) > 0)
        & (u_a >= -scale_a) & (u_a <= 1 + scale_a)
        & (u_b >= -scale_b) & (u_b <= 1 + scale_b)
    )
    out = []
    for k in np.flatnonzero(hit):
        out.append((int(ii[k]), int(jj[k]), p[k] + np.clip(u_a[k], 0, 1) * r[k]))
    return out
