"""The effector's profile as a smooth curve: a spline through its polyline (thesis §3).

A design stores its profile as points; everything that needs the curve between them (the
verifier, and the solver when it decides how many points the profile needs) uses this one
representation: a degree-``PROFILE_SPLINE_DEGREE`` interpolating spline in chord length.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.polyline import angle_between

__all__ = ["ProfileCurve"]


class ProfileCurve:
    """A smooth interpolant of one profile polyline, parametrised by chord length.

    Parameters
    ----------
    points : (n, 2) float, task units
        Profile vertices (n >= 2; the spline degree drops for very short profiles).
    normals : (n, 2) float
        Outward normals at the vertices; only their side is used, to orient the
        interpolant's normal.
    """

    def __init__(self, points: NDArray, normals: NDArray) -> None:
        from scipy.interpolate import make_interp_spline

        self.points = np.asarray(points, dtype=float)
        chord = np.linalg.norm(np.diff(self.points, axis=0), axis=1)
        self.u = np.concatenate([[0.0], np.cumsum(chord)])
        k = min(tol.PROFILE_SPLINE_DEGREE, len(self.u) - 1)
        self.spline = make_interp_spline(self.u, self.points, k=k, axis=0)
        self.d1 = self.spline.derivative(1)
        self.d2 = self.spline.derivative(2)
        tangent = self.d1(self.u)
        # Outward side: +J tangent or -J tangent, whichever agrees with the given normals.
        left = np.stack([-tangent[:, 1], tangent[:, 0]], -1)
        self.side = 1.0 if np.sum(left * np.asarray(normals)) >= 0 else -1.0
        self.spacing = float(chord.max())

    @property
    def length(self) -> float:
        return float(self.u[-1])

    def normal(self, u: NDArray) -> NDArray[np.float64]:
        d = self.d1(u)
        n = self.side * np.stack([-d[..., 1], d[..., 0]], -1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    def convex_curvature(self, u: NDArray) -> NDArray[np.float64]:
        """Signed curvature at ``u``: positive where the curve bulges towards the outward
        side (its centre of curvature behind it, on -n), negative where it is hollow."""
        d1, d2 = self.d1(u), self.d2(u)
        cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        # cross / speed^3 > 0: the centre on the left of the direction of travel
        return -self.side * cross / np.linalg.norm(d1, axis=-1) ** 3

    def knot_normal_error(self, normals: NDArray) -> NDArray[np.float64]:
        """Angle (rad) between the curve's normal at each point and the given normals."""
        return angle_between(self.normal(self.u), np.asarray(normals, dtype=float))
