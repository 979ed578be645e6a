"""The finger's centre line: the strips that lie in the joint's plane, solved and bridged as
one planar profile (thesis §8.2.3: "the central patches for grasping spheres follow the same
profile as the solution to the planar case", Fig. 32, 36).

A strip whose points and normals all lie in the plane through the joint perpendicular to a
``revolute3d`` axis is exactly a planar family: in that plane, with axes (e1, e2) such
that e1 x e2 = axis, the joint is a planar revolute turning counter-clockwise. So the hand
reuses the planar solver's bridges (:mod:`shapecli.synth.bridge`: G2 quintic, least
bending, the later grasp's start chosen for the smoothest bridge when the task file gives
none) and its checks (bridges that cross the profile, families on one orbit with
different normals). The bridges, lifted back to 3D, are constraints of the surface fit:
the region between two grasps follows the fair planar bridge instead of whatever the
thin-plate fill would make of the gap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.mechanisms.revolute import Revolute
from shapecli.synth.bridge import EndJet, bridge_between, end_jet
from shapecli.synth.planar import solve_families
from shapecli.targets.family import ContactFamily

__all__ = [
    "CentreLine",
    "LiftedBridge",
    "in_joint_plane",
    "joint_plane",
    "lead_in",
    "solve_centre_line",
]


@dataclass(frozen=True)
class LiftedBridge:
    """A planar bridge between two centre-line strips, in W at t = 0 (points, normals (m, 3))."""

    name: str
    points: NDArray[np.float64]
    normals: NDArray[np.float64]
    length: float
    bending: float
    start_chosen: bool

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "length": self.length,
            "bending": self.bending,
            "start_chosen": self.start_chosen,
            "points": self.points.tolist(),
            "normals": self.normals.tolist(),
        }


@dataclass(frozen=True)
class CentreLine:
    """Every family's start configuration (given or chosen) and the bridges between
    consecutive centre-line families."""

    starts: list[float]
    bridges: list[LiftedBridge]


def joint_plane(mechanism) -> tuple[NDArray, NDArray, NDArray]:
    """(origin, e1, e2) of the plane through a revolute3d joint perpendicular to its axis,
    e1 x e2 = axis; e1 is the world axis most nearly in the plane (x for the MLab Hand's
    finger 0, whose axis is -y, so e2 = z)."""
    axis = np.asarray(mechanism.axis, dtype=float)
    origin = np.asarray(mechanism.point, dtype=float)
    k = int(np.argmin(np.abs(axis)))
    e1 = np.eye(3)[k] - axis[k] * axis
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    return origin, e1, e2


def in_joint_plane(mechanism, family: ContactFamily, size: float) -> bool:
    """Whether every point and normal of ``family`` lies in the joint's plane (to
    ``PLANE_TOL_REL`` of the task's size; normals to the same as an angle)."""
    axis = np.asarray(mechanism.axis, dtype=float)
    origin = np.asarray(mechanism.point, dtype=float)
    off = np.abs((family.points - origin) @ axis).max() / size
    tilt = np.abs(family.normals @ axis).max()
    return bool(off <= tol.PLANE_TOL_REL and tilt <= tol.PLANE_TOL_REL)


def solve_centre_line(mechanism, families, starts, size: float) -> CentreLine:
    """Starts and bridges for the families in the joint's plane, in task order.

    ``starts[k]`` None means: the start that makes the least-bending bridge from the
    previous centre-line family (the first one's default is 0). Families off the plane
    keep their start (they must have one) and get no bridge.

    Raises
    ------
    InfeasibleFamily, SelfIntersection, ConflictingFamilies
        As :func:`shapecli.synth.planar.solve_families` does for the planar profile.
    """
    origin, e1, e2 = joint_plane(mechanism)
    E = np.stack([e1, e2], 1)  # (3, 2): W -> plane coordinates
    on = [k for k, f in enumerate(families) if in_joint_plane(mechanism, f, size)]
    out_starts = list(starts)
    if not on:
        return CentreLine(out_starts, [])
    planar = [
        ContactFamily.from_polyline(
            families[k].name,
            (families[k].points - origin) @ E,
            families[k].normals @ E,
            len(families[k].l),
        )
        for k in on
    ]
    chosen = [starts[k] for k in on]
    if chosen[0] is None:
        chosen[0] = 0.0
    joint = Revolute(center=(0.0, 0.0), travel=tuple(mechanism.travel))
    solution = solve_families(joint, planar, chosen, size)
    for k, t in zip(on, solution.starts, strict=True):
        out_starts[k] = float(t)
    bridges = [
        LiftedBridge(
            b.name,
            origin + b.points @ E.T,
            b.normals @ E.T,
            float(b.length),
            float(b.bending),
            bool(b.start_chosen),
        )
        for b in solution.bridges
    ]
    return CentreLine(out_starts, bridges)


def lead_in(mechanism, name: str, points: NDArray, normals: NDArray, z_low: float, turn: float):
    """The centre line below its lowest strip, down to height ``z_low`` (W at t = 0), as a
    G2 bridge (:func:`shapecli.synth.bridge.bridge_between`) into that strip's start from a
    straight line turned by ``turn`` (rad) away from the palm.

    Where the working surface reaches below the lowest centre-line strip (another grasp's
    contacts lie lower at the finger's sides), the lead gives the centre line there a fair
    shape that recedes from the palm (the thin-plate fill alone would carry on along the
    strip's tangent). It meets the strip G2; the surface fit is still given a curvature
    break at the junction (``fit_surface(breaks=...)``, from :mod:`shapecli.synth.hand`):
    the enveloping strip starts osculating its smallest sphere (curvature 1 / r), and the
    spline's rounding of the curvature change below it bulged into that sphere (measured:
    spheres of 0.76 in touched 0.0074 in below their plan, with or without the lead).
    Returns None when the strip does not run upwards at its start."""

    origin, e1, e2 = joint_plane(mechanism)
    E = np.stack([e1, e2], 1)
    p2, n2 = (points - origin) @ E, normals @ E
    j1 = end_jet(p2, n2, at_end=False)
    T1 = j1.tangent
    c, s = math.cos(turn), math.sin(turn)
    away = -j1.side * np.array([-T1[1], T1[0]])  # the outward normal is side x J T
    T0 = np.array([c * T1[0] - s * T1[1], s * T1[0] + c * T1[1]])
    if float(T0 @ away) > 0.0:  # turned towards the palm: turn the other way
        T0 = np.array([c * T1[0] + s * T1[1], -s * T1[0] + c * T1[1]])
    # heights in the plane: z = origin_z + (plane coordinates) . (e1_z, e2_z)
    rise = float(T0 @ E[2])
    if rise <= 0.0 or float(T1 @ E[2]) <= 0.0:
        return None
    j0 = EndJet(j1.point - (float(points[0, 2]) - z_low) / rise * T0, T0, 0.0, j1.side)
    spacing = float(np.min(np.linalg.norm(np.diff(p2[:3], axis=0), axis=1)))
    b = bridge_between("lead", name, j0, j1, spacing)
    return LiftedBridge(
        f"lead -> {name}",
        origin + b.points @ E.T,
        b.normals @ E.T,
        float(b.length),
        float(b.bending),
        False,
    )
