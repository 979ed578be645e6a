"""The whole finger, not just its working surface, against the objects.

The first-contact simulation (:mod:`shapecli.checks.first_contact3d`) closes the working surface
x = F(y, z) on each object. The part also has a back (the surface thickened inwards), side
walls, and a web and hub joining it to the joint (:mod:`shapecli.geometry.finger_solid`); any of
them could reach an object before the working surface does. Points on the solid's boundary
(its mesh subdivided to ``BODY_SAMPLE_EDGE_REL``, the working surface itself left out: it
is checked exactly) are closed on each object: exactly for spheres on a revolute joint (the
angle at which each point enters), on the simulation's configuration grid otherwise. An
object the body enters before the working surface touches it fails.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.screen import (
    PointClusters,
    boxes_reach,
    first_entries,
    lines_reach,
    point_speed,
)
from shapecli.geometry.finger_solid import finger_solid
from shapecli.geometry.se2 import apply, inverse_pose

__all__ = ["body_first_touch", "finger_body", "finger_body_vertices"]


def finger_body(surface, mechanism_model: dict, part: dict):
    """The finger solid (manifold3d, as exported) and :func:`finger_body_vertices` of it."""

    solid = finger_solid(surface, mechanism_model, part, tol.FINGER_MESH_GRID)
    return solid, finger_body_vertices(surface, part, solid)


def finger_body_vertices(surface, part: dict, solid) -> NDArray[np.float64]:
    """Points on the finger solid's whole boundary (n, 3), in W at t = 0: its mesh
    subdivided until no edge is longer than ``BODY_SAMPLE_EDGE_REL`` x its size (the hub's
    and web's long flat faces have no vertices inside otherwise)."""
    import trimesh

    mesh = solid.to_mesh()
    verts = np.asarray(mesh.vert_properties[:, :3], dtype=float)
    faces = np.asarray(mesh.tri_verts, dtype=np.int64)
    size = float(np.linalg.norm(np.ptp(verts, axis=0)))
    fine, _ = trimesh.remesh.subdivide_to_size(verts, faces, tol.BODY_SAMPLE_EDGE_REL * size)
    points = np.unique(np.asarray(fine, dtype=float).round(12), axis=0)
    # drop the working surface itself (checked exactly on the smooth surface; its mesh's
    # chords lie up to their sag in front of it): keep points a quarter of the thickness
    # behind it or outside its outline (sides, web, hub)
    y, z = points[:, 1], points[:, 2]
    behind = points[:, 0] - surface._eval(*surface.clip(y, z))
    keep = ~surface.inside(y, z) | (behind > 0.25 * float(part["thickness"]))
    return points[keep]


def body_first_touch(
    mechanism, verts: NDArray, obj, before: NDArray, grid_size: int = tol.FIRST_CONTACT_GRID
) -> NDArray:
    """For each object of ``obj`` (RoundObjects with or without axes, BoxObjects or
    MeshObjects), the first configuration of a ``grid_size`` grid, more than a grid step
    before ``before`` (k,; NaN: the whole travel), at which a body vertex enters it (NaN:
    none does)."""
    from scipy.spatial import cKDTree

    lo, hi = mechanism.travel
    grid = np.linspace(lo, hi, grid_size)
    step = grid[1] - grid[0]
    limit = np.where(np.isfinite(before), before, hi) - step  # more than a step earlier
    if hasattr(obj, "instance"):  # a user's mesh
        return _mesh_entries(mechanism, verts, obj, grid, limit)
    spheres = getattr(obj, "radii", None) is not None and obj.axes is None
    if spheres and hasattr(mechanism, "axis"):  # a revolute joint: exact entry angles
        exact = np.where(np.isfinite(before), before, hi) - tol.BODY_EXACT_MARGIN
        return _revolute_sphere_entry(mechanism, verts, obj.centres, obj.radii, exact)
    if spheres:  # every configuration at once: one k-d tree query
        tree = cKDTree(verts)
        q = apply(
            inverse_pose(mechanism.pose(np.broadcast_to(grid, (len(limit), grid.size)))),
            obj.centres[:, None, :],
        )
        # only the configurations before each touch: past it the sphere is deep in the
        # finger and a query would visit thousands of points
        before = grid[None, :] < limit[:, None]
        radius = np.broadcast_to(obj.radii[:, None], before.shape)[before]
        count = tree.query_ball_point(q[before], radius, return_length=True)
        inside = np.zeros(before.shape, dtype=bool)
        inside[before] = count > 0
        first = np.argmax(inside, axis=1)
        return np.where(inside.any(axis=1), grid[first], np.nan)
    clusters = PointClusters.of(verts)  # cylinders and boxes: no k-d tree query fits them
    boxes = hasattr(obj, "half_sizes")

    def reach(t, todo):
        T = inverse_pose(mechanism.pose(np.full(todo.size, t)))
        c = apply(T, obj.centres[todo])
        if boxes:  # moved into the finger's frame
            ax = np.einsum("kij,kjl->kil", T[:, :3, :3], obj.box_axes[todo])
            return boxes_reach(clusters, c, ax, obj.half_sizes[todo])
        a = np.einsum("kij,kj->ki", T[:, :3, :3], obj.axes[todo])
        return lines_reach(clusters, c, a, obj.radii[todo])

    first = first_entries(grid, len(limit), reach, limit, point_speed(mechanism, verts))
    return np.where(first >= 0, grid[np.maximum(first, 0)], np.nan)


def _mesh_entries(mechanism, verts: NDArray, obj, grid: NDArray, limit: NDArray) -> NDArray:
    """For each instance of a user's mesh (``obj``: MeshObjects), the first configuration
    of ``grid`` below its ``limit`` at which a point of ``verts`` (the body at t = 0) lies
    inside it (ray parity; NaN: none). Screened by conservative advancement: the body's
    points within the instance's bounding ball are measured against points covering its
    surface (within their cover), the rest bounded by the ball."""
    from scipy.spatial import cKDTree

    meshes = [obj.instance(i) for i in range(len(limit))]
    body = cKDTree(verts)
    balls = []
    for m in meshes:
        lo, hi = m.bounds
        centre = 0.5 * (lo + hi)
        radius = float(np.linalg.norm(m.vertices - centre, axis=1).max())
        spacing = float(f"{tol.BODY_MESH_SAMPLE_REL * m.size:.3g}")
        balls.append((centre, radius, m.sample_tree(spacing)))

    def reach(t, todo):
        T = mechanism.pose(t)
        T_inv = inverse_pose(T)
        inside = np.zeros(todo.size, dtype=bool)
        clearance = np.zeros(todo.size)
        for n, k in enumerate(todo):
            centre, radius, (tree, _, _, cover) = balls[k]
            c = apply(T_inv, centre)
            gap = float(body.query(c)[0]) - radius
            if gap > 0:
                clearance[n] = gap
                continue
            P = apply(T, verts[body.query_ball_point(c, radius)])
            inside[n] = bool(meshes[k].contains(P).any())
            clearance[n] = max(float(tree.query(P)[0].min()) - cover, 0.0)
        return inside, clearance

    first = first_entries(grid, len(limit), reach, limit, point_speed(mechanism, verts))
    return np.where(first >= 0, grid[np.maximum(first, 0)], np.nan)


def _revolute_sphere_entry(mechanism, verts, centres, radii, limit, chunk=16) -> NDArray:
    """For a revolute joint, the first t in [t_min, limit) at which any point of ``verts``
    (finger frame) enters each sphere, exactly: a point at u from the joint, turned by t,
    is at squared distance |u|^2 + |w|^2 - 2 (C0 + M cos(t - phi)) from a centre at w, so it
    is inside for cos(t - phi) >= kappa, an interval of t (NaN: never)."""
    a = np.asarray(mechanism.axis, dtype=float)
    o = np.asarray(mechanism.point, dtype=float)
    lo, _ = mechanism.travel
    u = verts - o
    u_par = u @ a
    u_perp = u - u_par[:, None] * a
    a_cross = np.cross(a, u_perp)
    uu = np.sum(u * u, axis=1)
    rho = np.sqrt(np.maximum(uu - u_par**2, 0.0))
    out = np.full(len(centres), np.nan)
    for s in range(0, len(centres), chunk):
        w = centres[s : s + chunk] - o  # (c, 3)
        r = radii[s : s + chunk, None]
        # a point's circle comes no nearer a centre than its axial and radial offsets: only
        # the points some sphere of the chunk can hold are measured (a margin for rounding)
        w_par = w @ a
        w_rho = np.sqrt(np.maximum(np.sum(w * w, axis=1) - w_par**2, 0.0))
        near = (u_par[None, :] - w_par[:, None]) ** 2 + (rho[None, :] - w_rho[:, None]) ** 2
        keep = np.flatnonzero(np.any(near <= r**2 * (1 + 1e-9) + 1e-12 * (uu.max() + 1), axis=0))
        if keep.size == 0:
            continue
        c0 = u_par[None, keep] * w_par[:, None]
        p = w @ u_perp[keep].T
        q = w @ a_cross[keep].T
        m = np.hypot(p, q)
        phi = np.arctan2(q, p)
        with np.errstate(divide="ignore", invalid="ignore"):
            kappa = (uu[None, keep] + np.sum(w * w, axis=1)[:, None] - 2.0 * c0 - r**2) / (2.0 * m)
        ok = kappa <= 1.0
        half = np.arccos(np.clip(kappa, -1.0, 1.0))
        first = np.full(kappa.shape, np.inf)
        for k in (-1, 0, 1):  # the travel is shorter than a turn
            start = phi - half + 2 * np.pi * k
            end = phi + half + 2 * np.pi * k
            enter = np.maximum(start, lo)
            valid = ok & (end >= lo) & (enter < limit[s : s + chunk, None])
            first = np.where(valid & (enter < first), enter, first)
        best = first.min(axis=1)
        out[s : s + chunk] = np.where(np.isfinite(best), best, np.nan)
    return out
