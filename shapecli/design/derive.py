"""Grasp values a hand task leaves to the finger itself (``auto``).

(A pinch's offset and crown radius follow from the finger's crown alone and are found
when the task loads: :func:`shapecli.targets.hand_grasps.pinch_on_crown`.)

A lying cylinder (thesis Fig. 34, prismatic enveloping) meets fingers 1 and 2 across their
bases: where on the finger's crowned flank it lands follows from the rest of the finger.
Planned anywhere else the oblique strips fight the cradle. With ``oblique_elevation_deg:
auto`` the finger is first made without those strips, fingers 1 and 2 are closed on the
cylinders, and the elevation, offset and start of their first touches become the strips'
plan (at the grasp's sample radii), so the task states only the cylinders' sizes.

A pinch's prisms meet the pad the other grasps shape (thesis Fig. 39): with ``start_deg:
auto`` its start is where finger 1 first touches the smallest prism on that same finger
(made without the pinch's strips), which puts the planned contact where the pad is.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from shapecli.checks.first_contact3d import first_touch_boxes, first_touch_spheres
from shapecli.design.travel import solved_widened
from shapecli.errors import InfeasibleFamily
from shapecli.geometry.se3 import rz
from shapecli.synth import synthesize
from shapecli.synth.hand import synthesize_hand
from shapecli.targets.hand_frame import FINGER_AZIMUTHS, finger_strips, strip_name, to_finger0
from shapecli.targets.hand_grasps import pinch_length, pinch_prisms
from shapecli.targets.mlab_hand import hand_size, plan_hand

__all__ = [
    "derived_task",
    "oblique_from_first_touch",
    "pinch_from_first_touch",
    "solved_derived",
]

_FINGER = 1  # fingers 1 and 2 are mirror images: finger 1's touches give both


def derived_task(task):
    """``task`` with every ``auto`` grasp value found and, for a planar one, its travel
    widened where it may and must be (:mod:`shapecli.design.travel`); unchanged when
    there is nothing to find."""
    return _derived(task)[0]


def solved_derived(task, method: str = "exact", interpolation: str = "rbf"):
    """(:func:`derived_task` of ``task``, its solution by ``method``): the derived task is
    solved once, the widened travel's last solve reused where it is that solve (the exact
    method's; :func:`shapecli.design.travel.solved_widened`)."""
    task, solution = _derived(task)
    if solution is None or method != "exact":
        solution = synthesize(task, method, interpolation)
    return task, solution


def _derived(task):
    """(the derived task, its exact solution or None where deriving did not solve it)."""
    hand = task.hand_spec
    if hand is None:
        return solved_widened(task)
    grasps = list(hand.grasps)
    lying = [
        k
        for k, g in enumerate(grasps)
        if g.type == "prismatic_enveloping" and g.oblique_elevation_deg == "auto"
    ]
    pinch = [k for k, g in enumerate(grasps) if g.type == "pinch" and g.start_deg == "auto"]
    auto = lying + pinch
    if not auto:
        return task, None
    # one finger made without every auto grasp's strips gives them all
    surface = synthesize_hand(task).surface
    for k in lying:
        grasps[k] = oblique_from_first_touch(task.mechanism, surface, grasps[k], k)
    for k in pinch:
        grasps[k] = pinch_from_first_touch(task.mechanism, surface, grasps[k], k)
    derived = hand.replace(grasps=tuple(grasps))
    plan = replace(plan_hand(derived, task.hand.meshes), seconds=task.hand.seconds)
    paths = dict(task.family_paths)
    for k in auto:
        label = grasps[k].name or f"{grasps[k].type}-{k}"
        for f in plan.families:
            if f.name in finger_strips(label):
                paths[f.name] = ("hand", "grasps", k)
    out = replace(
        task,
        families=plan.families,
        starts=plan.starts,
        hand=plan,
        hand_spec=derived,
        size=hand_size(plan, task.mechanism_spec.point),
        family_paths=paths,
    )
    return out, None  # the finger made without the auto strips is not this one


def pinch_from_first_touch(mechanism, surface, grasp, index: int):
    """A pinch with its start where finger 1 first touches its smallest prism on
    ``surface``: the pinch strips lie on the pad the other grasps shape (the prism's face
    meets the crown where it slopes 30 deg), so planned at any other t they fight it."""
    side = np.array([grasp.side[0]])
    *_, centres, half, axes = pinch_prisms(
        side, grasp.height, grasp.offset, pinch_length(grasp), _FINGER
    )
    touch = first_touch_boxes(mechanism, surface, centres, half, axes)
    if not np.isfinite(touch.t[0]):
        raise InfeasibleFamily(
            strip_name(grasp.name or f"pinch-{index}", _FINGER),
            0,
            f"finger {_FINGER} never touches the prism of side {side[0]:.6g} within its travel "
            "on the finger made without the pinch's strips, so no start can be derived (auto)",
            "give start_deg (a number or {search: [min, max]})",
        )
    return grasp.replace(start_deg=math.degrees(float(touch.t[0])))


def oblique_from_first_touch(mechanism, surface, grasp, index: int):
    """A prismatic enveloping grasp with fingers 1 and 2's elevation, offset (lists at its
    sample radii) and start where finger 1 first touches its cylinders on ``surface``."""
    lo, hi = grasp.radius
    r = np.linspace(lo, hi, grasp.samples)
    x0 = float(grasp.axis_x)
    centres = np.stack([np.full_like(r, x0), np.zeros_like(r), r], -1)
    axes = np.broadcast_to([0.0, 1.0, 0.0], centres.shape)
    c0, a0 = to_finger0(_FINGER, centres, axes)
    touch = first_touch_spheres(mechanism, surface, c0, r, axes=a0)
    name = strip_name(grasp.name or f"prismatic_enveloping-{index}", _FINGER)
    missed = np.flatnonzero(~np.isfinite(touch.t))
    if missed.size:
        i = int(missed[0])
        raise InfeasibleFamily(
            name,
            i,
            f"finger {_FINGER} never touches the lying cylinder r = {r[i]:.6g} within its travel "
            "on the finger made without its strips, so no contact can be derived (auto)",
            "give oblique_elevation_deg, offset and oblique_start_deg",
        )
    phi = FINGER_AZIMUTHS[_FINGER]
    p = touch.point @ rz(phi).T  # finger 1's contact in W
    beta = np.degrees(np.arctan2(p[:, 2] - r, x0 - p[:, 0]))
    side = -1.0  # finger 1's bevel leans to -y (targets.hand_grasps.lying_cylinders)
    offset = side * (p[:, 1] * math.cos(-phi) + math.sin(-phi) * p[:, 0])
    if not (offset > 0).all():
        i = int(np.flatnonzero(offset <= 0)[0])
        raise InfeasibleFamily(
            name,
            i,
            f"finger {_FINGER} first touches the lying cylinder r = {r[i]:.6g} on the wrong side "
            f"of its centre line (offset {offset[i]:.3g}), so no flank contact can be derived",
            "give oblique_elevation_deg, offset and oblique_start_deg",
        )
    return grasp.replace(
        oblique_elevation_deg=tuple(float(b) for b in beta),
        offset=tuple(float(o) for o in offset),
        oblique_start_deg=math.degrees(float(touch.t[0])),
    )
