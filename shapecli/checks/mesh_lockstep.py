"""A revolute finger's first touches of many placements of one mesh at once (thesis §8.2,
the MLab Hand closed on a user's object at every scale; the fast path of
:func:`shapecli.checks.first_contact_mesh.first_touch_meshes`).

The surface swept about the joint's axis (:mod:`shapecli.checks.mesh_sweep`) bounds each
face's first turn from its corners' (:mod:`shapecli.checks.mesh_turns`), all vertices of a
placement in one pass, then the few faces that may come first on their lattices: the least
lower bound over the faces ahead of the open finger opens the bracket, the least corner's
turn (with its margin) guesses its closing end, and the faces whose bounds reach into it
are the candidates. Their exact x-gaps (:mod:`shapecli.checks.mesh_gaps`, taken lazily by
:mod:`shapecli.checks.mesh_batch`) must open and close the bracket; they are then bisected
(the general path's Illinois regula falsi) for every placement in lockstep, one
evaluation of all placements' candidates a step. Where a candidate's footprint may reach
the outline's rim, the grid points near it are the fallback there too (a grid point in
the solid: the rim against a face), and the bracket closes on the first of the general
path's screened configurations that the candidates do (a feature sliding off the outline
leaves the x-gaps, so the bracket must be as tight as there).

A placement is handed back (None) to the general path where the bounds cannot settle it:
a face may cross the open finger's sheet, a face's turn is unbounded (one larger than its
distance from the axis), or the bracket's ends do not open and close on the candidates."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from itertools import chain

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.mesh_batch import batch_gaps, sag_table
from shapecli.checks.mesh_gaps import (
    Candidates,
    least,
    pose,
    pruned,
    to_finger,
)
from shapecli.checks.mesh_sweep import corner_bounds, swept_surface
from shapecli.checks.mesh_turns import (
    Turns,
    face_bounds,
    faces_between,
    placement_turns,
    refined,
)
from shapecli.geometry.mesh import ObjectMesh

__all__ = ["swept_touches"]

_WIDEN = 4.0  # a bracket whose end does not close on its candidates grows this many times
_TRIES = 3
_LEVEL = 3  # the candidate faces' lattices: 8 parts a side (45 points), margins / 64


@dataclass
class _Job:
    """One placement on the fast path: its vertices (n, 3) (the mesh's scaled by ``scale``,
    moved by ``offset``), its corners' turns, the faces that may come first and their
    lower bounds (``faces``, ``low``; None: to be found for a widened bracket), the bracket
    [a, b] with its ends' gaps, the candidates, the Illinois run and the touch found."""

    V: NDArray[np.float64]
    scale: float
    offset: NDArray[np.float64]
    turns: Turns
    faces: NDArray[np.int64] | None
    low: NDArray[np.float64]
    a: float
    b: float
    cand: Candidates | None = None
    fa: float = math.nan
    fb: float = math.nan
    gb: tuple | None = None
    run: int = 0
    result: tuple | None = None


