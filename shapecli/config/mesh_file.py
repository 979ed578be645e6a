"""A task's object given as a mesh file (STL, OBJ, PLY), read into an
:class:`shapecli.geometry.mesh.ObjectMesh` in the task's units (thesis §9.2: checking a
design against objects the synthesis never saw).

File reading is at the edge: this is the only place a mesh file is opened. The file is read
with trimesh (``trimesh.load(path, force="mesh")``); a mesh that is not a closed solid is
repaired where trimesh can (vertices merged, holes filled, normals and winding fixed, each
repair said in the record's ``repairs``) and refused where it cannot. Every refusal is a
:class:`shapecli.errors.TaskError` located at the task file's element (``where``, e.g.
``hand.grasps[2].object.mesh``) naming the file and the reason.
"""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

from shapecli import tolerances as tol
from shapecli.errors import TaskError, TaskIssue
from shapecli.geometry.mesh import ObjectMesh
from shapecli.geometry.units import UNIT_SCALE

__all__ = ["MESH_SUFFIXES", "hand_meshes", "read_mesh"]

# the formats read, by suffix (trimesh reads more; these are the ones tested)
MESH_SUFFIXES = (".stl", ".obj", ".ply")

_UNITS = ("mm", "in")


def _refuse(source: str, where: str, path: Path, reason: str) -> TaskError:
    return TaskError(source or str(path), [TaskIssue(where, f"mesh file '{path}': {reason}")])


def _file_units(loaded, units_of_file: str | None, task_units: str, refuse) -> str:
    """The units the file's numbers are in: those given, else the file's own (OBJ and PLY
    may say; STL cannot), else the task's."""
    if units_of_file is not None:
        if units_of_file not in _UNITS:
            raise refuse(f"unknown units {units_of_file!r}: expected one of {', '.join(_UNITS)}")
        return units_of_file
    declared = getattr(loaded, "units", None)
    aliases = {"mm": "mm", "millimeters": "mm", "millimetres": "mm", "in": "in", "inches": "in"}
    if declared and str(declared).lower() in aliases:
        return aliases[str(declared).lower()]
    return task_units


def _repair(mesh, refuse, soup: bool) -> list[str]:
    """Make ``mesh`` (a trimesh.Trimesh) a closed, outward-wound solid where trimesh can;
    what was done, in words. Refuses a mesh it cannot close. Coincident vertices are
    merged first; that is said only where the format shares vertices (``soup``: an STL,
    which stores every triangle's corners apart, is always merged)."""
    import trimesh

    repairs: list[str] = []
    verts_before = len(mesh.vertices)
    mesh.merge_vertices()
    if len(mesh.vertices) < verts_before and not soup:
        repairs.append(f"merged {verts_before - len(mesh.vertices)} duplicate vertices")
    degenerate = ~mesh.nondegenerate_faces()
    if degenerate.any():
        mesh.update_faces(~degenerate)
        repairs.append(f"removed {int(degenerate.sum())} degenerate faces")
    unique = mesh.unique_faces()
    if len(unique) < len(mesh.faces):
        repairs.append(f"removed {len(mesh.faces) - len(unique)} duplicate faces")
        mesh.update_faces(unique)
    mesh.remove_unreferenced_vertices()
    if not mesh.is_watertight:
        before = len(mesh.faces)
        trimesh.repair.fill_holes(mesh)
        if len(mesh.faces) > before:
            repairs.append(f"filled holes with {len(mesh.faces) - before} faces")
    if not mesh.is_watertight:
        raise refuse(
            "not a closed surface (it has open edges trimesh cannot fill): a solid "
            "object needs a watertight mesh"
        )
    if not mesh.is_winding_consistent:
        trimesh.repair.fix_winding(mesh)
        repairs.append("made the faces' winding consistent")
    with np.errstate(invalid="ignore", divide="ignore"):  # a flat solid: 0 / 0 centre
        volume = float(mesh.volume)
    if volume < 0:
        mesh.invert()
        repairs.append("turned the faces outward (the file's were inward)")
    return repairs


