"""Where a finger closing along a direction first meets a user's mesh: the object's
*support point* in that direction (thesis §8.2: each finger of the hand touches the object
where its supporting plane does), read off the smooth surface the mesh tessellates.

A tessellated curved object's polyhedral support point is a vertex, which jumps from one
vertex to the next as the direction turns and lies up to half a facet off the smooth
surface's point (0.035 r on an icosphere of subdivision 4). So where the mesh is locally
smooth, the point is taken on a quartic height field fitted to the vertices round the
support vertex, seen along the direction: the stationary point of the fit, where the fitted
surface's normal is the direction. On an icosphere it is the sphere's point to 1e-5 r. Where
the mesh is not smooth there (a box's face, edge or corner: the fit does not follow the
vertices, or its Hessian is not a cap's), the polyhedral support point is kept: the vertex,
or the mean of the vertices tied with it (a face or an edge square to the direction; a
tessellated sphere's facet square to it is still fitted, as a cap).

Also: whether a mesh is unchanged by the hand's turn of 120 deg about the palm's axis (then
fingers 1 and 2 meet it as finger 0 does, by symmetry).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli import tolerances as tol
from shapecli.geometry.mesh import ObjectMesh

__all__ = ["SupportPoint", "smooth_support", "surface_at", "turn_symmetric"]


@dataclass(frozen=True)
class SupportPoint:
    """The support point of a mesh along a unit direction: ``point`` (3,), ``how`` it was
    found (``"smooth"``: on the fitted surface; ``"vertex"``, ``"edge"`` or ``"face"``: the
    polyhedral support), ``facet``: the longest edge of the faces round the support vertex
    (how far off the plan a faceted object may be touched first) and ``facet_deg``: the
    largest angle between those faces' normals and the direction (how far a finger touching
    one of them may be turned from the plan)."""

    point: NDArray[np.float64]
    how: str
    facet: float
    facet_deg: float


def _frame(d: NDArray) -> NDArray[np.float64]:
    """Two unit vectors square to d and to each other (rows)."""
    a = np.array([1.0, 0.0, 0.0]) if abs(d[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(d, a)
    u /= np.linalg.norm(u)
    return np.stack([u, np.cross(d, u)])


# the height field's monomials a^i b^j, i + j <= 4 (a quartic: a sphere's cap, whose
# height field has only even terms, is then fitted to its sixth-order term)
_POWERS = np.array([(i, n - i) for n in range(5) for i in range(n, -1, -1)])


def _terms(a: NDArray, b: NDArray, da: int = 0, db: int = 0) -> NDArray[np.float64]:
    """The monomials (or their da-th, db-th partial derivatives) at (a, b): (n, 15)."""
    i, j = _POWERS[:, 0], _POWERS[:, 1]
    coef = np.ones(len(_POWERS))
    for k in range(da):
        coef = coef * (i - k)
    for k in range(db):
        coef = coef * (j - k)
    ei, ej = np.maximum(i - da, 0), np.maximum(j - db, 0)
    return coef * np.asarray(a)[..., None] ** ei * np.asarray(b)[..., None] ** ej


def _stationary(c: NDArray, r: float):
    """The stationary point (a, b) of the height field with coefficients c nearest the
    origin (Newton from it) and its Hessian there; None where Newton leaves the disk of
    radius r or the Hessian is singular."""
    x = np.zeros(2)
    for _ in range(20):
        a, b = x
        g = np.array([_terms(a, b, 1, 0) @ c, _terms(a, b, 0, 1) @ c])
        hab = _terms(a, b, 1, 1) @ c
        H = np.array([[_terms(a, b, 2, 0) @ c, hab], [hab, _terms(a, b, 0, 2) @ c]])
        try:
            step = np.linalg.solve(H, g)
        except np.linalg.LinAlgError:
            return None
        x = x - step
        if not np.all(np.isfinite(x)) or np.hypot(*x) > r:
            return None
        if np.hypot(*step) <= 1e-14 * r:
            break
    return x, H


def smooth_support(mesh: ObjectMesh, direction: ArrayLike) -> SupportPoint:
    """The support point of ``mesh`` along ``direction`` (module docstring): on the quartic
    fitted to the ``MESH_SUPPORT_NEIGHBOURS`` vertices nearest the support vertex where the
    fit follows them to ``MESH_SUPPORT_FIT_REL`` of the mesh's size and is a cap; else the
    polyhedral support point."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    V = mesh.vertices
    h = V @ d
    top = int(np.argmax(h))
    size = mesh.size
    tie = h >= h[top] - 1e-12 * size
    facet, facet_deg = _ring(mesh, top, d)
    feature = _feature(int(tie.sum()))
    # a face square to the direction is touched square on; an edge or a corner anywhere in
    # its cone of normals, the faces round it
    polyhedral = SupportPoint(
        V[tie].mean(axis=0), feature, facet, 0.0 if feature == "face" else facet_deg
    )
    k = min(tol.MESH_SUPPORT_NEIGHBOURS, len(V))
    if k < 15:
        return polyhedral
    frame = _frame(d)
    centre = polyhedral.point  # (a face or an edge square to d of a tessellated curve too)
    point = None
    for _ in range(tol.MESH_SUPPORT_REFITS):
        found = _fit_cap(V, centre, d, frame, k, size)
        if found is None:
            return polyhedral
        point = found
        # fitted again round the point found: the neighbourhood then lies about the
        # stationary point, where the sextic term the quartic misses has no slope
        centre = point
    return SupportPoint(point, "smooth", facet, facet_deg)


