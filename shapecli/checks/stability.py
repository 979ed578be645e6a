"""Grasp energy of a two-fingered gripper holding a disk (thesis §7.2, eq. 16, Fig. 23-26).

A motor at position t drives both fingers through springs of stiffness k_f; each finger
stops at its first contact with the disk, at angle theta_i. The motor, a constant torque
tau_m, stalls where the springs balance it: 2 k_f (t - mean theta) = tau_m. With t and
theta growing in the closing direction the motor's potential is -tau_m t (the thesis
writes +tau_m t with t measured the other way), so

    U = -tau_m t + sum_i k_f (theta_i - t)^2 / 2,   at t* = mean(theta) + tau_m / (2 k_f),
    U(x) = -tau_m mean(theta) + k_f ((theta_r - theta_l) / 2)^2 + const.

Stable grasps are minima of U over the disk's lateral position x; a sharper, deeper well
is a more stable grasp. The finger angles come from the first-contact simulation
(:mod:`shapecli.checks.first_contact`), for the designed fingers and for straight fingers on the
same mechanism (the tangent to the designed finger at its central contact).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.first_contact import first_contact_disks
from shapecli.errors import FirstContactError
from shapecli.geometry.profile import ProfileCurve

__all__ = [
    "EnergyCurve",
    "StabilityStudy",
    "energy_curve",
    "grasp_energy",
    "straight_finger",
    "study",
]


@dataclass(frozen=True)
class EnergyCurve:
    """U(x) for one pair of fingers.

    Attributes
    ----------
    label : str
    x : (m,) float
        Disk positions.
    theta_right, theta_left : (m,) float
        First-contact finger angles (mechanism configuration, rad).
    energy : (m,) float
        U(x), zeroed at its minimum.
    contacts : (m, 2) float
        Where the right finger first touches each disk.
    """

    label: str
    x: NDArray[np.float64]
    theta_right: NDArray[np.float64]
    theta_left: NDArray[np.float64]
    energy: NDArray[np.float64]
    contacts: NDArray[np.float64]

    @property
    def minimum_x(self) -> float:
        return float(self.x[np.argmin(self.energy)])

    def curvature(self) -> float:
        """U'' at the central grasp: least-squares a + b x + c x^2 over |x| <= 0.05."""
        near = np.abs(self.x) <= tol.STABILITY_FIT_HALF_WIDTH
        c = np.polyfit(self.x[near], self.energy[near], 2)
        return float(2 * c[0])

    def rise(self, dx: float = 0.1) -> float:
        """Mean energy rise from the centre to x = +-dx."""
        u0 = np.interp(0.0, self.x, self.energy)
        return float(
            0.5 * (np.interp(dx, self.x, self.energy) + np.interp(-dx, self.x, self.energy)) - u0
        )


@dataclass(frozen=True)
class StabilityStudy:
    designed: EnergyCurve
    straight: EnergyCurve


def grasp_energy(theta_right, theta_left, stiffness: float, torque: float) -> NDArray:
    """Eq. (16) at the motor's stall position, zeroed at its minimum."""
    theta_right, theta_left = np.asarray(theta_right), np.asarray(theta_left)
    t = 0.5 * (theta_right + theta_left) + torque / (2 * stiffness)
    u = -torque * t + 0.5 * stiffness * ((t - theta_right) ** 2 + (t - theta_left) ** 2)
    return u - np.min(u)


def straight_finger(design, margin: float = 0.2) -> NDArray[np.float64]:
    """A straight finger through the designed one's central contact, along its tangent,
    covering the designed finger's extent along that tangent (plus ``margin``)."""
    fam = design.families[0]
    k = len(fam.l) // 2
    point, normal = fam.shape[k], fam.shape_normals[k]
    tangent = np.array([-normal[1], normal[0]])
    along = (design.profile_points - point) @ tangent
    lo, hi = along.min(), along.max()
    pad = margin * (hi - lo)
    s = np.linspace(lo - pad, hi + pad, 200)
    return point + s[:, None] * tangent


def energy_curve(mechanism, profile, model, x: NDArray, label: str) -> EnergyCurve:
    """Simulate the right finger closing on a disk at each x; the left finger is its mirror."""
    r = model.disk_radius
    hits = first_contact_disks(mechanism, profile, np.stack([x, np.full_like(x, r)], -1), r)
    theta_right = np.array([h.t for h in hits])
    if np.any(np.isnan(theta_right)):
        bad = float(x[np.flatnonzero(np.isnan(theta_right))[0]])
        raise FirstContactError(f"{label}: the finger never touches the disk at x = {bad:.4g}")
    theta_left = theta_right[::-1]  # mirror symmetry: theta_l(x) = theta_r(-x), x symmetric
    energy = grasp_energy(theta_right, theta_left, model.finger_stiffness, model.stall_torque)
    return EnergyCurve(label, x, theta_right, theta_left, energy, np.array([h.point for h in hits]))


def study(task, design, count: int | None = None) -> StabilityStudy:
    """Energy curves of the designed and the straight fingers over the designed range."""
    model = task.stability
    count = count or tol.STABILITY_POSITIONS
    x = np.linspace(-model.displacement, model.displacement, count)
    # The simulation touches the disk with a polyline; its chords lean by half the turn
    # between points, which shifts the contact along the disk. Resampling the profile curve
    # STABILITY_UPSAMPLE times more densely cuts that shift (1.2e-3 -> ~1e-4 at 200 samples).
    curve = ProfileCurve(design.profile_points, design.profile_normals)
    dense = curve.spline(
        np.linspace(0.0, curve.length, tol.STABILITY_UPSAMPLE * len(design.profile_points))
    )
    designed = energy_curve(task.mechanism, dense, model, x, "designed fingers")
    straight = energy_curve(task.mechanism, straight_finger(design), model, x, "straight fingers")
    return StabilityStudy(designed, straight)
