"""A hand design's exports from its design file alone (issue "Spatial synthesis", file
contract): ``NAME.stl``, ``NAME.3mf`` and ``NAME.step`` finger 0 in W at t = 0 (one mesh for
all, so their volumes agree), ``NAME-assembly.stl`` the fingers and the palm, ``NAME.glb``
the same as a glTF scene (one node per part, metres), ``NAME-drawing.svg`` and ``.dxf`` the
finger's drawing (:mod:`shapecli.export.drawing`). The finger is rebuilt from the file's
surface spline (its own knots and coefficients), joint and part section, so ``shapecli
export`` and ``synth`` write the same bytes. The renders are
:func:`shapecli.plot.hand.render_files`'.
"""

from __future__ import annotations

from shapecli import tolerances as tol
from shapecli.errors import ExportError
from shapecli.export.drawing import drawing_dxf, drawing_svg, finger_views, scaled_views
from shapecli.export.glb import to_glb
from shapecli.export.step import to_step_mesh
from shapecli.export.units import UNIT_SCALE, has_ocp
from shapecli.geometry.finger_solid import finger_solid, hand_assembly, to_trimesh
from shapecli.geometry.surface import HeightSurface

__all__ = ["HAND_FORMATS", "hand_files"]

HAND_FORMATS = ("stl", "3mf", "step", "glb", "svg", "dxf")


def hand_files(design: dict, formats=("stl", "step"), units: str | None = None) -> dict:
    """{file name: bytes} of a hand design's exports (its JSON form; not design.json).

    ``stl`` also writes the assembly's STL, as synth always has. Raises
    :class:`~shapecli.errors.ExportError` for STEP without OCP installed.
    """
    import trimesh

    name = design["name"]
    to_units = units or design["units"]
    scale = UNIT_SCALE[(design["units"], to_units)]
    if "step" in formats and not has_ocp():
        raise ExportError(
            "STEP export needs OCP (Open CASCADE): pip install 'shapecli[step]' "
            "(it installs cadquery-ocp-novtk)"
        )
    surface = HeightSurface.from_dict(design["surface"])
    hand = design["hand"]
    solid = finger_solid(surface, design["mechanism"], hand["part"], tol.FINGER_MESH_GRID)
    finger = to_trimesh(solid)
    finger.apply_scale(scale)
    parts = [to_trimesh(p) for p in hand_assembly(solid, hand)]
    for part in parts:
        part.apply_scale(scale)
    files = {}
    if "stl" in formats:
        files[f"{name}.stl"] = finger.export(file_type="stl")
    if "3mf" in formats:
        files[f"{name}.3mf"] = finger.export(file_type="3mf")
    if "step" in formats:
        files[f"{name}.step"] = to_step_mesh(finger.vertices, finger.faces, name, to_units)
    if "stl" in formats:
        files[f"{name}-assembly.stl"] = trimesh.util.concatenate(parts).export(file_type="stl")
    if "svg" in formats or "dxf" in formats:
        views = finger_views(design, solid)
        if scale != 1.0:
            views = scaled_views(views, scale)
        if "svg" in formats:
            files[f"{name}-drawing.svg"] = drawing_svg(views, name, to_units).encode()
        if "dxf" in formats:
            files[f"{name}-drawing.dxf"] = drawing_dxf(views, name, to_units).encode()
    if "glb" in formats:
        names = [f"finger-{k}" for k in range(len(parts) - 1)] + ["palm"]
        files[f"{name}.glb"] = to_glb(
            list(zip(names, ((p.vertices, p.faces) for p in parts), strict=True)), to_units
        )
    return files
