"""Closed-form shapes for a straight contact line with a constant normal (thesis §6.1).

All three cases use the thesis's normalised frame: the rotation centre c at the origin and
the contact line parallel to the y axis; beta is the angle between the contact normal and
the contact line (the climbing cam's camming angle).

Case I   c on the contact line (x = 0): the logarithmic spiral r(theta) = C e^(-theta tan b).
Case II  contact line x = 1 (distance 1 from c), lower half (y < 0):
         theta(r) = -atan sqrt(r^2 - 1) - ln|sin b sqrt(r^2 - 1) - cos b| / tan b + C,
         theta(r) = -atan sqrt(r^2 - 1) + sqrt(r^2 - 1) + C           when tan b = 0.
Case III a prismatic joint: a straight segment along the contact tangent.

Orientation (pinned by tests against the ODE solver): the revolute turns counter-clockwise
and the effector's outward normal is n = (-sin b, cos b), so that n . v > 0 on the part of
the line the formulas describe. Case II is valid while r < 1/sin b for tan b > 0: there the
normal turns radial and the motion field becomes tangent to the profile (a singularity the
solver reports).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "case_i_radius",
    "case_ii_theta",
    "case_ii_radius",
    "case_ii_singular_radius",
    "case_iii_direction",
    "normal_for_beta",
    "fit_case_i",
    "fit_case_ii",
]


def normal_for_beta(beta: float) -> NDArray[np.float64]:
    """The effector-outward normal at angle ``beta`` (rad) to a contact line along +y."""
    return np.array([-np.sin(beta), np.cos(beta)])


def case_i_radius(theta: ArrayLike, beta: float, C: float) -> NDArray[np.float64]:
    """Case I: r(theta) = C exp(-theta tan beta) (thesis eq. 10)."""
    return C * np.exp(-np.asarray(theta, dtype=float) * np.tan(beta))


def case_ii_theta(r: ArrayLike, beta: float, C: float = 0.0) -> NDArray[np.float64]:
    """Case II: theta(r) on the lower half of the line x = 1 (thesis eq. 14, 15)."""
    u = np.sqrt(np.asarray(r, dtype=float) ** 2 - 1.0)
    if np.tan(beta) == 0.0:
        return -np.arctan(u) + u + C
    return -np.arctan(u) - np.log(np.abs(np.sin(beta) * u - np.cos(beta))) / np.tan(beta) + C


def _case_ii_dtheta_dr(r: NDArray, beta: float) -> NDArray[np.float64]:
    """d theta / dr of eq. (14): (r/u) (-1/(1+u^2) + cos b / (cos b - u sin b))."""
    u = np.sqrt(r**2 - 1.0)
    return (r / u) * (-1.0 / (1.0 + u**2) + np.cos(beta) / (np.cos(beta) - u * np.sin(beta)))


def case_ii_radius(
    theta: ArrayLike, beta: float, C: float, r_guess: ArrayLike, iterations: int = 60
) -> NDArray[np.float64]:
    """Invert eq. (14) for r by Newton's method from ``r_guess`` (vectorised).

    Newton stops when the step is below 1e-15 relative (float64 resolution) or after
    ``iterations`` steps.
    """
    theta = np.asarray(theta, dtype=float)
    r = np.asarray(r_guess, dtype=float).copy()
    for _ in range(iterations):
        step = (case_ii_theta(r, beta, C) - theta) / _case_ii_dtheta_dr(r, beta)
        r = r - step
        if np.all(np.abs(step) <= 1e-15 * r):
            break
    return r


def case_ii_singular_radius(beta: float) -> float:
    """Radius 1/sin(beta) at which Case II turns singular (inf when beta <= 0)."""
    return 1.0 / np.sin(beta) if np.sin(beta) > 0 else np.inf


def case_iii_direction(normal: ArrayLike) -> NDArray[np.float64]:
    """Case III: the profile is a straight segment along the contact tangent J^T n."""
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    return np.array([n[1], -n[0]])


def fit_case_i(points: ArrayLike, beta: float) -> tuple[float, NDArray[np.float64]]:
    """Fit C of Case I to profile points (normalised frame); return C and relative radius errors.

    Parameters
    ----------
    points : (n, 2) float
        Profile points with the rotation centre at the origin.
    """
    p = np.asarray(points, dtype=float)
    r = np.hypot(p[:, 0], p[:, 1])
    theta = np.unwrap(np.arctan2(p[:, 1], p[:, 0]))
    log_c = np.mean(np.log(r) + theta * np.tan(beta))
    C = float(np.exp(log_c))
    return C, np.abs(r - case_i_radius(theta, beta, C)) / r


def fit_case_ii(points: ArrayLike, beta: float) -> tuple[float, NDArray[np.float64]]:
    """Fit C of Case II to profile points (normalised frame, line x = 1); relative radius errors.

    C is fitted in theta (the formula is theta(r) + C); the error is then measured in
    radius, r_closed_form(theta) against r, so that it can be compared with Case I's.
    """
    p = np.asarray(points, dtype=float)
    r = np.hypot(p[:, 0], p[:, 1])
    theta = np.unwrap(np.arctan2(p[:, 1], p[:, 0]))
    C = float(np.mean(theta - case_ii_theta(r, beta)))
    r_cf = case_ii_radius(theta, beta, C, r)
    return C, np.abs(r - r_cf) / r
