"""glTF binary (GLB) of an assembly: one named node per part in glTF's own frame, metres
and +Y up, so that any glTF viewer or Blender shows the gripper at its true size, standing.

A planar design's workspace W has the palm below the fingers along +y already; a hand's W
is Z-up (the palm in z = 0, the fingers rising along +z) and is turned x -> x, z -> y,
y -> -z. Each mesh is split along its creases (faces meeting at more than
``CREASE_DEG``) and carries vertex normals, so flat faces render flat and the working
surface smooth, and each part has a plain PBR material (glTF's default renders black in
some viewers).
"""

from __future__ import annotations

import io

import numpy as np

from shapecli.design.file import DesignFile
from shapecli.design.records import ContactRecord
from shapecli.errors import ExportError
from shapecli.export.units import METRES

__all__ = ["CREASE_DEG", "Y_UP_FROM_Z_UP", "first_contact_of", "to_glb"]

# faces meeting at more than this are shaded as separate (a plate's edges, a hub's rim);
# the working surface's facets meet at ~1 deg on the shipped finger
CREASE_DEG = 30.0
# (x, y, z) of a Z-up frame -> glTF's Y-up (a right-handed turn of -90 deg about x)
Y_UP_FROM_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
# base colours (linear RGBA): fingers, palm, the object a scene is closed on
_COLOURS = {
    "finger": [0.55, 0.62, 0.72, 1.0],
    "palm": [0.25, 0.25, 0.28, 1.0],
    "object": [0.90, 0.45, 0.10, 1.0],
}


def first_contact_of(design: DesignFile, index: int) -> ContactRecord:
    """The design file's first-contact record of object ``index`` (for a closed scene)."""
    checks = design.contacts
    if not checks:
        raise ExportError("closed_on: the design has no objects (no targets) to close on")
    if not 0 <= index < len(checks):
        raise ExportError(
            f"closed_on: {index} is not an object of this design; expected 0 .. "
            f"{len(checks) - 1} (its checks.first_contact)"
        )
    return checks[index]


def _material(label: str):
    from trimesh.visual.material import PBRMaterial

    kind = "palm" if label == "palm" else "object" if label == "object" else "finger"
    return PBRMaterial(
        name=kind, baseColorFactor=_COLOURS[kind], metallicFactor=0.0, roughnessFactor=0.7
    )


def _shaded(vertices: np.ndarray, faces: np.ndarray):
    """The mesh with its vertices split along creases, and area-weighted vertex normals."""
    import trimesh
    from trimesh.graph import smooth_shade

    mesh = trimesh.Trimesh(vertices, faces, process=False)
    split = smooth_shade(mesh, angle=np.radians(CREASE_DEG), facet_minarea=None)
    return trimesh.Trimesh(
        split.vertices, split.faces, vertex_normals=_filled(split), process=False
    )


def _filled(mesh) -> np.ndarray:
    """The mesh's vertex normals, where trimesh gives none (a vertex only on sliver faces,
    whose cross product in metres is below trimesh's zero: a few on a finger's tip edge)
    the sum of its faces' cross products, normalised (a unit vector wherever the faces give
    a direction: all but exactly degenerate ones)."""
    normals = np.array(mesh.vertex_normals, dtype=float)
    empty = np.linalg.norm(normals, axis=1) < 0.5
    if not empty.any():
        return normals
    v, f = np.asarray(mesh.vertices, float), np.asarray(mesh.faces)
    cross = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    summed = np.zeros_like(v)
    for corner in range(3):
        np.add.at(summed, f[:, corner], cross)
    length = np.linalg.norm(summed[empty], axis=1)
    normals[empty] = summed[empty] / np.where(length > 0, length, 1.0)[:, None]
    return normals


def to_glb(parts, units: str, z_up: bool = False) -> bytes:
    """``parts``: (name, (vertices (n, 3), faces (m, 3))) in ``units``, in a frame with +y
    up (``z_up``: +z up, turned to glTF's +y); GLB bytes in metres, with normals."""
    import trimesh
    from trimesh.visual import TextureVisuals

    turn = Y_UP_FROM_Z_UP if z_up else np.eye(3)
    scene = trimesh.Scene()
    for label, (vertices, faces) in parts:
        points = (np.asarray(vertices, dtype=float) * METRES[units]) @ turn.T
        mesh = _shaded(points, np.asarray(faces))
        mesh.visual = TextureVisuals(material=_material(label))
        scene.add_geometry(mesh, node_name=label, geom_name=label)
    buffer = io.BytesIO()
    scene.export(buffer, file_type="glb", include_normals=True)
    return buffer.getvalue()
