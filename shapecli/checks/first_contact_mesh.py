"""The hand finger's first contact with an object given as a closed triangle mesh (thesis
§8.2, the MLab Hand's grasps; §9.2, the global compatibility the thesis leaves open: does the
planned part of the finger touch first?), the mesh counterpart of
:func:`shapecli.checks.first_contact3d.first_touch_spheres` and ``first_touch_boxes``.

The finger is finger 0 on its joint; its working surface is the graph x = F(y, z) over its
outline (:class:`shapecli.geometry.surface.HeightSurface`). A point of the object touches the
surface when its *x-gap* F(y, z) - x is zero with (y, z) in the outline, so the finger and
the mesh first touch when the least x-gap over the mesh's part above the outline first
reaches zero. Two stages:

1. *screening* on ``FIRST_CONTACT_GRID`` configurations (conservative advancement, as the
   spheres': a configuration the clearance cannot close is skipped; the clearance bounded
   by the solid's bounding ball, then the surface's coarse grid, then its fine grid,
   against points covering the solid's surface: its vertices and, on faces longer than
   the grid's spacing, points on them): entered where (a) a vertex or sample near the finger,
   moved into its frame by A(t)^-1, lies inside the outline with an x-gap <= 0 (through
   the sheet), or (b) a grid point of the surface near the solid, moved into the workspace
   by A(t), lies inside it (:meth:`ObjectMesh.contains`, ray parity). The first such
   configuration brackets the touch. A feature of the solid thinner than the grid's
   spacing (0.04 in across the MLab finger at the default grid) whose vertices and
   samples all miss the outline can slip through the screen: pass a finer ``grid``.
2. *refinement* on t to ``FIRST_CONTACT_TOL_REL`` of the travel (Illinois regula falsi,
   bisecting where it stalls) of the least x-gap over the faces near the sheet at the
   bracket's end (those that cannot reach zero within the bracket dropped as it
   shrinks), each face's least found
   exactly: at its corners, along its edges (Newton in the edge's parameter) and inside it
   where the surface bulges towards it (Newton on F's gradient against the face's slope,
   the face-on touch of ``first_touch_boxes``). A touch the faces cannot account for (the
   outline's rim against a face) is bisected on the grid points' containment instead and
   reported as feature ``"grid"``. The features' gaps are :mod:`shapecli.checks.mesh_gaps`'.

On a revolute joint the placements are first taken together from the surface swept about
its axis (:mod:`shapecli.checks.mesh_lockstep`: faces' bounds from the turn at their
corners, the candidates' x-gaps bisected in lockstep; the same touches to
``FIRST_CONTACT_TOL_REL``); a placement it cannot settle falls back to the two stages above.

Everything is float64 and vectorised over the candidate features.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from itertools import chain

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.mesh_gaps import (
    Candidates,
    candidates,
    feature_gaps,
    grid_entry,
    least,
    least_gaps,
    pose,
    pruned,
    to_finger,
    x_gap,
)
from shapecli.checks.mesh_lockstep import swept_touches
from shapecli.checks.screen import first_entries, point_speed
from shapecli.geometry.mesh import ObjectMesh
from shapecli.geometry.se2 import apply

__all__ = ["MeshTouch", "first_touch_mesh", "first_touch_meshes"]

# a face longer than this share of the solid's size (or twice the finger grid's spacing) is
# screened by points on it as well as its corners
_SAMPLE_REL = 0.02


@dataclass(frozen=True)
class MeshTouch:
    """The first touch of a mesh: t (NaN: never within the travel, or already overlapping),
    the contact point on the finger's surface in the workspace at t and the surface's
    outward normal there (3,) (NaN: no touch), its surface coordinates (y, z), which
    feature of the mesh touches (``"vertex"``, ``"edge"``, ``"face"``, ``"grid"`` (a grid
    point of the surface entering the solid), ``""`` none) and its index (the vertex, the
    edge in :attr:`ObjectMesh.edges`, the face, or the grid point), and whether the open
    finger already overlaps the object at t_min."""

    t: float
    point: NDArray[np.float64]
    normal: NDArray[np.float64]
    yz: NDArray[np.float64]
    feature: str
    index: int
    overlapping: bool

    @property
    def t_deg(self) -> float:
        """t in degrees (an angular joint's)."""
        return math.degrees(self.t)


def _grid(surface, shape: tuple[int, int]) -> tuple[NDArray, float, NDArray]:
    """The surface's grid points (n, 3), how near the smooth surface stays to them (within
    0.6 of the largest cell's diagonal: half of it, and the cells' bulge) and its normals
    there (n, 3)."""
    P, N = surface.grid(*shape)
    diag = np.maximum(
        np.linalg.norm(P[1:, 1:] - P[:-1, :-1], axis=-1),
        np.linalg.norm(P[1:, :-1] - P[:-1, 1:], axis=-1),
    )
    return P.reshape(-1, 3), 0.6 * float(diag.max()), N.reshape(-1, 3)


def _sampled_speed(mechanism, P: NDArray, ts: NDArray) -> float:
    """The surface points' greatest speed per unit of t over the screening's configurations,
    by differences between neighbours (every 16th point), doubled: for a mechanism that
    bounds none (:func:`shapecli.checks.screen.point_speed`). Only the screening's depth and
    the refinement's pruning use it; no configuration is skipped on it."""
    A = np.asarray(mechanism.pose(ts), dtype=float)
    X = np.einsum("kij,nj->kni", A[:, :3, :3], P[::16]) + A[:, None, :3, 3]
    step = np.linalg.norm(np.diff(X, axis=0), axis=2).max(axis=1) / np.abs(np.diff(ts))
    return 2.0 * float(step.max())


@dataclass(frozen=True)
class _Finger:
    """What the screening and the refinement need of the finger alone, the same for every
    object it closes on (built once per batch): the surface's fine grid ``P`` (n, 3), how
    near the smooth surface stays to it ``h`` and its k-d tree; the screened
    configurations ``ts`` and their ``step``; the points' speed (``bound``: the
    mechanism's, None where it gives none; ``speed``: that or the sampled one), how deep a
    point may go between two configurations (``depth``) and how fast an x-gap may change
    (``rate``); the coarse grid, its ``h_coarse``, and each fine point's nearest coarse
    point (``coarse_of``, within ``h_map``)."""

    P: NDArray[np.float64]
    h: float
    grid_tree: object
    ts: NDArray[np.float64]
    step: float
    bound: float | None
    speed: float
    depth: float
    rate: float
    coarse: NDArray[np.float64]
    h_coarse: float
    coarse_of: NDArray[np.int64]
    h_map: float


def _finger(mechanism, surface, grid: tuple[int, int], grid_size: int) -> _Finger:
    """The finger's side of the check (:class:`_Finger`)."""
    from scipy.spatial import cKDTree

    P, h, normals = _grid(surface, grid)
    lo, hi = mechanism.travel
    ts = np.linspace(lo, hi, grid_size)
    step = float(ts[1] - ts[0])
    bound = point_speed(mechanism, P)  # None: the mechanism gives no bound
    speed = bound if bound is not None else _sampled_speed(mechanism, P, ts)
    # how deep a point may go between two screened configurations (twice: the vertices'
    # own speed near the sheet is the sheet's, within h)
    depth = 2.0 * speed * step + h
    # how fast a feature's x-gap may change with t: its point's speed (twice the
    # surface's greatest, for a point up to the candidates' reach off it) times the
    # greatest |(1, F_y, F_z)|
    slope = float(np.max(1.0 / np.maximum(-normals[:, 0], 1e-12)))
    coarse, h_coarse, _ = _grid(surface, tol.FIRST_CONTACT_3D_COARSE)
    # each fine point's nearest coarse point
    h_map, coarse_of = cKDTree(coarse, balanced_tree=False).query(P)
    return _Finger(
        P,
        h,
        cKDTree(P, balanced_tree=False),
        ts,
        step,
        bound,
        speed,
        depth,
        2.0 * speed * slope,
        coarse,
        h_coarse,
        coarse_of,
        float(h_map.max()),
    )


@dataclass(frozen=True)
class _Solid:
    """One placement of a reference mesh: scaled by ``scale`` about the origin, then moved
    by ``offset``. Its vertices and samples are the placed mesh's
    (``mesh.scaled(scale).moved(offset)``'s, bit for bit); its point queries (nearest
    sample, samples in a ball, point-in-solid) move the points into the reference's frame,
    (x - offset) / scale, so that every placement shares the reference's k-d tree and face
    bins (built once, not once an instance); distances scale by ``scale``."""

    mesh: ObjectMesh  # the reference
    scale: float
    offset: NDArray[np.float64]
    vertices: NDArray[np.float64]
    faces: NDArray[np.int64]
    bounds: NDArray[np.float64]
    size: float
    samples: NDArray[np.float64]
    owners: NDArray[np.int64]
    cover: float
    tree: object  # the reference's samples' k-d tree

    @classmethod
    def of(cls, mesh: ObjectMesh, scale: float, offset, h: float) -> _Solid:
        """The placement, its samples every max(2 h, ``_SAMPLE_REL`` x its size) (in its
        own units, to 3 digits)."""
        offset = np.asarray(offset, dtype=float)
        V = scale * mesh.vertices + offset
        bounds = np.stack([V.min(axis=0), V.max(axis=0)])
        size = float(np.linalg.norm(bounds[1] - bounds[0]))
        # the solid's surface as points every point of it lies within the cover of (the
        # vertices, and a grid on each face longer than the finger's grid: a box's six)
        spacing = float(f"{max(2.0 * h, _SAMPLE_REL * size):.3g}")
        tree, samples, owners, cover = mesh.sample_tree(spacing / scale)
        S = scale * samples + offset
        return cls(mesh, scale, offset, V, mesh.faces, bounds, size, S, owners, scale * cover, tree)

    def local(self, x: NDArray) -> NDArray:
        """Workspace points (n, 3) in the reference mesh's frame."""
        return (x - self.offset) / self.scale

    def nearest(self, x: NDArray, upper: float) -> NDArray:
        """Each point's distance to the nearest sample (inf: farther than ``upper``)."""
        d, _ = self.tree.query(self.local(x), distance_upper_bound=upper / self.scale)
        return d * self.scale

    def near_samples(self, x: NDArray, radius: float) -> NDArray[np.int64]:
        """The samples within ``radius`` of any of the points, each once."""
        lists = self.tree.query_ball_point(self.local(x), radius / self.scale)
        return np.unique(np.fromiter(chain.from_iterable(lists), dtype=np.int64))

    def contains(self, x: NDArray) -> NDArray[np.bool_]:
        """Whether each point lies inside the solid (the reference's ray parity)."""
        return self.mesh.contains(self.local(x))

    def edge_index(self, a: int, b: int) -> int:
        """The row of the reference's :attr:`ObjectMesh.edges` holding the edge (a, b)."""
        return self.mesh.edge_index(a, b)


def first_touch_mesh(
    mechanism,
    surface,
    mesh: ObjectMesh,
    grid: tuple[int, int] = (21, 121),
    grid_size: int = tol.FIRST_CONTACT_GRID,
) -> MeshTouch:
    """First touch of the closing finger's working surface with a closed mesh (in the
    workspace, fixed), screened on ``grid_size`` configurations with the surface's
    ``grid`` (across, along) of points, then bisected on the least x-gap of the faces near
    it (module docstring)."""
    return first_touch_meshes(mechanism, surface, mesh, [1.0], [np.zeros(3)], grid, grid_size)[0]


def first_touch_meshes(
    mechanism,
    surface,
    mesh: ObjectMesh,
    scales,
    offsets,
    grid: tuple[int, int] = (21, 121),
    grid_size: int = tol.FIRST_CONTACT_GRID,
) -> list[MeshTouch]:
    """:func:`first_touch_mesh` on each placement of one mesh: scaled by ``scales[i]``
    about the origin, then moved by ``offsets[i]`` (3,) (a hand's instances of a user's
    mesh). The finger's grids and trees are built once for all, and the reference mesh's
    sample tree and face bins serve every placement (:class:`_Solid`)."""
    P, h, normals = _grid(surface, grid)
    fast = [None] * len(scales)
    speed = point_speed(mechanism, P)
    if speed is not None:  # a revolute: the swept surface's bounds (mesh_lockstep)
        rate = 2.0 * speed * float(np.max(1.0 / np.maximum(-normals[:, 0], 1e-12)))
        from scipy.spatial import cKDTree

        grid_h = (P, h, cKDTree(P, balanced_tree=False))
        fast = swept_touches(mechanism, surface, mesh, scales, offsets, grid_h, rate, grid_size)
    finger, out = None, []
    for s, o, touch in zip(scales, offsets, fast, strict=True):
        if touch is None:
            finger = finger or _finger(mechanism, surface, grid, grid_size)
            out.append(_first_touch(mechanism, surface, finger, _Solid.of(mesh, float(s), o, h)))
        elif isinstance(touch, str):
            nan3 = np.full(3, np.nan)
            over = touch == "overlapping"
            out.append(MeshTouch(math.nan, nan3, nan3, np.full(2, np.nan), "", -1, over))
        else:
            out.append(_touch(mechanism, surface, mesh, *touch))
    return out


def _first_touch(mechanism, surface, finger: _Finger, mesh: _Solid) -> MeshTouch:
    """:func:`first_touch_mesh` of one placed solid."""
    P, h, grid_tree, ts, step = finger.P, finger.h, finger.grid_tree, finger.ts, finger.step
    bound, speed, depth, rate = finger.bound, finger.speed, finger.depth, finger.rate
    coarse, h_coarse, h_map = finger.coarse, finger.h_coarse, finger.h_map
    coarse_of, V, samples, e_max = finger.coarse_of, mesh.vertices, mesh.samples, mesh.cover
    lo, hi = mechanism.travel
    centre = 0.5 * (V.min(axis=0) + V.max(axis=0))
    bound_radius = float(np.linalg.norm(V - centre, axis=1).max())
    # a clearance past it skips 8 steps
    near_bound = e_max + depth + max(8.0 * speed * step, h_map)

    def screen(t: float, every: bool = False):
        """Whether the solid is entered at t (a grid point in it, a vertex through the
        sheet) and a lower bound of the clearance: the solid's bounding ball against the
        grid first, then the coarse grid's points in that ball against its vertices,
        then the fine grid's."""
        A = pose(mechanism, t)
        c = to_finger(A, centre[None])[0]
        lb = float(grid_tree.query(c)[0]) - h - bound_radius
        if lb > 0:
            return False, lb
        if every:  # the open finger: any grid point inside the solid, however deep
            ball = np.arange(len(P))
        else:
            # only coarse points within the ball grown by near_bound can be nearer
            d = np.full(len(coarse), np.inf)
            sel = np.flatnonzero(
                np.sum((coarse - c) ** 2, axis=1) <= (bound_radius + near_bound) ** 2
            )
            d[sel] = mesh.nearest(apply(A, coarse[sel]), near_bound)
            lb = (float(d.min()) if np.isfinite(d.min()) else near_bound) - e_max - h_coarse
            if lb > 0:
                return False, lb
            # a fine point within e_max + depth of the solid has its nearest coarse point
            # within e_max + depth + h_map of it
            ball = np.flatnonzero((d <= e_max + depth + h_map)[coarse_of])
        if not ball.size:
            return False, depth - h
        Q = apply(A, P[ball])
        # only distances up to e_max + depth count: a farther least leaves the clearance
        # at depth - h (and a tighter bound prunes the k-d tree's search)
        d = mesh.nearest(Q, e_max + depth)
        least = float(d.min()) if np.isfinite(d.min()) else near_bound
        clearance = min(least - e_max - h, depth - h)
        solid = np.flatnonzero(d <= e_max + depth) if not every else np.arange(len(ball))
        inside = solid.size > 0 and bool(mesh.contains(Q[solid]).any())
        sheet = np.flatnonzero(d <= depth)
        if not inside and sheet.size:
            # the solid's samples (vertices, points on its long faces) near the sheet
            near = mesh.near_samples(Q[sheet], depth)
            if near.size:
                inside = bool((x_gap(surface, to_finger(A, samples[near])) <= 0).any())
        return inside, clearance

    overlapping = screen(ts[0], every=True)[0]
    nan3 = np.full(3, np.nan)
    if overlapping:
        return MeshTouch(math.nan, nan3, nan3, np.full(2, np.nan), "", -1, True)

    def reach(t, todo):
        inside, clearance = screen(float(t))
        return np.array([inside]), np.array([clearance])

    first = first_entries(ts, 1, reach, speed=bound or None)  # no bound: no skipping
    j = int(first[0])
    if j < 0:
        return MeshTouch(math.nan, nan3, nan3, np.full(2, np.nan), "", -1, False)
    cand = candidates(mechanism, mesh, P, ts[j], e_max + depth, grid_tree)

    def gap(t: float, cand: Candidates, gaps: dict | None = None):
        if gaps is None:
            gaps = feature_gaps(mechanism, surface, mesh, cand, t, 2.0 * h)
        best = least(cand, gaps)
        if best[0] > 0:
            best = grid_entry(mechanism, mesh, cand, P, t) or best
        return best, gaps

    a, b = ts[max(j - 1, 0)], ts[j]
    gaps_b = feature_gaps(mechanism, surface, mesh, cand, b, 2.0 * h)
    ga, _ = gap(a, *least_gaps(mechanism, surface, mesh, cand, gaps_b, a, rate * (b - a), h))
    while ga[0] <= 0 and a > lo:  # the smooth surface bulges past its grid points
        b, a, gaps_b = a, max(a - step, lo), None
        ga, _ = gap(a, cand)
    if ga[0] <= 0:
        return MeshTouch(math.nan, nan3, nan3, np.full(2, np.nan), "", -1, True)
    if cand.grid_points.size:  # the fallback needs only the grid points in it at b
        inside = mesh.contains(apply(pose(mechanism, b), P[cand.grid_points]))
        cand = replace(cand, grid_points=cand.grid_points[inside])
    gb, gaps = gap(b, cand, gaps_b)
    if gb[0] > 0:  # the features and the grid fallback both open at the screen's entry
        gb = (-1.0, "grid", -1, np.full(2, np.nan))
    else:
        cand = pruned(cand, gaps, rate * (b - a))
    width = tol.FIRST_CONTACT_TOL_REL * (hi - lo)
    fa, fb, run = ga[0], gb[0], 0  # run: how many probes in a row kept a (< 0) or b (> 0)
    while b - a > width:
        # Illinois regula falsi: the secant's root, the kept end's gap halved when that
        # end is kept twice in a row, a bisection after three (or where the gap jumps: the
        # grid fallback); the probe is kept width / 2 inside the bracket so that the probe
        # next to the touch also closes it
        smooth = fb < 0 < fa and np.isfinite(fa) and abs(run) < 3
        m = b - fb * (b - a) / (fb - fa) if smooth else 0.5 * (a + b)
        m = min(max(m, a + 0.5 * width), b - 0.5 * width)
        gm, gaps = gap(m, cand)
        if gm[0] <= 0:
            b, gb, fb = m, gm, gm[0]
            run = run + 1 if run > 0 else 1
            fa = 0.5 * fa if run == 2 else fa
        else:
            a, fa = m, gm[0]
            run = run - 1 if run < 0 else -1
            fb = 0.5 * fb if run == -2 else fb
        run = 0 if abs(run) > 3 else run
        cand = pruned(cand, gaps, rate * (b - a))
    t = 0.5 * (a + b)
    g, _ = gap(t, cand)
    if g[0] > 0:  # the middle still open: the touching end's feature
        g = gb
    _, feature, index, yz = g
    return _touch(mechanism, surface, mesh, t, feature, index, yz)


def _touch(mechanism, surface, mesh, t: float, feature: str, index: int, yz) -> MeshTouch:
    """The touch at t by a feature (an edge keyed a * n + b), at (y, z) on the surface."""
    nan3 = np.full(3, np.nan)
    if feature == "edge":  # its key: the row of ObjectMesh.edges
        n = len(mesh.vertices)
        index = mesh.edge_index(index // n, index % n)
    A = pose(mechanism, t)
    point = apply(A, surface.point(yz[0], yz[1])) if np.all(np.isfinite(yz)) else nan3
    normal = A[:3, :3] @ surface.normal(yz[0], yz[1]) if np.all(np.isfinite(yz)) else nan3
    return MeshTouch(float(t), point, normal, np.asarray(yz, dtype=float), feature, index, False)
