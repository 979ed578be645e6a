"""The part a planar design is made into, from its design file: the plate behind the working
edge, with a hub and web at a revolute joint or a flange otherwise
(:func:`shapecli.geometry.part.build_part`). A gripper with a palm gets the palm's keep-out:
what the palm sweeps in the finger's frame from the open configuration to the last first
contact, grown by the clearance, so the web is routed round the palm (whole-part
clearance).
"""

from __future__ import annotations

import math

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.part import part_clearance
from shapecli.design.file import DesignFile, as_design_file
from shapecli.diagnostics import failure
from shapecli.errors import PartError
from shapecli.geometry.part import Part, build_part
from shapecli.geometry.sweep import palm_polygon, swept_hulls, swept_region
from shapecli.geometry.units import UNIT_SCALE
from shapecli.mechanisms import from_spec
from shapecli.spec import Spec

__all__ = [
    "clearance_of_part",
    "design_mechanism_of",
    "finger_extent",
    "finger_points",
    "palm_keep_out",
    "part_and_clearance",
    "part_for_design",
    "used_travel",
]

_LENGTHS = (
    "thickness",
    "back_offset",
    "hub_radius",
    "bore_diameter",
    "flange_length",
    "flange_width",
)


def design_mechanism_of(design: DesignFile | dict):
    """The core mechanism of a design file synth wrote (its section has every default
    filled in; ``config.design_mechanism`` validates a file from elsewhere first)."""
    return from_spec(Spec(dict(as_design_file(design).mechanism.spec)))


def used_travel(design: DesignFile, mechanism) -> tuple[float, float]:
    """The configurations the part goes through: from the open end of the travel to the
    last first contact of its objects (the whole travel without objects)."""
    lo, hi = (float(v) for v in mechanism.travel)
    ts = [c.t for c in design.contacts if math.isfinite(c.t)]
    return (lo, max(ts)) if ts else (lo, hi)


def finger_points(design: DesignFile) -> np.ndarray:
    """The working profile's points and, at a revolute joint, its centre: what the
    finger's extent (the clearance's scale) is measured on."""
    points = design.profile.points
    if design.mechanism.is_revolute:
        points = np.concatenate([points, [design.mechanism.center]])
    return points


def finger_extent(design: DesignFile | dict) -> float:
    return float(np.max(np.ptp(finger_points(as_design_file(design)), axis=0)))


def palm_keep_out(design: DesignFile, mechanism, coarse: float | None = None):
    """The palm's swept region in the finger's frame, grown by the clearance (None without
    a palm): ``tol.PART_CLEARANCE_REL`` of the finger's extent (its profile and joint).
    ``coarse``: sampled that coarsely, with hulls between samples
    (:func:`shapecli.geometry.sweep.swept_hulls`; the design search's screen)."""
    import manifold3d

    points = finger_points(design)
    gripper = design.gripper
    centre = np.array([0.0 if gripper is None else gripper.axis_x, 0.0])
    reach = 1.5 * float(np.max(np.linalg.norm(points - centre, axis=1)))
    palm = palm_polygon(gripper, reach)
    if palm is None:
        return None
    clearance = tol.PART_CLEARANCE_REL * finger_extent(design)
    step = 0.5 * clearance  # the sweep is grown by its step, then by the rest
    used = used_travel(design, mechanism)
    if coarse is None:
        region = swept_region(mechanism.pose, used, palm, step)
    else:
        region = swept_hulls(mechanism.pose, used, palm, step, coarse)
    return region.offset(clearance - step, manifold3d.JoinType.Round, circular_segments=64)


def part_for_design(
    design: DesignFile | dict,
    part_model,
    units: str | None = None,
    mechanism=None,
    keep_out: bool = True,
    coarse: float | None = None,
) -> tuple[Part, str]:
    """Build the part of a design (its JSON form), optionally converted to other units.

    ``mechanism``: the design's (built from its file when not given), for a gripper's
    palm keep-out (with ``keep_out``, when every first contact in the file passes and the
    file does not record that the part could not be kept out; ``coarse``: the keep-out's
    sweep, see :func:`palm_keep_out`). Returns the part and the units it is in.
    """
    design = as_design_file(design)
    profile = design.profile
    # pieces joined by bridges share their junction points: one contiguous working edge
    if not profile.joined:
        raise PartError(
            "segments",
            f"the design's {len(profile.segments)} profile segments are not joined end to "
            "end; expected one working edge (families joined by bridges)",
        )
    from_units = design.units
    to_units = units or from_units
    scale = UNIT_SCALE[(from_units, to_units)]
    raw = profile.points
    points = raw * scale
    normals = profile.normals
    mech = design.mechanism
    joint = mech.center * scale if mech.is_revolute else None
    scaled = part_model.replace(**{k: getattr(part_model, k) * scale for k in _LENGTHS})
    extent = float(np.max(np.ptp(raw, axis=0)))
    region = None
    # the palm's keep-out once the working profile makes every planned first contact (a
    # failing design is exported as it is, for a look at why it fails)
    palm = design.gripper is not None and design.gripper.palm is not None
    if keep_out and design.part_kept_out and palm and design.all_touched_as_planned:
        region = palm_keep_out(design, mechanism or design_mechanism_of(design), coarse)
        if region is not None and scale != 1.0:
            region = region.scale((scale, scale))
    return build_part(points, normals, scaled, joint, extent * scale, region), to_units


def clearance_of_part(
    design: DesignFile | dict, part_model, mechanism, checks, step: float | None = None
) -> tuple[list, object]:
    """The whole part's clearance (:func:`shapecli.checks.part.part_clearance`) on the way
    to each of ``checks`` (the design's first-contact checks), the part built from the
    design file as it is exported. Returns the rows and the failure that kept the part
    from being routed round the palm (None when it was): such a part (its hub or plate
    inside what the palm sweeps) is measured as built without the keep-out. ``step``: a
    coarser sweep, for the part's clearance (:func:`shapecli.checks.part.part_clearance`)
    and its palm keep-out (:func:`palm_keep_out`): the design search's screen."""
    _, rows, problem = part_and_clearance(design, part_model, mechanism, checks, step)
    return rows, problem


def part_and_clearance(
    design: DesignFile | dict, part_model, mechanism, checks, step: float | None = None
) -> tuple[Part, list, object]:
    """(the part measured, :func:`clearance_of_part`'s rows and failure): without ``step``
    that part is the one :func:`part_for_design` builds for export (``part_model``, the
    design's units) once the design records the clearance, so the exporter may take it."""
    design = as_design_file(design)
    problem = None
    try:
        coarse = None if step is None else tol.SEARCH_SWEEP_HULL_REL * finger_extent(design)
        part, _ = part_for_design(design, part_model, None, mechanism, coarse=coarse)
    except PartError as e:
        problem = failure("part", e.key, str(e).split(": ", 1)[-1])
        part, _ = part_for_design(design, part_model, None, mechanism, False)
    rows = part_clearance(
        mechanism, part.polygons, design.gripper, checks, finger_extent(design), step
    )
    return part, rows, problem
