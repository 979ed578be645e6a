"""Exporters: a planar design's part as SVG, DXF, STL, 3MF and STEP (issue "Exports").

Pure functions from a :class:`~shapecli.geometry.part.Part` to bytes or text; the CLI writes
them with :func:`shapecli.app.files.write_atomic`. ``EXPORTERS`` maps a format to its function.
"""

from __future__ import annotations

from importlib.util import find_spec
from itertools import pairwise

import numpy as np

from shapecli import tolerances as tol
from shapecli.export.assembly import (
    ASSEMBLY_FORMATS,
    assembly_bytes,
    assembly_parts,
    has_assembly,
)
from shapecli.export.dxf import to_dxf
from shapecli.export.mesh import to_3mf, to_stl
from shapecli.export.step import to_step
from shapecli.export.svg import to_svg
from shapecli.geometry.part import Part, PartError, build_part

__all__ = [
    "EXPORTERS",
    "Part",
    "PartError",
    "build_part",
    "export_bytes",
    "export_files",
    "family_annotations",
    "part_for_design",
]

# inches and millimetres: 1 in = 25.4 mm exactly
UNIT_SCALE = {("mm", "mm"): 1.0, ("in", "in"): 1.0, ("in", "mm"): 25.4, ("mm", "in"): 1 / 25.4}


def _svg(part, name, units, annotations=()):

    return to_svg(part, name, units, annotations).encode()


def _dxf(part, name, units):

    return to_dxf(part, name, units).encode()


def _stl(part, name, units):

    return to_stl(part)


def _3mf(part, name, units):

    return to_3mf(part)


def _step(part, name, units):
    if find_spec("OCP") is None:  # OCP is the optional `step` extra
        raise PartError(
            "formats",
            "STEP export needs OCP (Open CASCADE): pip install 'shapecli[step]' "
            "(it installs cadquery-ocp-novtk)",
        )
    return to_step(part, name, units)


EXPORTERS = {"svg": _svg, "dxf": _dxf, "stl": _stl, "3mf": _3mf, "step": _step}


def part_for_design(design: dict, part_model, units: str | None = None) -> tuple[Part, str]:
    """Build the part of a design (its JSON form), optionally converted to other units.

    Returns the part and the units it is in.
    """
    segments = design["profile"].get("segments", [])
    # pieces joined by bridges share their junction points: one contiguous working edge
    joined = all(b["start"] == a["stop"] - 1 for a, b in pairwise(segments))
    if not joined:
        raise PartError(
            "segments",
            f"the design's {len(segments)} profile segments are not joined end to end; "
            "expected one working edge (families joined by bridges)",
        )
    from_units = design["units"]
    to_units = units or from_units
    scale = UNIT_SCALE[(from_units, to_units)]
    points = np.asarray(design["profile"]["points"], dtype=float) * scale
    normals = np.asarray(design["profile"]["normals"], dtype=float)
    mech = design["mechanism"]
    joint = np.asarray(mech["center"], dtype=float) * scale if mech["type"] == "revolute" else None
    scaled = part_model.replace(
        **{
            k: getattr(part_model, k) * scale
            for k in (
                "thickness",
                "back_offset",
                "hub_radius",
                "bore_diameter",
                "flange_length",
                "flange_width",
            )
        }
    )
    extent = float(np.max(np.ptp(points, axis=0)))
    return build_part(points, normals, scaled, joint, extent), to_units


def export_files(
    design: dict, part_model, formats, units: str | None = None, annotate: bool = False
) -> dict[str, bytes]:
    """Every requested export of a design (its JSON form), as {file name: bytes}."""

    part, part_units = part_for_design(design, part_model, units)
    notes = family_annotations(design, part_units) if annotate else ()
    name = design["name"]
    files = {f"{name}.{fmt}": export_bytes(part, fmt, name, part_units, notes) for fmt in formats}
    if has_assembly(design):
        scaled = dict(design)
        if design.get("gripper"):
            scaled["gripper"] = _scaled_gripper(
                design["gripper"], UNIT_SCALE[(design["units"], part_units)]
            )
        parts = assembly_parts(scaled, part)
        for fmt in formats:
            if fmt in ASSEMBLY_FORMATS:
                files[f"{name}-assembly.{fmt}"] = assembly_bytes(parts, fmt, name, part_units)
    return files


def _scaled_gripper(gripper: dict, scale: float) -> dict:
    """The gripper section's lengths in the export's units."""
    out = dict(gripper, axis_x=gripper.get("axis_x", 0.0) * scale)
    palm = gripper.get("palm")
    if palm:
        out["palm"] = {
            k: (v * scale if isinstance(v, (int, float)) and not isinstance(v, bool) else v)
            for k, v in palm.items()
        }
    return out


def export_bytes(part: Part, fmt: str, name: str, units: str, annotations=()) -> bytes:
    """One format's bytes; ``annotations`` (see :func:`family_annotations`) only for SVG."""
    if fmt == "svg":
        return _svg(part, name, units, annotations)
    return EXPORTERS[fmt](part, name, units)


def family_annotations(design: dict, units: str | None = None, per_family: int = 5):
    """(label, points) for each family: a few of its contact points on the working edge
    (the profile at the samples), labelled with the family's name and, for a straight
    contact line with a constant normal, the angle between them (a cam's camming angle)."""
    scale = UNIT_SCALE[(design["units"], units or design["units"])]
    out = []
    for fam in design["families"]:
        samples = fam["samples"]
        pick = np.unique(np.linspace(0, len(samples) - 1, per_family).astype(int))
        shape = np.array([samples[i]["shape_point"] for i in pick]) * scale
        points = np.array([s["point"] for s in samples])
        normals = np.array([s["normal"] for s in samples])
        label = fam["name"]
        line = points[-1] - points[0]
        rel = points - points[0]
        deviation = np.abs(line[0] * rel[:, 1] - line[1] * rel[:, 0])
        straight = deviation.max() < tol.STRAIGHT_REL * np.linalg.norm(line) ** 2
        if np.ptp(normals, axis=0).max() < tol.STRAIGHT_REL and straight:
            cos = abs(float(normals[0] @ line)) / np.linalg.norm(line)
            label += (
                f" (normal {np.degrees(np.arccos(min(cos, 1.0))):.4g} deg from the contact line)"
            )
        out.append((label, shape))
    return out
