"""First contact on polygon outlines: exact against a flat jaw (a corner's touch and an
edge's), the disk's verdict for a 256-gon, overlaps and misses."""

from __future__ import annotations

import math

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.first_contact import TouchProfile, first_touch_disks
from shapecli.checks.first_contact_outline import first_touch_polygons
from shapecli.mechanisms import Prismatic, Revolute

# a flat jaw: the segment x = 0, |y| <= 5, facing +x, closing along +x
JAW = Prismatic(direction=(1.0, 0.0), travel=(-2.0, 20.0))
Y = np.linspace(-5, 5, 201)
FLAT = TouchProfile([(np.stack([np.zeros_like(Y), Y], 1), np.tile([1.0, 0.0], (len(Y), 1)))])


def square(center, half: float, turn_deg: float = 0.0) -> np.ndarray:
    a = np.radians(turn_deg + 45.0 + 90.0 * np.arange(4))
    return np.asarray(center) + half * math.sqrt(2) * np.stack([np.cos(a), np.sin(a)], 1)


def test_a_corner_and_an_edge_touch_the_flat_jaw_exactly():
    edge = square((10.0, 0.3), 1.0)  # its left edge at x = 9
    corner = square((10.0, 0.3), 1.0, 45.0)  # its left corner at x = 10 - sqrt(2)
    touch = first_touch_polygons(JAW, FLAT, [edge, corner])
    width = tol.FIRST_CONTACT_TOL_REL * 22.0
    assert abs(touch.t[0] - 9.0) <= width
    assert abs(touch.t[1] - (10.0 - math.sqrt(2))) <= width
    assert np.allclose(touch.point[1], [10.0 - math.sqrt(2), 0.3], atol=1e-6)
    assert np.allclose(touch.normal, [[1.0, 0.0], [1.0, 0.0]], atol=1e-12)
    assert abs(touch.point[0][0] - 9.0) <= width and -0.7 - 1e-9 <= touch.point[0][1] <= 1.3


def test_overlapping_and_missed_polygons():
    inside = square((-1.0, 0.0), 0.5)  # across the open jaw (t_min = -2: jaw at x = -2)
    above = square((10.0, 8.0), 1.0)  # beyond the jaw's end
    both = np.stack([inside, above])
    touch = first_touch_polygons(JAW, FLAT, list(both))
    assert touch.overlapping.tolist() == [False, False]
    assert touch.t[0] == touch.t[0] and abs(touch.t[0] - (-1.5)) < 1e-6
    assert math.isnan(touch.t[1])
    deep = square((-2.0, 0.0), 0.5)
    assert first_touch_polygons(JAW, FLAT, [deep]).overlapping.tolist() == [True]


def test_a_256_gon_is_touched_like_its_disk():
    # a finger turning about (40, -15) with a circular-arc profile; disks of radius 15-30
    mech = Revolute(center=(40.0, -15.0), travel=(math.radians(-20), math.radians(90)))
    a = np.linspace(math.radians(150), math.radians(250), 400)
    arc = np.stack([40 + 35 * np.cos(a), 20 + 35 * np.sin(a)], 1)
    profile = TouchProfile([(arc, -np.stack([np.cos(a), np.sin(a)], 1))])
    r = np.linspace(15, 30, 9)
    centers = np.stack([np.zeros_like(r), r], 1)
    n = 256
    ang = (np.arange(n) + 0.5) * 2 * np.pi / n
    gons = [
        c + rr * np.stack([np.cos(ang), np.sin(ang)], 1) for c, rr in zip(centers, r, strict=True)
    ]
    disks = first_touch_disks(mech, profile, centers, r)
    polys = first_touch_polygons(mech, profile, gons)
    found = np.isfinite(disks.t)
    assert found.any()
    assert (np.isfinite(polys.t) == found).all()
    # the 256-gon lies between the disk and its inscribed one (r cos(pi/256)): it is touched
    # between their first touches
    inner = first_touch_disks(mech, profile, centers, r * math.cos(math.pi / n))
    assert np.all(polys.t[found] <= inner.t[found] + 1e-9)
    assert np.all(polys.t[found] >= disks.t[found] - 1e-9)
    # on the polygon: between the two circles
    d = np.linalg.norm(polys.point - centers, axis=1)[found]
    assert np.all(d <= r[found] + 1e-9) and np.all(d >= r[found] * math.cos(math.pi / n) - 1e-9)


def test_a_non_convex_outline_is_touched_by_its_arms():
    # a U open towards the jaw (-x): its arms' ends at x = 6, its centroid outside it
    u = np.array([[6, -3], [6, -2], [8, -2], [8, 2], [6, 2], [6, 3], [9, 3], [9, -3]], float)
    touch = first_touch_polygons(JAW, FLAT, [u])
    assert abs(touch.t[0] - 6.0) <= tol.FIRST_CONTACT_TOL_REL * 22.0
    assert 2.0 - 1e-9 <= abs(touch.point[0][1]) <= 3.0 + 1e-9
