"""Smooth bridges between consecutive contact families on one effector (thesis §8.2.2:
proximal and distal regions of one finger).

Between the end of one family's profile piece (point P0, unit tangent T0, signed curvature
k0) and the start of the next (P1, T1, k1) the bridge is the quintic Hermite curve

    B(s) = H0 P0 + H1 a T0 + H2 a^2 k0 N0 + H3 P1 + H4 b T1 + H5 b^2 k1 N1,   s in [0, 1],

(N = J T, the left normal), which meets both pieces with the same position, tangent and
curvature: G2 at both junctions. The speeds a, b > 0 are chosen for the least bending
(the elastic measure of :func:`_measure`). When the later family's start configuration is
not given, it is chosen the same way (:mod:`shapecli.synth.bridge_start`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.profile import ProfileCurve

__all__ = ["Bridge", "EndJet", "bridge_between", "end_jet"]

_GAUSS_S, _GAUSS_W = np.polynomial.legendre.leggauss(tol.BRIDGE_QUADRATURE)
_GAUSS_S = 0.5 * (_GAUSS_S + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


@dataclass(frozen=True)
class EndJet:
    """An end of a profile piece: point, unit tangent (direction of travel along the
    profile), signed curvature (positive turning left) and the outward side (+1: the
    outward normal is J T, -1: -J T)."""

    point: NDArray[np.float64]
    tangent: NDArray[np.float64]
    curvature: float
    side: float


@dataclass(frozen=True)
class Bridge:
    """A G2 bridge from family ``before`` to family ``after``.

    Attributes
    ----------
    points, normals : (m, 2) float
        The bridge at t = 0, from the end of ``before`` to the start of ``after`` (both
        endpoints included), outward normals.
    bending : float, 1 / task units
        int kappa^2 ds over the bridge.
    length : float, task units
    start_chosen : bool
        Whether ``after``'s start configuration was chosen for this bridge.
    """

    before: str
    after: str
    points: NDArray[np.float64]
    normals: NDArray[np.float64]
    bending: float
    length: float
    start_chosen: bool

    @property
    def name(self) -> str:
        return f"{self.before} -> {self.after}"


def end_jet(points: NDArray, normals: NDArray, at_end: bool) -> EndJet:
    """The jet of a solved profile piece at its end (``at_end``) or its start, from the
    profile curve (:mod:`shapecli.geometry.profile`) that every consumer of the design uses."""
    curve = ProfileCurve(points, normals)
    u = curve.length if at_end else 0.0
    d1, d2 = curve.d1(u), curve.d2(u)
    speed = float(np.hypot(*d1))
    tangent = d1 / speed
    kappa = float(d1[0] * d2[1] - d1[1] * d2[0]) / speed**3
    return EndJet(curve.spline(u), tangent, kappa, curve.side)


def _hermite(s: NDArray, derivative: int) -> NDArray[np.float64]:
    """Quintic Hermite basis (or its derivative), shape s.shape + (6,)."""
    s = np.asarray(s, dtype=float)[..., None]
    c = np.array(
        [  # coefficients of s^0 .. s^5 for H0 .. H5
            [1, 0, 0, -10, 15, -6],
            [0, 1, 0, -6, 8, -3],
            [0, 0, 0.5, -1.5, 1.5, -0.5],
            [0, 0, 0, 10, -15, 6],
            [0, 0, 0, -4, 7, -3],
            [0, 0, 0, 0.5, -1, 0.5],
        ],
        dtype=float,
    )
    for _ in range(derivative):
        c = c[:, 1:] * np.arange(1, c.shape[1])
    powers = s ** np.arange(c.shape[1])
    return powers @ c.T


_GAUSS_H1 = _hermite(_GAUSS_S, 1)
_GAUSS_H2 = _hermite(_GAUSS_S, 2)


def _controls(a: float, b: float, j0: EndJet, j1: EndJet) -> NDArray[np.float64]:
    """The six Hermite data (6, 2): P0, B'(0), B''(0), P1, B'(1), B''(1)."""
    n0 = np.array([-j0.tangent[1], j0.tangent[0]])
    n1 = np.array([-j1.tangent[1], j1.tangent[0]])
    return np.stack(
        [
            j0.point,
            a * j0.tangent,
            a * a * j0.curvature * n0,
            j1.point,
            b * j1.tangent,
            b * b * j1.curvature * n1,
        ]
    )


def _bending(a: float, b: float, j0: EndJet, j1: EndJet) -> tuple[float, float]:
    """int kappa^2 ds and the length of the bridge with end speeds a, b (Gauss-Legendre)."""
    C = _controls(a, b, j0, j1)
    d1 = _GAUSS_H1 @ C
    d2 = _GAUSS_H2 @ C
    speed = np.hypot(d1[:, 0], d1[:, 1])
    if not speed.min() > 1e-12 * (a + b):  # a cusp: no smooth bridge with these speeds
        return math.inf, math.inf
    kappa = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / speed**3
    return float(np.sum(_GAUSS_W * kappa**2 * speed)), float(np.sum(_GAUSS_W * speed))


def _measure(a: float, b: float, j0: EndJet, j1: EndJet, scale: float) -> float:
    """The bridge's bending measure: (int kappa^2 ds + L / scale^2) scale, dimensionless.

    Plain int kappa^2 ds falls as a curve grows (an arc of length L turning by theta has
    theta^2 / L), so minimising it lets the bridge balloon. An elastic strip under tension
    -- the elastica's energy int (kappa^2 + 1/scale^2) ds -- cannot: its arcs prefer the
    radius ``scale``. The scale is the gap the bridge has to cross (the shortest chord
    between the two pieces over the candidate starts), so the bridge neither balloons
    nor kinks.
    """
    energy, length = _bending(a, b, j0, j1)
    value = (energy + length / scale**2) * scale
    return value if math.isfinite(value) else math.inf


def _least_bending(
    j0: EndJet, j1: EndJet, scale: float | None = None
) -> tuple[float, float, float]:
    """End speeds (a, b) of the least-bending bridge and its measure (:func:`_measure`)."""
    from scipy.optimize import minimize

    chord = float(np.hypot(*(j1.point - j0.point)))
    if chord <= 0.0:
        return 0.0, 0.0, 0.0
    scale = scale or chord
    limit = tol.BRIDGE_SPEED_LOG_RANGE

    def measure(x):
        if np.max(np.abs(x)) > limit:
            return math.inf
        return _measure(chord * math.exp(x[0]), chord * math.exp(x[1]), j0, j1, scale)

    best = minimize(
        measure,
        [0.0, 0.0],
        method="Nelder-Mead",
        options={"xatol": tol.BRIDGE_SPEED_XTOL, "fatol": 0.0, "maxiter": 400},
    )
    return chord * math.exp(best.x[0]), chord * math.exp(best.x[1]), float(best.fun)


def bridge_between(
    before: str,
    after: str,
    j0: EndJet,
    j1: EndJet,
    spacing: float,
    start_chosen: bool = False,
    scale: float | None = None,
) -> Bridge:
    """The least-bending G2 bridge from jet ``j0`` to jet ``j1``, sampled as a polyline.

    ``scale`` is the bending measure's length scale (:func:`_measure`; default the chord).

    The polyline's points are uniform in arc length, at most ``spacing`` apart and turning
    by at most ``PROFILE_MAX_TURN_DEG`` between points.
    """
    a, b, _ = _least_bending(j0, j1, scale)
    if a == 0.0:
        pts = np.stack([j0.point, j1.point])
        n = j0.side * np.array([-j0.tangent[1], j0.tangent[0]])
        return Bridge(before, after, pts, np.stack([n, n]), 0.0, 0.0, start_chosen)
    energy, _ = _bending(a, b, j0, j1)
    C = _controls(a, b, j0, j1)
    s = np.linspace(0.0, 1.0, tol.BRIDGE_EVAL_POINTS)
    pos = _hermite(s, 0) @ C
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pos, axis=0).T))])
    length = float(arc[-1])
    d1, d2 = _hermite(s, 1) @ C, _hermite(s, 2) @ C
    kappa_max = float(
        np.max(np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.hypot(*d1.T) ** 3)
    )
    count = max(
        int(math.ceil(length / spacing)),
        # uniform in arc length, a segment turns by at most kappa_max x its length
        int(math.ceil(length * kappa_max / math.radians(tol.PROFILE_MAX_TURN_DEG))),
        tol.BRIDGE_MIN_SEGMENTS,
    )
    # a bridge bent almost to a cusp would need unbounded points: cap it (the first-contact
    # check and the part builder then see the sharp bend)
    count = min(count, tol.BRIDGE_MAX_SEGMENTS)
    s_uniform = np.interp(np.linspace(0.0, length, count + 1), arc, s)
    points = _hermite(s_uniform, 0) @ C
    points[0], points[-1] = j0.point, j1.point  # exact junctions
    d1 = _hermite(s_uniform, 1) @ C
    tangent = d1 / np.linalg.norm(d1, axis=1, keepdims=True)
    normals = j0.side * np.stack([-tangent[:, 1], tangent[:, 0]], -1)
    return Bridge(before, after, points, normals, energy, length, start_chosen)
