"""Spatial synthesis of the MLab Hand's finger (thesis §8.2.3).

Stages: every grasp's strip on finger 0 (exact ODE, :mod:`shapecli.synth.spatial`), the
centre line's bridges and lead, and one working surface through all strips and patches
(:mod:`shapecli.geometry.surface`). The checks of that surface (at every strip sample, and
the first contact of every object) are :mod:`shapecli.checks.hand`'s.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from shapecli import tolerances as tol
from shapecli.errors import InfeasibleFamily, SurfaceError
from shapecli.geometry.surface import fit_surface
from shapecli.geometry.units import UNIT_SCALE
from shapecli.synth.centre_line import in_joint_plane, lead_in, solve_centre_line
from shapecli.synth.claims import claimed_twice
from shapecli.synth.spatial import solve_patch, solve_strip

__all__ = ["HandSolution", "outline_taper", "outline_z", "synthesize_hand"]


@dataclass(frozen=True)
class HandSolution:
    """The finger's strips, bridges, patches and the working surface fitted through them."""

    strips: list
    bridges: list
    patches: list
    surface: object
    stage_times: dict = field(default_factory=dict)


def outline_taper(outline, z: tuple[float, float]) -> tuple[float, float, float] | None:
    """(za, zb, tip_width / width) for :class:`shapecli.geometry.surface.HeightSurface` on
    an outline spanning ``z`` (None: no taper)."""
    if outline.tip_width is None:
        return None
    za, zb = outline.taper_z or z
    return (float(za), float(zb), float(outline.tip_width) / float(outline.width))


def outline_z(outline, fit_points) -> tuple[float, float]:
    """The working surface's height range: the outline's ``z``, its ``auto`` top (or the
    whole range when omitted) from the constraints' highest (lowest) point."""
    top = float(fit_points[:, 2].max())
    if outline.z is None:
        return float(fit_points[:, 2].min()), top
    lo, hi = outline.z
    if hi == "auto":
        if not float(lo) < top:
            raise SurfaceError(
                f"hand.outline.z: [{float(lo):g}, auto]: the highest constraint is at "
                f"{top:g}; expected min below it"
            )
        return float(lo), top
    return float(lo), float(hi)


def synthesize_hand(task) -> HandSolution:
    """Strips, bridges, patches and the working surface of a ``hand`` task."""
    times = {"targets": task.hand.seconds}  # planned when the task was loaded
    started = time.perf_counter()
    centre = solve_centre_line(task.mechanism, task.families, task.starts, task.size)
    for fam, start in zip(task.families, centre.starts, strict=True):
        if start is None:
            raise InfeasibleFamily(
                fam.name,
                0,
                "it lies off the finger's centre plane, so no bridge can choose its start",
                "give this grasp a start_deg",
            )
    strips = [
        solve_strip(task.mechanism, fam, start, task.size)
        for fam, start in zip(task.families, centre.starts, strict=True)
    ]
    patches = [
        solve_patch(name, task.mechanism, P, N, t0) for name, P, N, t0 in task.hand.patches or []
    ]
    times["strips"] = time.perf_counter() - started
    hand = task.hand_spec
    bridges = list(centre.bridges)
    lead = _lead(task, strips, hand)
    if lead is not None:
        bridges.insert(0, lead)
    # the fit's pieces: the strips, the bridges joining the centre-line strips
    # (synth.centre_line) and each patch row (fixed lam), each a curve of its own for the
    # knots' turning measure
    pieces = (
        [(s.shape, s.shape_normals) for s in strips]
        + [(b.points, b.normals) for b in bridges]
        + [row for p in patches for row in zip(p.shape, p.shape_normals, strict=True)]
    )
    fit_points = np.concatenate([p for p, _ in pieces])
    fit_normals = np.concatenate([n for _, n in pieces])
    groups = np.concatenate([np.full(len(p), k) for k, (p, _) in enumerate(pieces)])
    half = 0.5 * hand.outline.width
    z_span = outline_z(hand.outline, fit_points)
    mark = time.perf_counter()
    try:
        surface = fit_surface(
            fit_points,
            fit_normals,
            (-half, half, *z_span),
            tuple(hand.surface.intervals),
            hand.surface.smoothing,
            task.size,
            taper=outline_taper(hand.outline, z_span),
            groups=groups,
            crown=_crown(strips, task.hand.crowns),
            crown_curvature=(
                0.0 if hand.surface.crown_radius is None else 1.0 / hand.surface.crown_radius
            ),
            # the lead keeps the strip's curvature only at the junction: let it jump there
            breaks=() if lead is None else (float(lead.points[-1, 2]),),
            inch=UNIT_SCALE[("in", task.units)],
        )
    except SurfaceError as e:
        # whether any finger could make these strips: one lying inside another's objects
        claim = claimed_twice(task.mechanism, strips, task.hand.objects, task.size)
        pieces_only = [p for p, _ in pieces]
        raise _located_surface_error(e, pieces_only, strips, bridges, patches, claim) from None
    times["surface fit"] = time.perf_counter() - mark
    return HandSolution(strips, bridges, patches, surface, times)


def _lead(task, strips, hand):
    """The centre line's lead into its lowest strip (:func:`shapecli.synth.centre_line.lead_in`)
    where the task's outline reaches below every centre-line strip and bridge; else None."""
    if hand.outline.z is None:
        return None
    on = [
        s
        for s, f in zip(strips, task.families, strict=True)
        if in_joint_plane(task.mechanism, f, task.size)
    ]
    if not on:
        return None
    low = min(on, key=lambda s: float(s.shape[:, 2].min()))
    z_low = float(hand.outline.z[0])
    if z_low >= float(low.shape[:, 2].min()) - tol.VERIFY_POSITION_REL * task.size:
        return None
    return lead_in(
        task.mechanism,
        low.name,
        low.shape,
        low.shape_normals,
        z_low,
        math.radians(hand.surface.lead_deg),
    )


def _located_surface_error(error, pieces, strips, bridges, patches, claim=None):
    """The fit's refusal, naming the strip (and sample), bridge or patch it concerns, and
    ``claim`` (:func:`shapecli.synth.claims.claimed_twice`) when two grasps conflict."""
    if claim:
        error = SurfaceError(f"{error}; {claim}", getattr(error, "index", None))
    names = (
        [s.name for s in strips]
        + [f"bridge {b.name}" for b in bridges]
        + [f"patch {p.name}" for p in patches for _ in p.shape]
    )
    index = getattr(error, "index", None)
    if index is not None:
        ends = np.cumsum([len(p) for p in pieces])
        k = int(np.searchsorted(ends, index, side="right"))
        sample = index - (int(ends[k - 1]) if k else 0)
        if k < len(strips):  # a strip: located at its grasp or contact in the task file
            return InfeasibleFamily(
                strips[k].name,
                sample,
                str(error),
                "move this grasp's contacts, its start, or the finger's outline",
            )
        return SurfaceError(f"hand.outline: {names[k]}: {error}")
    return SurfaceError(f"hand.outline: {error}")


def _crown(strips, crowns):
    """The surface fit's curvature-across rows for the strips that ask for one (pinch)."""
    picked = [(s, k) for s, k in zip(strips, crowns or [None] * len(strips), strict=True) if k]
    if not picked:
        return None
    points = np.concatenate([s.shape for s, _ in picked])
    normals = np.concatenate([s.shape_normals for s, _ in picked])
    kappa = np.concatenate([np.full(len(s.shape), k) for s, k in picked])
    return points, kappa, normals[:, 1] / -normals[:, 0]
