"""Curves flattened to chords: every chord within the sagitta asked for (measured on the
curve densely sampled), a bulge's arc where ezdxf puts it, chord counts no larger than the
bound needs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ezdxf.math import bulge_to_arc

from shapecli.geometry.flatten import bezier_steps, bulge_arc, chord_steps


def _bezier(controls: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Bernstein form, independent of the code under test."""
    n = len(controls) - 1
    coef = [math.comb(n, k) * t**k * (1 - t) ** (n - k) for k in range(n + 1)]
    return sum(c[:, None] * p for c, p in zip(coef, controls, strict=True))


def _worst_gap(curve: np.ndarray, t_curve: np.ndarray, knots: np.ndarray) -> float:
    """The largest distance from the curve's points to the chord over their step."""
    chord_of = np.clip(np.searchsorted(knots, t_curve, side="right") - 1, 0, len(knots) - 2)
    worst = 0.0
    for k in range(len(knots) - 1):
        pts = curve[chord_of == k]
        if not len(pts):
            continue
        a, b = pts[0], pts[-1]  # the sampled step's ends are the chord's (knots sampled)
        d = b - a
        u = np.clip(((pts - a) @ d) / max(d @ d, 1e-300), 0, 1)
        worst = max(worst, float(np.max(np.linalg.norm(pts - (a + u[:, None] * d), axis=1))))
    return worst


@pytest.mark.parametrize("degree", [2, 3])
def test_bezier_chords_keep_within_the_sagitta(degree):
    rng = np.random.default_rng(7 + degree)
    for _ in range(20):
        controls = rng.uniform(-10, 10, (degree + 1, 2))
        sagitta = 10 ** rng.uniform(-5, -2)
        n = bezier_steps(controls, sagitta)
        knots = np.linspace(0, 1, n + 1)
        t = np.unique(np.concatenate([knots, np.linspace(0, 1, 40 * n + 1)]))
        assert _worst_gap(_bezier(controls, t), t, knots) <= sagitta
        # and not wastefully many: halving the steps would break it by ~4x the margin
        assert n <= 1 or _worst_gap(_bezier(controls, t), t, np.linspace(0, 1, n // 2 + 1)) > (
            sagitta / 16
        )


def test_a_straight_bezier_is_one_chord_and_other_degrees_are_refused():
    assert bezier_steps([[0, 0], [1, 1], [2, 2]], 1e-9) == 1
    assert bezier_steps([[0, 0], [1, 0], [2, 0], [3, 0]], 1e-9) == 1
    with pytest.raises(ValueError, match="expected 3"):
        bezier_steps([[0, 0], [1, 1]], 1e-3)
    with pytest.raises(ValueError, match="positive"):
        chord_steps(1.0, 1.0, 0.0)


def test_a_circle_takes_the_chord_count_its_sagitta_gives():
    # a chord of angle h on radius r has the sagitta r (1 - cos(h / 2)) <= r h^2 / 8
    r, s = 20.0, 1e-3
    n = chord_steps(2 * math.pi, r, s)
    h = 2 * math.pi / n
    assert r * (1 - math.cos(h / 2)) <= s < r * (1 - math.cos(2 * math.pi / (n - 1) / 2)) * 1.01


@pytest.mark.parametrize("bulge", [1.0, -1.0, 0.3, -0.3, 2.5, -0.01])
def test_a_bulge_is_the_arc_ezdxf_describes(bulge):
    p0, p1 = np.array([2.0, -1.0]), np.array([7.0, 3.0])
    s = 1e-4
    pts = np.concatenate([p0[None], bulge_arc(p0, p1, bulge, s)])
    centre, a_start, a_end, radius = bulge_to_arc(tuple(p0), tuple(p1), bulge)
    assert np.allclose(np.linalg.norm(pts - np.array(centre)[:2], axis=1), radius, atol=1e-12)
    assert np.array_equal(pts[-1], p1)
    # the way round: ezdxf's arc is counter-clockwise from a_start to a_end (from the end
    # point where the bulge is negative); ours walks from p0 the bulge's way
    a = np.unwrap(np.arctan2(pts[:, 1] - centre[1], pts[:, 0] - centre[0]))
    span = (a_end - a_start) % (2 * math.pi)
    assert np.isclose(a[-1] - a[0], math.copysign(span, bulge), atol=1e-12)
    assert np.isclose(abs(a[-1] - a[0]), 4 * math.atan(abs(bulge)), atol=1e-12)
    steps = np.diff(a)
    sagitta = radius * (1 - np.cos(steps / 2))
    assert np.all(sagitta <= s) and np.allclose(steps, steps[0])


def test_a_zero_bulge_is_the_straight_segment():
    assert np.array_equal(bulge_arc([0, 0], [3, 4], 0.0, 1e-6), [[3.0, 4.0]])
    assert np.array_equal(bulge_arc([1, 1], [1, 1], 0.5, 1e-6), [[1.0, 1.0]])
