"""A design file's exports in memory: :func:`export_files` (planar part, gripper assembly,
GLB scene; a hand's through :mod:`shapecli.export.hand`) and :func:`export_bytes`, one format
of a planar part."""

from __future__ import annotations

import numpy as np

from shapecli import tolerances as tol
from shapecli.design.file import DesignFile, as_design_file
from shapecli.design.part import design_mechanism_of, part_for_design
from shapecli.errors import ExportError, PartError
from shapecli.export.assembly import (
    assembly_bytes,
    assembly_parts,
    has_assembly,
)
from shapecli.export.dxf import to_dxf
from shapecli.export.glb import first_contact_of, to_glb
from shapecli.export.hand import hand_files
from shapecli.export.mesh import to_3mf, to_stl, to_trimesh
from shapecli.export.step import to_step
from shapecli.export.svg import to_svg
from shapecli.export.units import UNIT_SCALE, has_ocp
from shapecli.formats import (
    ASSEMBLY_FORMATS,
    FORMATS,
    HAND_FORMATS,
    MESH_UNITS,
)
from shapecli.geometry.part import Part

__all__ = ["closed_scene", "export_bytes", "export_files", "family_annotations"]


def _svg(part, name, units, annotations=()):

    return to_svg(part, name, units, annotations).encode()


def _dxf(part, name, units):

    return to_dxf(part, name, units).encode()


def _stl(part, name, units, mesh_units=None):
    return to_stl(part, UNIT_SCALE[(units, mesh_units or MESH_UNITS)])


def _3mf(part, name, units, mesh_units=None):
    to = mesh_units or MESH_UNITS
    return to_3mf(part, name, to, UNIT_SCALE[(units, to)])


def _step(part, name, units):
    if not has_ocp():
        raise PartError(
            "formats",
            "STEP export needs OCP (Open CASCADE): pip install 'shapecli[step]' "
            "(it installs cadquery-ocp-novtk)",
        )
    return to_step(part, name, units)


# the writer of each planar part format (the registry, shapecli/formats.py, says which
# formats there are; the GLB is the whole gripper's scene, written by export_files)
EXPORTERS = {"svg": _svg, "dxf": _dxf, "stl": _stl, "3mf": _3mf, "step": _step}


def export_files(
    design: DesignFile | dict,
    part_model,
    formats,
    units: str | None = None,
    annotate: bool = False,
    closed_on: int | None = None,
    part=None,
) -> dict[str, bytes]:
    """Every requested export of a design (its JSON form), as {file name: bytes}.

    ``part_model`` (the planar part's dimensions) is not used for a hand design, whose
    part section is in the file. ``closed_on``: the GLB shows the gripper closed on this
    object (its index in design.json's ``checks.first_contact``), with the object, instead
    of open at t = 0. ``part``: the planar part as :func:`part_for_design` builds it from
    these arguments, built already (the pipeline's: the part synth checked for clearance).
    Raises :class:`~shapecli.errors.ExportError` for a format or an option that does not
    apply to the design.
    """
    if closed_on is not None and "glb" not in formats:
        raise ExportError("closed_on: only the GLB scene can show the gripper closed; add glb")

    design = as_design_file(design)
    if design.is_hand:
        wrong = [f for f in formats if f not in HAND_FORMATS]
        if wrong:
            raise ExportError(
                f"format {wrong[0]!r} does not apply to a hand design; expected one of "
                f"{', '.join(HAND_FORMATS)}"
            )
        return hand_files(design, formats, units, closed_on)
    if part is None or (units or design.units) != design.units:
        part, part_units = part_for_design(design, part_model, units)
    else:  # the part the checks measured, in the design's units
        part_units = design.units
    notes = family_annotations(design, part_units) if annotate else ()
    name = design.name
    parts = [(name, part)]
    scale = UNIT_SCALE[(design.units, part_units)]
    if has_assembly(design.gripper):
        parts = assembly_parts(design.gripper.scaled(scale), part)
    # the part file's one object is named as the scene's node of that part
    label = parts[0][0]
    mesh_units = units or MESH_UNITS
    files = {
        f"{name}.{fmt}": export_bytes(part, fmt, name, part_units, notes, mesh_units, label)
        for fmt in formats
        if fmt in EXPORTERS
    }
    if has_assembly(design.gripper):
        for fmt in formats:
            if fmt in ASSEMBLY_FORMATS:
                to = mesh_units if FORMATS[fmt].units == "mesh" else part_units
                files[f"{name}-assembly.{fmt}"] = assembly_bytes(parts, fmt, name, part_units, to)
    if "glb" in formats:
        meshes = [(label, to_trimesh(p)) for label, p in parts]
        if closed_on is not None:
            meshes = closed_scene(design, meshes, closed_on, scale, part.thickness)
        files[f"{name}.glb"] = to_glb([(k, (m.vertices, m.faces)) for k, m in meshes], part_units)
    return files


