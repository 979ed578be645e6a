"""A hand design's exports from its design file alone: ``NAME.stl`` and ``NAME.3mf`` finger 0
in W at t = 0 as a mesh (millimetres unless asked: STL has no unit and slicers read mm),
``NAME.step`` as a B-rep whose working face is the fitted spline itself
(:mod:`shapecli.export.step_finger`), ``NAME-assembly.stl`` and ``.3mf`` the fingers and the
palm, ``NAME.glb`` the same as a glTF scene (one node per part, metres, +Y up),
``NAME-drawing.svg`` and ``.dxf`` the finger's drawing (:mod:`shapecli.export.drawing`). The
finger is rebuilt from the file's surface spline (its own knots and coefficients), joint and
part section, so ``shapecli export`` and ``synth`` write the same bytes. The renders are
:func:`shapecli.plot.hand.render_files`'."""

from __future__ import annotations

from shapecli import tolerances as tol
from shapecli.design.file import DesignFile, as_design_file
from shapecli.design.part import design_mechanism_of
from shapecli.errors import ExportError
from shapecli.export.drawing import drawing_dxf, drawing_svg, finger_views
from shapecli.export.glb import first_contact_of, to_glb
from shapecli.export.step_finger import to_step_finger
from shapecli.export.threemf import to_3mf_objects
from shapecli.export.units import UNIT_SCALE, has_ocp
from shapecli.formats import MESH_UNITS
from shapecli.geometry.finger_solid import finger_solid, hand_assembly, to_trimesh

__all__ = ["closed_hand", "hand_default_formats", "hand_files"]


def hand_default_formats() -> tuple[str, ...]:
    """What synth writes of a hand, and export without a format flag: the finger's STL
    and, with the ``step`` extra, its STEP."""
    return ("stl", "step") if has_ocp() else ("stl",)


def closed_hand(design: DesignFile, solid, index: int):
    """(finger 0's solid at each finger's closed pose, one per finger, untouched by the
    finger's turn about the palm; the object as a trimesh in W) for object ``index``: a
    sphere or an upright cylinder on the hand's axis, which every finger closes on alike,
    or a user's mesh, each finger at its own first contact with that instance (its strip's,
    or the one strip every finger shares)."""
    import math

    import numpy as np
    import trimesh

    obj = first_contact_of(design, index)
    if obj.kind == "mesh":
        rows = _mesh_rows(design, obj)
        mechanism = design_mechanism_of(design)
        closed = [solid.transform(mechanism.pose(np.array(r.t))[:3, :4].tolist()) for r in rows]
        shape = design.mesh_object(obj, world=True)
        return closed, trimesh.Trimesh(shape.vertices, shape.faces, process=False)
    centre = obj.center
    upright = obj.kind == "cylinder" and np.allclose(obj.axis, [0.0, 0.0, 1.0])
    if not (obj.kind == "sphere" or upright) or np.hypot(*centre[:2]) > 1e-9:
        raise ExportError(
            f"closed_on: object {index} ({obj.target}, a {obj.kind}) is not on the hand's "
            "axis, so the fingers do not close on it alike; expected a sphere, an upright "
            "cylinder or a mesh object"
        )
    if math.isnan(obj.t_deg):
        raise ExportError(f"closed_on: object {index} is never touched, so no closed pose")
    pose = design_mechanism_of(design).pose(np.array(math.radians(obj.t_deg)))
    r = obj.radius
    if obj.kind == "sphere":
        shape = trimesh.creation.icosphere(subdivisions=4, radius=r)
    else:
        shape = trimesh.creation.cylinder(radius=r, height=2.0 * centre[2], sections=128)
    shape.apply_translation(centre)
    closed = solid.transform(pose[:3, :4].tolist())
    return [closed] * design.hand.fingers, shape


