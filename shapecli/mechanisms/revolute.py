"""Planar revolute joint (thesis §6): the effector turns counter-clockwise about a centre."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.geometry.se2 import J, se2

__all__ = ["Revolute"]


@dataclass(frozen=True)
class Revolute:
    """Revolute joint at ``center``; t is the rotation angle (rad), counter-clockwise.

    Notes
    -----
    A(t) = Trans(c) Rot(t) Trans(-c), so A(0) = I. The motion field is
    v(p, t) = J (p - c), independent of t: its orbits are concentric circles and a
    constraint's locus follows the same circle backwards (thesis §6, Prop. 1).
    """

    center: tuple[float, float]
    travel: tuple[float, float]
    kind: str = "revolute"
    angular: bool = True

    @classmethod
    def from_spec(cls, spec) -> Revolute:
        lo, hi = np.radians(spec.travel_deg)
        return cls(center=tuple(map(float, spec.center)), travel=(float(lo), float(hi)))

    def pose(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        c = np.asarray(self.center)
        # Trans(c) Rot(t) Trans(-c): translation c - R(t) c.
        cos, sin = np.cos(t), np.sin(t)
        x = c[0] - (cos * c[0] - sin * c[1])
        y = c[1] - (sin * c[0] + cos * c[1])
        return se2(t, x, y)

    def velocity(self, p: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(p, dtype=float)
        return (p - np.asarray(self.center)) @ J.T
