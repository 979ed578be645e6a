"""Curves flattened to chords within a stated distance (the sagitta), whatever their radius.

One bound serves every curve: a chord over a parameter step h of a C² curve c(t) lies within
h² max|c''| / 8 of the curve (the chord's error interpolates c linearly). So the number of
chords follows from a bound on the second derivative: an elliptical arc parameterised by its
angle has |c''| at most its major radius; a quadratic Bézier's c'' is constant, a cubic's
is linear in t (its largest at an end). Readers of outline files (DXF, SVG) call these with
the sagitta their tolerance states, in the curve's own coordinates.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["bezier_steps", "bulge_arc", "chord_steps"]


def chord_steps(span: float, second_derivative: float, sagitta: float) -> int:
    """How many equal parameter steps over ``span`` keep each chord within ``sagitta`` of a
    curve whose second derivative is at most ``second_derivative`` (at least one)."""
    if not sagitta > 0:
        raise ValueError(f"sagitta {sagitta!r}: expected a positive distance")
    need = abs(span) * math.sqrt(max(second_derivative, 0.0) / (8.0 * sagitta))
    return max(1, math.ceil(need))


def bezier_steps(controls: NDArray, sagitta: float) -> int:
    """Equal steps in t that keep a Bézier segment's chords within ``sagitta`` of it
    (``controls``: its 3 or 4 control points, rows of x, y)."""
    p = np.asarray(controls, dtype=float)
    if len(p) == 3:
        bound = 2.0 * float(np.linalg.norm(p[0] - 2 * p[1] + p[2]))
    elif len(p) == 4:
        ends = (p[0] - 2 * p[1] + p[2], p[1] - 2 * p[2] + p[3])
        bound = 6.0 * max(float(np.linalg.norm(d)) for d in ends)
    else:
        raise ValueError(f"{len(p)} control points; expected 3 (quadratic) or 4 (cubic)")
    return chord_steps(1.0, bound, sagitta)


def bulge_arc(start: NDArray, end: NDArray, bulge: float, sagitta: float) -> NDArray[np.float64]:
    """The points after ``start`` up to ``end`` of a DXF polyline segment with ``bulge``
    (the tangent of a quarter of its included angle, positive counter-clockwise): the arc's
    chords within ``sagitta`` of it, its last point ``end`` itself; a zero bulge is the
    straight segment (``end`` alone)."""
    p0, p1 = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    d = p1 - p0
    chord = float(np.hypot(d[0], d[1]))
    if bulge == 0 or chord == 0:
        return p1[None, :].copy()
    theta = 4.0 * math.atan(bulge)  # the included angle, counter-clockwise positive
    radius = chord / (2.0 * abs(math.sin(theta / 2)))
    left = np.array([-d[1], d[0]]) / chord
    centre = 0.5 * (p0 + p1) + left * (0.5 * chord / math.tan(theta / 2))
    a0 = math.atan2(p0[1] - centre[1], p0[0] - centre[0])
    n = chord_steps(theta, radius, sagitta)
    a = a0 + theta * np.arange(1, n + 1) / n
    out = centre + radius * np.stack([np.cos(a), np.sin(a)], 1)
    out[-1] = p1
    return out