def _mesh_rows(design: DesignFile, obj) -> list:
    """Each finger's first-contact row on the mesh instance of row ``obj``: the row itself
    for every finger when its grasp has one strip, else finger k's strip's row at the same
    scale; refused when a finger never touches it."""
    rows = []
    for k in range(design.hand.fingers):
        if not obj.per_finger:
            rows.append(obj)
            continue
        family = f"{obj.strip}.finger{k}"
        same = [
            c
            for c in design.contacts
            if c.family == family and c.spec.get("scale") == obj.spec.get("scale")
        ]
        if not same:
            raise ExportError(
                f"closed_on: object {obj.index} ({obj.target}): finger {k} has no check of "
                f"this mesh at scale {obj.spec.get('scale')} (no strip {family!r})"
            )
        rows.append(same[0])
    for k, r in enumerate(rows):
        if not r.touched:
            raise ExportError(
                f"closed_on: object {obj.index}: finger {k} never touches the mesh at scale "
                f"{obj.spec.get('scale')}, so no closed pose"
            )
    return rows


def hand_files(
    design: DesignFile | dict, formats=("stl", "step"), units: str | None = None, closed_on=None
) -> dict:
    """{file name: bytes} of a hand design's exports (its JSON form; not design.json).

    ``stl`` also writes the assembly's STL, as synth always has. Raises
    :class:`~shapecli.errors.ExportError` for STEP without OCP installed.
    """
    import trimesh

    design = as_design_file(design)
    name = design.name
    to_units = units or design.units
    if "step" in formats and not has_ocp():
        raise ExportError(
            "STEP export needs OCP (Open CASCADE): pip install 'shapecli[step]' "
            "(it installs cadquery-ocp-novtk)"
        )
    if set(formats) <= {"step"}:  # the B-rep is built from the spline, not the mesh
        return {f"{name}.step": to_step_finger(design, to_units)} if formats else {}
    hand = design.hand
    solid = finger_solid(
        design.surface, design.mechanism.spec, hand.part.spec, tol.FINGER_MESH_GRID
    )
    # meshes (STL, 3MF) in millimetres unless asked: STL has no unit, slicers read mm
    mesh_units = units or MESH_UNITS
    mesh_scale = UNIT_SCALE[(design.units, mesh_units)]
    finger = to_trimesh(solid)
    finger.apply_scale(mesh_scale)
    parts = [to_trimesh(p) for p in hand_assembly(solid, hand.spec)]
    for part in parts:
        part.apply_scale(mesh_scale)
    names = [f"finger-{k}" for k in range(len(parts) - 1)] + ["palm"]
    files = {}
    if "stl" in formats:
        files[f"{name}.stl"] = finger.export(file_type="stl")
    if "3mf" in formats:
        files[f"{name}.3mf"] = to_3mf_objects(
            [("finger-0", finger.vertices, finger.faces)], mesh_units, f"{name} finger"
        )
    if "step" in formats:
        files[f"{name}.step"] = to_step_finger(design, to_units)
    if "stl" in formats:
        files[f"{name}-assembly.stl"] = trimesh.util.concatenate(parts).export(file_type="stl")
    if "3mf" in formats:
        files[f"{name}-assembly.3mf"] = to_3mf_objects(
            [(k, p.vertices, p.faces) for k, p in zip(names, parts, strict=True)],
            mesh_units,
            f"{name} assembly",
        )
    if "svg" in formats or "dxf" in formats:
        views = finger_views(design, solid, to_units)
        if "svg" in formats:
            files[f"{name}-drawing.svg"] = drawing_svg(views, name, to_units).encode()
        if "dxf" in formats:
            files[f"{name}-drawing.dxf"] = drawing_dxf(views, name, to_units).encode()
    if "glb" in formats:  # in metres: the mesh units' scene, converted by to_glb
        scene = parts
        if closed_on is not None:
            closed, shape = closed_hand(design, solid, closed_on)
            shape.apply_scale(mesh_scale)
            scene = [to_trimesh(p) for p in hand_assembly(closed, hand.spec)]
            for part in scene:
                part.apply_scale(mesh_scale)
            scene.append(shape)
        labels = names + ["object"] * (len(scene) - len(names))
        files[f"{name}.glb"] = to_glb(
            list(zip(labels, ((p.vertices, p.faces) for p in scene), strict=True)),
            mesh_units,
            z_up=True,
        )
    return files
