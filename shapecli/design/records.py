"""A design file's sections as frozen typed records (docs/conventions.md §4).

:func:`shapecli.design.file.read_design` builds them once; the exporters, the simulator,
the re-check and the commands read these fields, never the file's keys. Where a lower
layer takes a section in its task-file form (the mechanism for ``mechanisms.from_spec``,
the hand's part for the finger solid), the record keeps that form as ``spec``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
from numpy.typing import NDArray

from shapecli.checks.contact_curvature import CurvatureBound
from shapecli.geometry.polygon import centroid
from shapecli.targets.hand_frame import strip_of
from shapecli.targets.objects import ObjectInstance

__all__ = [
    "ContactRecord",
    "ExportRecord",
    "FamilySamples",
    "HandPartRecord",
    "HandRecord",
    "MechanismRecord",
    "ProfileRecord",
    "Segment",
    "TargetRecord",
    "contacts_of",
    "section_copy",
]


def section_copy(data: Mapping | None) -> dict | None:
    """A section in its task-file form, copied (None stays None): read, never changed
    (a plain dict, since designs travel to worker processes and a mapping proxy does not
    pickle)."""
    return None if data is None else dict(data)


def _vec(value) -> NDArray[np.float64] | None:
    return None if value is None else np.asarray(value, dtype=float)


def _num(value) -> float:
    """A number the file may hold as null (NaN then)."""
    return math.nan if value is None else float(value)


@dataclass(frozen=True)
class MechanismRecord:
    """The mechanism section: its ``type``, travel, and the joint's place (a planar
    revolute's ``center``; a hand finger's ``point`` and ``axis``); ``spec`` the section as
    written, for :func:`shapecli.mechanisms.from_spec`."""

    type: str
    spec: Mapping
    travel_deg: tuple[float, float] | None
    center: NDArray[np.float64] | None
    point: NDArray[np.float64] | None
    axis: NDArray[np.float64] | None

    @classmethod
    def from_dict(cls, data: Mapping) -> MechanismRecord:
        travel = data.get("travel_deg")
        return cls(
            str(data["type"]),
            section_copy(data),
            None if travel is None else (float(travel[0]), float(travel[1])),
            _vec(data.get("center")),
            _vec(data.get("point")),
            _vec(data.get("axis")),
        )

    @property
    def is_revolute(self) -> bool:
        return self.type == "revolute"


@dataclass(frozen=True)
class Segment:
    """One piece of the working profile: a family's or a bridge's, points start:stop."""

    name: str
    bridge: bool
    start: int
    stop: int


@dataclass(frozen=True)
class ProfileRecord:
    """A planar design's working profile: points and outward normals (n, 2) and its
    pieces in order (neighbours joined by a bridge share their junction point)."""

    points: NDArray[np.float64]
    normals: NDArray[np.float64]
    segments: tuple[Segment, ...]
    segmented: bool  # whether the file lists its segments (older files do not)

    @classmethod
    def from_dict(cls, data: Mapping) -> ProfileRecord:
        points = np.asarray(data["points"], dtype=float)
        rows = data.get("segments") or []
        segments = tuple(
            Segment(
                str(s.get("family") or s.get("bridge") or ""),
                "bridge" in s,
                int(s["start"]),
                int(s["stop"]),
            )
            for s in rows
        )
        return cls(points, np.asarray(data["normals"], dtype=float), segments, bool(rows))

    def pieces(self) -> list[tuple[str, NDArray, NDArray]]:
        """(name, points, normals) per piece; one piece, ``profile``, without segments."""
        segments = self.segments or (Segment("profile", False, 0, len(self.points)),)
        return [
            (s.name, self.points[s.start : s.stop], self.normals[s.start : s.stop])
            for s in segments
        ]

    @property
    def joined(self) -> bool:
        """Whether the pieces join end to end (one contiguous working edge)."""
        return all(b.start == a.stop - 1 for a, b in pairwise(self.segments))


@dataclass(frozen=True)
class FamilySamples:
    """A contact family's samples: configurations ``t`` (rad or length), the contact
    points and normals in the workspace and the points on the shape (k, 2 or 3)."""

    name: str
    l: NDArray[np.float64]  # the samples' arc length along the contact curve
    t: NDArray[np.float64]
    points: NDArray[np.float64]
    normals: NDArray[np.float64]
    shape_points: NDArray[np.float64]

    @classmethod
    def from_dict(cls, data: Mapping) -> FamilySamples:
        samples = data["samples"]

        def col(key):
            return np.asarray([s[key] for s in samples], dtype=float)

        return cls(
            str(data["name"]), col("l"), col("t"), col("point"), col("normal"), col("shape_point")
        )


@dataclass(frozen=True)
class ExportRecord:
    """A planar design's export section: the formats the task asked for (empty: every
    one), the part's dimensions (``part``: the task-file form, validated by the config
    layer) and whether SVGs mark the families' contacts."""

    formats: tuple[str, ...]
    part: Mapping
    annotate: bool

    @classmethod
    def from_dict(cls, data: Mapping | None) -> ExportRecord:
        data = data or {}
        return cls(
            tuple(str(f) for f in data.get("formats") or ()),
            section_copy(data.get("part") or {}),
            bool(data.get("annotate", False)),
        )


@dataclass(frozen=True)
class HandPartRecord:
    """A hand finger's part: plate thickness, hub radius, palm disk thickness."""

    thickness: float
    hub_radius: float
    palm_thickness: float
    spec: Mapping


