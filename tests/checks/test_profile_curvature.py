"""A planar profile's and part outline's curvature (checks/profile_curvature.py) against
closed forms: an arc of radius R bulging towards the object reports convex R, the same arc
hollow concave R; a plate with a round hole of radius r and a notch reports the hole's
concave r, its outside corners and the notch's inside corner where it is; min_radius
fails what is tighter, by how much, and grades it."""

import math

import numpy as np
import pytest

from shapecli import tolerances as tol
from shapecli.checks.profile_curvature import (
    PlanarCurvature,
    outline_curvature,
    profile_curvature,
)

R = 3.0


def _arc(hollow: bool, n: int = 61):
    """Points on the circle of radius R about the origin, from -40 to 40 deg about +y, and
    the outward normals of an effector bulging towards +y (away from the centre) or, with
    ``hollow``, cupping an object at the centre (towards it)."""
    a = np.radians(np.linspace(-40.0, 40.0, n))
    radial = np.stack([np.sin(a), np.cos(a)], 1)
    return R * radial, (-radial if hollow else radial)


@pytest.mark.parametrize("hollow", [False, True])
def test_an_arc_reports_its_radius_as_convex_or_concave(hollow):
    points, normals = _arc(hollow)
    c = profile_curvature(points, normals, [("family", "a", 0, 30), ("bridge", "b", 29, 61)])
    bend, none = (c.concave, c.convex) if hollow else (c.convex, c.concave)
    # the quintic spline through 61 points of the circle, chord-length parametrised
    assert bend.radius == pytest.approx(R, rel=1e-6)
    assert none.radius == math.inf and none.at is None
    i = int(np.argmin(np.linalg.norm(points - bend.at, axis=1)))
    assert np.allclose(points[i], bend.at)
    # s: the chord length to that point; its piece: the one holding it
    assert bend.s == pytest.approx(np.sum(np.linalg.norm(np.diff(points[: i + 1], axis=0), axis=1)))
    assert bend.piece == ("a" if i < 30 else "b")
    d = c.to_dict()
    key = "concave" if hollow else "convex"
    assert d[f"{key}_radius"] == bend.radius and d[f"{key}_piece"] == {bend.piece_kind: bend.piece}


def _plate_with_hole(r: float, segments: int = 128):
    """A 10 x 10 square, counter-clockwise, with a notch cut into its top edge (an inside
    corner at (4, 8), one at (6, 8)) and a clockwise regular hole of radius r at (5, 3)."""
    outer = np.array(
        [[0, 0], [10, 0], [10, 10], [6, 10], [6, 8], [4, 8], [4, 10], [0, 10]], dtype=float
    )
    a = -np.linspace(0, 2 * np.pi, segments, endpoint=False)  # clockwise
    hole = np.stack([5 + r * np.cos(a), 3 + r * np.sin(a)], 1)
    return [outer, hole]


def test_a_plate_reports_its_hole_and_its_corners():
    o = outline_curvature(_plate_with_hole(1.5), np.zeros((0, 2)), 10.0)
    # three consecutive vertices of a regular polygon lie on its circle
    assert o.concave.radius == pytest.approx(1.5, rel=1e-12)
    assert np.hypot(o.concave.at[0] - 5, o.concave.at[1] - 3) == pytest.approx(1.5)
    assert o.convex.radius == math.inf  # straight edges, corners apart
    # four outside corners of the square, two at the notch's mouth; the notch's floor
    assert o.convex_corners == 6
    assert sorted(o.concave_corners) == [(4.0, 8.0), (6.0, 8.0)]
    assert o.to_dict()["corner_deg"] == tol.OUTLINE_CORNER_DEG


def test_the_working_edge_is_left_to_the_profile():
    """The outline's vertices on the working edge's inner points are not measured there
    (the profile is, on its spline; its ends are, where the strip's corners are): the
    hole's vertices as a working edge's inner points leave only the square."""
    polygons = _plate_with_hole(1.5)
    edge = np.concatenate([[[20.0, 20.0]], polygons[1], [[30.0, 30.0]]])
    o = outline_curvature(polygons, edge, 10.0)
    assert o.concave.radius == math.inf and len(o.concave_corners) == 2


def test_min_radius_fails_a_tighter_concave_radius_by_its_shortfall():
    points, normals = _arc(True)
    profile = profile_curvature(points, normals, [("family", "cup", 0, 61)])
    outline = outline_curvature(_plate_with_hole(1.5), np.zeros((0, 2)), 10.0)
    assert PlanarCurvature(profile, outline).passed  # reported only
    assert PlanarCurvature(profile, outline, 1.0).passed
    between = PlanarCurvature(profile, outline, 2.0)  # the hole is tighter, the cup not
    assert not between.passed and [w for w, _ in between.too_tight] == ["part outline"]
    (hole,) = [d for d in between.diagnostics("mm") if d.level == "failure"]
    assert hole.location == "part 'outline'" and "by 0.5 mm" in hole.message
    both = PlanarCurvature(profile, outline, 4.0)
    fails = [d for d in both.diagnostics("mm") if d.level == "failure"]
    assert [d.location for d in fails] == ["family 'cup'", "part 'outline'"]
    assert f"by {4.0 - profile.concave.radius:.3g} mm" in fails[0].message
    # the inside corners are reported, not failed
    (corners,) = [d for d in both.diagnostics("mm") if d.level == "warning"]
    assert "2 inside corners" in corners.message
    # graded: decades of min_radius over the tightest, from the floor
    spread = 1 - tol.SHORTFALL_FLOOR
    expect = tol.SHORTFALL_FLOOR + spread * math.log10(4.0 / 1.5) / tol.SHORTFALL_DECADES
    assert both.shortfall == pytest.approx(expect)
    assert 0 < between.shortfall < both.shortfall
    d = both.to_dict()
    assert d["min_radius"] == 4.0 and d["passed"] is False and "part" in d
