"""The whole gripper as exported files: finger 0, its mirror image and the palm, at t = 0.

(Issue "Grasp targets": "every export and plot shows the assembly".) ``NAME.FORMAT`` stays
the one part a maker cuts or prints; ``NAME-assembly.FORMAT`` places every part of the
gripper in the workspace frame W at t = 0 (DESIGN.md §4): SVG and DXF with one group or
layer per part, STL and 3MF with one closed body per part, STEP with one solid per part.
"""

from __future__ import annotations

import io

import numpy as np

from shapecli.export.dxf import INSUNITS
from shapecli.export.mesh import to_trimesh
from shapecli.export.step import to_step_assembly
from shapecli.export.svg import to_svg_assembly
from shapecli.geometry.part import Part
from shapecli.geometry.sweep import assembly_palm
from shapecli.targets.objects import mirror_point

__all__ = ["ASSEMBLY_FORMATS", "assembly_bytes", "assembly_parts", "has_assembly"]

ASSEMBLY_FORMATS = ("svg", "dxf", "stl", "3mf", "step")


def has_assembly(design: dict) -> bool:
    """Whether the design describes more than its one part (a second finger or a palm)."""
    gripper = design.get("gripper") or {}
    return gripper.get("fingers", 1) == 2 or bool(gripper.get("palm"))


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


def assembly_parts(design: dict, finger: Part) -> list[tuple[str, Part]]:
    """(name, Part) for every part of the gripper: ``finger-0``, ``finger-1``, ``palm``."""
    gripper = design.get("gripper") or {}
    axis = float(gripper.get("axis_x", 0.0))
    parts = [("finger-0", finger)]
    if gripper.get("fingers", 1) == 2:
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


def assembly_bytes(parts, fmt: str, name: str, units: str) -> bytes:
    """One assembly file's bytes."""
    if fmt == "svg":
        return to_svg_assembly(parts, name, units).encode()
    if fmt == "dxf":
        return _dxf(parts, units).encode()
    if fmt == "step":
        return to_step_assembly(parts, name, units)
    meshes = [_mesh(part) for _, part in parts]
    if fmt == "stl":
        import trimesh

        return trimesh.util.concatenate(meshes).export(file_type="stl")
    if fmt == "3mf":
        import trimesh

        scene = trimesh.Scene()
        for (label, _), mesh in zip(parts, meshes, strict=True):
            scene.add_geometry(mesh, node_name=label, geom_name=label)
        buffer = io.BytesIO()
        scene.export(buffer, file_type="3mf")
        return buffer.getvalue()
    raise ValueError(f"no assembly export for {fmt!r}; expected one of {ASSEMBLY_FORMATS}")


def _mesh(part: Part):

    return to_trimesh(part)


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
    stream = io.StringIO()
    doc.write(stream)
    return stream.getvalue()
