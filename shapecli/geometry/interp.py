"""Smooth interpolation of tabulated data (contact polylines, pose tables)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["smooth_interpolant"]


class _Segment:
    """The straight line through two samples, called like a scipy spline: f(x), f(x, nu).

    Two samples make a degree-1 spline anyway; this one is plain arithmetic, which matters
    inside the ODE's right-hand side (called thousands of times per family).
    """

    def __init__(self, x: np.ndarray, y: np.ndarray) -> None:
        self.x0 = float(x[0])
        self.dx = float(x[1] - x[0])
        self.y0 = y[0]
        self.dy = y[1] - y[0]

    def __call__(self, x, nu: int = 0):
        x = np.asarray(x, dtype=float)
        if nu == 0:
            return self.y0 + np.multiply.outer((x - self.x0) / self.dx, self.dy)
        rate = self.dy / self.dx if nu == 1 else np.zeros_like(self.dy)
        return np.broadcast_to(rate, x.shape + np.shape(self.dy)).copy()


def smooth_interpolant(x: ArrayLike, y: ArrayLike):
    """An interpolating spline through (x, y) along axis 0, as smooth as the data allow.

    Degree 5 (C4) from 6 points on, 3 from 4, 2 for 3 points, 1 (a line) for 2. The result
    is called as ``f(x)`` or ``f(x, nu)`` for the nu-th derivative.

    Notes
    -----
    The exact solver integrates an ODE whose right-hand side contains these splines and
    their first derivative. A cubic spline makes it only C1 across the knots, where an
    8th-order integrator's error estimate goes blind: measured on a 400-vertex contact
    family driven by a 281-row pose table, cubic splines left 1.1e-4 deg of normal error
    in the profile, degree 5 left 3.5e-7 deg (tests/synth/test_solver.py, the looping profile).
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    n = len(x)
    if n == 2:
        return _Segment(x, y)
    from scipy.interpolate import make_interp_spline  # heavy (~0.2 s): not for a line

    k = 5 if n >= 6 else 3 if n >= 4 else n - 1
    return make_interp_spline(x, y, k=k, axis=0)
