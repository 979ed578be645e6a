"""Closed polygons (geometry/polygon.py): the signed distance of points to an outline."""

import numpy as np


def test_the_near_edges_distance_equals_the_every_edge_one(monkeypatch):
    """Polygons of many edges are measured on the edges near each point only: the same
    distance, nearest edge and side as over every edge (random star-shaped polygons of
    either orientation, points anywhere and within 1e-4 of the boundary)."""
    from shapecli.geometry import polygon

    rng = np.random.default_rng(7)
    for trial in range(12):
        n = int(rng.integers(65, 400))
        polys = []
        for _ in range(3):
            angle = np.sort(rng.uniform(0.0, 2 * np.pi, n))
            r = rng.uniform(0.5, 1.5, n)
            v = np.stack([r * np.cos(angle), r * np.sin(angle)], 1) + rng.uniform(-1, 1, 2)
            polys.append(v if trial % 2 else v[::-1])
        polys = np.array(polys)
        k = rng.integers(0, n, 300)
        near = polys[0][k] + rng.uniform(0, 1, (300, 1)) * (
            np.roll(polys[0], -1, 0)[k] - polys[0][k]
        )
        points = np.concatenate(
            [rng.uniform(-3, 3, (900, 2)), near + rng.normal(0, 1e-4, (300, 2))]
        )
        which = np.r_[rng.integers(0, 3, 900), np.zeros(300, dtype=int)]
        local = polygon.signed_distance(points, polys, which)
        monkeypatch.setattr(polygon, "LOCAL_EDGES", 10**9)
        every = polygon.signed_distance(points, polys, which)
        monkeypatch.undo()
        assert np.array_equal(local[0], every[0]) and np.array_equal(local[1], every[1])
        assert np.array_equal(local[2], every[2])


def test_indexed_distance_to_moved_polygons_is_the_moved_polygons_distance(monkeypatch):
    """An indexed polygon moved by a pose per point measures as the moved polygon does
    over every edge (the same numbers), many edges or few, points near the boundary, far
    off and NaN."""
    from shapecli.geometry import polygon
    from shapecli.geometry.se2 import apply, inverse_pose, se2

    rng = np.random.default_rng(3)
    for n in (12, 300, 2000):
        angle = np.sort(rng.uniform(0.0, 2 * np.pi, n))
        r = rng.uniform(0.8, 1.2, n)
        base = np.stack([r * np.cos(angle), r * np.sin(angle)], 1)
        polys = np.array([base * s + rng.uniform(-5, 5, 2) for s in (1.0, 3.0, 10.0)])
        index = polygon.edge_index(polys)
        m = 400
        which = rng.integers(0, 3, m)
        pose = inverse_pose(se2(rng.uniform(-3, 3, m), rng.normal(0, 5, m), rng.normal(0, 5, m)))
        k = rng.integers(0, n, m)
        on = polys[which, k] + 1e-4 * rng.normal(size=(m, 2))
        points = apply(
            pose, np.where(rng.uniform(size=(m, 1)) < 0.5, on, rng.uniform(-30, 30, (m, 2)))
        )
        points[:3] = np.nan
        got = polygon.indexed_signed_distance(points, index, which, pose)
        moved = apply(pose[:, None], polys[which])
        monkeypatch.setattr(polygon, "LOCAL_EDGES", 10**9)
        want = polygon.signed_distance(points[3:], moved[3:], np.arange(m - 3))
        monkeypatch.undo()
        for g, w in zip(got, want, strict=True):
            assert np.array_equal(g[3:], w)
        assert np.isnan(got[0][:3]).all()
