"""Re-check a design from its design.json alone (docs/conventions.md §4: "so the check can be
re-run by anyone"), planar or hand.

A planar file holds the mechanism, the profile with its segments and every object instance
with its planned contact; the same first-contact simulation as ``synth``'s is run again
(:func:`shapecli.checks.grasp.check_objects`). A hand file holds finger 0's joint
(``mechanism``), the working surface as its spline
(``surface``: knots, coefficients, outline, taper) and every object instance of every grasp
with its planned contact (``targets``; spheres, upright cylinders, pinched prisms in finger
0's frame). From these alone the same first-contact simulation as ``synth``'s
(:func:`shapecli.checks.hand.first_contact_checks`) is run again.
"""

from __future__ import annotations

import numpy as np

from shapecli.checks.body import finger_body
from shapecli.checks.contact_curvature import (
    contact_bends,
    contact_curvature_bounds,
    planar_contact_bends,
)
from shapecli.checks.curvature import SurfaceCurvature, surface_curvature
from shapecli.checks.grasp import GripperGeometry, ObjectCheck, check_objects
from shapecli.checks.hand import HandSetting, first_contact_checks
from shapecli.checks.hand_hold import hand_holds
from shapecli.checks.hold_conditions import HoldConditions
from shapecli.checks.planar_hold import planar_holds
from shapecli.checks.profile_curvature import (
    PlanarCurvature,
    outline_curvature,
    profile_curvature,
)
from shapecli.design.file import DesignFile, as_design_file
from shapecli.design.part import part_for_design
from shapecli.errors import PartError
from shapecli.targets.hand_objects import BoxObjects, MeshObjects, RoundObjects

__all__ = [
    "check_design_file",
    "check_hand_design_file",
    "contact_bends_of_file",
    "curvature_of_file",
    "hand_holds_of_file",
    "planar_holds_of_file",
]


def _strip_objects(design: DesignFile) -> list:
    """RoundObjects / BoxObjects / MeshObjects per strip (a target of a hand file) from its
    checks (and a mesh's object from the file's ``meshes``)."""
    out = []
    for target in design.targets:
        objs = [c for c in design.contacts if c.family == target.name]
        if not objs:
            continue

        def col(key, objs=objs):
            return np.asarray([getattr(o, key) for o in objs], dtype=float)

        sampled = np.asarray([o.sampled for o in objs])
        first = objs[0]
        if first.kind == "mesh":
            out.append(
                MeshObjects(
                    target.name,
                    first.target,
                    first.finger,
                    design.meshes[target.name],
                    str(first.spec.get("mesh", "")),
                    np.asarray([o.spec["scale"] for o in objs], dtype=float),
                    np.asarray([o.spec["lift"] for o in objs], dtype=float),
                    col("center"),
                    col("planned_point"),
                    col("planned_normal"),
                    sampled,
                    np.asarray([o.spec["facet"] for o in objs], dtype=float),
                    float(first.spec["facet_deg"]),
                )
            )
        elif first.kind == "prism":
            out.append(
                BoxObjects(
                    target.name,
                    first.target,
                    first.finger,
                    col("side"),
                    col("center"),
                    col("half_sizes"),
                    col("box_axes"),
                    col("planned_point"),
                    col("planned_normal"),
                    sampled,
                )
            )
        else:
            out.append(
                RoundObjects(
                    target.name,
                    first.target,
                    col("center"),
                    col("radius"),
                    col("planned_point"),
                    col("planned_normal"),
                    sampled,
                    col("axis") if first.kind == "cylinder" else None,
                    finger=first.finger,
                )
            )
    return out


def _hand_setting(design: DesignFile, mechanism) -> HandSetting:
    """The hand checks' setting of a hand file: its joint, size, objects and fingers."""
    return HandSetting(
        mechanism=mechanism,
        size=design.size,
        objects=_strip_objects(design),
        fingers=design.hand.fingers,
        units=design.units,
    )


