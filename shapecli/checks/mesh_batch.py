"""The candidate features' x-gaps of many placements of one mesh at once, each at its own
configuration (thesis §8.2; the lockstep refinement of :mod:`shapecli.checks.mesh_lockstep`),
evaluated lazily: every corner's x-gap first (one point each), then only the edges and
faces whose least gap can be below their placement's least so far, from their corners'
gaps less their sag (F's Hessian bounded on the spline's cells,
:meth:`HeightSurface.curvature_bounds`: along a segment d the x-gap's second derivative
is at most |F_yy| d_y^2 + 2 |F_yz| |d_y d_z| + |F_zz| d_z^2, and a triangle sags below its
corners' plane by at most a sixth of its largest edge's). The least of each placement is
the exact one of :func:`shapecli.checks.mesh_gaps.feature_gaps`; a feature left out gets
its lower bound as its gap (above the least, so never chosen; pruning on it keeps it
where the exact gap might not)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli.checks.mesh_gaps import edge_gaps, face_gaps, x_gap

__all__ = ["SagTable", "batch_gaps", "sag_table"]


@dataclass(frozen=True)
class SagTable:
    """Bounds of |F_yy|, |F_yz|, |F_zz| (..., 3) on the spline's cells across and along,
    each the largest over the cells within ``reach`` (a feature's size) of it; the cells'
    edges."""

    edges_y: NDArray[np.float64]
    edges_z: NDArray[np.float64]
    bound: NDArray[np.float64]

    def at(self, y: NDArray, z: NDArray) -> NDArray[np.float64]:
        """The bounds (n, 3) in the cell of each point (clipped to the cells)."""
        i = np.clip(np.searchsorted(self.edges_y, y, side="right") - 1, 0, len(self.edges_y) - 2)
        j = np.clip(np.searchsorted(self.edges_z, z, side="right") - 1, 0, len(self.edges_z) - 2)
        return self.bound[i, j]


def sag_table(surface, reach: float) -> SagTable:
    """The surface's Hessian bounds gathered over ``reach`` each way."""
    from scipy.ndimage import maximum_filter

    ey, ez, H = surface.curvature_bounds()
    di = int(math.ceil(reach / float(np.diff(ey).min()))) + 1
    dj = int(math.ceil(reach / float(np.diff(ez).min()))) + 1
    bound = maximum_filter(H, size=(2 * di + 1, 2 * dj + 1, 1), mode="nearest")
    return SagTable(ey, ez, bound)


def _sag(table: SagTable, p: NDArray, d: NDArray) -> NDArray:
    """The bound of a gap's second derivative along the segments d (k, 3) from p."""
    H = table.at(p[:, 1], p[:, 2])
    dy, dz = np.abs(d[:, 1]), np.abs(d[:, 2])
    return H[:, 0] * dy**2 + 2.0 * H[:, 1] * dy * dz + H[:, 2] * dz**2


def batch_gaps(mechanism, surface, mesh, jobs: list, ts, piece: float, table: SagTable) -> list:
    """Every job's candidates' x-gaps at its own t (``job.cand``, ``job.V``): a list of
    :func:`mesh_gaps.feature_gaps`-like dicts (module docstring)."""
    if not jobs:
        return []
    A = np.asarray(mechanism.pose(np.asarray(ts, dtype=float)), dtype=float).reshape(-1, 4, 4)
    count = len(jobs)
    # each job's corners once: moved into the finger's frame, their gaps taken once
    points, owner, index = (
        [],
        [],
        {"v": [], "e0": [], "e1": [], "f": [], "ov": [], "oe": [], "of": []},
    )
    start = 0
    for n, job in enumerate(jobs):
        c = job.cand
        corners = mesh.faces[c.faces]
        U = np.unique(np.concatenate([c.verts, c.edges.ravel(), corners.ravel()]))
        points.append(job.V[U])
        owner.append(np.full(len(U), n))
        index["v"].append(start + np.searchsorted(U, c.verts))
        index["e0"].append(start + np.searchsorted(U, c.edges[:, 0]))
        index["e1"].append(start + np.searchsorted(U, c.edges[:, 1]))
        index["f"].append(start + np.searchsorted(U, corners.ravel()))
        index["ov"].append(np.full(len(c.verts), n))
        index["oe"].append(np.full(len(c.edges), n))
        index["of"].append(np.full(len(c.faces), n))
        start += len(U)
    cat = {k: np.concatenate(v).astype(np.int64) for k, v in index.items()}
    o = np.concatenate(owner)
    X = np.concatenate(points)
    q = np.einsum("kj,kji->ki", X - A[o, :3, 3], A[o, :3, :3])  # to_finger, each its pose
    g_all = x_gap(surface, q)
    qv, gv = q[cat["v"]], g_all[cat["v"]]
    q0, q1 = q[cat["e0"]], q[cat["e1"]]
    tri = q[cat["f"]].reshape(-1, 3, 3)
    own = {"v": cat["ov"], "e": cat["oe"], "f": cat["of"]}
    best = np.full(count, np.inf)
    np.minimum.at(best, own["v"], gv)
    # edges: the corners' gaps less the sag (-inf where a corner is off the outline)
    g01 = np.stack([g_all[cat["e0"]], g_all[cat["e1"]]])
    lower_e = np.minimum(g01[0], g01[1]) - _sag(table, q0, q1 - q0) / 8.0
    lower_e[~np.isfinite(g01).all(axis=0)] = -np.inf
    ev = np.flatnonzero(lower_e <= best[own["e"]])
    ge = np.maximum(lower_e, np.nextafter(best[own["e"]], np.inf))
    ye = np.full((len(ge), 2), np.nan)
    g, s = edge_gaps(surface, q0[ev], q1[ev], piece)
    ge[ev] = g
    ye[ev] = (q0[ev] + s[:, None] * (q1[ev] - q0[ev]))[:, 1:]
    np.minimum.at(best, own["e"][ev], g)
    # faces: the corners' gaps less the sag over the largest edge's
    gc = g_all[cat["f"]].reshape(-1, 3)
    sag = np.max(
        [_sag(table, tri[:, i], tri[:, (i + 1) % 3] - tri[:, i]) for i in range(3)], axis=0
    )
    lower_f = gc.min(axis=1) - sag / 6.0
    lower_f[~np.isfinite(gc).all(axis=1)] = -np.inf
    fv = np.flatnonzero(lower_f <= best[own["f"]])
    gf = np.maximum(lower_f, np.nextafter(best[own["f"]], np.inf))
    yf = np.full((len(gf), 2), np.nan)
    g, y = face_gaps(surface, tri[fv])
    gf[fv], yf[fv] = g, y
    out, iv, ie, jf = [], 0, 0, 0
    for job in jobs:
        c = job.cand
        kv, ke, kf = len(c.verts), len(c.edges), len(c.faces)
        out.append(
            {
                "vertex": (gv[iv : iv + kv], qv[iv : iv + kv, 1:]),
                "edge": (ge[ie : ie + ke], ye[ie : ie + ke]),
                "face": (gf[jf : jf + kf], yf[jf : jf + kf]),
            }
        )
        iv, ie, jf = iv + kv, ie + ke, jf + kf
    return out
