"""STL (binary) and 3MF of a part's solid: manifold3d extrusion, written through trimesh."""

from __future__ import annotations

import io

__all__ = ["to_stl", "to_3mf", "to_trimesh"]


def to_trimesh(part):
    """The part's solid as a trimesh.Trimesh (checked watertight with positive volume)."""
    import trimesh

    mesh = part.solid().to_mesh()
    tm = trimesh.Trimesh(vertices=mesh.vert_properties[:, :3], faces=mesh.tri_verts, process=False)
    if not tm.is_watertight or tm.volume <= 0:
        raise RuntimeError("the part's mesh is not a closed, positively oriented solid")
    return tm


def to_stl(part) -> bytes:
    return to_trimesh(part).export(file_type="stl")


def to_3mf(part) -> bytes:
    buffer = io.BytesIO()
    to_trimesh(part).export(buffer, file_type="3mf")
    data = buffer.getvalue()
    if not data:
        raise RuntimeError("trimesh wrote an empty 3MF (are networkx and lxml installed?)")
    return data
