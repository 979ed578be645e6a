"""Reading a design file (``design.json``, docs/conventions.md §4): the one place that parses
and validates it, so that every command that takes one (``export``, ``check``,
``simulate``) refuses a file that is not a design, or one from a newer shapecli, with the
same located message.

:func:`read_design` gives a :class:`DesignFile`: its name, units and kind checked, and
every section as a frozen typed record (:mod:`shapecli.design.records`), built once: the
exporters, the checks, the simulator and the commands read those fields, not the file's
keys.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from shapecli import tolerances as tol
from shapecli.design.records import (
    ContactRecord,
    ExportRecord,
    FamilySamples,
    HandRecord,
    MechanismRecord,
    ProfileRecord,
    TargetRecord,
    contacts_of,
    section_copy,
)
from shapecli.errors import DesignFileError
from shapecli.geometry.gripper import GripperLayout, gripper_layout
from shapecli.geometry.mesh import ObjectMesh
from shapecli.geometry.se3 import rz
from shapecli.geometry.surface import HeightSurface
from shapecli.targets.hand_frame import FINGER_AZIMUTHS

__all__ = [
    "FORMAT_VERSION",
    "SCHEMA",
    "DesignFile",
    "as_design_file",
    "design_file_of",
    "is_hand_design",
    "read_design",
]

SCHEMA = "shapecli.design/1"  # a design file's "schema": its format and version
FORMAT_VERSION = int(SCHEMA.rsplit("/", 1)[1])
_SCHEMA = re.compile(r"shapecli\.design/(\d+)")
_UNITS = ("mm", "in")


@dataclass(frozen=True)
class DesignFile:
    """A validated design file: ``kind`` is ``planar`` (a profile) or ``hand`` (a finger
    surface), each section a typed record; ``data`` the file's JSON form as written (for
    writing it back and for a digest of it, never for reading a value)."""

    source: str
    name: str
    units: str
    kind: str
    method: str
    size: float | None  # a hand's scale (the tolerances' unit); None for a planar design
    mechanism: MechanismRecord
    families: tuple[FamilySamples, ...]
    targets: tuple[TargetRecord, ...]
    contacts: tuple[ContactRecord, ...]  # checks.first_contact, in the file's order
    profile: ProfileRecord | None  # planar
    gripper: GripperLayout | None  # planar
    export: ExportRecord | None  # planar
    hand: HandRecord | None  # hand
    simulation: Mapping | None  # the task's simulation section, when it had one
    stability: Mapping | None  # a planar task's grasp_stability section (thesis §7.2)
    checks: Mapping  # the file's verdicts and measures (checks), as written
    data: dict
    meshes: Mapping = field(default_factory=dict)  # a hand's mesh objects: family -> mesh

    @property
    def is_hand(self) -> bool:
        return self.kind == "hand"

    @cached_property
    def surface(self) -> HeightSurface:
        """A hand design's working surface, its fitted spline exactly."""
        return HeightSurface.from_dict(self.data["surface"])

    @property
    def part_kept_out(self) -> bool:
        """Whether the part was routed round the palm (or had no palm to keep out of)."""
        return bool((self.checks.get("part_clearance") or {}).get("kept_out_of_palm", True))

    def mesh_object(self, contact: ContactRecord, world: bool = True) -> ObjectMesh:
        """The user's mesh object a hand contact row (kind ``mesh``) checked: its grasp's
        mesh at the row's scale and lift, in W (``world``; the finger that makes its strip
        turned back to its azimuth) or in finger 0's frame, where the check saw it."""
        spec = contact.spec
        mesh = self.meshes[contact.family].scaled(float(spec["scale"]))
        mesh = mesh.moved((0.0, 0.0, float(spec["lift"])))
        if world and contact.finger:
            mesh = mesh.turned(rz(FINGER_AZIMUTHS[contact.finger]))
        return mesh

    @property
    def min_radius(self) -> float | None:
        """The task's smallest concave radius allowed, as the file records it (None: the
        task had none, or the file predates it)."""
        value = (self.checks.get("curvature") or {}).get("min_radius")
        return None if value is None else float(value)

    @property
    def all_touched_as_planned(self) -> bool:
        return all(c.ok for c in self.contacts)


def is_hand_design(design: dict) -> bool:
    """Whether a design file's JSON form is a hand's (spatial finger) rather than a planar
    part's."""
    return design.get("hand") is not None


