"""Planar first contact (checks/first_contact.py): the turning arc's wall and disk contacts
and a straight finger's against geometry, point-to-polyline against brute force, and the
first-touch bracket's refinement (first_touch_configuration): each obstacle's touch to the
tolerance, on smooth, kinked and flat gaps, in a few probes where the gap is smooth and
never many more than bisection's where it is not."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from shapecli import tolerances as tol
from shapecli.checks.first_contact import (
    TouchProfile,
    first_contact_disk,
    first_touch_configuration,
    first_touch_disks,
    first_touch_half_planes,
    point_to_polyline,
)
from shapecli.mechanisms import Revolute

GRID = np.linspace(0.0, 1.0, 65)
WIDTH = tol.FIRST_CONTACT_TOL_REL * (GRID[-1] - GRID[0])
BISECTION = math.ceil(math.log2((GRID[1] - GRID[0]) / WIDTH))  # probes from a grid step

GAPS = {  # (gap of t, its root, most probes)
    "smooth": (
        lambda t, r: (r - t) * (1.0 + 3.0 * (r - t) ** 2) + 0.2 * (r - t) ** 2,
        0.4111111,
        8,
    ),
    # a kink just before the touch: the nearest point jumps there
    "kinked": (lambda t, r: (r - t) + 5.0 * np.maximum(r - 0.003 - t, 0.0), 0.2521, 10),
    # a gap as flat as a cube before the touch
    "flat": (
        lambda t, r: np.where(t < r, (r - t) ** 3, 0.5 * (r - t)),
        0.7023456789,
        BISECTION + 8,
    ),
}


@pytest.mark.parametrize("name", GAPS)
def test_a_touch_is_found_to_the_tolerance_in_few_probes(name):
    gap, root, most = GAPS[name]
    probes = []

    def counted(t):
        probes.append(t)
        return gap(t, root)

    screened = (root - GRID)[None, :]  # the grid's exact sign
    t, found, overlapping = first_touch_configuration(GRID, screened, counted)
    assert found.all() and not overlapping.any()
    assert abs(float(t[0]) - root) <= WIDTH
    assert len(probes) <= most


def test_no_touch_and_an_overlap_are_left_alone():
    screened = np.array([np.ones(GRID.size), -np.ones(GRID.size)])
    t, found, overlapping = first_touch_configuration(GRID, screened, lambda t: np.ones(2))
    assert not found.any() and overlapping.tolist() == [False, True]
    assert np.all(np.isfinite(t))


def _arc(radius: float, a0: float, a1: float, n: int = 400):
    """A circular-arc finger about the origin, outward normals pointing away from it."""
    a = np.linspace(a0, a1, n)
    pts = radius * np.stack([np.cos(a), np.sin(a)], -1)
    return pts, pts / radius


def test_wall_contact_of_a_turning_arc_matches_geometry():
    """An arc of radius R centred at c = (2, 0) on a joint at the origin turns CCW into the
    wall y >= h: the first touch is where the arc's top, c' + (0, R) with c' = R(t) c,
    reaches y = h, i.e. 2 sin t + R = h -- independent of the polyline's vertices."""
    mech = Revolute(center=np.zeros(2), travel=(-0.5, 1.5))
    R, h = 1.0, 2.2
    pts, nrm = _arc(R, 0.0, math.pi, 300)
    pts = pts + [2.0, 0.0]
    profile = TouchProfile([(pts, nrm)])
    touch = first_touch_half_planes(mech, profile, np.array([[0.0, h]]), np.array([[0.0, -1.0]]))
    t_exact = math.asin((h - R) / 2.0)
    assert touch.t[0] == pytest.approx(t_exact, abs=1e-9 * 2.0)
    top = 2.0 * np.array([math.cos(t_exact), math.sin(t_exact)]) + [0.0, R]
    assert np.allclose(touch.point[0], top, atol=1e-7)
    assert np.allclose(touch.normal[0], [0.0, 1.0], atol=1e-7)


def test_disk_contact_of_a_turning_arc_matches_geometry():
    """The same arc closing on a disk: first touch when |R(t) c - q| = R + r."""
    mech = Revolute(center=np.zeros(2), travel=(-0.5, 1.5))
    R, r = 1.0, 0.5
    q = np.array([0.5, 2.5])
    pts, nrm = _arc(R, 0.0, math.pi, 300)
    profile = TouchProfile([(pts + [2.0, 0.0], nrm)])
    touch = first_touch_disks(mech, profile, q[None], np.array([r]))

    def gap(t):
        return np.hypot(*(2.0 * np.array([math.cos(t), math.sin(t)]) - q)) - (R + r)

    t_exact = brentq(gap, -0.5, 1.5, xtol=1e-15)
    assert touch.t[0] == pytest.approx(t_exact, abs=1e-9 * 2.0)
    c = 2.0 * np.array([math.cos(t_exact), math.sin(t_exact)])
    expected_point = c + R * (q - c) / np.linalg.norm(q - c)
    assert np.allclose(touch.point[0], expected_point, atol=1e-7)


def test_first_contact_of_a_straight_finger_matches_geometry():
    """A radial finger along +y turning about the origin first touches a disk of radius 1
    at (-3, 5) when its line is at distance 1 from the centre: 3 cos t - 5 sin t = 1."""
    mech = Revolute(center=(0.0, 0.0), travel=(0.0, 1.5))
    finger = np.stack([np.zeros(500), np.linspace(1, 10, 500)], -1)
    hit = first_contact_disk(mech, finger, np.array([-3.0, 5.0]), 1.0)
    expected = math.acos(1 / math.sqrt(34)) - math.atan2(5, 3)
    assert abs(hit.t - expected) <= 1e-9 * 1.5
    direction = np.array([-math.sin(expected), math.cos(expected)])
    assert abs(np.linalg.norm(hit.point - np.array([-3.0, 5.0])) - 1.0) <= 1e-9
    assert abs(hit.normal @ direction) <= 1e-9  # normal perpendicular to the finger


def test_point_to_polyline_matches_brute_force():
    rng = np.random.default_rng(4)
    s = np.linspace(0, 3, 300)
    poly = np.stack([s, np.sin(s)], -1)
    q = rng.uniform(-1, 4, (500, 2))
    d, p = point_to_polyline(q, poly)
    a, b = poly[:-1], poly[1:]
    ab = b - a
    u = np.clip(np.einsum("mkj,kj->mk", q[:, None] - a, ab) / np.sum(ab * ab, 1), 0, 1)
    brute = np.linalg.norm(q[:, None] - (a + u[..., None] * ab), axis=-1).min(axis=1)
    # exact for points off the curve by more than its sampling; all of these are
    far = brute > 0.05
    assert np.allclose(d[far], brute[far], atol=1e-12)
