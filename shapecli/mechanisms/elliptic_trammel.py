"""Elliptic trammel: a rod whose ends slide on two perpendicular guides (thesis Fig. 11-14).

The guides are the x and y axes through ``origin``. The rod end P1 = origin +
L (cos q, 0) slides on the x guide and P2 = origin + (0, L sin q) on the y guide, q being
the rod's angle parameter: q = angle + t. Every rod point traces an ellipse; the midpoint
M = origin + (L/2)(cos q, sin q) traces a circle of radius L/2.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.geometry.se2 import J, inverse_pose, se2

__all__ = ["EllipticTrammel"]


@dataclass(frozen=True)
class EllipticTrammel:
    """The effector frame is the rod's: origin at the midpoint M, x along P1 -> P2.

    Notes
    -----
    P2 - P1 = L (-cos q, sin q), so the rod frame's angle is pi - q: it turns clockwise at
    unit rate while M moves counter-clockwise. v(p, t) = M' - J (p - M), with
    M' = (L/2)(-sin q, cos q).
    """

    origin: tuple[float, float]
    length: float
    angle: float
    travel: tuple[float, float]
    kind: str = "elliptic_trammel"
    angular: bool = True
    _T0_inv: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_T0_inv", inverse_pose(self._rod_frame(np.array(0.0))))

    @classmethod
    def from_spec(cls, spec) -> EllipticTrammel:
        return cls(
            origin=tuple(map(float, spec.origin)),
            length=float(spec.length),
            angle=float(np.radians(spec.angle_deg)),
            travel=tuple(map(float, np.radians(spec.travel_deg))),
        )

    def midpoint(self, t: ArrayLike) -> NDArray[np.float64]:
        q = self.angle + np.asarray(t, dtype=float)
        return np.asarray(self.origin) + 0.5 * self.length * np.stack([np.cos(q), np.sin(q)], -1)

    def ends(self, t: ArrayLike) -> tuple[NDArray, NDArray]:
        q = self.angle + np.asarray(t, dtype=float)
        o = np.asarray(self.origin)
        zero = np.zeros_like(q)
        return (
            o + self.length * np.stack([np.cos(q), zero], -1),
            o + self.length * np.stack([zero, np.sin(q)], -1),
        )

    def _rod_frame(self, t: NDArray) -> NDArray[np.float64]:
        q = self.angle + t
        M = self.midpoint(t)
        return se2(np.pi - q, M[..., 0], M[..., 1])

    def pose(self, t: ArrayLike) -> NDArray[np.float64]:
        return self._rod_frame(np.asarray(t, dtype=float)) @ self._T0_inv

    def velocity(self, p: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(p, dtype=float)
        t = np.asarray(t, dtype=float)
        q = self.angle + t
        M = self.midpoint(t)
        dM = 0.5 * self.length * np.stack([-np.sin(q), np.cos(q)], -1)
        return dM - (p - M) @ J.T
