"""The MLab Hand's grasps planned: every grasp of a ``hand`` section as strips on finger 0
and the objects that check them (thesis §8.2.3; docs/conventions.md §6), and the hand
task's size. The hand's frame is :mod:`shapecli.targets.hand_frame`, the grasps' contacts
:mod:`shapecli.targets.hand_grasps`, the objects :mod:`shapecli.targets.hand_objects`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from shapecli.targets.cone import offset_varies, planned_elevation, planned_elevations
from shapecli.targets.family import ContactFamily
from shapecli.targets.hand_frame import strip_name
from shapecli.targets.hand_grasps import (
    enveloping_spheres,
    finger0_pending,
    fingertip_cylinders,
    fingertip_spheres,
    lying_cylinders,
    pinch_length,
    pinch_prisms,
)
from shapecli.targets.hand_mesh import mesh_strips
from shapecli.targets.hand_objects import BoxObjects, RoundObjects
from shapecli.targets.plan import CHECK_DENSITY

__all__ = ["HandPlan", "grasp_family", "hand_size", "plan_hand"]


@dataclass(frozen=True)
class HandPlan:
    """The hand's grasps as strips on finger 0 and the spheres that check them."""

    families: list
    starts: list[float]
    objects: list[RoundObjects]
    crowns: list = None  # per family: curvature across its strip (pinch), or None
    patches: list = None  # explicit patches: (name, points (m, k, 3), normals, start)
    seconds: float = 0.0  # how long planning took (the "targets" stage)
    meshes: dict = None  # the mesh of each mesh grasp, by its index (to plan again)


def plan_hand(model, meshes: dict | None = None) -> HandPlan:
    """Strips and check objects for every grasp and explicit contact of a ``hand`` section
    (each grasp type planned by its entry in ``_PLANNERS``); ``meshes``: the mesh of each
    ``mesh`` grasp, by its index (:func:`shapecli.config.mesh_file.hand_meshes`)."""

    plan = _Lists([], [], [], [])
    for i, grasp in enumerate(model.grasps):
        name = grasp_family(grasp.name, grasp.type, i)
        if grasp.type == "mesh":
            _mesh(grasp, name, (meshes or {})[i], model, plan, i)
            continue
        _PLANNERS[grasp.type](grasp, name, model, plan)
    families, starts, objects, crowns = plan
    patches = []
    for c in model.contacts:  # explicit strips and patches (no objects to close on)
        if c.grid is None:
            families.append(ContactFamily.from_polyline(c.name, c.points, c.normals, c.samples))
            starts.append(None if c.start_deg is None else math.radians(c.start_deg))
            crowns.append(None)
        else:
            normals = np.asarray(c.grid.normals, dtype=float)
            normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
            patches.append(
                (c.name, np.asarray(c.grid.points, dtype=float), normals, math.radians(c.start_deg))
            )
    return HandPlan(families, starts, objects, crowns, patches, meshes=meshes or {})


def grasp_family(name: str | None, kind: str, index: int) -> str:
    """The strip (family) name of the hand's grasp ``index``: its ``name``, else its type
    and index."""
    return name or f"{kind}-{index}"


class _Lists(NamedTuple):
    """What the planners append to: strips, their starts, check objects, crowns."""

    families: list
    starts: list
    objects: list
    crowns: list


def _pinch(grasp, name: str, model, plan: _Lists) -> None:
    # auto: its start is found on the finger made without its strips
    # (shapecli.design.derive), which plans this grasp again with its value
    if grasp.start_deg != "auto":
        _plan_pinch(grasp, name, plan.families, plan.starts, plan.objects)
        plan.crowns.extend([1.0 / grasp.crown_radius] * 2)


def _mesh(grasp, name: str, mesh, model, plan: _Lists, index: int) -> None:
    families, objects = mesh_strips(grasp, name, mesh, int(model.fingers), index)
    start = None if grasp.start_deg is None else math.radians(grasp.start_deg)
    plan.families.extend(families)
    plan.objects.extend(objects)
    plan.starts.extend([start] * len(families))
    plan.crowns.extend([None] * len(families))


def _prismatic_enveloping(grasp, name: str, model, plan: _Lists) -> None:
    shared = None  # finger0 omitted or auto (found): no grasp's strip shared
    if grasp.finger0 not in (None, "auto"):
        enveloping = [g for g in model.grasps if g.type == "circular_enveloping"]
        shared = next((g for g in enveloping if g.name == grasp.finger0), None)
    added = _plan_prismatic_enveloping(
        grasp, name, plan.families, plan.starts, plan.objects, shared
    )
    plan.crowns.extend([None] * added)


def _elevation(grasp, radii):
    """A sphere grasp's planned elevation (deg): one number, or one a radius where its
    cone's offset varies along the radii."""
    one = planned_elevation(grasp)
    return planned_elevations(grasp, radii) if one is None else one


