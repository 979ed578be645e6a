"""A spatial revolute joint (docs/conventions.md §3, `revolute3d`; thesis §8, the MLab Hand's
fingers)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.geometry.se3 import axis_rotation, se3, unit

__all__ = ["Revolute3D"]


@dataclass(frozen=True)
class Revolute3D:
    """Rotation by t (rad, right-hand rule) about ``axis`` through ``point``.

    Notes
    -----
    A(t) = Trans(c) Rot(k, t) Trans(-c), so A(0) = I; the motion field is
    v(p, t) = k x (p - c), independent of t: the orbits are circles about the axis.
    """

    point: tuple[float, float, float]
    axis: tuple[float, float, float]
    travel: tuple[float, float]
    kind: str = "revolute3d"
    angular: bool = True

    @classmethod
    def from_spec(cls, spec) -> Revolute3D:
        lo, hi = np.radians(spec.travel_deg)
        return cls(
            point=tuple(map(float, spec.point)),
            axis=tuple(map(float, unit(spec.axis))),
            travel=(float(lo), float(hi)),
        )

    def pose(self, t: ArrayLike) -> NDArray[np.float64]:
        c = np.asarray(self.point)
        R = axis_rotation(self.axis, t)
        return se3(R, c - R @ c)

    def velocity(self, p: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(p, dtype=float)
        return np.cross(np.asarray(self.axis), p - np.asarray(self.point))