def read_mesh(
    path: str | Path,
    units_of_file: str | None,
    task_units: str,
    where: str = "",
    source: str = "",
) -> ObjectMesh:
    """Read a mesh file as a closed solid in the task's units.

    Parameters
    ----------
    path : the STL, OBJ or PLY file
    units_of_file : "mm", "in" or None
        The units its numbers are in (an STL has no unit field); None: the file's own where
        it declares them, else the task's.
    task_units : "mm" or "in"
    where : the YAML path of the element that names the file (for the error)
    source : the task file (for the error; empty: the mesh file)

    Raises
    ------
    TaskError
        Missing or unreadable file, not a mesh or empty, unknown units, not closed and not
        repairable, degenerate (no volume).
    """
    import trimesh

    path = Path(path)

    def refuse(reason: str) -> TaskError:
        return _refuse(source, where, path, reason)

    if task_units not in _UNITS:
        raise refuse(f"unknown task units {task_units!r}: expected one of {', '.join(_UNITS)}")
    if units_of_file is not None and units_of_file not in _UNITS:
        raise refuse(f"unknown units {units_of_file!r}: expected one of {', '.join(_UNITS)}")
    if not path.is_file():
        raise refuse("no such file")
    if path.suffix.lower() not in MESH_SUFFIXES:
        raise refuse(f"not a mesh format shapecli reads (expected {', '.join(MESH_SUFFIXES)})")
    try:
        loaded = trimesh.load(path, force="mesh", process=False)
    except Exception as e:  # trimesh raises what its parsers raise
        raise refuse(f"cannot be read as a mesh: {e}") from e
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise refuse("holds no triangles")
    units = _file_units(loaded, units_of_file, task_units, refuse)
    mesh = trimesh.Trimesh(
        np.asarray(loaded.vertices, dtype=float), np.asarray(loaded.faces), process=False
    )
    if not np.all(np.isfinite(mesh.vertices)):
        raise refuse("has vertices that are not finite numbers")
    repairs = _repair(mesh, refuse, soup=path.suffix.lower() == ".stl")
    scale = UNIT_SCALE[(units, task_units)]
    out = ObjectMesh(np.asarray(mesh.vertices, dtype=float) * scale, mesh.faces, tuple(repairs))
    volume = out.volume
    if not volume > 1e-12 * out.size**3:
        raise refuse(f"encloses no volume ({volume:.3g} {task_units}^3): a degenerate solid")
    return out


@functools.lru_cache(maxsize=16)
def _read_once(path: str, stamp: int, units_of_file, task_units: str) -> ObjectMesh:
    """A mesh file read once per process and file version (a search re-reads its task for
    every candidate); the error's location is added by the caller."""
    return read_mesh(path, units_of_file, task_units)


def _sized_for(mesh: ObjectMesh, grasp, model, source: str, path: Path) -> None:
    """Refuse a mesh far too big for the hand (over ``MESH_PALM_SPAN_MAX`` times the
    palm's diameter across in the palm's plane, at its largest scale): read in the wrong
    units (an STL or PLY file carries none; 25.4 or 1000 times too big), it would only
    fail later as contacts off the finger's outline. Its height is not judged (a tall
    object may stand on the palm)."""
    scale = grasp.scale if isinstance(grasp.scale, (int, float)) else max(grasp.scale)
    across = float(np.max(np.ptp(mesh.vertices[:, :2], axis=0))) * float(scale)
    palm = 2.0 * float(model.hand.palm_radius)
    if across > tol.MESH_PALM_SPAN_MAX * palm:
        read_as = grasp.object.units or f"its own units, else the task's ({model.units})"
        raise _refuse(
            source,
            "",
            path,
            f"{across:.4g} {model.units} across the palm's plane at scale {float(scale):g} "
            f"(its lengths read in {read_as}), against a palm {palm:g} {model.units} across: "
            f"expected an object the hand can close on (are its units right? object.units "
            f"gives them)",
        )


def hand_meshes(model, source: str, lines: dict) -> dict[int, ObjectMesh]:
    """The mesh of every ``mesh`` grasp of a hand task (grasp index -> mesh, task units),
    paths relative to the task file. Raises one TaskError naming every file that cannot be
    read, at its ``hand.grasps[k].object.mesh`` (file, line, reason)."""
    from shapecli.config.lines import format_path, line_of

    base = Path(source).parent if not source.startswith("<") else Path.cwd()
    out, issues = {}, []
    for k, grasp in enumerate(model.hand.grasps):
        if grasp.type != "mesh":
            continue
        loc = ("hand", "grasps", k, "object", "mesh")
        path = (base / grasp.object.mesh).resolve()
        try:
            try:
                stamp = path.stat().st_mtime_ns
            except OSError:
                raise _refuse(
                    source,
                    "",
                    Path(grasp.object.mesh),
                    f"no such file (paths are relative to the task file: {path})",
                ) from None
            out[k] = _read_once(str(path), stamp, grasp.object.units, model.units)
            _sized_for(out[k], grasp, model, source, path)
        except TaskError as e:
            shown = grasp.object.mesh
            for issue in e.issues:
                message = issue.message.replace(f"'{path}'", f"'{shown}'")
                issues.append(TaskIssue(format_path(loc), message, line_of(loc, lines)))
    if issues:
        raise TaskError(source, issues)
    return out
