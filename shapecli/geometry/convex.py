"""A planar part's outline cut into convex pieces (a simulator
collides each mesh by its convex hull, so a concave finger plate is given as convex parts
that cover it exactly and never fill its working edge's concavity).

The outline is triangulated (manifold3d's, holes included) and neighbouring triangles are
merged while the union stays convex (Hertel and Mehlhorn: at most four times the fewest
convex pieces).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["convex_pieces"]


def convex_pieces(polygons: list[NDArray], slack: float = 1e-12) -> list[NDArray]:
    """Convex polygons (each (m, 2), counter-clockwise) whose union is the region of
    ``polygons`` (outer contours and holes, even-odd), overlapping only on their edges.
    A corner turning clockwise by less than ``slack`` x the edges' lengths counts as
    straight."""
    import manifold3d

    section = manifold3d.CrossSection(
        [np.asarray(p, dtype=float).tolist() for p in polygons], manifold3d.FillRule.EvenOdd
    )
    mesh = manifold3d.Manifold.extrude(section, 1.0).to_mesh()
    verts = _given(np.asarray(mesh.vert_properties[:, :2], dtype=float), polygons)
    z = np.asarray(mesh.vert_properties[:, 2], dtype=float)
    tris = np.asarray(mesh.tri_verts, dtype=np.int64)
    top = tris[np.all(z[tris] > 0.5, axis=1)]  # the top face: counter-clockwise from +z
    pieces = {k: [int(v) for v in tri] for k, tri in enumerate(top)}
    owner = {}
    for k, ring in pieces.items():
        for a, b in zip(ring, ring[1:] + ring[:1], strict=True):
            owner[(a, b)] = k
    for a, b in sorted(owner):
        first, second = owner.get((a, b)), owner.get((b, a))
        if first is None or second is None or first == second:
            continue
        merged = _joined(pieces[first], pieces[second], a, b)
        if not (_convex_at(verts, merged, a, slack) and _convex_at(verts, merged, b, slack)):
            continue
        del owner[(a, b)], owner[(b, a)]
        for u, v in zip(merged, merged[1:] + merged[:1], strict=True):
            owner[(u, v)] = first
        pieces[first] = merged
        del pieces[second]
    return [verts[ring] for ring in pieces.values()]


def _given(verts: NDArray, polygons: list[NDArray]) -> NDArray:
    """The triangulation's vertices (manifold3d keeps float32) as the given float64
    corners they are."""
    from scipy.spatial import cKDTree

    corners = np.concatenate([np.asarray(p, dtype=float) for p in polygons])
    _, k = cKDTree(corners).query(verts)
    return corners[k]


def _joined(first: list, second: list, a: int, b: int) -> list:
    """The ring of two counter-clockwise rings sharing edge a -> b (of ``first``)."""
    i, j = first.index(a), second.index(b)
    ours = first[i + 1 :] + first[: i + 1]  # b ... a
    theirs = second[j + 1 :] + second[: j + 1]  # a ... b
    return ours + theirs[1:-1]


def _convex_at(verts: NDArray, ring: list, v: int, slack: float) -> bool:
    """Whether ``ring`` turns counter-clockwise (or goes straight) at vertex ``v``."""
    k = ring.index(v)
    p, q, r = verts[ring[k - 1]], verts[v], verts[ring[(k + 1) % len(ring)]]
    u, w = q - p, r - q
    cross = u[0] * w[1] - u[1] * w[0]
    return cross >= -slack * float(np.linalg.norm(u) * np.linalg.norm(w))
