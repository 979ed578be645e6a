"""glTF binary (GLB) of an assembly: one named node per part, in metres (glTF's unit), so
any glTF viewer or Blender shows the gripper at its true size."""

from __future__ import annotations

import io

import numpy as np

from shapecli.export.units import METRES

__all__ = ["to_glb"]


def to_glb(parts, units: str) -> bytes:
    """``parts``: (name, (vertices (n, 3), faces (m, 3))) in ``units``; GLB bytes."""
    import trimesh

    scene = trimesh.Scene()
    for label, (vertices, faces) in parts:
        mesh = trimesh.Trimesh(
            np.asarray(vertices, dtype=float) * METRES[units], np.asarray(faces), process=False
        )
        scene.add_geometry(mesh, node_name=label, geom_name=label)
    buffer = io.BytesIO()
    scene.export(buffer, file_type="glb")
    return buffer.getvalue()
