"""The per-contact curvature bound (checks/contact_curvature.py) against closed forms: a
trough x = -(R - sqrt(R^2 - z^2)) is hollow along z with curvature 1 / R everywhere, so a
sphere of radius r at any contact meets r / R of its own curvature; a spherical cap
bulges towards the spheres (hollow -1 / R) and passes any bound, 0 too."""

import numpy as np
import pytest

from shapecli.checks.contact_curvature import (
    CurvatureBound,
    contact_bends,
    contact_curvature_bounds,
    contact_curvature_failures,
    contact_curvature_section,
    contact_curvature_shortfall,
)
from shapecli.targets.hand_objects import RoundObjects
from tests.checks.test_curvature import R, _cap, _Graph, _trough


def _spheres(radii, sampled, family="env", axes=None):
    k = len(radii)
    zeros = np.zeros((k, 3))
    return RoundObjects(
        family,
        "circular_enveloping",
        zeros,
        np.asarray(radii, float),
        zeros,
        zeros,
        np.asarray(sampled, bool),
        axes,
    )


# the strip's sample points on the surface (x is not read), one per sampled sphere
POINTS = np.array([[0.0, 0.0, -0.3], [0.0, 0.1, 0.0], [0.0, -0.2, 0.4]])
RADII = [0.5, 9.0, 1.0, 9.0, 1.5]  # the 9s are checked between samples, not bounded
SAMPLED = [True, False, True, False, True]


def test_a_trough_meets_each_sphere_at_r_over_its_radius():
    objects = [_spheres(RADII, SAMPLED)]
    bends = contact_bends(_Graph(_trough), {"env": POINTS}, objects, {"env": 0.4})
    assert [b.radius for b in bends] == [0.5, 1.0, 1.5]
    assert np.allclose([b.hollow for b in bends], 1.0 / R, rtol=1e-12)
    assert np.allclose([b.rel for b in bends], np.array([0.5, 1.0, 1.5]) / R, rtol=1e-12)
    assert [b.ok for b in bends] == [True, False, False]  # 0.25 | 0.5, 0.75 > 0.4
    assert [b.at for b in bends] == [(0.0, -0.3), (0.1, 0.0), (-0.2, 0.4)]
    (fail,) = contact_curvature_failures(bends, "in")
    assert fail.location == "grasp 'env'" and fail.message.startswith("2 of 3 sampled spheres")
    assert "r = 1 in at y 0.1, z 0 in" in fail.message and "over the bound by 0.1" in fail.message
    row = contact_curvature_section(bends)[0]
    assert (row["checked"], row["failed"]) == (3, 2)
    assert row["largest_rel"] == pytest.approx(0.75)
    assert 0 < contact_curvature_shortfall(bends[:2]) < contact_curvature_shortfall(bends)


def test_a_cap_bulging_towards_the_spheres_passes_a_zero_bound():
    objects = [_spheres(RADII, SAMPLED)]
    bends = contact_bends(_Graph(_cap), {"env": POINTS}, objects, {"env": 0.0})
    assert all(b.ok for b in bends) and contact_curvature_shortfall(bends) == 0.0
    assert np.allclose([b.hollow for b in bends], -1.0 / R, rtol=1e-12)
    assert contact_curvature_failures(bends, "in") == []


def test_only_bounded_sphere_grasps_are_checked():
    objects = [
        _spheres(RADII, SAMPLED),
        _spheres(RADII, SAMPLED, "tip"),
        _spheres(RADII, SAMPLED, "cyl", axes=np.tile([0.0, 0.0, 1.0], (5, 1))),
    ]
    points = {"env": POINTS, "tip": POINTS, "cyl": POINTS}
    bounds = {"tip": 1.0, "cyl": 1.0}
    assert {b.family for b in contact_bends(_Graph(_trough), points, objects, bounds)} == {"tip"}
    with pytest.raises(ValueError, match="3 sampled spheres for 2 strip samples"):
        contact_bends(_Graph(_trough), {"env": POINTS[:2]}, objects[:1], {"env": 1.0})


def test_the_bounds_are_read_from_the_hand_section_by_strip_name():
    hand = {
        "grasps": [
            {"type": "circular_enveloping", "name": "env", "curvature": {"max_rel": 0.8}},
            {"type": "circular_fingertip", "name": None, "curvature": {"max_rel": 1.0}},
            {"type": "pinch", "name": "p"},  # no bound (older files: no key)
        ]
    }
    assert contact_curvature_bounds(hand) == {
        "env": CurvatureBound(0.8),
        "circular_fingertip-1": CurvatureBound(1.0),
    }
    assert contact_curvature_bounds({}) == {}


def test_an_exact_curvature_is_met_within_five_percent_of_the_spheres():
    """A trough of hollow curvature 1 / R (R = 2) asked for exactly 0.5 / in passes at every
    sphere; asked for 0.46 / in it misses each by 0.04 r (r = 0.5, 1, 1.5: 0.02, 0.04,
    0.06 of its curvature): the largest fails, located, graded by the shortfall."""
    objects = [_spheres(RADII, SAMPLED)]
    exact = contact_bends(
        _Graph(_trough), {"env": POINTS}, objects, {"env": CurvatureBound(None, 0.5)}
    )
    assert all(b.ok for b in exact) and contact_curvature_shortfall(exact) == 0.0
    assert np.allclose([b.miss for b in exact], 0.0, atol=1e-12)
    near = contact_bends(
        _Graph(_trough), {"env": POINTS}, objects, {"env": CurvatureBound(None, 0.46)}
    )
    assert np.allclose([b.miss for b in near], [0.02, 0.04, 0.06], rtol=1e-9)
    assert [b.ok for b in near] == [True, True, False]
    (fail,) = contact_curvature_failures(near, "in")
    assert fail.message.startswith("1 of 3 sampled spheres meet a finger whose hollow curvature")
    assert "not the 0.46 /in asked" in fail.message and "r = 1.5 in" in fail.message
    assert contact_curvature_shortfall(near) > 0.0
    assert contact_curvature_section(near)[0]["equals"] == 0.46


def test_the_report_counts_each_constraint_apart():
    """Both keys on one grasp: the bound's line counts the objects over the bound, the exact
    curvature's those off it (a trough of 1 / R = 0.5 / in, bound 0.9, asked 0.3 / in)."""
    from shapecli.cli.curvature_lines import contact_curvature_lines

    objects = [_spheres(RADII, SAMPLED)]
    both = CurvatureBound(0.9, 0.3)
    bends = contact_bends(_Graph(_trough), {"env": POINTS}, objects, {"env": both})
    bound, exact = contact_curvature_lines(bends, "in")
    assert "bound 0.9" in bound and bound.endswith("3 within it")  # rel 0.25, 0.5, 0.75
    assert "asked 0.3 /in" in exact and exact.endswith("3 of 3 off it")  # 0.1, 0.2, 0.3 r
    (fail,) = contact_curvature_failures(bends, "in")
    assert "not the 0.3 /in asked" in fail.message
