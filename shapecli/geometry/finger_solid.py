"""The spatial finger as a solid, and the hand assembly.

The working surface x = F(y, z) (in W at t = 0) is thickened inwards along -n by the part's
thickness (less where the surface is more sharply convex: :func:`back_offsets`) into a
closed slab (front grid, back grid, four side strips: watertight and
consistently wound by construction) on :func:`finger_grid` (uniform across, rows along the
finger where its chords need them: :func:`mesh_rows`), and joined to a hub on the joint axis
by the convex hull of the hub and the slab's proximal edge. manifold3d's booleans keep the
union a valid 2-manifold; its status and volume are checked. The hand assembly places the
finger at the three azimuths and adds the palm disk below z = 0.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.errors import ShapeError

__all__ = [
    "back_offsets",
    "finger_grid",
    "finger_solid",
    "hand_assembly",
    "hub_solid",
    "mesh_rows",
    "to_trimesh",
    "web_rim",
]

# segments of the hub and palm circles (1.5e-4 of the radius from a true circle)
CIRCLE_SEGMENTS = 128
# the web's rim lies this share of the thickness inside the slab's front and back
WEB_RIM_INSET = 0.05


def mesh_rows(surface, ny: int, nz: int) -> NDArray[np.float64]:
    """The mesh's rows along the finger (heights z, increasing): ``nz`` uniform rows, the
    outline's kinks (the taper's ends: rows that miss them cut its corners) and, where the
    chord between two rows sags from the surface by more than ``FINGER_MESH_SAG_REL`` of
    the outline's length at any of the ``ny`` points across, their midpoint, until none
    does (a sharp bend between uniform rows, as the MLab finger's knuckle)."""
    y0, y1, z0, z1 = surface.outline
    kinks = [] if surface.taper is None else [v for v in surface.taper[:2] if z0 < v < z1]
    uniform = np.linspace(z0, z1, nz)
    apart = [np.all(np.abs(z - np.asarray(kinks)) > 1e-9 * (z1 - z0)) for z in uniform]
    rows = np.sort(np.r_[uniform[apart], kinks])  # a row on a kink is the kink
    c, s = 0.5 * (y0 + y1), np.linspace(-1.0, 1.0, ny)[:, None]
    bar = tol.FINGER_MESH_SAG_REL * (z1 - z0)

    def at(z):  # the grid's points across at heights z: (ny, len(z), 3)
        return surface.point(c + s * surface.half_width(z), np.broadcast_to(z, (ny, len(z))))

    for _ in range(tol.FINGER_MESH_SAG_SPLITS):
        a, b = rows[:-1], rows[1:]
        m = 0.5 * (a + b)
        # the surface's point half way from the chord's midpoint
        sag = np.linalg.norm(at(m) - 0.5 * (at(a) + at(b)), axis=-1).max(axis=0)
        if not np.any(sag > bar):
            break
        rows = np.sort(np.r_[rows, m[sag > bar]])
    return rows


def finger_grid(surface, ny: int, nz: int) -> tuple[NDArray, NDArray]:
    """The mesh's vertices on the working surface (ny, rows, 3) and their normals:
    uniform across the outline at each of :func:`mesh_rows`."""
    y0, y1, _, _ = surface.outline
    S, Z = np.meshgrid(np.linspace(-1.0, 1.0, ny), mesh_rows(surface, ny, nz), indexing="ij")
    Y = 0.5 * (y0 + y1) + S * surface.half_width(Z)
    return surface.point(Y, Z), surface.normal(Y, Z)


def back_offsets(surface, front: NDArray, thickness: float) -> NDArray[np.float64]:
    """How far behind each front vertex (ny, nz, 3) the slab's back lies: the part's
    thickness, or less where the surface is sharply convex towards the palm, so that the
    back never passes a centre of curvature (an offset beyond it folds the back onto
    itself). Each cross-section (fixed z) keeps one thickness, at most
    ``FINGER_OFFSET_SHARE`` of the smallest convex radius across it and along the finger
    there (a thickness varying across the section would tilt its back and fold it anyway),
    and the thickness changes along the finger at most ``FINGER_OFFSET_SLOPE`` per unit
    length (a sharp dip would spike the back)."""
    y, z = front[..., 1], front[..., 2]
    fy, fz = surface._eval(y, z, dy=1), surface._eval(y, z, dz=1)
    across = surface._eval(y, z, dy=2) / (1.0 + fy**2) ** 1.5
    along = surface._eval(y, z, dz=2) / (1.0 + fz**2) ** 1.5
    convex = np.max(np.maximum(across, along), axis=0)  # per cross-section
    limit = np.minimum(thickness, tol.FINGER_OFFSET_SHARE / np.maximum(convex, 1e-300))
    # the largest offset under the limit that changes at most FINGER_OFFSET_SLOPE per unit
    # along the finger (each section's z: the grid is uniform across at each z)
    zs = z[0]
    envelope = np.min(limit[None, :] + tol.FINGER_OFFSET_SLOPE * np.abs(zs[:, None] - zs), axis=1)
    return np.broadcast_to(envelope, y.shape)


def _slab(surface, thickness: float, grid: tuple[int, int]):
    import manifold3d

    front, normals = finger_grid(surface, *grid)
    back = front - back_offsets(surface, front, thickness)[..., None] * normals
    ny, nz = front.shape[:2]
    idx = np.arange(ny * nz).reshape(ny, nz)
    off = ny * nz
    faces = []

    def quads(a, b, c, d):  # two triangles a-b-c, a-c-d
        faces.append(np.stack([a, b, c], 1))
        faces.append(np.stack([a, c, d], 1))

    i00, i10 = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    i11, i01 = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    quads(i00, i01, i11, i10)  # front, facing the working side
    quads(i00 + off, i10 + off, i11 + off, i01 + off)  # back, the other way
    # the rim, in order: each side quad as four triangles round its centre, so that the
    # strip keeps to the ruled side between the front's and back's edges where the quad is
    # twisted (two triangles leave a quarter of the twist; four, a sixteenth)
    grid = np.concatenate([front.reshape(-1, 3), back.reshape(-1, 3)])
    centres = []
    for edge in (idx[0, :], idx[:, -1], idx[-1, ::-1], idx[::-1, 0]):
        a, b = edge[:-1], edge[1:]
        c = 2 * off + sum(len(x) for x in centres) + np.arange(len(a))
        centres.append(0.25 * (grid[a] + grid[a + off] + grid[b + off] + grid[b]))
        for p, q in ((a, a + off), (a + off, b + off), (b + off, b), (b, a)):
            faces.append(np.stack([p, q, c], 1))
    tri = np.concatenate(faces)
    verts = np.concatenate([grid, *centres])
    mesh = manifold3d.Mesh(
        vert_properties=verts.astype(np.float32), tri_verts=tri.astype(np.uint32)
    )
    slab = manifold3d.Manifold(mesh)
    if slab.status() != manifold3d.Error.NoError or slab.volume() <= 0:
        # wound the other way round: flip every triangle
        mesh = manifold3d.Mesh(
            vert_properties=verts.astype(np.float32), tri_verts=tri[:, ::-1].astype(np.uint32)
        )
        slab = manifold3d.Manifold(mesh)
    if slab.status() != manifold3d.Error.NoError or slab.volume() <= 0:
        raise ShapeError(
            f"hand.part.thickness: the thickened surface is not a solid ({slab.status()})"
        )
    return slab, front, normals, back


def hub_solid(surface, mechanism_model: dict, part: dict):
    """The hub: a cylinder of ``CIRCLE_SEGMENTS`` sides on the joint axis, centred on the
    joint, as wide as the outline."""
    import manifold3d

    point = np.asarray(mechanism_model["point"], dtype=float)
    axis = np.asarray(mechanism_model["axis"], dtype=float)
    axis /= np.linalg.norm(axis)
    width = surface.outline[1] - surface.outline[0]
    r = float(part["hub_radius"])
    hub = manifold3d.Manifold.cylinder(width, r, r, CIRCLE_SEGMENTS, True)
    # the cylinder runs along z: turn z onto the joint axis, then move it to the joint
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, axis)
    c = float(z @ axis)
    if np.linalg.norm(v) < 1e-12:
        R = np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    else:
        K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
        R = np.eye(3) + K + K @ K / (1 + c)
    T = np.hstack([R, point[:, None]])
    return hub.transform(T.tolist())


