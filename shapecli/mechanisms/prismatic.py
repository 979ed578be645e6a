"""Planar prismatic joint (thesis §6.1.3, Case III): the effector translates along a line."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.geometry.se2 import se2

__all__ = ["Prismatic"]


@dataclass(frozen=True)
class Prismatic:
    """Prismatic joint along unit ``direction``; t is the displacement (task length units).

    Notes
    -----
    A(t) = Trans(t d); the motion field v(p, t) = d is uniform, so every constraint's
    locus is a straight line and the synthesised shape for a straight contact line with a
    constant normal is a straight segment (thesis §6.1.3).
    """

    direction: tuple[float, float]
    travel: tuple[float, float]
    kind: str = "prismatic"
    angular: bool = False

    @classmethod
    def from_spec(cls, spec) -> Prismatic:
        d = np.asarray(spec.direction, dtype=float)
        d = d / np.linalg.norm(d)
        return cls(direction=(float(d[0]), float(d[1])), travel=tuple(map(float, spec.travel)))

    def pose(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        return se2(np.zeros_like(t), t * self.direction[0], t * self.direction[1])

    def velocity(self, p: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(p, dtype=float)
        return np.broadcast_to(np.asarray(self.direction), p.shape).copy()
