"""Keep-out regions in a part's own frame: what a fixed body (the palm) sweeps relative to
the moving part over the configurations the part goes through.

A point x of the part at t = 0 is at A(t) x; it enters the palm P when x is in
A(t)^-1 P. The union over the configurations used is the region the part must stay out
of (whole-part clearance). Poses are sampled until
consecutive ones move the region's vertices by at most ``step``; the union is then grown
by that step, so it covers the motion between samples (conservative by at most ``step``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from shapecli.geometry.gripper import GripperLayout, gripper_layout
from shapecli.geometry.se2 import apply, inverse_pose

__all__ = [
    "assembly_palm",
    "outline_and_palm",
    "palm_polygon",
    "swept_hulls",
    "swept_region",
    "swept_samples",
]

# at most this many configurations are sampled for one region (a finer step is refused)
MAX_SAMPLES = 4096


def palm_polygon(gripper: GripperLayout | dict | None, reach: float) -> NDArray[np.float64] | None:
    """The palm's rectangle (counter-clockwise) from design.json's ``gripper`` section, as
    the assembly draws it; an unbounded palm (the ground) is ``reach`` wide either side of
    the axis and as deep, so it stands for a half-plane near the part. None: no palm."""
    gripper = gripper_layout(gripper)
    if gripper is None or gripper.palm is None:
        return None
    axis, palm = gripper.axis_x, gripper.palm
    h = palm.height
    if palm.half_width is None:
        half, depth = reach, reach
    else:
        half, depth = palm.half_width, palm.thickness
    return np.array(
        [[axis - half, h - depth], [axis + half, h - depth], [axis + half, h], [axis - half, h]]
    )


def assembly_palm(gripper: GripperLayout | dict | None, polygons) -> NDArray[np.float64] | None:
    """The palm's rectangle (counter-clockwise) as the gripper's assembly builds it (and
    the robot files): :func:`palm_polygon`'s, an unbounded palm (the ground) 1.25 x the
    parts' reach from the axis (``polygons``: the fingers' outlines) either side and as
    deep as its thickness. None: no palm."""
    gripper = gripper_layout(gripper)
    if gripper is None or gripper.palm is None:
        return None
    if gripper.palm.half_width is None:
        extent = np.concatenate(list(polygons))
        reach = float(np.max(np.abs(extent[:, 0] - gripper.axis_x)))
        gripper = gripper.with_palm_half_width(1.25 * reach)
    return palm_polygon(gripper, 0.0)


def swept_samples(pose, t_range: tuple[float, float], points: NDArray, step: float):
    """Configurations in ``t_range`` such that the points ``points`` (in W) seen from the
    part, A(t)^-1 x, move by at most ``step`` between consecutive ones."""
    t0, t1 = t_range
    n = 16
    while True:
        ts = np.linspace(t0, t1, n + 1)
        seen = apply(inverse_pose(pose(ts))[:, None], points[None])  # (n + 1, k, 2)
        moved = float(np.max(np.linalg.norm(np.diff(seen, axis=0), axis=-1), initial=0.0))
        if moved <= step or n >= MAX_SAMPLES:
            return ts
        n = min(MAX_SAMPLES, int(np.ceil(n * moved / step)) + 1)


def swept_region(pose, t_range: tuple[float, float], polygon: NDArray, step: float):
    """The union over t in ``t_range`` of A(t)^-1 ``polygon``, grown by ``step``, as a
    manifold3d CrossSection in the part's frame at t = 0."""
    import manifold3d

    polygon = np.asarray(polygon, dtype=float)
    ts = swept_samples(pose, t_range, polygon, step)
    seen = apply(inverse_pose(pose(ts))[:, None], polygon[None])
    pieces = [manifold3d.CrossSection([p.tolist()]) for p in seen]
    union = manifold3d.CrossSection.batch_boolean(pieces, manifold3d.OpType.Add)
    return union.offset(step, manifold3d.JoinType.Round, circular_segments=32)


def swept_hulls(pose, t_range: tuple[float, float], polygon: NDArray, step: float, coarse: float):
    """A faster :func:`swept_region` of a convex ``polygon`` (the palm): poses sampled so
    that its vertices move by at most ``coarse`` between them, and the convex hull of each
    consecutive pair, which holds the rigid motion between them but for the arcs' sagitta
    (a point moving by a chord c while turning by d has sagitta c tan(d / 4) / 2, at most
    ``coarse`` tan(d_max / 4) / 2), unioned and grown by ``step`` plus that sagitta: it
    contains the exact sweep grown by ``step``. What the design search screens with."""
    import manifold3d

    polygon = np.asarray(polygon, dtype=float)
    ts = swept_samples(pose, t_range, polygon, coarse)
    poses = pose(ts)
    seen = apply(inverse_pose(poses)[:, None], polygon[None])
    turn = np.abs(np.diff(np.unwrap(np.arctan2(poses[:, 1, 0], poses[:, 0, 0]))))
    sagitta = 0.5 * coarse * float(np.tan(np.max(turn, initial=0.0) / 4.0))
    pieces = [
        manifold3d.CrossSection([np.concatenate([a, b]).tolist()]).hull()
        for a, b in zip(seen[:-1], seen[1:], strict=True)
    ] or [manifold3d.CrossSection([seen[0].tolist()])]
    union = manifold3d.CrossSection.batch_boolean(pieces, manifold3d.OpType.Add)
    return union.offset(step + sagitta, manifold3d.JoinType.Round, circular_segments=32)


def outline_and_palm(polygons, gripper: GripperLayout | dict | None):
    """A planar part's outline (``polygons`` at t = 0) as a manifold3d CrossSection, the
    gripper's axis, the outline's vertices and the palm's CrossSection (None without a
    palm; an unbounded one a rectangle 1.5 x the part's reach about the axis): what the
    whole-part clearance and the travel's stop measure overlaps with."""
    import manifold3d

    gripper = gripper_layout(gripper)
    axis = 0.0 if gripper is None else gripper.axis_x
    part = manifold3d.CrossSection([p.tolist() for p in polygons], manifold3d.FillRule.EvenOdd)
    vertices = np.concatenate(polygons)
    reach = 1.5 * float(np.max(np.linalg.norm(vertices - [axis, 0.0], axis=1)))
    rect = palm_polygon(gripper, reach)
    palm = None if rect is None else manifold3d.CrossSection([rect.tolist()])
    return part, axis, vertices, palm
