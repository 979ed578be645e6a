"""The outline check's searches (checks/outline_shapes.py): the corners nearest the
profile, found from the profile's vertices or from the outline's, are those of every
vertex; the circle screening's signs are the polyline gap's."""

import math

import numpy as np
import pytest

from shapecli.checks import outline_shapes
from shapecli.checks.first_contact import TouchProfile
from shapecli.mechanisms import Revolute

MECH = Revolute(center=(40.0, -15.0), travel=(math.radians(-20), math.radians(90)))


def _profile(count: int) -> TouchProfile:
    a = np.linspace(math.radians(150), math.radians(250), count)
    arc = np.stack([40 + 35 * np.cos(a), 20 + 35 * np.sin(a)], 1)
    return TouchProfile([(arc, -np.stack([np.cos(a), np.sin(a)], 1))])


def _family(n: int, wobble: float) -> np.ndarray:
    """Copies of one wavy n-gon at radii 15..30 on both sides of x = 0 (mirrored)."""
    ang = (np.arange(n) + 0.5) * 2 * np.pi / n
    ref = np.stack([np.cos(ang), np.sin(ang)], 1) * (1 + wobble * np.cos(5 * ang))[:, None]
    r = np.linspace(15, 30, 6)
    gons = [c + rr * ref for c, rr in zip(np.stack([np.zeros_like(r), r], 1), r, strict=True)]
    return np.array(gons + [g * [-1.0, 1.0] + [2.0, 0.0] for g in gons])


@pytest.mark.parametrize("n, wobble", [(2000, 0.0), (2000, 0.05), (300, 0.02)])
def test_the_nearest_corners_are_every_vertex_s(monkeypatch, n, wobble):
    profile = _profile(600)
    outlines = outline_shapes.Outlines(MECH, _family(n, wobble))
    k = len(outlines.vertices)
    rng = np.random.default_rng(n)
    ids = np.repeat(np.arange(k), 8)
    A, T = outlines.poses(rng.uniform(*MECH.travel, len(ids)))
    found = {}
    for way, spacing in (("tree", np.inf), ("runs", 0.0)):
        monkeypatch.setattr(outline_shapes, "_TREE_SPACING", spacing)
        found[way] = outline_shapes.nearest_corners(profile, outlines, ids, T, 4)
    monkeypatch.setattr(outline_shapes, "LOCAL_EDGES", 10**9)
    every = outline_shapes.nearest_corners(profile, outlines, ids, T, 4)
    for way in found:
        q, vertex = found[way]
        assert np.array_equal(q, every[0]), way
        assert np.array_equal(vertex, every[1]), way


def test_the_circle_screening_signs_are_the_polyline_gaps():
    profile = _profile(157)
    outlines = outline_shapes.Outlines(MECH, _family(2000, 0.0))
    grid = np.linspace(*MECH.travel, 512)
    T = np.linalg.inv(MECH.pose(grid))
    c = np.einsum("gij,kj->kgi", T[:, :2, :2], outlines.center) + T[None, :, :2, 2]
    want = profile.polyline_disk_gap(c, outlines.radius[:, None]) <= 0
    assert want.any() and not want.all()
    assert np.array_equal(outline_shapes.circle_inside(profile, c, outlines.radius), want)