def _round(strip, smallest_first: bool, axis=None):
    """A planner of one strip every finger shares (objects on the palm's axis): ``strip(radii,
    grasp)`` its contacts and objects, from the smallest radius or the largest, the
    objects' ``axis`` (cylinders)."""

    def plan_round(grasp, name: str, model, plan: _Lists) -> None:
        lo, hi = grasp.radius
        values = (lo, hi) if smallest_first else (hi, lo)
        count = CHECK_DENSITY * (grasp.samples - 1) + 1
        radii = np.linspace(values[0], values[1], count)
        pp, nn, centres = strip(radii, grasp)
        # a constant elevation makes a straight strip, kept exactly straight from its ends;
        # one that varies with the radius a curve through every checked sphere's contact
        # (sample k the contact on the k-th sampled sphere, every CHECK_DENSITY-th)
        curved = offset_varies(getattr(grasp, "normal_offset_deg", 0.0))
        p, n = (pp, nn) if curved else strip(np.array(values), grasp)[:2]
        along = np.linspace(0.0, 1.0, count) if curved else None
        plan.families.append(ContactFamily.from_polyline(name, p, n, grasp.samples, along))
        plan.crowns.append(None)
        plan.starts.append(None if grasp.start_deg is None else math.radians(grasp.start_deg))
        sampled = np.arange(count) % CHECK_DENSITY == 0
        axes = None if axis is None else np.broadcast_to(axis, centres.shape).copy()
        plan.objects.append(RoundObjects(name, grasp.type, centres, radii, pp, nn, sampled, axes))

    return plan_round


_PLANNERS = {
    # away from the joint: small spheres touch the proximal part
    "circular_enveloping": _round(lambda r, g: enveloping_spheres(r, _elevation(g, r)), True),
    "circular_fingertip": _round(
        lambda r, g: fingertip_spheres(r, g.height, _elevation(g, r)), False
    ),
    "prismatic_fingertip": _round(
        lambda r, g: fingertip_cylinders(r, g.height), False, (0.0, 0.0, 1.0)
    ),
    "prismatic_enveloping": _prismatic_enveloping,
    "pinch": _pinch,
}


def _plan_pinch(grasp, name: str, families: list, starts: list, objects: list) -> None:
    """The two strips a pinch puts on finger 0 (fingers 1 and 2) and their prisms."""

    length = pinch_length(grasp)
    count = CHECK_DENSITY * (grasp.samples - 1) + 1
    sides = np.linspace(*grasp.side, count)
    sampled = np.arange(count) % CHECK_DENSITY == 0
    for finger in (1, 2):
        fam = strip_name(name, finger)
        p, n, *_ = pinch_prisms(np.array(grasp.side), grasp.height, grasp.offset, length, finger)
        families.append(ContactFamily.from_polyline(fam, p, n, grasp.samples))
        starts.append(math.radians(grasp.start_deg))
        pp, nn, centres, half, axes = pinch_prisms(
            sides, grasp.height, grasp.offset, length, finger
        )
        objects.append(
            BoxObjects(fam, "pinch", finger, sides, centres, half, axes, pp, nn, sampled)
        )


def _plan_prismatic_enveloping(grasp, name, families, starts, objects, shared=None) -> int:
    """The strips on finger 0 (its own contacts and fingers 1, 2 turned onto it; finger 0's
    none when it shares the ``shared`` circular_enveloping grasp's strip or touches where
    the finger meets it, ``finger0: auto``) and the cylinders that check every finger.
    Returns how many strips it added."""

    lo, hi = grasp.radius
    count = CHECK_DENSITY * (grasp.samples - 1) + 1
    radii = np.linspace(lo, hi, count)
    sampled = np.arange(count) % CHECK_DENSITY == 0
    if shared is not None:  # finger 0 touches the circles of the shared grasp's spheres
        one = planned_elevation(shared)  # or at each checked radius, where it varies
        grasp = grasp.replace(
            elevation_deg=one if one is not None else tuple(planned_elevations(shared, radii))
        )
    if grasp.axis_x == "auto":
        return 0  # the cylinders' place is found on the finger made without this grasp
    added = 0
    # auto: a finger's contacts are found on the finger made without them
    # (shapecli.design.derive), which plans this grasp again with their values
    own = grasp.finger0 is None
    fingers = (() if finger0_pending(grasp) else (0,)) + (
        () if grasp.oblique_elevation_deg == "auto" else (1, 2)
    )
    for finger in fingers:
        fam = strip_name(name, finger)
        pp, nn, centres, axes = lying_cylinders(radii, grasp, finger)
        objects.append(
            RoundObjects(fam, grasp.type, centres, radii, pp, nn, sampled, axes, finger=finger)
        )
        if finger == 0 and not own:
            continue
        # the strip through its contacts at the sample radii (exactly straight when the
        # elevation and offset are constant: from_polyline keeps a straight polyline so)
        p, n, _, _ = lying_cylinders(np.linspace(lo, hi, grasp.samples), grasp, finger)
        families.append(ContactFamily.from_polyline(fam, p, n, grasp.samples))
        start = grasp.start_deg if finger == 0 else grasp.oblique_start_deg
        starts.append(None if start is None else math.radians(start))
        added += 1
    return added


def hand_size(plan: HandPlan, joint_point) -> float:
    """A hand task's size: the diagonal of the box round every strip, patch and the joint."""
    pts = np.concatenate(
        [f.points for f in plan.families]
        + [p[1].reshape(-1, 3) for p in plan.patches]
        + [np.atleast_2d(np.asarray(joint_point, dtype=float))]
    )
    return float(np.linalg.norm(np.ptp(pts, axis=0)))
