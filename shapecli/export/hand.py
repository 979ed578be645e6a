"""Every file a hand design exports, in memory (issue "Spatial synthesis", file contract):
``NAME.stl`` and ``NAME.step`` finger 0 in W at t = 0 (one mesh for both, so their volumes
agree; STEP when OCP is installed), ``NAME-assembly.stl`` the three fingers and the palm.
The renders are :func:`shapecli.plot.hand.render_files`'; the app writes both atomically."""

from __future__ import annotations

from importlib.util import find_spec

from shapecli import tolerances as tol
from shapecli.export.step import to_step_mesh
from shapecli.geometry.finger_solid import finger_solid, hand_assembly, to_trimesh

__all__ = ["hand_files"]


def hand_files(task, design, design_dict: dict) -> dict[str, bytes]:
    """{file name: bytes} of a hand design's exports (not design.json)."""
    import trimesh

    solid = finger_solid(
        design.surface, design_dict["mechanism"], design.hand["part"], tol.FINGER_MESH_GRID
    )
    finger = to_trimesh(solid)
    files = {f"{task.name}.stl": finger.export(file_type="stl")}
    if find_spec("OCP") is not None:  # OCP is the optional `step` extra: the STL is complete
        files[f"{task.name}.step"] = to_step_mesh(
            finger.vertices, finger.faces, task.name, design.units
        )
    assembly = trimesh.util.concatenate([to_trimesh(p) for p in hand_assembly(solid, design.hand)])
    files[f"{task.name}-assembly.stl"] = assembly.export(file_type="stl")
    return files
