"""Length units of the exports, and whether the optional STEP writer (OCP) is installed."""

from __future__ import annotations

from importlib.util import find_spec

from shapecli.geometry.units import METRES, UNIT_SCALE

__all__ = ["MESH_FORMATS", "MESH_UNITS", "METRES", "UNIT_SCALE", "file_units", "has_ocp"]

# STL has no unit and slicers read it as millimetres: mesh files are written in millimetres
# unless `--units` asks otherwise (3MF says its unit, and follows the same default so that
# the two agree)
MESH_UNITS = "mm"
MESH_FORMATS = ("stl", "3mf")
# files whose format fixes the unit: glTF and MuJoCo's and URDF's models are in metres
_METRE_SUFFIXES = (".glb", ".xml", ".urdf")


def file_units(file_name: str, design_units: str, asked: str | None = None) -> str | None:
    """The length unit an export file is written in (``mm``, ``in`` or ``m``), from its
    name; None for a file without lengths (design.json, a picture)."""
    suffix = file_name[file_name.rfind(".") :].lower()
    if suffix in _METRE_SUFFIXES or "-meshes/" in file_name:
        return "m"
    if suffix in (".stl", ".3mf"):
        return asked or MESH_UNITS
    if suffix in (".svg", ".dxf", ".step"):
        return asked or design_units
    return None


def has_ocp() -> bool:
    """OCP is the optional ``step`` extra; without it the other formats are complete."""
    return find_spec("OCP") is not None
