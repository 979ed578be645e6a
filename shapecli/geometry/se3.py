"""SE(3) stacks for the spatial mechanisms (docs/conventions.md §3; thesis §8, Fig. 27-28).

A spatial mechanism is a smooth map A: T -> SE(3) with A(0) = I, as a planar one is into
SE(2); ``pose(t)`` returns (..., 4, 4) stacks and ``velocity(p, t)`` the motion field
v(p, t) = dA/dt A^-1 p for points (..., 3). :func:`shapecli.mechanisms.base.apply` and
:func:`~shapecli.mechanisms.base.inverse_pose` work on both.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["axis_rotation", "cross", "rz", "se3", "unit"]


def unit(v: ArrayLike) -> NDArray[np.float64]:
    """v / |v| (the caller guarantees v != 0: task directions are validated at load)."""
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def cross(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64]:
    """a x b over the last axis (3), broadcast: ``np.cross``'s products in its order (the
    same bits) without its axis handling, which costs ~0.1 ms a call on small stacks."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def axis_rotation(axis: ArrayLike, angle: ArrayLike) -> NDArray[np.float64]:
    """Rotations by ``angle`` (rad, right-hand rule) about the unit ``axis``: Rodrigues'
    formula R = I + sin(a) K + (1 - cos(a)) K^2, shape angle.shape + (3, 3)."""
    k = unit(axis)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    a = np.asarray(angle, dtype=float)[..., None, None]
    return np.eye(3) + np.sin(a) * K + (1.0 - np.cos(a)) * (K @ K)


def se3(R: ArrayLike, d: ArrayLike) -> NDArray[np.float64]:
    """Homogeneous SE(3) stack from rotations (..., 3, 3) and translations (..., 3)."""
    R = np.asarray(R, dtype=float)
    d = np.asarray(d, dtype=float)
    shape = np.broadcast_shapes(R.shape[:-2], d.shape[:-1])
    out = np.zeros(shape + (4, 4))
    out[..., :3, :3] = R
    out[..., :3, 3] = d
    out[..., 3, 3] = 1.0
    return out


def rz(phi: float) -> NDArray[np.float64]:
    """The rotation by phi about z (the hand's palm axis), from cos and sin directly
    (:func:`axis_rotation`'s Rodrigues form rounds its diagonal differently)."""
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
