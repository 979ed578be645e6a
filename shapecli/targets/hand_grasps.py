"""The MLab Hand's five grasps as contacts on finger 0 and the objects that check them
(thesis §8.2.3, Fig. 35-39; docs/conventions.md §6): spheres enveloped and held at the
fingertips, upright cylinders at the fingertips, lying cylinders enveloped, square prisms
pinched between fingers 1 and 2. Each builder gives the contacts (points, normals) in
finger 0's frame (:func:`shapecli.targets.hand_frame.to_finger0`) and the objects' places.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from shapecli.targets.family import along_family
from shapecli.targets.hand_frame import FINGER_AZIMUTHS, to_finger0

__all__ = [
    "along_radius",
    "enveloping_spheres",
    "fingertip_cylinders",
    "finger0_pending",
    "fingertip_spheres",
    "lying_cylinders",
    "pinch_length",
    "pinch_on_crown",
    "pinch_prisms",
]


def fingertip_cylinders(radii: NDArray, height: float = 3.0):
    """Prismatic fingertip grasp: upright cylinders on the palm's axis, touched square on
    (normal -x for finger 0) at ``height``. Returns (points, normals, axis points) (n, 3).

    Only the contact line's middle is imposed: an exact line contact over a range of sizes
    is not possible for a finger on one revolute joint (the (r, z) patch is incompatible:
    :func:`shapecli.synth.spatial.solve_patch` measures it), so the check reports how well
    the finger meets the rest of the line."""
    r = np.asarray(radii, dtype=float)
    centres = np.stack([np.zeros_like(r), np.zeros_like(r), np.full_like(r, height)], -1)
    points = centres + r[:, None] * np.array([1.0, 0.0, 0.0])
    normals = np.broadcast_to([-1.0, 0.0, 0.0], points.shape).copy()
    return points, normals, centres


def _sphere_strip(radii: NDArray, centre_z: NDArray, psi):
    """Contacts at elevation psi (rad: one, or one a sphere) on spheres of ``radii``."""
    centres = np.stack([np.zeros_like(radii), np.zeros_like(radii), centre_z], -1)
    if np.ndim(psi) == 0:
        u = np.array([math.cos(psi), 0.0, math.sin(psi)])
        points = centres + radii[:, None] * u
        return points, np.broadcast_to(-u, points.shape).copy(), centres
    psi = np.asarray(psi, dtype=float)
    u = np.stack([np.cos(psi), np.zeros_like(psi), np.sin(psi)], -1)
    return centres + radii[:, None] * u, -u, centres


def _radians(deg):
    """One elevation or one a sphere, in radians."""
    return math.radians(deg) if np.ndim(deg) == 0 else np.radians(np.asarray(deg, dtype=float))


def enveloping_spheres(radii: NDArray, psi_deg=20.0):
    """Circular enveloping grasp: spheres resting on the palm, centre (0, 0, r), touched in
    finger 0's radial plane at elevation psi above the equator (deg: one, or one a sphere).

    Returns (points, normals, centres), each (n, 3): the constraints on finger 0 and the
    spheres that check them.
    """
    r = np.asarray(radii, dtype=float)
    return _sphere_strip(r, r, _radians(psi_deg))


def fingertip_spheres(radii: NDArray, height: float = 2.2, psi_deg=-15.0):
    """Circular fingertip grasp: spheres held with their centre at (0, 0, height), touched
    at elevation psi (deg: one, or one a sphere; below the equator: the fingertips hold
    them from beneath)."""
    r = np.asarray(radii, dtype=float)
    return _sphere_strip(r, np.full_like(r, height), _radians(psi_deg))


def pinch_length(grasp) -> float:
    """A pinch's prisms' height: the grasp's, or twice its contact height."""
    return grasp.length or 2.0 * grasp.height


