"""Two synchronised revolutes in series (docs/conventions.md §3, `double_revolute`; thesis §8,
Fig. 28)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.geometry.se2 import apply
from shapecli.geometry.se3 import unit
from shapecli.mechanisms.revolute3d import Revolute3D

__all__ = ["DoubleRevolute"]


@dataclass(frozen=True)
class DoubleRevolute:
    """The first joint turns by t about (``point``, ``axis``); the second, carried by the
    first link, turns by ``ratio`` t about (``point2``, ``axis2``) (both given at t = 0).

    Notes
    -----
    A(t) = A1(t) A2(ratio t), with A1, A2 the revolutes' motions in W at t = 0: the second
    joint's axis moves with the first link, so its motion in W is A1 A2 A1^-1 applied after
    A1, which is A1 A2. A(0) = I. The motion field is the sum of the two joints' twists:
    v(p, t) = k1 x (p - c1) + ratio (R1 k2) x (p - A1 c2).
    """

    first: Revolute3D
    second: Revolute3D
    ratio: float
    travel: tuple[float, float]
    kind: str = "double_revolute"
    angular: bool = True

    @classmethod
    def from_spec(cls, spec) -> DoubleRevolute:
        lo, hi = np.radians(spec.travel_deg)
        travel = (float(lo), float(hi))
        first = Revolute3D(
            tuple(map(float, spec.point)), tuple(map(float, unit(spec.axis))), travel
        )
        second = Revolute3D(
            tuple(map(float, spec.point2)), tuple(map(float, unit(spec.axis2))), travel
        )
        return cls(first=first, second=second, ratio=float(spec.ratio), travel=travel)

    def pose(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        return self.first.pose(t) @ self.second.pose(self.ratio * t)

    def velocity(self, p: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(p, dtype=float)
        t = np.asarray(t, dtype=float)
        A1 = self.first.pose(t)
        k2 = np.einsum("...ij,j->...i", A1[..., :3, :3], np.asarray(self.second.axis))
        c2 = apply(A1, np.asarray(self.second.point))
        return self.first.velocity(p, t) + self.ratio * np.cross(k2, p - c2)
