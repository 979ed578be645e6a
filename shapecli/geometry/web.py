"""The web: what joins a revolute part's hub to its strip (the plate behind the working edge).

By default the fan from the joint to the back edge, or, when that fan would reach over the
working edge, a straight arm from the hub to the strip's nearer end. When a keep-out region
is given (what the palm sweeps in the part's frame, :mod:`shapecli.geometry.sweep`) and the
straight web enters it, the arm is routed round it: the shortest path on a grid from the hub
to the strip whose centre line stays half the arm's width outside the region, shortened by
line of sight, then swept by a disk of that half-width.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.polyline import signed_area

__all__ = ["arm_or_fan", "routed_arm"]


def arm_or_fan(points: NDArray, back: NDArray, joint: NDArray, hub_radius: float, size: float):
    """The fan from the joint to the back edge when the joint is behind the working edge,
    else an arm from the hub to the strip's nearer end (a finger whose working face looks
    towards its joint, e.g. a pick-up tool's)."""
    import manifold3d
    from scipy.spatial import ConvexHull

    fan = np.concatenate([joint[None], back])
    if signed_area(fan) < 0:
        fan = fan[::-1]
    if not _fan_crosses_edge(points, fan, size):
        return manifold3d.CrossSection([fan.tolist()], manifold3d.FillRule.NonZero)
    end = 0 if np.linalg.norm(points[0] - joint) <= np.linalg.norm(points[-1] - joint) else -1
    toward = points[end] - joint
    perp = np.array([-toward[1], toward[0]]) / np.linalg.norm(toward)
    corners = np.stack(
        [joint + hub_radius * perp, joint - hub_radius * perp, points[end], back[end]]
    )
    hull = corners[ConvexHull(corners).vertices]
    return manifold3d.CrossSection([hull.tolist()])


def routed_arm(strip, joint: NDArray, hub_radius: float, half_width: float, keep_out, size):
    """An arm of half-width ``half_width`` from the hub to ``strip`` (CrossSections) that
    stays out of ``keep_out``, or None when no such path exists on the grid.

    The grid's cell is ``tol.WEB_GRID_REL`` of the region's extent; the arm's centre line
    keeps ``half_width`` plus one cell from the keep-out, so the swept disk clears it.
    """
    import manifold3d
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import dijkstra

    grown = keep_out.offset(half_width, manifold3d.JoinType.Round, circular_segments=64)
    (sx0, sy0), (sx1, sy1) = strip.bounds()[:2], strip.bounds()[2:]
    lo = np.minimum([sx0, sy0], joint - hub_radius)
    hi = np.maximum([sx1, sy1], joint + hub_radius)
    extent = float(np.max(hi - lo))
    h = tol.WEB_GRID_REL * extent
    lo, hi = lo - 0.3 * extent, hi + 0.3 * extent
    xs = np.arange(lo[0], hi[0] + h, h)
    ys = np.arange(lo[1], hi[1] + h, h)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    cells = np.stack([X.ravel(), Y.ravel()], -1)
    # grown by one more cell, then simplified within a quarter cell (fewer vertices to test)
    blocked = _inside(grown.offset(h, manifold3d.JoinType.Round, 2.0, 64).simplify(0.25 * h), cells)
    free = ~blocked
    sources = np.flatnonzero(free & (np.linalg.norm(cells - joint, axis=1) <= hub_radius))
    targets = free & _inside(strip, cells)
    if not sources.size or not targets.any():
        return None
    index = np.arange(cells.shape[0]).reshape(X.shape)
    I, J = np.meshgrid(np.arange(X.shape[0]), np.arange(X.shape[1]), indexing="ij")
    rows, cols, weights = [], [], []
    for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
        inside = (I + di < X.shape[0]) & (J + dj >= 0) & (J + dj < X.shape[1])
        a = index[inside]
        b = index[I[inside] + di, J[inside] + dj]
        ok = free[a] & free[b]
        rows.append(a[ok])
        cols.append(b[ok])
        weights.append(np.full(int(ok.sum()), h * np.hypot(di, dj)))
    n = cells.shape[0]
    graph = coo_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    ).tocsr()
    dist, pred, _ = dijkstra(
        graph, directed=False, indices=sources, min_only=True, return_predecessors=True
    )
    reach = np.where(targets, dist, np.inf)
    end = int(np.argmin(reach))
    if not np.isfinite(reach[end]):
        return None
    path = [end]
    while pred[path[-1]] >= 0:
        path.append(int(pred[path[-1]]))
    vertices = _line_of_sight(cells[path[::-1]], free, xs, ys, h)
    capsules = [
        manifold3d.CrossSection.batch_hull(
            [manifold3d.CrossSection.circle(half_width, 32).translate(tuple(p)) for p in (a, b)]
        )
        for a, b in zip(vertices[:-1], vertices[1:], strict=True)
    ]
    return manifold3d.CrossSection.batch_boolean(capsules, manifold3d.OpType.Add)


def _line_of_sight(path: NDArray, free: NDArray, xs: NDArray, ys: NDArray, h: float):
    """The path's vertices, each run that a straight free segment from its start can replace
    cut to that segment (greedy, forward)."""
    shape = (len(xs), len(ys))

    def clear(a, b):
        k = max(2, int(np.ceil(np.linalg.norm(b - a) / (0.25 * h))) + 1)
        s = a + np.linspace(0.0, 1.0, k)[:, None] * (b - a)
        i = np.clip(np.rint((s[:, 0] - xs[0]) / h).astype(int), 0, shape[0] - 1)
        j = np.clip(np.rint((s[:, 1] - ys[0]) / h).astype(int), 0, shape[1] - 1)
        return bool(np.all(free[i * shape[1] + j]))

    out = [path[0]]
    k = 0
    while k < len(path) - 1:
        far = k + 1
        while far + 1 < len(path) and clear(path[k], path[far + 1]):
            far += 1
        out.append(path[far])
        k = far
    return np.array(out)


def _inside(section, points: NDArray) -> NDArray[np.bool_]:
    """Whether each point is inside a CrossSection (its contours by the even-odd rule)."""
    from matplotlib.path import Path

    count = np.zeros(len(points), dtype=int)
    for contour in section.to_polygons():
        count += Path(np.asarray(contour)).contains_points(points)
    return count % 2 == 1


def _fan_crosses_edge(points: NDArray, fan: NDArray, size: float) -> bool:
    """Whether the fan polygon reaches over any working-edge point (even-odd test)."""
    from matplotlib.path import Path

    inside = Path(fan).contains_points(points[1:-1], radius=-tol.FAN_INSIDE_REL * size)
    return bool(np.any(inside))
