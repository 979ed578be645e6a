"""Grasp values a hand task leaves to the finger itself (``auto``).

(A pinch's offset and crown radius follow from the finger's crown alone and are found
when the task loads: :func:`shapecli.targets.hand_grasps.pinch_on_crown`.)

A lying cylinder (thesis Fig. 34, prismatic enveloping) meets fingers 1 and 2 across their
bases: where on the finger's crowned flank it lands follows from the rest of the finger.
Planned anywhere else the oblique strips fight the cradle. With ``oblique_elevation_deg:
auto`` the finger is first made without those strips, fingers 1 and 2 are closed on the
cylinders, and the elevation, offset and start of their first touches become the strips'
plan (at the grasp's sample radii), so the task states only the cylinders' sizes; with
``axis_x: auto`` the cylinders lie where all three fingers touch them at once
(:mod:`shapecli.design.lying`).

A pinch's prisms meet the pad the other grasps shape (thesis Fig. 39): with ``start_deg:
auto`` its start is where finger 1 first touches the smallest prism on that same finger
(made without the pinch's strips), which puts the planned contact where the pad is.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from shapecli.checks.first_contact3d import first_touch_boxes
from shapecli.design.lying import (
    FINGER,
    axis_from_first_touch,
    finger0_from_first_touch,
    oblique_from_first_touch,
)
from shapecli.design.travel import solved_widened
from shapecli.errors import InfeasibleFamily
from shapecli.synth import synthesize
from shapecli.synth.hand import synthesize_hand
from shapecli.targets.hand_frame import strip_name
from shapecli.targets.hand_grasps import finger0_pending, pinch_length, pinch_prisms
from shapecli.targets.mlab_hand import hand_size, plan_hand

__all__ = [
    "derived_task",
    "pinch_from_first_touch",
    "solved_derived",
]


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
        if g.type == "prismatic_enveloping"
        and ("auto" in (g.oblique_elevation_deg, g.axis_x) or finger0_pending(g))
    ]
    pinch = [k for k, g in enumerate(grasps) if g.type == "pinch" and g.start_deg == "auto"]
    auto = lying + pinch
    if not auto:
        return task, None
    # one finger made without every auto grasp's strips gives them all
    surface = synthesize_hand(task).surface
    for k in lying:
        grasps[k] = _lying_from_first_touch(task.mechanism, surface, grasps[k], k, hand)
    for k in pinch:
        grasps[k] = pinch_from_first_touch(task.mechanism, surface, grasps[k], k)
    derived = hand.replace(grasps=tuple(grasps))
    plan = replace(plan_hand(derived, task.hand.meshes), seconds=task.hand.seconds)
    # the strips found here already have their grasp's path: the task's maps every grasp's
    # finger strips (shapecli.config.resolve)
    out = replace(
        task,
        families=plan.families,
        starts=plan.starts,
        hand=plan,
        hand_spec=derived,
        size=hand_size(plan, task.mechanism_spec.point),
    )
    return out, None  # the finger made without the auto strips is not this one


def pinch_from_first_touch(mechanism, surface, grasp, index: int):
    """A pinch with its start where finger 1 first touches its smallest prism on
    ``surface``: the pinch strips lie on the pad the other grasps shape (the prism's face
    meets the crown where it slopes 30 deg), so planned at any other t they fight it."""
    side = np.array([grasp.side[0]])
    *_, centres, half, axes = pinch_prisms(
        side, grasp.height, grasp.offset, pinch_length(grasp), FINGER
    )
    touch = first_touch_boxes(mechanism, surface, centres, half, axes)
    if not np.isfinite(touch.t[0]):
        raise InfeasibleFamily(
            strip_name(grasp.name or f"pinch-{index}", FINGER),
            0,
            f"finger {FINGER} never touches the prism of side {side[0]:.6g} within its travel "
            "on the finger made without the pinch's strips, so no start can be derived (auto)",
            "give start_deg (a number or {search: [min, max]})",
        )
    return grasp.replace(start_deg=math.degrees(float(touch.t[0])))


def _lying_from_first_touch(mechanism, surface, grasp, index: int, hand):
    """A prismatic enveloping grasp with its ``auto`` values found on ``surface``: the
    cylinders' axis first (where the fingers touch them together), then finger 0's
    elevation and fingers 1 and 2's contacts there."""
    if grasp.axis_x == "auto":
        grasp = axis_from_first_touch(mechanism, surface, grasp, index, hand.palm_radius)
    elif finger0_pending(grasp):
        grasp = finger0_from_first_touch(mechanism, surface, grasp, index)
    if grasp.oblique_elevation_deg == "auto":
        grasp = oblique_from_first_touch(mechanism, surface, grasp, index)
    return grasp