def _ring(mesh: ObjectMesh, vertex: int, normal: NDArray) -> tuple[float, float]:
    """The faces round ``vertex``: their longest edge (how far off a planned point the
    facets let a touch be) and the largest angle (deg) between their normals and
    ``normal`` (how far they turn from it)."""
    ring = np.flatnonzero(np.any(mesh.faces == vertex, axis=1))
    tri = mesh.triangles[ring]
    facet = float(np.linalg.norm(tri - np.roll(tri, -1, axis=1), axis=2).max(initial=0.0))
    turn = np.degrees(np.arccos(np.clip(mesh.face_normals[ring] @ normal, -1.0, 1.0)))
    return facet, float(np.nanmax(turn, initial=0.0))


def _height_field(V: NDArray, centre: NDArray, d: NDArray, frame: NDArray, k: int, size: float):
    """The quartic height field along d (in ``frame``'s coordinates over r) fitted to the k
    vertices nearest ``centre``: (its coefficients, r: the neighbourhood's radius); None
    where it does not follow them to ``MESH_SUPPORT_FIT_REL`` of ``size``."""
    dist = np.linalg.norm(V - centre, axis=1)
    near = np.argpartition(dist, k - 1)[:k]
    r = float(dist[near].max())
    uv = (V[near] - centre) @ frame.T
    height = (V[near] - centre) @ d
    A = _terms(uv[:, 0] / r, uv[:, 1] / r)
    c, *_ = np.linalg.lstsq(A, height, rcond=None)
    if np.abs(A @ c - height).max() > tol.MESH_SUPPORT_FIT_REL * size:
        return None
    return c, r


def _fit_cap(V: NDArray, centre: NDArray, d: NDArray, frame: NDArray, k: int, size: float):
    """The stationary point of the quartic height field along d fitted to the k vertices
    nearest ``centre``; None where the fit does not follow them or is not a cap."""
    fit = _height_field(V, centre, d, frame, k, size)
    if fit is None:
        return None
    c, r = fit
    found = _stationary(c, 1.0)
    if found is None:
        return None
    x, H = found
    if not np.all(np.linalg.eigvalsh(H) < 0):  # a cap bulges towards d: a maximum
        return None
    a, b = x
    up = float(_terms(a, b) @ c)
    return centre + r * (a * frame[0] + b * frame[1]) + up * d