def _candidates(mesh: ObjectMesh, faces: NDArray) -> Candidates:
    """The faces, their edges (each once, keyed a * n + b, a < b) and vertices."""
    nv = len(mesh.vertices)
    e = np.sort(mesh.faces[faces][:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    keys = np.unique(e[:, 0] * nv + e[:, 1])
    edges = np.stack([keys // nv, keys % nv], -1)
    verts = np.unique(mesh.faces[faces].ravel())
    return Candidates(verts, edges, keys, faces, np.zeros(0, dtype=np.int64))


def _ahead(fine, mesh, turns, V, edge, lo: float, below: float, start: float):
    """The faces ahead of the open finger whose first turn may be at most ``below``, their
    lower bounds and closing guesses (:func:`mesh_turns.face_bounds`, then sharpened on
    their lattices, :func:`mesh_turns.refined`)."""
    faces, low, _, close = face_bounds(turns, mesh, faces_between(turns, mesh, lo, below), start)
    keep = (low >= lo) & (low <= below)
    faces, low, close = faces[keep], low[keep], close[keep]
    if faces.size:
        low, close = refined(fine, mesh, V, faces, edge, low, close, _LEVEL)
        keep = low <= below
        faces, low, close = faces[keep], low[keep], close[keep]
    return faces, low, close


def _convex(surface) -> bool:
    """Whether the outline is convex (a narrowing taper ending below the tip, or a
    widening one starting above the base, makes a reflex corner)."""
    if surface.taper is None:
        return True
    za, zb, scale = surface.taper
    _, _, z0, z1 = surface.outline
    return not ((scale < 1.0 and zb < z1) or (scale > 1.0 and za > z0))


def _rim_points(mechanism, surface, mesh, edge, job: _Job, grid) -> NDArray[np.int64]:
    """The grid points (``grid``: the surface's fine grid and its k-d tree) that may enter
    the solid through a candidate face over the bracket, where a candidate's (y, z)
    footprint may reach the outline's rim (the rim against a face, which the features'
    x-gaps do not see: the general path's grid fallback): those within the face's longest
    edge and the bracket's turn (the corners' distance from the axis times it) of its
    corners at the bracket's end, for the faces whose footprint may leave the outline (not
    inside it, clear of the rim by the turn and, the outline not convex, by the face's
    edge)."""
    c = job.cand
    X = job.V[mesh.faces[c.faces]].reshape(-1, 3)
    d = X - np.asarray(mechanism.point, dtype=float)
    k = np.asarray(mechanism.axis, dtype=float)
    k = k / np.linalg.norm(k)
    radius = np.sqrt(np.maximum(np.sum(d * d, axis=1) - (d @ k) ** 2, 0.0))
    q = to_finger(pose(mechanism, job.b), X)
    y, z = q[:, 1], q[:, 2]
    clear = np.minimum(surface.edge_distance(y, z), z - surface.outline[2])
    e = np.repeat(edge[c.faces], 3)
    turn = (radius + e) * (job.b - job.a)
    need = turn + (0.0 if _convex(surface) else e)
    free = (surface.inside(y, z) & (clear > need)).reshape(-1, 3).all(axis=1)
    if free.all():
        return np.zeros(0, dtype=np.int64)
    rim = np.repeat(~free, 3)
    P, tree = grid
    lists = tree.query_ball_point(q[rim], (e + turn)[rim])
    return np.unique(np.fromiter(chain.from_iterable(lists), dtype=np.int64))


def _grid_entries(mechanism, mesh: ObjectMesh, jobs: list[_Job], ts, P) -> list:
    """For each job, its first candidate grid point inside the solid at its t as
    (-1, "grid", index, (y, z)), or None: one ray-parity test of all jobs' points."""
    pts, owner = [], []
    for n, (job, t) in enumerate(zip(jobs, ts, strict=True)):
        gp = job.cand.grid_points
        if gp.size:
            A = pose(mechanism, t)
            x = P[gp] @ A[:3, :3].T + A[:3, 3]
            pts.append((x - job.offset) / job.scale)
            owner.append(np.full(gp.size, n))
    out = [None] * len(jobs)
    if not pts:
        return out
    owner = np.concatenate(owner)
    inside = mesh.contains(np.concatenate(pts))
    for n in np.unique(owner[inside]):
        gp = jobs[n].cand.grid_points
        k = int(gp[np.flatnonzero(inside[owner == n])[0]])
        out[n] = (-1.0, "grid", k, P[k, 1:])
    return out


def _leasts(mechanism, surface, mesh, jobs: list[_Job], ts, piece, P, table) -> tuple[list, list]:
    """Each job's least at its t (:func:`mesh_gaps.least`, the grid fallback where the
    features are all open) and its features' gaps."""
    gaps = batch_gaps(mechanism, surface, mesh, jobs, ts, piece, table)
    best = [least(j.cand, g) for j, g in zip(jobs, gaps, strict=True)]
    open_ = [
        n
        for n, (b, j) in enumerate(zip(best, jobs, strict=True))
        if b[0] > 0 and j.cand.grid_points.size
    ]
    if open_:
        entries = _grid_entries(
            mechanism, mesh, [jobs[n] for n in open_], [ts[n] for n in open_], P
        )
        for n, e in zip(open_, entries, strict=True):
            best[n] = e or best[n]
    return best, gaps


def swept_touches(
    mechanism, surface, mesh: ObjectMesh, scales, offsets, grid, rate, grid_size: int
) -> list:
    """For each placement (``scales[i]`` about the origin, then ``offsets[i]``): None
    (the general path's), ``"overlapping"``, ``"never"``, or the first touch (t, feature,
    index (an edge keyed a * n + b), (y, z)) to ``FIRST_CONTACT_TOL_REL`` of the travel.
    ``grid``: the surface's fine grid points (n, 3), how near the smooth surface stays to
    them (the edges' Newton pieces are twice that) and their k-d tree; ``rate``: the
    x-gaps' largest rate in t (the candidates' pruning); ``grid_size``: the general path's
    screened configurations (a bracket that may meet the rim is one of theirs)."""
    count = len(scales)
    piece, grid = 2.0 * grid[1], (grid[0], grid[2])
    sweep = swept_surface(mechanism, surface)
    if sweep is None or not len(mesh.faces):
        return [None] * count
    tri = mesh.triangles
    edge_ref = np.linalg.norm(tri - np.roll(tri, -1, axis=1), axis=2).max(axis=1)
    longest = float(np.max(scales)) * float(edge_ref.max())
    bounds = corner_bounds(sweep, longest)
    fine = corner_bounds(sweep, longest / 2**_LEVEL)
    table = sag_table(surface, longest)
    lo, hi = mechanism.travel
    start = lo - 0.5 * (2.0 * math.pi - (hi - lo))
    width = tol.FIRST_CONTACT_TOL_REL * (hi - lo)
    A_lo = pose(mechanism, lo)
    y0, y1, z0, z1 = surface.outline
    sheet_point = A_lo[:3, :3] @ surface.point(0.5 * (y0 + y1), 0.5 * (z0 + z1)) + A_lo[:3, 3]
    out: list = [None] * count
    jobs: dict[int, _Job] = {}
    edges: dict[int, NDArray] = {}
    vertex_edge = np.zeros(len(mesh.vertices))
    for k in range(3):
        np.maximum.at(vertex_edge, mesh.faces[:, k], edge_ref)
    basis = np.stack([sweep.u, sweep.w, sweep.axis])
    proj = basis @ mesh.vertices.T  # (3, n): each placement's, scaled and shifted
    # the open finger's sheet point in each placement (the reference's frame)
    places = (sheet_point - np.asarray(offsets, dtype=float)) / np.asarray(scales, float)[:, None]
    inside_lo = mesh.contains(places)
    for i, (s, o) in enumerate(zip(scales, offsets, strict=True)):
        s, o = float(s), np.asarray(o, dtype=float)
        V = s * mesh.vertices + o
        shift = (o - sweep.centre) @ basis.T
        frame = (s * proj[0] + shift[0], s * proj[1] + shift[1], s * proj[2] + shift[2])
        turns = placement_turns(bounds, mesh, frame, s * edge_ref, s * vertex_edge, start)
        faces, low, high, _ = face_bounds(turns, mesh, faces_between(turns, mesh, lo, lo), start)
        if np.any((low < lo) & (high >= lo)):  # may cross the open finger's sheet
            continue
        if inside_lo[i]:
            out[i] = "overlapping"  # the whole sheet inside: no face crosses it
            continue
        with np.errstate(invalid="ignore"):
            b = float(np.min(turns.close[turns.lower >= lo], initial=np.inf))
        b = min(b, hi)
        faces, low, close = _ahead(fine, mesh, turns, V, s * edge_ref, lo, b, start)
        if not faces.size:
            if b >= hi:
                out[i] = "never"
            continue  # (the general path's where the corners' guess misses)
        b = min(b, float(close.min()))
        a = float(low.min())
        jobs[i] = _Job(V, s, o, turns, faces, low, a, max(b, a + width))
        edges[i] = s * edge_ref
    P = grid[0]
    ts = np.linspace(lo, hi, grid_size)
    # the bracket's closing end: the candidates' least gap <= 0 there (widened if not); a
    # job whose candidates may meet the rim closes at the first of the general path's
    # screened configurations that does (as there: a feature's x-gap is lost once it slides
    # off the outline, so the bracket must be as tight)
    todo = list(jobs)
    for _ in range(_TRIES):
        if not todo:
            break
        probes = {}
        for i in todo:
            job = jobs[i]
            if job.faces is None:  # widened: the faces that may reach the new end
                job.faces, job.low, _ = _ahead(
                    fine, mesh, job.turns, job.V, edges[i], lo, job.b, start
                )
            job.cand = _candidates(mesh, job.faces[job.low <= job.b])
            rim = _rim_points(mechanism, surface, mesh, edges[i], job, grid)
            job.cand = replace(job.cand, grid_points=rim)
            inner = ts[(ts > job.a) & (ts < job.b)] if rim.size else ts[:0]
            probes[i] = [*inner.tolist(), job.b]
        retry, step = [], 0
        while probes:
            keys = list(probes)
            batch = [jobs[i] for i in keys]
            at = [probes[i][step] for i in keys]
            best, gaps = _leasts(mechanism, surface, mesh, batch, at, piece, P, table)
            for i, t, g, bg in zip(keys, at, gaps, best, strict=True):
                job = jobs[i]
                if bg[0] <= 0:
                    job.a = probes[i][step - 1] if step else job.a
                    job.b, job.gb, job.fb = t, bg, bg[0]
                    gp = job.cand.grid_points
                    if gp.size:  # the grid fallback needs only the points in the solid at b
                        A = pose(mechanism, t)
                        x = (P[gp] @ A[:3, :3].T + A[:3, 3] - job.offset) / job.scale
                        job.cand = replace(job.cand, grid_points=gp[mesh.contains(x)])
                    job.cand = pruned(job.cand, g, rate * (job.b - job.a))
                    del probes[i]
                elif step + 1 < len(probes[i]):
                    continue
                elif job.b < hi:
                    job.b = min(job.a + _WIDEN * (job.b - job.a), hi)
                    job.faces = None  # the faces that may reach the new end: found again
                    retry.append(i)
                    del probes[i]
                else:
                    del jobs[i], probes[i]  # none closes within the travel: the general path's
            step += 1
        todo = retry
    for i in todo:
        del jobs[i]
    # the opening end: every candidate clear there (the bounds' promise, checked)
    batch = list(jobs.values())
    best, _ = _leasts(mechanism, surface, mesh, batch, [j.a for j in batch], piece, P, table)
    for i, bg in zip(list(jobs), best, strict=True):
        jobs[i].fa = bg[0]
        if not bg[0] > 0:
            del jobs[i]
    _illinois(mechanism, surface, mesh, jobs, piece, rate, width, P, table)
    for i, job in jobs.items():
        out[i] = job.result
    return out


def _illinois(mechanism, surface, mesh, jobs: dict, piece, rate, width, P, table) -> None:
    """Every job's bracket shrunk to ``width`` in lockstep (the general path's Illinois
    regula falsi, one step of every job per evaluation), then its touch at the middle (the
    closing end's feature where the middle is still open) as ``job.result``."""
    active = [i for i, j in jobs.items() if j.b - j.a > width]
    while active:
        ms = []
        for i in active:
            j = jobs[i]
            smooth = j.fb < 0 < j.fa and np.isfinite(j.fa) and abs(j.run) < 3
            m = j.b - j.fb * (j.b - j.a) / (j.fb - j.fa) if smooth else 0.5 * (j.a + j.b)
            ms.append(min(max(m, j.a + 0.5 * width), j.b - 0.5 * width))
        batch = [jobs[i] for i in active]
        best, gaps = _leasts(mechanism, surface, mesh, batch, ms, piece, P, table)
        for i, m, g, gm in zip(active, ms, gaps, best, strict=True):
            j = jobs[i]
            if gm[0] <= 0:
                j.b, j.gb, j.fb = m, gm, gm[0]
                j.run = j.run + 1 if j.run > 0 else 1
                j.fa = 0.5 * j.fa if j.run == 2 else j.fa
            else:
                j.a, j.fa = m, gm[0]
                j.run = j.run - 1 if j.run < 0 else -1
                j.fb = 0.5 * j.fb if j.run == -2 else j.fb
            j.run = 0 if abs(j.run) > 3 else j.run
            j.cand = pruned(j.cand, g, rate * (j.b - j.a))
        active = [i for i in active if jobs[i].b - jobs[i].a > width]
    batch = list(jobs.values())
    mids = [0.5 * (j.a + j.b) for j in batch]
    best, _ = _leasts(mechanism, surface, mesh, batch, mids, piece, P, table) if batch else ([], [])
    for j, t, bg in zip(batch, mids, best, strict=True):
        _, feature, index, yz = bg if bg[0] <= 0 else j.gb
        j.result = (t, feature, index, yz)
