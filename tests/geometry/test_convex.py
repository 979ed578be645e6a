"""A planar part cut into convex pieces (geometry/convex.py): the pieces are convex, cover
the outline exactly and keep its concave working edge."""

import numpy as np

from shapecli.geometry.convex import convex_pieces


def _area(p) -> float:
    x, y = np.asarray(p).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _convex(p) -> bool:
    d = np.roll(p, -1, axis=0) - p
    cross = d[:, 0] * np.roll(d[:, 1], -1) - d[:, 1] * np.roll(d[:, 0], -1)
    return bool(np.all(cross >= -1e-12 * np.max(np.abs(p)) ** 2))


def test_a_crescent_is_cut_into_convex_pieces_that_cover_it_exactly():
    """A half-disk with a concave bite (a cradle): every piece convex, counter-clockwise,
    the areas summing to the outline's, every piece inside the outline (no piece fills
    the bite: each corner of every piece is a corner of the outline), and far fewer
    pieces than triangles."""
    a = np.linspace(0.0, np.pi, 61)
    outer = np.stack([2.0 * np.cos(a), 2.0 * np.sin(a)], -1)
    bite = np.stack([np.cos(a[::-1]), 0.6 * np.sin(a[::-1])], -1)  # back along the bite
    polygon = np.concatenate([outer, bite])
    pieces = convex_pieces([polygon])
    assert all(_convex(p) and _area(p) > 0 for p in pieces)
    assert abs(sum(_area(p) for p in pieces) - _area(polygon)) <= 1e-12 * _area(polygon)
    corners = {tuple(v) for v in polygon}
    assert all(tuple(v) in corners for p in pieces for v in p)
    assert len(pieces) < len(polygon) - 2  # merged: a triangulation has n - 2 triangles


def test_a_hole_is_left_out():
    """A square with a square hole: the pieces cover the ring, not the hole."""
    outer = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]])
    hole = np.array([[1.0, 1.0], [1.0, 3.0], [3.0, 3.0], [3.0, 1.0]])  # clockwise
    pieces = convex_pieces([outer, hole])
    assert abs(sum(_area(p) for p in pieces) - 12.0) <= 1e-12
    assert all(_convex(p) for p in pieces)
