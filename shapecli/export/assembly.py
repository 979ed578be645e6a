"""The whole gripper as exported files: finger 0, its mirror image and the palm, at t = 0.

``NAME.FORMAT`` stays the one part a maker cuts or prints; ``NAME-assembly.FORMAT`` places
every part of the gripper in the workspace frame W at t = 0 (docs/conventions.md §4): SVG and
DXF with one group or layer per part, STL and 3MF with one closed body per part (named
``finger-0``, ``finger-1``, ``palm``), STEP with one solid per part.
"""

from __future__ import annotations

import numpy as np

from shapecli.export.dxf import INSUNITS, write_dxf
from shapecli.export.mesh import to_trimesh
from shapecli.export.step import to_step_assembly
from shapecli.export.svg import to_svg_assembly
from shapecli.export.threemf import to_3mf_objects
from shapecli.export.units import UNIT_SCALE
from shapecli.formats import ASSEMBLY_FORMATS
from shapecli.geometry.gripper import GripperLayout
from shapecli.geometry.part import Part
from shapecli.geometry.sweep import assembly_palm
from shapecli.targets.objects import mirror_point

__all__ = ["assembly_bytes", "assembly_parts", "has_assembly"]


def has_assembly(gripper: GripperLayout | None) -> bool:
    """Whether the gripper has more than its one part (a second finger or a palm)."""
    return gripper is not None and gripper.has_assembly


def _part_from_polygons(polygons, working_edge, joint, bore, thickness, hub=0.0) -> Part:
    import manifold3d

    section = manifold3d.CrossSection([p.tolist() for p in polygons], manifold3d.FillRule.EvenOdd)
    return Part(
        polygons=[np.asarray(p, dtype=float) for p in section.to_polygons()],
        working_edge=working_edge,
        joint=joint,
        bore_radius=bore,
        thickness=thickness,
        area=float(section.area()),
        cross_section=section,
        hub_radius=hub,
    )


def assembly_parts(gripper: GripperLayout | None, finger: Part) -> list[tuple[str, Part]]:
    """(name, Part) for every part of the gripper (its layout in the part's units):
    ``finger-0``, ``finger-1``, ``palm``."""
    axis = 0.0 if gripper is None else gripper.axis_x
    parts = [("finger-0", finger)]
    if gripper is not None and gripper.mirrored:
        mirrored = [mirror_point(p, axis)[::-1] for p in finger.polygons]
        parts.append(
            (
                "finger-1",
                _part_from_polygons(
                    mirrored,
                    mirror_point(finger.working_edge, axis),
                    None if finger.joint is None else mirror_point(finger.joint, axis),
                    finger.bore_radius,
                    finger.thickness,
                    finger.hub_radius,
                ),
            )
        )
    # the palm; an unbounded one (the ground) as wide as the fingers reach, and a bit
    rect = assembly_palm(gripper, [p for _, part in parts for p in part.polygons])
    if rect is not None:
        parts.append(
            ("palm", _part_from_polygons([rect], rect[2:4][::-1], None, 0.0, finger.thickness))
        )
    return parts


def assembly_bytes(parts, fmt: str, name: str, units: str, to_units: str | None = None) -> bytes:
    """One assembly file's bytes: the parts are in ``units``; STL and 3MF are written in
    ``to_units`` (default ``units``), the 3MF with one object per part, named as the part."""
    if fmt == "svg":
        return to_svg_assembly(parts, name, units).encode()
    if fmt == "dxf":
        return _dxf(parts, units).encode()
    if fmt == "step":
        return to_step_assembly(parts, name, units)
    to_units = to_units or units
    meshes = [to_trimesh(part, UNIT_SCALE[(units, to_units)]) for _, part in parts]
    if fmt == "stl":
        import trimesh

        return trimesh.util.concatenate(meshes).export(file_type="stl")
    if fmt == "3mf":
        pairs = zip(parts, meshes, strict=True)
        objects = [(label, m.vertices, m.faces) for (label, _), m in pairs]
        return to_3mf_objects(objects, to_units, f"{name} assembly")
    raise ValueError(f"no assembly export for {fmt!r}; expected one of {ASSEMBLY_FORMATS}")


def _dxf(parts, units: str) -> str:
    import ezdxf

    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = INSUNITS[units]
    doc.header["$MEASUREMENT"] = 1 if units == "mm" else 0
    msp = doc.modelspace()
    for k, (label, part) in enumerate(parts):
        layer = label.upper().replace("-", "_")
        doc.layers.add(layer, color=k + 1)
        for poly in part.polygons:
            msp.add_lwpolyline(poly.tolist(), close=True, dxfattribs={"layer": layer})
    return write_dxf(doc)