@dataclass(frozen=True)
class HandRecord:
    """The hand section: palm disk radius, finger count, the finger's part and the grasps
    as the task gave them (``spec``: the section as written, for the finger solid)."""

    palm_radius: float
    fingers: int
    part: HandPartRecord
    spec: Mapping

    @classmethod
    def from_dict(cls, data: Mapping) -> HandRecord:
        part = data["part"]
        return cls(
            float(data["palm_radius"]),
            int(data.get("fingers", 3)),
            HandPartRecord(
                float(part["thickness"]),
                float(part["hub_radius"]),
                float(part["palm_thickness"]),
                section_copy(part),
            ),
            section_copy(data),
        )


@dataclass(frozen=True)
class ContactRecord:
    """One object's first-contact check as the file records it (planar or hand): which
    object (its target or grasp, family, finger, shape), the plan, the contact found
    (``t`` NaN when never touched) and the verdict. Fields a kind lacks are None; an
    outline's ``vertices`` (N, 2, the workspace) are its target row's, its ``center``
    their area centroid."""

    index: int
    family: str
    finger: int
    kind: str  # disk, crack, outline (planar: the target's object), sphere, cylinder, prism
    target: str  # the planar target's name, or the hand's grasp
    sampled: bool
    ok: bool
    t: float
    t_deg: float  # as the file gives it (NaN: none; a prismatic joint's t is a length)
    center: NDArray[np.float64] | None
    radius: float | None  # a disk's, sphere's or cylinder's
    side: float | None  # a prism's
    axis: NDArray[np.float64] | None
    half_sizes: NDArray[np.float64] | None
    box_axes: NDArray[np.float64] | None
    planned_point: NDArray[np.float64] | None
    planned_normal: NDArray[np.float64] | None
    finger0_t_deg: float | None  # a pinch: where finger 0 first touches the prism
    spec: Mapping
    vertices: NDArray[np.float64] | None = None  # an outline's polygon (N, 2)

    @property
    def strip(self) -> str:
        """The grasp family this object checks (its strip's name without the finger)."""
        return strip_of(self.family, self.finger)

    @property
    def per_finger(self) -> bool:
        """Whether its grasp has a strip per finger (``NAME.fingerJ``)."""
        return self.family != self.strip

    @property
    def touched(self) -> bool:
        return math.isfinite(self.t)


def _contact(index: int, row: Mapping, shape: Mapping | None) -> ContactRecord:
    """A first-contact row with, for a planar design, its object's shape (the targets'
    object instance of the same index)."""
    source = shape if shape is not None else row
    if "t" in row:
        t = _num(row["t"])
    else:
        t = math.radians(row["t_deg"]) if row.get("t_deg") is not None else math.nan
    radius, side = source.get("radius"), source.get("side")
    finger0 = row.get("finger0")
    vertices = _vec(source.get("vertices"))
    center = _vec(source.get("center"))
    if center is None and vertices is not None:
        center = centroid(vertices)
    return ContactRecord(
        index=index,
        family=str(row.get("family", "")),
        finger=int(row.get("finger", 0)),
        kind=str(source.get("type", "")),
        target=str(row.get("target") or row.get("grasp") or ""),
        sampled=bool(row.get("sampled", True)),
        ok=bool(row.get("ok")),
        t=t,
        t_deg=_num(row.get("t_deg")),
        center=center,
        radius=None if radius is None else float(radius),
        side=None if side is None else float(side),
        axis=_vec(source.get("axis")),
        half_sizes=_vec(source.get("half_sizes")),
        box_axes=_vec(source.get("box_axes")),
        planned_point=_vec(row.get("planned_point")),
        planned_normal=_vec(row.get("planned_normal")),
        finger0_t_deg=None if not finger0 else _num(finger0.get("t_deg")),
        spec=section_copy(row),
        vertices=vertices,
    )


def contacts_of(data: Mapping, planar: bool) -> tuple[ContactRecord, ...]:
    """Every first-contact check of a design file, in the file's order; a planar file's
    rows get the shape of the object instance they check (the targets list them in the
    same order)."""
    rows = (data.get("checks") or {}).get("first_contact") or []
    shapes: list = []
    if planar:
        shapes = [o for t in data.get("targets") or [] for o in t.get("objects") or []]
    return tuple(
        _contact(k, row, shapes[k] if k < len(shapes) else None) for k, row in enumerate(rows)
    )


@dataclass(frozen=True)
class TargetRecord:
    """A target as the file lists it: its name, type, families and (planar) object
    instances with their planned contacts and its curvature bound; a hand's grasps keep
    theirs as the checks."""

    name: str
    type: str
    families: tuple[str, ...]
    objects: tuple[ObjectInstance, ...]
    cone: dict | None = None  # a contact given as a cone (its half-angle, the offset)
    max_rel: float | None = None  # a disk target's curvature bound (checks.contact_curvature)
    curvature_equals: float | None = None  # ... or its exact hollow curvature (1 / length)

    @classmethod
    def from_dict(cls, data: Mapping, planar: bool) -> TargetRecord:
        name = str(data["name"])
        objects = data.get("objects") or []
        cone = data.get("contact_cone")
        bound = CurvatureBound.of(data.get("curvature") or {})
        return cls(
            name,
            str(data.get("type") or ""),
            tuple(str(f) for f in data.get("families") or []),
            tuple(ObjectInstance.from_dict(name, o) for o in objects) if planar else (),
            cone=dict(cone) if isinstance(cone, Mapping) else None,
            max_rel=bound.max_rel,
            curvature_equals=bound.equals,
        )
