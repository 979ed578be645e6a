"""A solution checked and assembled into its design: :func:`build_design` (planar or hand)
and the planar checks it runs (first contact on the targets, the whole part, the margin)."""

from __future__ import annotations

from dataclasses import replace
from typing import Protocol, runtime_checkable

import numpy as np

from shapecli.checks.contact_curvature import planar_contact_bends
from shapecli.checks.grasp import GripperGeometry, check_objects
from shapecli.checks.hold_conditions import HoldConditions
from shapecli.checks.local import verify_local
from shapecli.checks.margin import planar_margin
from shapecli.checks.planar_hold import planar_holds
from shapecli.checks.profile_curvature import (
    PlanarCurvature,
    outline_curvature,
    profile_curvature,
)
from shapecli.design.hand import hand_design
from shapecli.design.part import part_and_clearance, part_for_design
from shapecli.design.planar import PlanarDesign, design_from_solution
from shapecli.diagnostics import Diagnostic
from shapecli.errors import PartError
from shapecli.synth.hand import HandSolution

__all__ = [
    "DesignLike",
    "build_design",
    "check_part",
    "check_targets",
    "close_on_targets",
    "curvature_of",
    "exported_part",
    "holds_of",
    "margin_of",
]


@runtime_checkable
class DesignLike(Protocol):
    """What every design offers the app and the CLI."""

    name: str
    units: str

    @property
    def passed(self) -> bool: ...

    @property
    def diagnostics(self) -> list[Diagnostic] | tuple[Diagnostic, ...]: ...

    def to_dict(self) -> dict: ...

    def to_json(self, as_dict: dict | None = None) -> str: ...

    def summary_rows(self) -> list[dict]: ...


def build_design(task, solution, method: str = "exact", first_contact: bool = True):
    """Check a solution and assemble its design.

    Planar: every family verified locally (verification 1), then, with ``first_contact``,
    every target object closed on (verification 2) and, for a gripper, its whole part on
    the way to each (:mod:`shapecli.checks.part`); then its curvature (with
    ``first_contact`` its part outline's too, the part kept for the export;
    :func:`curvature_of`). Hand: the surface at every strip
    sample and every object's first contact.
    """
    if isinstance(solution, HandSolution):
        return hand_design(task, solution)
    profile = [(points, normals) for _, _, points, normals in solution.pieces()]
    checks = [
        verify_local(task.mechanism, profile, f.points, f.normals, task.size)
        for f in solution.families
    ]
    design = design_from_solution(task, solution, checks, method)
    if task.targets and first_contact:
        design = close_on_targets(task, design)
    part = design.part
    if first_contact and part is None:
        part = exported_part(task, design)
    shapes = {f.name: f.shape for f in design.families}
    bends = planar_contact_bends(
        design.profile_points, design.profile_normals, shapes, design.targets
    )
    return design.with_curvature(curvature_of(design, part, task.min_radius), part, bends)


def exported_part(task, design: PlanarDesign):
    """The part the export builds from the design (:func:`shapecli.design.part.
    part_for_design`, the task's part dimensions), or None where they cannot build it."""
    try:
        return part_for_design(design.to_dict(), task.export.part)[0]
    except PartError:
        return None


def curvature_of(design: PlanarDesign, part=None, min_radius: float | None = None):
    """How sharply the design's working profile bends and its ``part``'s outline (the part
    as exported; None: not measured), held to ``min_radius``
    (:mod:`shapecli.checks.profile_curvature`)."""
    ranges = design.piece_ranges()
    profile = profile_curvature(design.profile_points, design.profile_normals, ranges)
    shape = None
    if part is not None:
        extent = float(np.max(np.ptp(design.profile_points, axis=0)))
        shape = outline_curvature(part.polygons, part.working_edge, extent)
    return PlanarCurvature(profile, shape, min_radius)


def close_on_targets(
    task, design: PlanarDesign, sampled_only: bool = False, part: bool = True, step=None
) -> PlanarDesign:
    """The design closed on its targets' objects (all, or the sampled ones: the design
    search's screen) and, for a gripper, its margin and, once its working profile makes
    every planned first contact (and with ``part``), its whole part's clearance
    (``step``: the sweep's, :func:`check_part`)."""
    design = design.with_first_contact(check_targets(task.mechanism, design, sampled_only))
    if task.gripper is not None:
        design = design.with_margin(margin_of(task.mechanism, design))
        if part and design.first_contact_failed == 0:
            design = check_part(task, design, step)
        if not sampled_only:
            design = design.with_holds(holds_of(task, design))
    return design


def holds_of(task, design: PlanarDesign, pushes: bool = True) -> list:
    """The holding analysis of a gripper's sampled objects at their first contacts
    (:func:`shapecli.checks.planar_hold.planar_holds`: the task's simulation section's
    friction, mass, motor and push; the part's thickness); without ``pushes``, the
    gravity loads alone (the design search's screen)."""
    conditions = replace(HoldConditions.of(design.simulation, design.units), pushes=pushes)
    thickness = (design.export.get("part") or {}).get("thickness")
    return planar_holds(task.mechanism, design.first_contact, design.gripper, conditions, thickness)


def check_part(task, design: PlanarDesign, step: float | None = None) -> PlanarDesign:
    """The design with its whole part's clearance on the way to every object (the part as
    exported). A part that cannot be kept out of the palm (its hub or plate inside what the
    palm sweeps) fails the design with the reason, and is checked as built without the
    keep-out, so its overlaps are measured and its files can be looked at."""
    part, rows, problem = part_and_clearance(
        design.to_dict(), task.export.part, task.mechanism, design.first_contact, step
    )
    # the part as exported (task.export.part, the design's units) is kept for the exporter;
    # a coarser sweep's (the search's screen) is not that part
    return design.with_part_clearance(rows, problem, part if step is None else None)


def margin_of(mechanism, design: PlanarDesign):
    """The margin of a gripper's design at its objects' first contacts
    (:func:`shapecli.checks.margin.planar_margin`)."""
    return planar_margin(
        mechanism, design.profile_points, design.gripper, design.first_contact, design.size
    )


def check_targets(mechanism, design: PlanarDesign, sampled_only: bool = False) -> list:
    """The first-contact check of every object instance of a design's targets (or of the
    sampled ones only: the design search's screen)."""
    instances = [o for t in design.targets for o in t.objects if o.sampled or not sampled_only]
    pieces = [(name, points, normals) for _, name, points, normals in design.pieces()]
    return check_objects(mechanism, pieces, instances, GripperGeometry.from_dict(design.gripper))
