"""A spatial mechanism given as a table of effector poses (docs/conventions.md §3, `poses3d`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.geometry.interp import smooth_interpolant
from shapecli.geometry.se2 import inverse_pose
from shapecli.geometry.se3 import se3

__all__ = ["PoseTable3D"]


@dataclass(frozen=True)
class PoseTable3D:
    """Effector frame poses B(t) = (x(t), R(t)) at tabulated t, made smooth.

    The origin is interpolated by splines in t
    (:func:`~shapecli.geometry.interp.smooth_interpolant`) and the
    orientation by scipy's ``RotationSpline`` (C2, with its angular rate); the
    mechanism is A(t) = B(t) B(0)^-1, so A(0) = I.

    Notes
    -----
    dA/dt A^-1 = dB/dt B^-1, so v(p, t) = w(t) x (p - x(t)) + x'(t) with w the angular
    velocity in W (thesis §3.1, Def. 2 in 3D).
    """

    t: tuple[float, ...]
    origins: tuple[tuple[float, float, float], ...]
    rotvecs: tuple[tuple[float, float, float], ...]
    travel: tuple[float, float]
    kind: str = "poses3d"
    angular: bool = False
    _origin: object = field(init=False, repr=False, compare=False)
    _rotation: object = field(init=False, repr=False, compare=False)
    _B0_inv: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        from scipy.spatial.transform import Rotation, RotationSpline

        t = np.asarray(self.t, dtype=float)
        object.__setattr__(self, "_origin", smooth_interpolant(t, np.asarray(self.origins)))
        rot = RotationSpline(t, Rotation.from_rotvec(np.asarray(self.rotvecs, dtype=float)))
        object.__setattr__(self, "_rotation", rot)
        object.__setattr__(self, "_B0_inv", inverse_pose(self._frame(np.array(0.0))))

    @classmethod
    def from_spec(cls, spec) -> PoseTable3D:
        rows = np.asarray(spec.table, dtype=float)
        travel = spec.travel if spec.travel is not None else (rows[0, 0], rows[-1, 0])
        return cls(
            t=tuple(rows[:, 0]),
            origins=tuple(map(tuple, rows[:, 1:4])),
            rotvecs=tuple(map(tuple, np.radians(rows[:, 4:7]))),
            travel=(float(travel[0]), float(travel[1])),
        )

    def _frame(self, t: NDArray) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        R = self._rotation(t.ravel()).as_matrix().reshape(t.shape + (3, 3))
        return se3(R, self._origin(t))

    def pose(self, t: ArrayLike) -> NDArray[np.float64]:
        return self._frame(np.asarray(t, dtype=float)) @ self._B0_inv

    def velocity(self, p: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(p, dtype=float)
        t = np.asarray(t, dtype=float)
        flat = t.ravel()
        # RotationSpline's rate is in the moving (body) frame: turn it into W
        R = self._rotation(flat).as_matrix()
        omega = np.einsum("kij,kj->ki", R, self._rotation(flat, 1)).reshape(t.shape + (3,))
        return np.cross(omega, p - self._origin(t)) + self._origin(t, 1)
