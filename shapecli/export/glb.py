"""glTF binary (GLB) of an assembly: one named node per part, in metres (glTF's unit), so
any glTF viewer or Blender shows the gripper at its true size."""

from __future__ import annotations

import io

import numpy as np

from shapecli.errors import ExportError
from shapecli.export.units import METRES

__all__ = ["first_contact_of", "to_glb"]


def first_contact_of(design: dict, index: int) -> dict:
    """The design file's first-contact record of object ``index`` (for a closed scene)."""
    checks = design.get("checks", {}).get("first_contact", [])
    if not checks:
        raise ExportError("closed_on: the design has no objects (no targets) to close on")
    if not 0 <= index < len(checks):
        raise ExportError(
            f"closed_on: {index} is not an object of this design; expected 0 .. "
            f"{len(checks) - 1} (its checks.first_contact)"
        )
    return checks[index]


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
