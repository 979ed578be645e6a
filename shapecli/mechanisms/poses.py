"""A mechanism given as a table of effector poses, interpolated smoothly in t
(docs/conventions.md §3)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.geometry.interp import smooth_interpolant
from shapecli.geometry.se2 import J, inverse_pose, se2

__all__ = ["PoseTable"]


@dataclass(frozen=True)
class PoseTable:
    """Effector frame poses B(t) = (x(t), y(t), theta(t)) at tabulated t, made smooth.

    x, y and theta are each interpolated by a spline in t
    (:func:`~shapecli.geometry.interp.smooth_interpolant`: degree 5, so C4, from 6 rows on; at
    least C2 from 4 rows) and the mechanism is normalised as A(t) = B(t) B(0)^-1 so that
    A(0) = I.

    Notes
    -----
    The motion field follows from dA/dt A^-1 = dB/dt B^-1 (the constant B(0)^-1 cancels):
    v(p, t) = theta'(t) J (p - x(t)) + x'(t), with x(t) the frame origin (thesis §3.1).
    """

    t: tuple[float, ...]
    xy: tuple[tuple[float, float], ...]
    theta: tuple[float, ...]
    travel: tuple[float, float]
    kind: str = "poses"
    angular: bool = False
    _splines: tuple = field(init=False, repr=False, compare=False)
    _B0_inv: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        xy = np.asarray(self.xy, dtype=float)
        theta = np.unwrap(np.asarray(self.theta, dtype=float))
        splines = (
            smooth_interpolant(t, xy[:, 0]),
            smooth_interpolant(t, xy[:, 1]),
            smooth_interpolant(t, theta),
        )
        object.__setattr__(self, "_splines", splines)
        object.__setattr__(self, "_B0_inv", inverse_pose(self._frame(np.array(0.0))))

    @classmethod
    def from_spec(cls, spec) -> PoseTable:
        rows = np.asarray(spec.table, dtype=float)
        travel = spec.travel if spec.travel is not None else (rows[0, 0], rows[-1, 0])
        return cls(
            t=tuple(rows[:, 0]),
            xy=tuple(map(tuple, rows[:, 1:3])),
            theta=tuple(np.radians(rows[:, 3])),
            travel=(float(travel[0]), float(travel[1])),
        )

    def _frame(self, t: NDArray) -> NDArray[np.float64]:
        sx, sy, sth = self._splines
        return se2(sth(t), sx(t), sy(t))

    def pose(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        return self._frame(t) @ self._B0_inv

    def velocity(self, p: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(p, dtype=float)
        t = np.asarray(t, dtype=float)
        sx, sy, sth = self._splines
        origin = np.stack([sx(t), sy(t)], -1)
        origin_rate = np.stack([sx(t, 1), sy(t, 1)], -1)
        omega = sth(t, 1)[..., None]
        return omega * ((p - origin) @ J.T) + origin_rate
