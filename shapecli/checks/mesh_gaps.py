"""The x-gaps of a mesh's features near the finger's working surface (thesis §8.2; the
refinement stage of :mod:`shapecli.checks.first_contact_mesh`): a point of the object
touches the surface x = F(y, z) where F(y, z) - x reaches zero inside the outline, so each
candidate vertex, edge and face has its least gap found exactly (an edge by Newton in its
parameter, a face by Newton on F's gradient against its slope), the candidates near the
sheet at a configuration chosen, and those that cannot close within a bracket dropped."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli.geometry.se2 import apply

__all__ = [
    "Candidates",
    "NEWTON_STEPS",
    "candidates",
    "edge_gaps",
    "face_gaps",
    "feature_gaps",
    "grid_entry",
    "in_footprint",
    "least",
    "least_gaps",
    "pose",
    "pruned",
    "to_finger",
    "x_gap",
]

NEWTON_STEPS = 8  # quadratic convergence from a face's middle or an edge's best sample


def pose(mechanism, t: float) -> NDArray[np.float64]:
    return np.asarray(mechanism.pose(np.asarray(t, dtype=float)), dtype=float)


def to_finger(A: NDArray, x: NDArray) -> NDArray:
    """Workspace points (n, 3) in the finger's frame at pose A: A^-1 x."""
    return (x - A[:3, 3]) @ A[:3, :3]


def x_gap(surface, q: NDArray) -> NDArray:
    """F(y, z) - x for points q (n, 3) in the finger's frame; +inf outside the outline."""
    inside = surface.inside(q[:, 1], q[:, 2])
    f = surface.point(q[:, 1], q[:, 2])[:, 0]
    return np.where(inside, f - q[:, 0], np.inf)


def edge_gaps(surface, p0: NDArray, p1: NDArray, piece: float):
    """The least x-gap along each segment p0 -> p1 (e, 3) and its parameter s in [0, 1].
    Each segment is cut in pieces of at most ``piece`` (a long edge crossing the outline's
    rim: its part inside found by one piece or another); on each piece the best of five
    samples, then Newton on phi(s) = F(y(s), z(s)) - x(s) kept in the piece (where phi''
    <= 0 the least is at an end, which the vertices or the neighbouring piece hold)."""
    if not len(p0):
        return np.zeros(0), np.zeros(0)
    parts = np.maximum(np.ceil(np.linalg.norm(p1 - p0, axis=1) / piece), 1).astype(np.int64)
    owner = np.repeat(np.arange(len(p0)), parts)
    k = np.arange(parts.sum()) - np.repeat(np.cumsum(parts) - parts, parts)
    lo, hi = k / parts[owner], (k + 1) / parts[owner]  # each piece's range of s
    a, d = p0[owner], (p1 - p0)[owner]
    s_try = lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, 7)[None, 1:-1]
    q = a[:, None, :] + s_try[:, :, None] * d[:, None, :]
    g = x_gap(surface, q.reshape(-1, 3)).reshape(len(a), -1)
    s = s_try[np.arange(len(a)), np.argmin(g, axis=1)]
    for _ in range(NEWTON_STEPS):
        y, z = a[:, 1] + s * d[:, 1], a[:, 2] + s * d[:, 2]
        _, fy, fz, fyy, fyz, fzz = surface.jet(y, z)
        g1 = fy * d[:, 1] + fz * d[:, 2] - d[:, 0]
        g2 = fyy * d[:, 1] ** 2 + 2.0 * fyz * d[:, 1] * d[:, 2] + fzz * d[:, 2] ** 2
        step = np.where(g2 > 0, g1 / np.where(g2 > 0, g2, 1.0), 0.0)
        s, last = np.clip(s - step, lo, hi), s
        if np.array_equal(s, last):  # a fixed point: the steps left would repeat it
            break
    g = x_gap(surface, a + s[:, None] * d)
    # each segment's least over its pieces (the first of equal ones)
    order = np.lexsort((g, owner))
    first = order[np.searchsorted(owner[order], np.arange(len(p0)))]
    return g[first], s[first]