def check_hand_design_file(design: DesignFile | dict, mechanism) -> list:
    """The first-contact checks (:class:`shapecli.checks.hand.HandObjectCheck`) of a hand
    design, re-run from the file with finger 0's joint ``mechanism`` (built from the file's
    ``mechanism`` section)."""
    design = as_design_file(design)
    setting = _hand_setting(design, mechanism)
    body = finger_body(design.surface, design.mechanism.spec, design.hand.part.spec)
    return first_contact_checks(setting, design.surface, body)


def hand_holds_of_file(design: DesignFile | dict, mechanism, checks) -> list:
    """The holding analysis (:func:`shapecli.checks.hand_hold.hand_holds`) of a hand
    design's re-run ``checks``, under its file's ``simulation`` section."""
    design = as_design_file(design)
    setting = _hand_setting(design, mechanism)
    return hand_holds(setting, checks, HoldConditions.of(design.simulation, design.units))


def planar_holds_of_file(design: DesignFile | dict, mechanism, checks) -> list:
    """The holding analysis (:func:`shapecli.checks.planar_hold.planar_holds`) of a planar
    gripper design's re-run ``checks``, under its file's ``simulation`` section (none
    without a gripper)."""
    design = as_design_file(design)
    if design.gripper is None:
        return []
    conditions = HoldConditions.of(design.simulation, design.units)
    thickness = None if design.export is None else (design.export.part or {}).get("thickness")
    return planar_holds(mechanism, checks, design.gripper, conditions, thickness)


def check_design_file(design: DesignFile | dict, mechanism) -> list[ObjectCheck]:
    """Re-run the planar first-contact check from a design file's contents alone
    (docs/conventions.md §4): its mechanism (built from the file's section), profile (with its
    segments) and target object instances."""
    design = as_design_file(design)
    instances = [o for t in design.targets for o in t.objects]
    return check_objects(
        mechanism,
        design.profile.pieces(),
        instances,
        GripperGeometry.from_dict(design.gripper),
    )


def curvature_of_file(
    design: DesignFile | dict, part_model=None
) -> SurfaceCurvature | PlanarCurvature:
    """A design's tightest bends from its file alone (thesis §9.2): a hand's working surface
    (:func:`shapecli.checks.curvature.surface_curvature`, its spline), a planar design's
    working profile and, with ``part_model`` (the file's part dimensions), its part's
    outline as the export builds it (none where they cannot build it), held to the file's
    ``min_radius`` (:class:`shapecli.checks.profile_curvature.PlanarCurvature`)."""
    design = as_design_file(design)
    if design.is_hand:
        return surface_curvature(design.surface)
    p = design.profile
    ranges = [("bridge" if s.bridge else "family", s.name, s.start, s.stop) for s in p.segments]
    outline = None
    if part_model is not None:
        try:
            part, _ = part_for_design(design, part_model)
        except PartError:
            part = None
        if part is not None:
            size = float(np.max(np.ptp(p.points, axis=0)))
            outline = outline_curvature(part.polygons, part.working_edge, size)
    return PlanarCurvature(
        profile_curvature(p.points, p.normals, ranges), outline, design.min_radius
    )


def contact_bends_of_file(design: DesignFile | dict) -> list:
    """A design's bounded grasps' (disk targets') curvature at their planned contacts
    (:mod:`shapecli.checks.contact_curvature`) from its file: a hand's surface spline,
    strips' sample points, sampled spheres and the hand section's bounds; a planar
    design's profile, families' sample points and targets with their bounds (none in a
    file that has none)."""
    design = as_design_file(design)
    if not design.is_hand:
        points = {f.name: f.shape_points for f in design.families}
        p = design.profile
        return planar_contact_bends(p.points, p.normals, points, design.targets)
    bounds = contact_curvature_bounds(design.hand.spec)
    if not bounds:
        return []
    points = {f.name: f.shape_points for f in design.families}
    return contact_bends(design.surface, points, _strip_objects(design), bounds)
