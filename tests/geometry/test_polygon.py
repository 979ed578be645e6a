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
