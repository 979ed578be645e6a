"""The clustered screens (checks/screen.py): the same as measuring every point; first entries
before each object's limit."""

from __future__ import annotations

import numpy as np


def test_clustered_line_screen_equals_measuring_every_point():
    """The body check's cylinders (first_contact3d.lines_reach): clusters skipped by their
    bounding radius, the rest measured -- the same verdict as every point's distance, for
    lines that miss, graze and cut a cloud, at several cluster sizes."""
    from shapecli.checks.screen import PointClusters, line_distances, lines_reach

    rng = np.random.default_rng(7)
    points = rng.normal(size=(4000, 3)) * [1.0, 0.5, 2.0]
    q = rng.uniform(-2.0, 2.0, size=(300, 3))
    a = rng.normal(size=(300, 3))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    nearest = line_distances(points, q, a).min(axis=1)
    # radii just below and above each line's nearest point, and some far misses
    radii = nearest * rng.choice([0.999, 1.001, 0.5], size=300)
    expected = nearest <= radii
    assert 50 < expected.sum() < 250
    for h in (0.05, 0.3, 1.0):
        clusters = PointClusters.of(points, h)
        assert len(clusters.groups.centres) < len(clusters.centres) <= len(points)
        inside, clearance = lines_reach(clusters, q, a, radii)
        assert np.array_equal(inside, expected)
        # the clearance bounds the true one from below, and is exact where measured
        assert np.all(clearance <= nearest - radii + 1e-12)
        assert np.all(clearance[inside] <= 0.0)


def test_clustered_box_screen_equals_measuring_every_point():
    """The body check's prisms (first_contact3d.boxes_reach): the same verdict as every
    point's signed box distance, for turned boxes that miss, graze and hold points."""
    from shapecli.checks.screen import PointClusters, box_distances, boxes_reach

    rng = np.random.default_rng(11)
    points = rng.normal(size=(3000, 3)) * [1.0, 0.5, 2.0]
    k = 200
    centres = rng.uniform(-2.0, 2.0, size=(k, 3))
    axes = np.linalg.qr(rng.normal(size=(k, 3, 3)))[0]  # random rotations (columns)
    half = rng.uniform(0.02, 0.3, size=(k, 3))
    # grazing boxes: grown by their gap to the nearest point, give or take 1e-6 of it
    gap = box_distances(points, centres, axes, half).min(axis=1)
    graze = rng.choice([1.0 - 1e-6, 1.0 + 1e-6, 0.0], size=k)
    half = half + np.maximum(gap, 0.0)[:, None] * graze[:, None]
    expected = box_distances(points, centres, axes, half).min(axis=1) <= 0.0
    assert 30 < expected.sum() < 170, expected.sum()
    gap = box_distances(points, centres, axes, half).min(axis=1)
    for h in (0.05, 0.3, 1.0):
        clusters = PointClusters.of(points, h)
        inside, clearance = boxes_reach(clusters, centres, axes, half)
        assert np.array_equal(inside, expected)
        assert np.all(clearance <= np.maximum(gap, 0.0) + 1e-12)


def test_first_entries_finds_each_objects_first_configuration_before_its_limit():
    """The screening loop shared by the box and cylinder first contact and the body check:
    the first grid configuration at which each object is reached, none past its limit."""
    from shapecli.checks.screen import first_entries

    grid = np.linspace(0.0, 1.0, 11)
    enter = np.array([0.0, 0.35, 0.7, 2.0, 0.5])  # object 3 is never reached
    calls = []

    def reach(t, todo):
        calls.append(todo.copy())
        return t >= enter[todo] - 1e-12, enter[todo] - t

    assert first_entries(grid, 5, reach).tolist() == [0, 4, 7, -1, 5]
    # entered objects leave the loop: object 0 is asked once
    assert sum(0 in c for c in calls) == 1
    asked = sum(len(c) for c in calls)
    limit = np.array([1.0, 0.3, 1.0, 1.0, 0.55])  # only t < limit counts
    assert first_entries(grid, 5, reach, limit).tolist() == [0, -1, 7, -1, 5]
    # with the points' speed (clearance enter - t closes at 1 per unit of t) an object
    # skips the configurations its clearance rules out: the same entries, fewer questions
    calls.clear()
    assert first_entries(grid, 5, reach, speed=1.0).tolist() == [0, 4, 7, -1, 5]
    assert sum(3 in c for c in calls) == 1  # 2 away: never asked again
    assert sum(len(c) for c in calls) < asked / 2
