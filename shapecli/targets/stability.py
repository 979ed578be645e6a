"""Contact constraints of the grasp-stability study (thesis §7.2, Fig. 24).

The right finger's contact with a disk of radius r resting on the palm at lateral position
x is at angle psi(x) = psi_0 - k x about the disk's centre (x, r): the contact point
p = (x + r cos psi, r + r sin psi) with the finger's outward normal n = -(cos psi, sin psi),
towards the disk's centre.
"""

from __future__ import annotations

import numpy as np

__all__ = ["contact_angle", "disk_contact", "disk_positions", "stability_contact"]


def contact_angle(model, x):
    """psi(x) (rad): the right finger's planned contact angle on a disk at position x."""
    return np.radians(model.central_contact_deg - model.contact_slope_deg * np.asarray(x))


def disk_contact(model, x):
    """Planned contact points (..., 2) and normals (..., 2) on disks at positions x."""
    psi = contact_angle(model, x)
    r = model.disk_radius
    x = np.asarray(x, dtype=float)
    points = np.stack([x + r * np.cos(psi), r + r * np.sin(psi)], -1)
    normals = -np.stack([np.cos(psi), np.sin(psi)], -1)
    return points, normals


def stability_contact(spec) -> tuple[np.ndarray, np.ndarray]:
    """The right finger's contact family: points and normals, one per sample of x (so the
    family's polyline follows the curved contact path exactly)."""
    x = np.linspace(-spec.displacement, spec.displacement, max(spec.samples, 10))
    return disk_contact(spec, x)


def disk_positions(model, count: int) -> np.ndarray:
    """Lateral disk positions for the energy curve: the designed range, ``count`` points."""
    return np.linspace(-model.displacement, model.displacement, count)