def pinch_prisms(sides: NDArray, height: float, offset: float, length: float, finger: int):
    """Pinch grasp (docs/conventions.md §6 item 5): upright square prisms between fingers 1 and 2,
    finger ``finger`` (1: +y face, 2: -y face) touching at ``height`` with the point
    ``offset`` off its centre line. Returns, in finger 0's frame (the constraint finger
    ``finger`` puts on finger 0): points, normals (n, 3), and the prisms as boxes:
    centres (n, 3), half sizes (n, 3) and box axes (n, 3, 3) (columns)."""
    a = np.asarray(sides, dtype=float)
    side = 1.0 if finger == 1 else -1.0
    x_c = -(offset + a / 4.0) / math.cos(math.radians(30.0))
    points = np.stack([x_c, side * a / 2.0, np.full_like(a, height)], -1)
    normals = np.broadcast_to([0.0, -side, 0.0], points.shape).copy()
    centres = np.stack([x_c, np.zeros_like(a), np.full_like(a, length / 2.0)], -1)
    half = np.stack([a / 2.0, a / 2.0, np.full_like(a, length / 2.0)], -1)
    p0, n0 = to_finger0(finger, points, normals)
    c0, axes = to_finger0(finger, centres, np.eye(3))
    return p0, n0, c0, half, np.broadcast_to(axes.T, (len(a), 3, 3)).copy()


def along_radius(grasp, value, radii: NDArray) -> NDArray[np.float64]:
    """A grasp parameter given as one number or as a list of values from the smallest to
    the largest radius (at evenly spaced radii, linear between), at ``radii`` (one number
    needs no range: ``grasp.radius`` is read for a list only)."""
    if np.ndim(value) == 0:
        return along_family(value, radii, 0.0, 0.0)
    return along_family(value, radii, *grasp.radius)


def finger0_pending(grasp) -> bool:
    """Whether a lying-cylinder grasp's finger 0 contact is still to be found (``finger0:
    auto``: a task cannot give its elevation then, so a list there is the one found)."""
    return grasp.finger0 == "auto" and not isinstance(grasp.elevation_deg, tuple)


def lying_cylinders(radii, grasp, finger: int):
    """Prismatic enveloping (docs/conventions.md §6 item 4): cylinders on the palm, axis along y
    through x = axis_x (one number or a list along the radii), touched by ``finger``.
    Returns, in finger 0's frame: contact points, normals, axis points (n, 3) and axis
    directions (n, 3)."""
    r = np.asarray(radii, dtype=float)
    x0 = along_radius(grasp, grasp.axis_x, r)
    centres = np.stack([x0, np.zeros_like(r), r], -1)
    axis = np.broadcast_to([0.0, 1.0, 0.0], centres.shape).copy()
    if finger == 0:
        psi = np.radians(along_radius(grasp, grasp.elevation_deg, r))
        u = np.stack([np.cos(psi), np.zeros_like(r), np.sin(psi)], -1)
        return centres + r[:, None] * u, -u, centres, axis
    oblique = grasp.oblique_elevation_deg
    beta = np.radians(along_radius(grasp, grasp.elevation_deg if oblique is None else oblique, r))
    offset = along_radius(grasp, grasp.offset, r)
    phi = FINGER_AZIMUTHS[finger]
    x = x0 - r * np.cos(beta)
    side = -1.0 if finger == 1 else 1.0  # where the turned normal leans: the bevel's side
    # the contact's lateral coordinate on the finger: y' = sin(-phi) x + cos(-phi) y_c
    y_c = (side * offset - math.sin(-phi) * x) / math.cos(-phi)
    points = np.stack([x, y_c, r + r * np.sin(beta)], -1)
    normals = np.stack([np.cos(beta), np.zeros_like(r), -np.sin(beta)], -1)
    p0, n0 = to_finger0(finger, points, normals)
    c0, a0 = to_finger0(finger, centres, axis)
    return p0, n0, c0, a0


def pinch_on_crown(grasp, crown_radius):
    """A pinch with its ``auto`` offset and crown radius found on the finger's crown
    x = y^2 / (2 R): the prism's faces (normals +-y in W) meet fingers 1 and 2, turned by
    120 deg, at 30 deg across, where the crown's slope y / R is tan 30 deg; there its radius
    of curvature is R (1 + tan^2 30 deg)^(3/2). Applied when the task loads
    (:mod:`shapecli.config.resolve`), so :func:`plan_hand` sees numbers."""
    slope = math.tan(math.radians(30.0))
    changes = {}
    if grasp.offset == "auto":
        changes["offset"] = crown_radius * slope
    if grasp.crown_radius == "auto":
        changes["crown_radius"] = crown_radius * (1.0 + slope**2) ** 1.5
    return grasp.replace(**changes) if changes else grasp
