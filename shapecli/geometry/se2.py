"""SE(2) stacks: rotations and rigid motions of the plane as (..., 3, 3) arrays, and the
inverse and action shared with SE(3) (docs/conventions.md §1; thesis §3)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["J", "apply", "inverse_pose", "rotation", "se2"]

# Rotation by +90 deg: J @ v turns v counter-clockwise (the planar cross product z x v).
J = np.array([[0.0, -1.0], [1.0, 0.0]])


def rotation(theta: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrices, shape theta.shape + (2, 2), counter-clockwise by theta (rad)."""
    theta = np.asarray(theta, dtype=float)
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def se2(theta: ArrayLike, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
    """Homogeneous SE(2) stack from a rotation angle and a translation, broadcast together."""
    theta, x, y = np.broadcast_arrays(
        np.asarray(theta, float), np.asarray(x, float), np.asarray(y, float)
    )
    out = np.zeros(theta.shape + (3, 3))
    out[..., :2, :2] = rotation(theta)
    out[..., 0, 2] = x
    out[..., 1, 2] = y
    out[..., 2, 2] = 1.0
    return out


def inverse_pose(T: ArrayLike) -> NDArray[np.float64]:
    """Inverse of an SE(2) (..., 3, 3) or SE(3) (..., 4, 4) stack, without a general
    matrix inverse."""
    T = np.asarray(T, dtype=float)
    d = T.shape[-1] - 1
    R = T[..., :d, :d]
    Rt = np.swapaxes(R, -1, -2)
    out = np.zeros_like(T)
    out[..., :d, :d] = Rt
    out[..., :d, d] = -np.einsum("...ij,...j->...i", Rt, T[..., :d, d])
    out[..., d, d] = 1.0
    return out


def apply(T: ArrayLike, p: ArrayLike) -> NDArray[np.float64]:
    """Apply an SE(2) stack (..., 3, 3) to points (..., 2), or SE(3) (..., 4, 4) to (..., 3)."""
    T = np.asarray(T, dtype=float)
    p = np.asarray(p, dtype=float)
    d = T.shape[-1] - 1
    if d == 2:  # the products written out, in einsum's order (the same numbers, faster)
        x, y = p[..., 0], p[..., 1]
        return np.stack(
            [
                T[..., 0, 0] * x + T[..., 0, 1] * y + T[..., 0, 2],
                T[..., 1, 0] * x + T[..., 1, 1] * y + T[..., 1, 2],
            ],
            axis=-1,
        )
    return np.einsum("...ij,...j->...i", T[..., :d, :d], p) + T[..., :d, d]
