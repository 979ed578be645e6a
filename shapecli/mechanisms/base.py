"""The Mechanism protocol and SE(2) stack helpers shared by every planar mechanism."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from shapecli.config.task import MechanismModel

__all__ = ["Mechanism", "from_model", "inverse_pose", "rotation", "se2", "J"]

# Rotation by +90 deg: J @ v turns v counter-clockwise (the planar cross product z x v).
J = np.array([[0.0, -1.0], [1.0, 0.0]])


@runtime_checkable
class Mechanism(Protocol):
    """A 1-DOF planar mechanism A: T -> SE(2) with A(0) = I (thesis §3)."""

    kind: str
    angular: bool
    travel: tuple[float, float]

    def pose(self, t: ArrayLike) -> NDArray[np.float64]:
        """A(t) = T_world_effector(t), shape t.shape + (3, 3)."""
        ...

    def velocity(self, p: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
        """Motion field v(p, t), shape p.shape (..., 2); t broadcasts against p[..., 0]."""
        ...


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
    return np.einsum("...ij,...j->...i", T[..., :d, :d], p) + T[..., :d, d]


def from_model(model: MechanismModel) -> Mechanism:
    """Resolve a validated task-file mechanism model into a core mechanism.

    Parameters
    ----------
    model : MechanismModel
        The pydantic model of the task's ``mechanism:`` section.
    """
    from shapecli.mechanisms.double_revolute import DoubleRevolute
    from shapecli.mechanisms.elliptic_trammel import EllipticTrammel
    from shapecli.mechanisms.four_bar import FourBar
    from shapecli.mechanisms.poses import PoseTable
    from shapecli.mechanisms.poses3d import PoseTable3D
    from shapecli.mechanisms.prismatic import Prismatic
    from shapecli.mechanisms.revolute import Revolute
    from shapecli.mechanisms.revolute3d import Revolute3D

    table = {
        "revolute": Revolute,
        "prismatic": Prismatic,
        "four_bar": FourBar,
        "hoekens": FourBar,
        "elliptic_trammel": EllipticTrammel,
        "poses": PoseTable,
        "revolute3d": Revolute3D,
        "double_revolute": DoubleRevolute,
        "poses3d": PoseTable3D,
    }
    return table[model.type].from_model(model)
