"""Copies of one outline (geometry/polygon_copies.py): polygons recognised as similarities
of a reference, and the edge index built from the references measuring as every edge."""

import numpy as np

from shapecli.geometry.polygon_copies import find_copies
from shapecli.geometry.se2 import apply


def _star(rng, n: int) -> np.ndarray:
    angle = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    r = rng.uniform(0.6, 1.4, n)
    return np.stack([r * np.cos(angle), r * np.sin(angle)], 1)


def _copy(v, scale, turn, shift, mirror):
    c, s = np.cos(turn), np.sin(turn)
    w = v * [-1.0, 1.0] if mirror else v
    return scale * w @ np.array([[c, -s], [s, c]]).T + shift


def test_copies_are_found_with_their_scale_and_side():
    rng = np.random.default_rng(11)
    ref = _star(rng, 300) + [40.0, -15.0]
    made = [(2.5, 0.3, [3.0, 1.0], False), (0.4, -2.0, [-7.0, 2.0], True), (1.0, 0.0, 0, True)]
    other = _star(rng, 300)
    nudged = _copy(ref, 1.7, 1.0, [1.0, 1.0], False)
    nudged[5] += 1e-9  # 1e-9 of the size off: not a copy
    polys = np.array([ref, *(_copy(ref, *m) for m in made), other, nudged])
    copies = find_copies(polys)
    assert copies.ref.tolist() == [0, 0, 0, 0, 4, 5]
    assert np.allclose(copies.scale[:4], [1.0, 2.5, 0.4, 1.0], rtol=1e-14)
    assert copies.mirrored.tolist() == [False, False, True, True, False, False]
    # each reference's image is its copy (to rounding), and back
    size = np.ptp(ref, axis=0).max()
    for i in range(4):
        assert np.max(np.abs(apply(copies.from_ref[i], ref) - polys[i])) <= 1e-13 * size
        assert np.max(np.abs(apply(copies.to_ref[i], polys[i]) - ref)) <= 1e-13 * size
        assert copies.dev[i] <= 1e-14 * size * copies.scale[i]
    assert copies.dev[4] == copies.dev[5] == 0.0
    assert copies.references.tolist() == [0, 4, 5]


def test_turned_and_mirrored_copies_measure_as_every_edge(monkeypatch):
    """The edge index of copies (its run lengths and sides from the reference) gives the
    distances, edges and sides of every edge of each copy."""
    from shapecli.geometry import polygon

    rng = np.random.default_rng(5)
    ref = _star(rng, 800)
    polys = np.array(
        [
            _copy(ref, s, a, rng.uniform(-5, 5, 2), m)
            for s, a, m in [
                (1.0, 0.0, False),
                (3.0, 2.0, True),
                (0.5, -1.0, False),
                (7.0, 0.5, True),
            ]
        ]
    )
    assert find_copies(polys).ref.tolist() == [0, 0, 0, 0]
    m = 1200
    which = rng.integers(0, 4, m)
    k = rng.integers(0, 800, m)
    on = polys[which, k] + 1e-4 * rng.normal(size=(m, 2)) * polys[which].std()
    far = polys[which].mean(axis=1) + rng.uniform(-10, 10, (m, 2))
    points = np.where(rng.uniform(size=(m, 1)) < 0.6, on, far)
    got = polygon.signed_distance(points, polys, which)
    monkeypatch.setattr(polygon, "LOCAL_EDGES", 10**9)
    want = polygon.signed_distance(points, polys, which)
    monkeypatch.undo()
    for g, w in zip(got, want, strict=True):
        assert np.array_equal(g, w)
