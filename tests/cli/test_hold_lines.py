"""The report's holding lines and a design's holding warning (shapecli.cli.hold_lines,
shapecli.checks.hand_hold.hold_warnings): how many objects fail each load, how much of it
is held (never rounded up to all of it), and the warning naming the worst dropped object."""

import math

import numpy as np
import pytest

from shapecli.checks.hand_hold import ObjectHold, hold_warnings
from shapecli.checks.hold import Hold
from shapecli.cli.hold_lines import hold_lines

GRAVITY = [f"gravity {s}{a}" for a in "xyz" for s in "+-"]
PUSHES = [f"push {s}{a}" for a in "xy" for s in "+-"]


def _object(size: float, margins: dict) -> ObjectHold:
    """A sphere's holding analysis: every load held twice over but those in ``margins``."""
    loads = tuple(
        Hold(n, m >= 1.0, m, 1.0 / m if m > 0 else math.inf, math.nan)
        for n in GRAVITY + PUSHES
        for m in [margins.get(n, 2.0)]
    )
    return ObjectHold("tips", "tips", size, np.zeros(3), 3, 0, loads, 0.2)


def test_a_failing_load_says_how_many_objects_fail_it_and_is_never_held_to_1():
    holds = [
        _object(0.5, {"push -x": 0.99996}),
        _object(0.6, {"push -x": 0.99998, "push +y": -0.0}),
        _object(0.7, {}),
    ]
    (line,) = hold_lines(holds)[1:]
    assert "3 of 3 held under gravity in all six directions, 1 against the pushes" in line
    assert "push -x (2 of 3; held to 0.99996 of it)" in line
    assert "push +y (1 of 3; held to 0 of it)" in line  # not "-0"
    assert line.endswith("; no torque holds every load")  # a load held by no force at all


def test_a_failing_grasp_says_how_much_more_torque_holds_every_load():
    """The forces scale with the motor's torque (its bound is the analysis's only one): the
    least margin 0.779 is held from 1/0.779 = 1.2837x it, said rounded up (1.29, not
    1.28, which would still fall short)."""
    from shapecli.checks.hold import load_margin
    from shapecli.checks.hold_contacts import Contacts, Joints

    holds = [_object(0.5, {"push -x": 0.779}), _object(0.6, {"push +x": 0.9})]
    (line,) = hold_lines(holds)[1:]
    assert line.endswith("; every load held from 1.29x the motor's torque")
    # the scaling it rests on: two jaws on one motor, a pull held in proportion to its torque
    points, normals = np.array([[-1.0, 0, 0], [1.0, 0, 0]]), np.array([[1.0, 0, 0], [-1.0, 0, 0]])
    axes = np.array([[0.0, 0, -1], [0.0, 0, -1]])  # each finger's push closes it
    pivots = points + [[0, -4.0, 0], [0, 4.0, 0]]

    def margin(torque):
        joints = Joints(np.array([0, 1]), pivots, axes, torque)
        return load_margin(Contacts(points, normals, 0.5, joints=joints), [0, 0.3, 0.2, 0, 0, 0])

    assert 0.5 < margin(8.0) < 1e3  # a finite grip's
    assert margin(8.0 / 0.779) == pytest.approx(margin(8.0) / 0.779, rel=1e-9)


def test_a_design_warns_of_the_worst_object_dropped_under_gravity_at_its_friction():
    held = [_object(0.5, {}), _object(0.6, {"push +x": 0.5})]
    assert hold_warnings(held, {"friction": 0.3}, "in") == []
    assert hold_warnings(None, None, "in") == []
    dropped = held + [_object(0.7, {"gravity +z": 0.4}), _object(0.8, {"gravity -y": 0.9})]
    (warning,) = hold_warnings(dropped, {"friction": 0.3}, "in")
    assert warning.level == "warning"
    assert str(warning).endswith(
        "holding analysis: tips: the object of size 0.7 is not held under gravity +z at "
        "friction 0.3 (the grip balances 0.4 of it; 2 of 4 objects not held under gravity)"
    )