def read_design(path: str | Path) -> DesignFile:
    """Read and validate a design file; :class:`~shapecli.errors.DesignFileError` naming
    the file, the line (for bad JSON) or key, and what was expected."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DesignFileError(source, "", "no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise DesignFileError(source, "", f"cannot read the file: {e}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise DesignFileError(
            source, "", f"not JSON at line {e.lineno}, column {e.colno}: {e.msg}"
        ) from None
    return design_file_of(data, source)


def design_file_of(data: Any, source: str = "<design>") -> DesignFile:
    """Validate a design file's parsed JSON (see :func:`read_design`)."""
    if not isinstance(data, dict):
        raise DesignFileError(source, "", f"expected a JSON object, got {type(data).__name__}")
    schema = data.get("schema")
    match = _SCHEMA.fullmatch(schema) if isinstance(schema, str) else None
    if match is None:
        raise DesignFileError(source, "schema", f"{schema!r}; expected {SCHEMA!r}")
    version = int(match.group(1))
    if version > FORMAT_VERSION:
        raise DesignFileError(
            source,
            "schema",
            f"{schema!r}: written by a newer shapecli (format {version}); this one reads "
            f"format {FORMAT_VERSION}: update shapecli",
            newer=True,
        )
    name = data.get("name")
    if not isinstance(name, str) or not name:
        raise DesignFileError(source, "name", f"{name!r}: expected the design's name")
    units = data.get("units")
    if units not in _UNITS:
        raise DesignFileError(source, "units", f"{units!r}: expected one of {', '.join(_UNITS)}")
    mechanism = data.get("mechanism")
    if not isinstance(mechanism, dict) or not isinstance(mechanism.get("type"), str):
        raise DesignFileError(source, "mechanism", "expected a mechanism section with its type")
    kind = "hand" if is_hand_design(data) else "planar"
    shape = "surface" if kind == "hand" else "profile"
    if not isinstance(data.get(shape), dict):
        raise DesignFileError(
            source, shape, f"a {kind} design keeps its shape here; the section is missing"
        )
    try:
        return _records(source, name, units, kind, data)
    except (KeyError, TypeError, ValueError, IndexError) as e:
        raise DesignFileError(
            source, "", f"not a shapecli {kind} design: {type(e).__name__} {e}"
        ) from None


def _records(source: str, name: str, units: str, kind: str, data: dict) -> DesignFile:
    planar = kind == "planar"
    size = data.get("size")
    if not planar and size is None:  # files before "size" was written: the tolerance it set
        size = data["checks"]["tolerances"]["position_error"] / tol.SURFACE_POSITION_REL
    return DesignFile(
        source=source,
        name=name,
        units=units,
        kind=kind,
        method=str(data.get("method", "")),
        size=None if size is None else float(size),
        mechanism=MechanismRecord.from_dict(data["mechanism"]),
        families=tuple(FamilySamples.from_dict(f) for f in data.get("families") or []),
        targets=tuple(TargetRecord.from_dict(t, planar) for t in data.get("targets") or []),
        contacts=contacts_of(data, planar),
        profile=ProfileRecord.from_dict(data["profile"]) if planar else None,
        gripper=gripper_layout(data.get("gripper")) if planar else None,
        export=ExportRecord.from_dict(data.get("export")) if planar else None,
        hand=None if planar else HandRecord.from_dict(data["hand"]),
        simulation=section_copy(data.get("simulation")),
        stability=section_copy(data.get("grasp_stability")),
        checks=section_copy(data.get("checks") or {}),
        data=data,
        meshes=_meshes(data.get("meshes") or []),
    )


def _meshes(rows: list) -> dict:
    """``meshes``: each mesh grasp's object as its strip's finger sees it (finger 0's
    frame, standing on the palm at scale 1), by the strip's family."""
    return {
        str(r["family"]): ObjectMesh(
            np.asarray(r["vertices"], dtype=float), np.asarray(r["faces"], dtype=np.int64)
        )
        for r in rows
    }


def as_design_file(design: DesignFile | Mapping) -> DesignFile:
    """A design's typed records: a :class:`DesignFile` as it is, a design's JSON form
    (what ``PlanarDesign.to_dict()`` gives, or a parsed file) validated and read into one."""
    return design if isinstance(design, DesignFile) else design_file_of(dict(design))
