"""The hand's holding analysis per object (shapecli.checks.hand_hold): where an object
rests on the palm, and the shipped hand's verdicts as the physics check finds them."""

import numpy as np
import trimesh

from shapecli import tolerances as tol
from shapecli.checks.hand_hold import _footprint


def test_a_flat_bottom_rests_on_its_footprints_corners_and_a_round_one_on_a_point():
    can = trimesh.creation.cylinder(radius=1.0, height=2.0, sections=96)
    v = np.array(can.vertices)
    low = v[v[:, 2] <= v[:, 2].min() + 1e-9]
    corners = _footprint(low, 1e-3)
    assert 3 <= len(corners) <= tol.HOLD_PALM_CORNERS
    assert np.allclose(np.hypot(corners[:, 0], corners[:, 1]), 1.0)  # on the rim
    ball = np.array(trimesh.creation.icosphere(subdivisions=4).vertices)
    flat = tol.HOLD_PALM_FLAT_REL * 2.0 * np.sqrt(3)
    low = ball[ball[:, 2] <= ball[:, 2].min() + flat]
    (point,) = _footprint(low, flat)  # its lowest vertex
    assert np.isclose(point[2], -1.0, atol=1e-12)


def test_a_line_rests_on_its_two_ends():
    low = np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0]])
    ends = _footprint(low, 1e-3)
    assert {tuple(e) for e in ends} == {(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)}


def test_the_conditions_are_the_simulation_sections():
    from shapecli.checks.hold_conditions import HoldConditions

    c = HoldConditions.of({"friction": 0.7, "object_mass": 0.2, "motor": {"grip": 3.0}}, "in")
    assert (c.friction, c.palm_friction, c.mass, c.grip_force) == (0.7, 0.7, 0.2, 3.0)
    assert np.isnan(c.stall_torque)
    # a stall torque in N m, with the task's unit in metres (0.1 N m is 100 N mm)
    mm = HoldConditions.of({"motor": {"stall_torque": 0.1}}, "mm")
    assert mm.stall_torque / mm.metres == 100.0