def face_gaps(surface, tri: NDArray):
    """The least x-gap over each face's inside (f, 3, 3) where F bulges towards it: F's
    gradient equal to the face's slope (x = a + b y + c z), by Newton from the face's
    middle; +inf where F's Hessian there is not positive definite, the point leaves the
    face's (y, z) footprint or the outline (its least is then on an edge). Also the (y, z)
    found."""
    if not len(tri):
        return np.zeros(0), np.zeros((0, 2))
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    n = np.cross(b - a, c - a)
    facing = n[:, 0] > 0  # only a face looking towards +x (at the sheet) is met face-on
    nx = np.where(facing, n[:, 0], 1.0)
    slope_y, slope_z = -n[:, 1] / nx, -n[:, 2] / nx
    yz = (a[:, 1:] + b[:, 1:] + c[:, 1:]) / 3.0
    for _ in range(NEWTON_STEPS):
        _, fy, fz, fyy, fyz, fzz = surface.jet(yz[:, 0], yz[:, 1])
        gy, gz = fy - slope_y, fz - slope_z
        det = fyy * fzz - fyz * fyz
        ok = (det > 0) & (fyy > 0)
        det = np.where(ok, det, 1.0)
        yz, last = (
            (
                yz
                - np.where(
                    ok[:, None], np.stack([fzz * gy - fyz * gz, fyy * gz - fyz * gy], -1), 0.0
                )
                / det[:, None]
            ),
            yz,
        )
        if np.array_equal(yz, last):  # a fixed point: the steps left would repeat it
            break
    _, fy, fz, fyy, fyz, fzz = surface.jet(yz[:, 0], yz[:, 1])
    converged = np.hypot(fy - slope_y, fz - slope_z) <= 1e-9 * (1.0 + np.hypot(slope_y, slope_z))
    ok = facing & converged & (fyy * fzz - fyz * fyz > 0) & (fyy > 0)
    ok &= in_footprint(tri[:, :, 1:], yz)
    x_plane = a[:, 0] + slope_y * (yz[:, 0] - a[:, 1]) + slope_z * (yz[:, 1] - a[:, 2])
    q = np.stack([x_plane, yz[:, 0], yz[:, 1]], -1)
    return np.where(ok, x_gap(surface, q), np.inf), yz


def in_footprint(tri2: NDArray, p: NDArray) -> NDArray[np.bool_]:
    """Whether each point p (f, 2) lies in its triangle's (y, z) footprint (f, 3, 2)."""
    a, b, c = tri2[:, 0], tri2[:, 1], tri2[:, 2]

    def cross(u, v, w):
        return (v[:, 0] - u[:, 0]) * (w[:, 1] - u[:, 1]) - (v[:, 1] - u[:, 1]) * (w[:, 0] - u[:, 0])

    s0, s1, s2 = cross(a, b, p), cross(b, c, p), cross(c, a, p)
    return ((s0 >= 0) & (s1 >= 0) & (s2 >= 0)) | ((s0 <= 0) & (s1 <= 0) & (s2 <= 0))


@dataclass(frozen=True)
class Candidates:
    """The features near the sheet at the bracket's end, whose x-gaps the bisection
    follows: vertices, edges (pairs of vertex indices), faces; and the grid points near the
    solid, whose containment is the fallback."""

    verts: NDArray[np.int64]
    edges: NDArray[np.int64]
    edge_ids: NDArray[np.int64]  # a * n + b for the edge (a, b), a < b
    faces: NDArray[np.int64]
    grid_points: NDArray[np.int64]


def feature_gaps(mechanism, surface, mesh, cand: Candidates, t: float, piece):
    """The x-gaps at t of the candidate vertices, edges and faces: each kind's (gaps, the
    (y, z) of its least)."""
    A = pose(mechanism, t)
    V = mesh.vertices
    q = to_finger(A, V[cand.verts])
    out = {"vertex": (x_gap(surface, q), q[:, 1:])}
    p0, p1 = to_finger(A, V[cand.edges[:, 0]]), to_finger(A, V[cand.edges[:, 1]])
    g, s = edge_gaps(surface, p0, p1, piece)
    out["edge"] = (g, (p0 + s[:, None] * (p1 - p0))[:, 1:])
    tri = to_finger(A, V[mesh.faces[cand.faces]].reshape(-1, 3)).reshape(-1, 3, 3)
    out["face"] = face_gaps(surface, tri)
    return out


