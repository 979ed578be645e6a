"""Polylines (geometry/polyline.py): segment crossings against brute force."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from shapecli.geometry.polyline import segment_crossings


def _brute_crossings(a, b=None):
    same = b is None
    b = a if same else b
    out = set()
    for i in range(len(a) - 1):
        for j in range(len(b) - 1):
            if same and j <= i + 1:
                continue
            p, r = a[i], a[i + 1] - a[i]
            q, s = b[j], b[j + 1] - b[j]
            rxs = r[0] * s[1] - r[1] * s[0]
            if rxs == 0:
                continue
            ua = ((q - p)[0] * s[1] - (q - p)[1] * s[0]) / rxs
            ub = ((q - p)[0] * r[1] - (q - p)[1] * r[0]) / rxs
            if 0 <= ua <= 1 and 0 <= ub <= 1:
                out.add((i, j))
    return out


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_segment_crossings_match_brute_force(seed):
    rng = np.random.default_rng(seed)
    # random walks with a mix of short and long steps (exercising the long-segment path)
    a = np.cumsum(rng.normal(size=(40, 2)) * rng.choice([0.1, 1, 8], size=(40, 1)), axis=0)
    b = np.cumsum(rng.normal(size=(30, 2)), axis=0)
    assert {(i, j) for i, j, _ in segment_crossings(a)} == _brute_crossings(a)
    assert {(i, j) for i, j, _ in segment_crossings(a, b)} == _brute_crossings(a, b)
