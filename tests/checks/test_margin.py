"""The margin of a design (shapecli.checks.margin): a gripper's palm and finger gaps at
each planned first contact against brute-force distances, a hand's contacts against the
outline's edges measured on a densely sampled boundary."""

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.geometry.surface import HeightSurface


def test_the_gripper_margin_is_the_smallest_gap_at_the_planned_contacts(shipped):
    task, design = (
        shipped.task("scale_invariant_gripper"),
        shipped.design("scale_invariant_gripper"),
    )
    margin = design.margin
    points = design.profile_points
    palm = design.gripper["palm"]
    finger, palm_gap = math.inf, math.inf
    for c in design.first_contact:
        posed = apply(task.mechanism.pose(np.array(c.t)), points)
        mirrored = posed * [-1.0, 1.0]  # the other finger, about x = 0
        finger = min(finger, float(cKDTree(mirrored).query(posed)[0].min()))
        over = np.abs(posed[:, 0]) <= palm["half_width"]
        palm_gap = min(palm_gap, float(np.min(posed[over, 1] - palm["height"])))
    # the exact finger gap is twice the distance to the axis, the brute force's vertices
    # are up to half a segment off it
    step = float(np.max(np.linalg.norm(np.diff(points, axis=0), axis=1)))
    assert margin.finger_gap <= finger <= margin.finger_gap + step
    assert margin.palm_gap == palm_gap
    travel = np.ptp(task.mechanism.travel)
    palm_travel = min((c.palm_t - c.t) / travel for c in design.first_contact)
    assert margin.palm_travel == palm_travel
    expected = min(margin.finger_gap / design.size, palm_gap / design.size, palm_travel)
    assert margin.value == expected > 0
    assert "finger gap" in margin.limiting  # the smallest disk, between the fingertips


def test_edge_distance_matches_a_densely_sampled_outline():
    knots = np.r_[[0.0] * 4, [1.0] * 4]
    surface = HeightSurface(
        knots - 0.5, knots * 3, np.zeros((4, 4)), (-0.4, 0.4, 0.0, 3.0), (1.0, 2.0, 0.5)
    )
    z = np.linspace(0.0, 3.0, 20001)
    hw = surface.half_width(z)
    boundary = np.concatenate(
        [
            np.stack([hw, z], -1),
            np.stack([-hw, z], -1),
            np.stack([np.linspace(-0.2, 0.2, 4001), np.full(4001, 3.0)], -1),
        ]
    )
    rng = np.random.default_rng(0)
    zs = rng.uniform(0.0, 3.0, 500)
    ys = rng.uniform(-1.0, 1.0, 500) * surface.half_width(zs)
    brute = cKDTree(boundary).query(np.stack([ys, zs], -1))[0]
    assert np.allclose(surface.edge_distance(ys, zs), brute, atol=2e-4)


@pytest.mark.slow
def test_the_hand_margin_finds_contacts_at_the_finger_edge(shipped):
    """The shipped MLab finger's fingertip spheres are met at the outline's tip itself and
    the lying cylinders' flank contacts 0.042 in inside the side edge: the margin says so."""
    task, design = shipped.task("mlab_hand.resolved"), shipped.design("mlab_hand.resolved")
    margin = design.margin
    assert margin.edge < 1e-4 and "circular_fingertip" in margin.edge_limiting
    surface = design.surface
    flanks = [c for c in design.first_contact if c.family == "lying.finger1"]
    body = np.stack(
        [apply(inverse_pose(task.mechanism.pose(np.array(c.t))), c.point) for c in flanks]
    )
    side = surface.half_width(body[:, 2]) - np.abs(body[:, 1] - np.mean(surface.outline[:2]))
    assert 0.03 < side.min() < 0.06  # in
    assert margin.edge <= side.min()
    assert design.to_dict()["checks"]["margin"]["edge"] == margin.edge


@pytest.mark.slow
def test_the_hand_margin_is_the_check_slack_at_the_object_nearest_to_failing(shipped):
    """The hand's margin is the share of the first-contact limits the worst object leaves
    unused, read here from design.json's own rows (normal error and off-geometry against
    0.5 deg, point error against the surface's position limit); a design whose contacts use
    none of their limits would score 1, one at a limit 0."""
    from shapecli import tolerances as tol

    design = shipped.design("mlab_hand.resolved")
    rows = design.to_dict()["checks"]["first_contact"]
    limit, point = tol.FIRST_CONTACT_3D_NORMAL_DEG, tol.SURFACE_POSITION_REL * design.size
    used = max(
        max(
            v
            for v in (
                r["normal_error_deg"] / limit,
                (r["through_centre_deg"] or 0.0) / limit,
                r["point_error"] / point,
            )
        )
        for r in rows
    )
    assert design.passed and 0.0 < design.margin.value < 1.0
    assert abs(design.margin.value - (1.0 - used)) < 1e-12
    assert design.to_dict()["checks"]["margin"]["slack"] == design.margin.value
