"""STL (binary) and 3MF of a part's solid: manifold3d extrusion, as a trimesh.

STL carries no unit and every slicer reads it as millimetres, so the exports write meshes
in millimetres unless asked otherwise (:data:`~shapecli.export.units.MESH_UNITS`); 3MF
declares the unit its coordinates are in (:mod:`shapecli.export.threemf`).
"""

from __future__ import annotations

from shapecli.export.threemf import to_3mf_objects

__all__ = ["to_stl", "to_3mf", "to_trimesh"]


def to_trimesh(part, scale: float = 1.0):
    """The part's solid as a trimesh.Trimesh (checked watertight with positive volume), its
    coordinates times ``scale`` (a unit conversion)."""
    import trimesh

    mesh = part.solid().to_mesh()
    tm = trimesh.Trimesh(
        vertices=mesh.vert_properties[:, :3] * scale, faces=mesh.tri_verts, process=False
    )
    if not tm.is_watertight or tm.volume <= 0:
        raise RuntimeError("the part's mesh is not a closed, positively oriented solid")
    return tm


def to_stl(part, scale: float = 1.0) -> bytes:
    return to_trimesh(part, scale).export(file_type="stl")


def to_3mf(part, label: str, units: str, scale: float = 1.0) -> bytes:
    """One part as a 3MF object named ``label``, in ``units`` (the part's times ``scale``)."""
    mesh = to_trimesh(part, scale)
    return to_3mf_objects([(label, mesh.vertices, mesh.faces)], units, label)
