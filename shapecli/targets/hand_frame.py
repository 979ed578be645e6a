"""The MLab Hand's frame (thesis §8.2.3, Fig. 34; docs/conventions.md §6): the palm is a
disk in z = 0; finger k stands at azimuth phi_k (0, 120, 240 deg) on a ``revolute3d`` joint
through R_z(phi_k) (P, 0, h) with axis R_z(phi_k) (0, -1, 0), so t > 0 turns it towards
the palm's centre. A contact (p, n) asked of finger k is the constraint
(R_z(-phi_k) p, R_z(-phi_k) n) on finger 0 (:func:`to_finger0`).

A grasp whose fingers touch differently (a pinch, the lying cylinders) puts a strip per
finger on finger 0, named ``NAME.fingerJ`` (:func:`strip_name`); :func:`strip_of` gives
the grasp's name back from a strip's name and its finger.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from shapecli.geometry.se3 import rz
from shapecli.mechanisms.revolute3d import Revolute3D

__all__ = [
    "FINGER_AZIMUTHS",
    "finger_joint",
    "finger_strips",
    "strip_name",
    "strip_of",
    "to_finger0",
]

FINGER_AZIMUTHS = (0.0, 2 * np.pi / 3, 4 * np.pi / 3)  # finger k's phi_k about the palm's axis


def to_finger0(k: int, p: NDArray, n: NDArray) -> tuple[NDArray, NDArray]:
    """Finger k's contact as the constraint it puts on finger 0 (rotation R_z(-phi_k))."""
    Rz = rz(-FINGER_AZIMUTHS[k])
    return np.asarray(p) @ Rz.T, np.asarray(n) @ Rz.T


def finger_joint(
    k: int, palm_radius: float, joint_height: float, travel: tuple[float, float]
) -> Revolute3D:
    """Finger k's joint on a palm of ``palm_radius``, ``joint_height`` above it."""
    c, s = np.cos(FINGER_AZIMUTHS[k]), np.sin(FINGER_AZIMUTHS[k])
    point = (palm_radius * c, palm_radius * s, joint_height)
    axis = (s, -c, 0.0)  # R_z(phi) (0, -1, 0)
    return Revolute3D(point, axis, travel)


def strip_name(grasp: str, finger: int) -> str:
    """The name of the strip finger ``finger`` puts on finger 0 for a grasp whose fingers
    each have their own."""
    return f"{grasp}.finger{finger}"


def finger_strips(grasp: str) -> tuple[str, ...]:
    """The names a grasp's strips have when each finger has its own."""
    return tuple(strip_name(grasp, k) for k in range(len(FINGER_AZIMUTHS)))


def strip_of(family: str, finger: int) -> str:
    """The grasp a strip (or its objects' family) belongs to: ``NAME`` of ``NAME.fingerJ``
    (J the strip's finger), the name itself for a strip every finger shares."""
    suffix = strip_name("", finger)
    return family[: -len(suffix)] if family.endswith(suffix) else family