def least(cand: Candidates, gaps: dict):
    """The least of the features' gaps: (gap, feature, index, (y, z))."""
    best = (math.inf, "", -1, np.full(2, np.nan))
    ids = {"vertex": cand.verts, "edge": cand.edge_ids, "face": cand.faces}
    for kind, (g, yz) in gaps.items():
        if g.size:
            k = int(np.argmin(g))
            if g[k] < best[0]:
                best = (float(g[k]), kind, int(ids[kind][k]), yz[k])
    return best


def pruned(cand: Candidates, gaps: dict, bound: float) -> Candidates:
    """The candidates whose gap may still reach zero within the bracket: those at most
    ``bound`` (the gaps' greatest rate times the bracket's width)."""
    keep = {kind: g <= bound for kind, (g, _) in gaps.items()}
    return Candidates(
        cand.verts[keep["vertex"]],
        cand.edges[keep["edge"]],
        cand.edge_ids[keep["edge"]],
        cand.faces[keep["face"]],
        cand.grid_points,
    )


def least_gaps(mechanism, surface, mesh, cand: Candidates, gaps_b: dict, t, bound, h):
    """The candidates and their x-gaps at t (a bracket's open end) for their least
    (:func:`least`): those whose gaps at the other end ``gaps_b`` are at most ``bound`` (the gaps'
    greatest rate times the bracket's width) when their least is below every other's
    gap at b less the bound (what those can have fallen to): the same least as from all
    of them at a fraction of the cost (the bisection's first probe, on every feature near
    the sheet). Else all of them. Only the least is meant: the others are left out."""
    kept = pruned(cand, gaps_b, bound)
    floor = min(
        (float(np.min(g[g > bound])) - bound for g, _ in gaps_b.values() if np.any(g > bound)),
        default=math.inf,
    )
    gaps = feature_gaps(mechanism, surface, mesh, kept, t, 2.0 * h)
    if least(kept, gaps)[0] < floor:
        return kept, gaps
    return cand, feature_gaps(mechanism, surface, mesh, cand, t, 2.0 * h)


def grid_entry(mechanism, mesh, cand: Candidates, grid_f, t: float):
    """The grid fallback at t: (-1, "grid", grid point, (y, z)) for the first candidate
    grid point inside the solid; None if none is."""
    if not cand.grid_points.size:
        return None
    inside = mesh.contains(apply(pose(mechanism, t), grid_f[cand.grid_points]))
    if not inside.any():
        return None
    k = int(cand.grid_points[int(np.flatnonzero(inside)[0])])
    return (-1.0, "grid", k, grid_f[k, 1:])


def candidates(mechanism, mesh, P, t: float, radius: float, grid_tree):
    """The features near the sheet at t: the faces with a vertex or a sample within
    ``radius`` of a grid point of the surface, their edges and vertices; the grid points
    within it of a sample."""
    A = pose(mechanism, t)
    Q = apply(A, P)
    lo, hi = mesh.bounds
    grid_points = np.flatnonzero(np.all((Q >= lo - radius) & (Q <= hi + radius), axis=1))
    grid_points = grid_points[np.isfinite(mesh.nearest(Q[grid_points], radius))]
    S = to_finger(A, mesh.samples)
    near = np.all((S >= P.min(axis=0) - radius) & (S <= P.max(axis=0) + radius), axis=1)
    rows = np.flatnonzero(near)
    ds, _ = grid_tree.query(S[rows], distance_upper_bound=radius)
    near[rows[~np.isfinite(ds)]] = False
    nv = len(mesh.vertices)
    mask = near[:nv]
    faces = np.flatnonzero(mask[mesh.faces].any(axis=1))
    faces = np.union1d(faces, mesh.owners[nv:][near[nv:]])
    # the faces' edges, each once, by the key a * n + b of its vertices a < b (an edge's
    # row in ObjectMesh.edges is looked up only for the one that touches)
    e = np.sort(mesh.faces[faces][:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    keys = np.unique(e[:, 0] * nv + e[:, 1])
    edges = np.stack([keys // nv, keys % nv], -1)
    verts = np.unique(mesh.faces[faces].ravel())
    return Candidates(verts, edges, keys, faces, grid_points)