def _closest_on_faces(tri: NDArray, p: NDArray) -> tuple[NDArray, NDArray]:
    """The closest point of each triangle (m, 3, 3) to p (3,) and its distance (m,):
    the plane's foot where it falls inside, else the nearest of the three edges."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    n = np.cross(b - a, c - a)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    foot = p - np.sum((p - a) * n, axis=1, keepdims=True) * n
    inside = np.ones(len(tri), dtype=bool)
    for u, v in ((a, b), (b, c), (c, a)):
        inside &= np.sum(np.cross(v - u, foot - u) * n, axis=1) >= 0.0
    best = np.where(inside[:, None], foot, np.nan)
    for u, v in ((a, b), (b, c), (c, a)):
        e = v - u
        s = np.clip(np.sum((p - u) * e, axis=1) / np.maximum(np.sum(e * e, axis=1), 1e-300), 0, 1)
        q = u + s[:, None] * e
        closer = ~inside & ~(np.linalg.norm(best - p, axis=1) <= np.linalg.norm(q - p, axis=1))
        best[closer] = q[closer]
    return best, np.linalg.norm(best - p, axis=1)


def surface_at(mesh: ObjectMesh, point: ArrayLike) -> tuple[SupportPoint, NDArray, float]:
    """The smooth surface the mesh tessellates at a given ``point`` near it (a contact the
    user places): (the point moved onto the surface, with ``how``/``facet``/``facet_deg``
    as :func:`smooth_support`'s; the outward unit normal there; the point's distance from
    the mesh). The height field is fitted along the normal of the nearest face round the
    nearest point of the mesh; where it does not follow the mesh (a flat face, a crease)
    that face's own normal is kept, at the mesh's nearest point."""
    p = np.asarray(point, dtype=float)
    V = mesh.vertices
    feet, dist = _closest_on_faces(mesh.triangles, p)
    f = int(np.argmin(dist))
    q, gap = feet[f], float(dist[f])
    d = mesh.face_normals[f]
    tri = mesh.triangles[f]
    face_edge = float(np.linalg.norm(tri - np.roll(tri, -1, axis=0), axis=1).max())
    flat = SupportPoint(q, "face", face_edge, 0.0), d, gap
    k = min(tol.MESH_SUPPORT_NEIGHBOURS, len(V))
    if k < 15:
        return flat
    frame = _frame(d)
    fit = _height_field(V, q, d, frame, k, mesh.size)
    if fit is None:
        return flat
    c, r = fit
    curved = np.abs(c[3:6]).max() * r > tol.MESH_SUPPORT_FIT_REL * mesh.size  # not a plane
    if not curved:
        return flat
    a, b = ((p - q) @ frame.T) / r
    h = float(_terms(a, b) @ c)
    ha, hb = float(_terms(a, b, 1, 0) @ c), float(_terms(a, b, 0, 1) @ c)
    normal = d - (ha * frame[0] + hb * frame[1]) / r
    normal /= np.linalg.norm(normal)
    on = q + r * (a * frame[0] + b * frame[1]) + h * d
    facet, facet_deg = _ring(mesh, int(np.argmin(np.linalg.norm(V - on, axis=1))), normal)
    return SupportPoint(on, "smooth", facet, facet_deg), normal, gap


def _feature(tied: int) -> str:
    return "vertex" if tied == 1 else "edge" if tied == 2 else "face"


def turn_symmetric(mesh: ObjectMesh, axis_point: ArrayLike, turns: int = 3) -> bool:
    """Whether turning ``mesh`` by 360/turns deg about the vertical line through
    ``axis_point`` maps its vertices onto its vertices (to ``MESH_SYMMETRY_REL`` of its
    size) and its faces onto its faces: the hand's fingers then meet it alike."""
    from scipy.spatial import cKDTree

    c = np.asarray(axis_point, dtype=float)
    phi = 2.0 * math.pi / turns
    R = np.array([[math.cos(phi), -math.sin(phi), 0.0], [math.sin(phi), math.cos(phi), 0.0]])
    R = np.vstack([R, [0.0, 0.0, 1.0]])
    V = mesh.vertices
    turned = c + (V - c) @ R.T
    dist, index = cKDTree(V).query(turned)
    if dist.max() > tol.MESH_SYMMETRY_REL * mesh.size:
        return False
    faces = {tuple(sorted(f)) for f in mesh.faces.tolist()}
    return all(tuple(sorted(f)) in faces for f in index[mesh.faces].tolist())
