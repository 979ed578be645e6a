"""Planar four-bar linkage with the effector on the coupler (thesis §3, §7; docs/conventions.md §3).

Ground pivots A (crank) and D (rocker); crank AB, coupler BC, rocker DC. t is the crank's
counter-clockwise rotation from ``crank_angle``. The coupler's pose is closed in closed
form (intersection of the circles about B and D) and its velocity analytically, so the
motion field needs no finite differences.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli import tolerances as tol
from shapecli.errors import LinkageError
from shapecli.geometry.se2 import J, inverse_pose, se2

__all__ = ["FourBar", "hoekens_geometry"]


@dataclass(frozen=True)
class FourBar:
    """Four-bar linkage; the effector frame is the coupler's (origin B, x along B -> C).

    Attributes
    ----------
    crank_pivot, rocker_pivot : (2,) float, task units
        Ground pivots A and D.
    crank, coupler, rocker : float, task units
        Link lengths |AB|, |BC|, |DC|.
    crank_angle : float, rad
        Crank angle at t = 0 (from +x, counter-clockwise).
    branch : {"open", "crossed"}
        Assembly mode: ``open`` puts C on the left of the directed line B -> D, ``crossed``
        on its right. It is kept over the whole travel (no branch flips).
    travel : (float, float), rad
    kind : str
        ``four_bar`` (or ``hoekens`` when built from that preset).

    Notes
    -----
    With phi = crank_angle + t: B = A + a (cos phi, sin phi); C = B + (x e + s y J e)/|e|
    with e = D - B, x = (b^2 - c^2 + |e|^2) / (2 |e|), y = sqrt(b^2 - x^2), s = +1 (open)
    or -1 (crossed). Velocities: B' = J (B - A); the rocker turns at
    w_r = B'.(C - B) / (J (C - D)).(C - B), so C' = w_r J (C - D), and the coupler at
    w_c = (C' - B').J(C - B) / b^2. Then v(p, t) = B' + w_c J (p - B).
    """

    crank_pivot: tuple[float, float]
    rocker_pivot: tuple[float, float]
    crank: float
    coupler: float
    rocker: float
    crank_angle: float
    branch: str
    travel: tuple[float, float]
    kind: str = "four_bar"
    angular: bool = True
    _T0_inv: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self._check_travel()
        object.__setattr__(self, "_T0_inv", inverse_pose(self._coupler_frame(np.array(0.0))))

    @classmethod
    def from_spec(cls, spec) -> FourBar:
        if spec.type == "hoekens":
            a, d = hoekens_geometry(spec.origin, spec.scale, np.radians(spec.rotation_deg))
            return cls(
                crank_pivot=a,
                rocker_pivot=d,
                crank=spec.scale,
                coupler=2.5 * spec.scale,
                rocker=2.5 * spec.scale,
                crank_angle=float(np.radians(spec.crank_angle_deg)),
                branch=spec.branch,
                travel=tuple(map(float, np.radians(spec.travel_deg))),
                kind="hoekens",
            )
        return cls(
            crank_pivot=tuple(map(float, spec.crank_pivot)),
            rocker_pivot=tuple(map(float, spec.rocker_pivot)),
            crank=float(spec.crank),
            coupler=float(spec.coupler),
            rocker=float(spec.rocker),
            crank_angle=float(np.radians(spec.crank_angle_deg)),
            branch=spec.branch,
            travel=tuple(map(float, np.radians(spec.travel_deg))),
        )

    # ------------------------------------------------------------------ kinematics

    def joints(self, t: ArrayLike) -> tuple[NDArray, NDArray, NDArray]:
        """Crank pin B, coupler-rocker joint C (..., 2) and the closure's y (...) at t."""
        t = np.asarray(t, dtype=float)
        A = np.asarray(self.crank_pivot)
        D = np.asarray(self.rocker_pivot)
        phi = self.crank_angle + t
        B = A + self.crank * np.stack([np.cos(phi), np.sin(phi)], -1)
        e = D - B
        dist = np.linalg.norm(e, axis=-1)
        x = (self.coupler**2 - self.rocker**2 + dist**2) / (2 * dist)
        y2 = self.coupler**2 - x**2
        y = np.sqrt(np.maximum(y2, 0.0))
        s = 1.0 if self.branch == "open" else -1.0
        C = B + (x[..., None] * e + s * y[..., None] * (e @ J.T)) / dist[..., None]
        return B, C, np.where(y2 < 0, -np.sqrt(-np.minimum(y2, 0.0)), y)

    def _coupler_frame(self, t: NDArray) -> NDArray[np.float64]:
        B, C, _ = self.joints(t)
        d = C - B
        return se2(np.arctan2(d[..., 1], d[..., 0]), B[..., 0], B[..., 1])

    def pose(self, t: ArrayLike) -> NDArray[np.float64]:
        return self._coupler_frame(np.asarray(t, dtype=float)) @ self._T0_inv

    def velocity(self, p: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
        p = np.asarray(p, dtype=float)
        if p.shape == (2,) and np.ndim(t) == 0:
            return self._velocity_scalar(float(p[0]), float(p[1]), float(t))
        B, C, _ = self.joints(t)
        A = np.asarray(self.crank_pivot)
        D = np.asarray(self.rocker_pivot)
        dB = (B - A) @ J.T
        CB = C - B
        JCD = (C - D) @ J.T
        w_r = np.sum(dB * CB, axis=-1) / np.sum(JCD * CB, axis=-1)
        dC = w_r[..., None] * JCD
        w_c = np.sum((dC - dB) * (CB @ J.T), axis=-1) / self.coupler**2
        return dB + w_c[..., None] * ((p - B) @ J.T)

    def _velocity_scalar(self, px: float, py: float, t: float) -> NDArray[np.float64]:
        """The same motion field for one point and one t, in plain floats: the ODE's
        right-hand side calls it once per step stage, where numpy's per-call overhead
        (~50 us) dominated the solve."""
        ax, ay = self.crank_pivot
        dx, dy = self.rocker_pivot
        phi = self.crank_angle + t
        bx, by = ax + self.crank * math.cos(phi), ay + self.crank * math.sin(phi)
        ex, ey = dx - bx, dy - by
        dist = math.hypot(ex, ey)
        x = (self.coupler**2 - self.rocker**2 + dist**2) / (2 * dist)
        y = math.sqrt(max(self.coupler**2 - x**2, 0.0))
        s = 1.0 if self.branch == "open" else -1.0
        cx = bx + (x * ex - s * y * ey) / dist
        cy = by + (x * ey + s * y * ex) / dist
        dbx, dby = -(by - ay), bx - ax  # J (B - A)
        cbx, cby = cx - bx, cy - by
        jcdx, jcdy = -(cy - dy), cx - dx  # J (C - D)
        w_r = (dbx * cbx + dby * cby) / (jcdx * cbx + jcdy * cby)
        dcx, dcy = w_r * jcdx, w_r * jcdy
        w_c = ((dcx - dbx) * -cby + (dcy - dby) * cbx) / self.coupler**2
        return np.array([dbx - w_c * (py - by), dby + w_c * (px - bx)])

    def _check_travel(self) -> None:
        """Refuse a travel in which the linkage cannot assemble or reaches a dead point.

        The reference configuration t = 0 must assemble; from there the travel is scanned
        outwards in both directions, and the first configuration where the closure's y
        falls below ``LINKAGE_DEAD_REL`` of the shorter floating link is where the coupler
        and rocker line up: the linkage locks there (a dead point) and cannot be driven
        further by the crank.
        """
        limit = tol.LINKAGE_DEAD_REL * min(self.coupler, self.rocker)
        _, _, y0 = self.joints(np.array(0.0))
        if y0 <= limit:
            raise LinkageError(
                f"the linkage cannot be assembled at t = 0 (crank at "
                f"{np.degrees(self.crank_angle):.4g} deg): the coupler and rocker "
                + ("cannot reach each other" if y0 < 0 else "are lined up (a dead point)")
                + "; expected a crank angle at which it assembles"
            )
        lo, hi = self.travel
        n = tol.LINKAGE_CHECK_POINTS
        for side in (np.linspace(0.0, hi, n), np.linspace(0.0, lo, n)):
            _, _, y = self.joints(side)
            bad = np.flatnonzero(y <= limit)
            if bad.size:
                t_bad = side[int(bad[0])]
                raise LinkageError(
                    f"the linkage reaches a dead point near t = {np.degrees(t_bad):.4g} deg "
                    f"(crank at {np.degrees(self.crank_angle + t_bad):.4g} deg): coupler and "
                    "rocker line up and the crank cannot drive it further; expected a travel "
                    "that stops short of it"
                )


def hoekens_geometry(origin, scale: float, rotation: float):
    """Ground pivots of the Hoekens straight-line linkage (crank 1, coupler 2.5, rocker
    2.5, ground 2, times ``scale``), the rocker pivot at 2 scale along ``rotation``."""
    o = np.asarray(origin, dtype=float)
    d = o + 2.0 * scale * np.array([np.cos(rotation), np.sin(rotation)])
    return (float(o[0]), float(o[1])), (float(d[0]), float(d[1]))