def web_rim(front: NDArray, normals: NDArray, back: NDArray, thickness: float) -> NDArray:
    """The slab's points the web's hull takes (with the hub's): a section a few rows in
    from its proximal end, pulled in from its sides and faces by ``WEB_RIM_INSET`` of the
    thickness, so that no face of the hull coincides with one of the slab's (coincident
    faces leave slivers in the union)."""
    inset = WEB_RIM_INSET * thickness
    row = min(3, front.shape[1] - 1)
    keep = slice(1, -1)
    return np.concatenate(
        [
            front[keep, row, :] - inset * normals[keep, row, :],
            back[keep, row, :] + inset * normals[keep, row, :],
        ]
    )


def finger_solid(surface, mechanism_model: dict, part: dict, grid=(41, 201)):
    """Finger 0 as a manifold3d solid in W at t = 0: the slab (on :func:`finger_grid`) and
    the web, the hull of the hub and :func:`web_rim`."""
    import manifold3d

    thickness = float(part["thickness"])
    slab, front, normals, back = _slab(surface, thickness, grid)
    hub = hub_solid(surface, mechanism_model, part)
    web = manifold3d.Manifold.hull_points(web_rim(front, normals, back, thickness).tolist())
    web = (web + hub).hull()
    solid = slab + web
    if solid.status() != manifold3d.Error.NoError or solid.volume() <= 0:
        raise ShapeError(f"hand.part: the finger solid is not valid ({solid.status()})")
    return solid


def hand_assembly(finger, hand: dict):
    """Three fingers at 0, 120, 240 deg about z and the palm disk (top face z = 0).
    ``finger``: finger 0's solid, or one per finger (each as finger 0, before its turn)."""
    import manifold3d

    parts = []
    for k in range(int(hand.get("fingers", 3))):
        phi = 2 * math.pi * k / 3
        c, s = math.cos(phi), math.sin(phi)
        own = finger[k] if isinstance(finger, list | tuple) else finger
        parts.append(own.transform([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0]]))
    th = float(hand["part"]["palm_thickness"])
    palm = manifold3d.Manifold.cylinder(th, float(hand["palm_radius"]), -1.0, CIRCLE_SEGMENTS)
    parts.append(palm.translate((0.0, 0.0, -th)))
    return parts


def to_trimesh(solid):
    import trimesh

    mesh = solid.to_mesh()
    return trimesh.Trimesh(
        vertices=mesh.vert_properties[:, :3], faces=mesh.tri_verts, process=False
    )
