"""The Mechanism protocol every planar and spatial mechanism implements (thesis §3)."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Mechanism"]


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