def closed_scene(design: DesignFile, meshes: list, index: int, scale: float, thickness: float):
    """The scene's meshes with finger 0 (and its mirror image) turned to the first contact
    of object ``index`` and the object added (a disk as a cylinder as thick as the part,
    an outline as its polygon extruded as thick)."""
    import trimesh

    contact = first_contact_of(design, index)
    if not contact.touched:
        raise ExportError(f"closed_on: object {index} is never touched, so no closed pose")
    pose = design_mechanism_of(design).pose(np.array(contact.t))
    move = np.eye(4)
    move[:2, :2], move[:2, 3] = pose[:2, :2], pose[:2, 2] * scale
    axis = (0.0 if design.gripper is None else design.gripper.axis_x) * scale
    out = []
    finger = None
    for label, mesh in meshes:
        if label == "finger-1":
            continue
        if label != "palm":
            mesh = mesh.copy()
            mesh.apply_transform(move)
            finger = mesh
        out.append((label, mesh))
    if any(label == "finger-1" for label, _ in meshes):
        mirror = np.diag([-1.0, 1.0, 1.0, 1.0])
        mirror[0, 3] = 2 * axis
        twin = finger.copy()
        twin.apply_transform(mirror)  # trimesh flips the winding of a reflection
        out.insert(1, ("finger-1", twin))
    if contact.kind == "disk":
        disk = trimesh.creation.cylinder(radius=contact.radius * scale, height=thickness)
        disk.apply_translation([*(contact.center * scale), 0.5 * thickness])
        out.append(("object", disk))
    elif contact.kind == "outline" and contact.vertices is not None:
        out.append(("object", _extruded(contact.vertices * scale, thickness)))
    return out


def _extruded(vertices, thickness: float):
    """A polygon (N, 2; either orientation) extruded from z = 0 to ``thickness``, as a
    trimesh (its corners exactly the polygon's)."""
    import manifold3d
    import trimesh

    v = np.asarray(vertices, dtype=float)
    section = manifold3d.CrossSection([v.tolist()], manifold3d.FillRule.EvenOdd)
    mesh = manifold3d.Manifold.extrude(section, thickness).to_mesh()
    points = np.asarray(mesh.vert_properties[:, :3], dtype=float)
    # manifold3d keeps float32: each corner back to the polygon's float64 one
    nearest = np.argmin(np.linalg.norm(points[:, None, :2] - v[None], axis=2), axis=1)
    points[:, :2] = v[nearest]
    points[:, 2] = np.where(points[:, 2] > 0.5 * thickness, thickness, 0.0)
    return trimesh.Trimesh(points, np.asarray(mesh.tri_verts, dtype=np.int64), process=False)


def export_bytes(
    part: Part,
    fmt: str,
    name: str,
    units: str,
    annotations=(),
    mesh_units: str | None = None,
    label: str | None = None,
) -> bytes:
    """One format's bytes of ``part`` (in ``units``); ``annotations`` (see
    :func:`family_annotations`) only for SVG; STL and 3MF in ``mesh_units`` (default
    :data:`~shapecli.formats.MESH_UNITS`), the 3MF's object named ``label`` (default
    ``name``)."""
    if fmt == "svg":
        return _svg(part, name, units, annotations)
    if FORMATS[fmt].units == "mesh":
        return EXPORTERS[fmt](part, label or name, units, mesh_units)
    return EXPORTERS[fmt](part, name, units)


def family_annotations(design: DesignFile, units: str | None = None, per_family: int = 5):
    """(label, points) for each family: a few of its contact points on the working edge
    (the profile at the samples), labelled with the family's name and, for a straight
    contact line with a constant normal, the angle between them (a cam's camming angle)."""
    design = as_design_file(design)
    scale = UNIT_SCALE[(design.units, units or design.units)]
    out = []
    for fam in design.families:
        pick = np.unique(np.linspace(0, len(fam.t) - 1, per_family).astype(int))
        shape = fam.shape_points[pick] * scale
        points, normals = fam.points, fam.normals
        label = fam.name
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
