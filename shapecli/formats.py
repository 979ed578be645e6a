"""Every export format, registered once: its flag, what it holds, the unit it is written in
and which designs it applies to. The exporters, the task file's ``export.formats``, the
``export`` command's flags and its report read this table.

Units: ``mesh`` formats (STL, 3MF) are written in millimetres unless ``--units`` says
otherwise (STL has no unit field and every slicer reads mm; 3MF declares its unit);
``design`` formats (SVG, DXF, STEP) carry the design's unit unless converted; ``metres``
formats (GLB, MJCF, URDF) are always in metres, their formats' own unit.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "ASSEMBLY_FORMATS",
    "FORMATS",
    "HAND_FORMATS",
    "MESH_UNITS",
    "PLANAR_FORMATS",
    "ExportFormat",
    "file_units",
    "format_units",
]

MESH_UNITS = "mm"


@dataclass(frozen=True)
class ExportFormat:
    """One format: ``key`` is its flag (``--stl``) and its name in a task's
    ``export.formats``; ``suffixes`` the file names it writes end in."""

    key: str
    title: str
    units: str  # "mesh", "design" or "metres" (see the module's docstring)
    suffixes: tuple[str, ...]
    planar: bool = True  # a planar part's NAME.SUFFIX
    assembly: bool = False  # a gripper's NAME-assembly.SUFFIX too
    hand: bool = True  # a hand design's (finger, assembly or drawing)
    robot: bool = False  # a model of the whole mechanism, for a simulator (not a task format)
    extra: str | None = None  # the optional install it needs


FORMATS: dict[str, ExportFormat] = {
    f.key: f
    for f in (
        ExportFormat("svg", "SVG outline in true units (a hand: the finger's drawing)", "design",
                     (".svg",), assembly=True),
        ExportFormat("dxf", "DXF outline on named layers (a hand: the finger's drawing)",
                     "design", (".dxf",), assembly=True),
        ExportFormat("stl", "Binary STL of the solid, millimetres unless --units", "mesh",
                     (".stl",), assembly=True),
        ExportFormat("3mf", "3MF of the solid, one named object per part, its unit declared",
                     "mesh", (".3mf",), assembly=True),
        ExportFormat("step", "STEP B-rep solid (needs shapecli[step])", "design", (".step",),
                     assembly=True, extra="step"),
        ExportFormat("glb", "glTF binary of every part, metres, +Y up (any viewer)", "metres",
                     (".glb",)),
        ExportFormat("mjcf", "MuJoCo model (NAME.xml) of the gripper or hand (needs "
                     "shapecli[sim])", "metres", (".xml",), robot=True, extra="sim"),
        ExportFormat("urdf", "URDF robot (NAME.urdf and NAME-meshes/)", "metres",
                     (".urdf",), robot=True),
    )
}  # fmt: skip

PLANAR_FORMATS = tuple(k for k, f in FORMATS.items() if f.planar and not f.robot)
ASSEMBLY_FORMATS = tuple(k for k, f in FORMATS.items() if f.assembly)
HAND_FORMATS = tuple(k for k, f in FORMATS.items() if f.hand and not f.robot)
_BY_SUFFIX = {s: f for f in FORMATS.values() for s in f.suffixes}
_METRES = "m"


def format_units(key: str, design_units: str, asked: str | None = None) -> str:
    """The unit format ``key``'s files are written in (``mm``, ``in`` or ``m``)."""
    kind = FORMATS[key].units
    if kind == "metres":
        return _METRES
    if kind == "mesh":
        return asked or MESH_UNITS
    return asked or design_units


def file_units(file_name: str, design_units: str, asked: str | None = None) -> str | None:
    """The unit an export file is written in, from its name; None for a file without
    lengths (design.json, a picture). A robot's mesh folder is in metres."""
    if "-meshes/" in file_name:
        return _METRES
    fmt = _BY_SUFFIX.get(file_name[file_name.rfind(".") :].lower())
    return None if fmt is None else format_units(fmt.key, design_units, asked)
