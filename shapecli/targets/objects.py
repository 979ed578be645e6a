"""Objects a gripper must grasp, as checked by the first-contact simulation (docs/conventions.md
§4).

An object instance is one physical object (a disk of one size at one place, a crack of one
width) with the contact planned on it for one finger. Object instances are what design.json
lists under ``targets``, so that anyone can re-run the check from the file alone.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from shapecli.geometry.polygon import centroid

__all__ = [
    "Crack",
    "Disk",
    "ObjectInstance",
    "Outline",
    "mirror_point",
    "mirror_direction",
    "shape_from_dict",
]


def mirror_point(p: NDArray, axis_x: float) -> NDArray[np.float64]:
    """Reflection of points (..., 2) about the line x = axis_x."""
    p = np.array(p, dtype=float)
    p[..., 0] = 2.0 * axis_x - p[..., 0]
    return p


def mirror_direction(d: NDArray) -> NDArray[np.float64]:
    """Reflection of directions (..., 2) about a vertical line."""
    d = np.array(d, dtype=float)
    d[..., 0] = -d[..., 0]
    return d


@dataclass(frozen=True)
class Disk:
    """A disk (a sphere in the finger's plane)."""

    center: NDArray[np.float64]
    radius: float
    type: str = "disk"

    @property
    def size(self) -> float:
        return self.radius

    def mirrored(self, axis_x: float) -> Disk:
        return replace(self, center=mirror_point(self.center, axis_x))

    def to_dict(self) -> dict:
        return {"type": "disk", "center": self.center.tolist(), "radius": self.radius}

    def describe(self) -> str:
        x, y = self.center
        return f"disk r = {self.radius:.6g} at ({x:.6g}, {y:.6g})"


@dataclass(frozen=True)
class Crack:
    """Two parallel walls at distance ``width`` apart, symmetric about the line through
    ``center`` along ``axis`` (unit). The rock is beyond each wall."""

    center: NDArray[np.float64]
    axis: NDArray[np.float64]
    width: float
    type: str = "crack"

    @property
    def size(self) -> float:
        return self.width

    @property
    def across(self) -> NDArray[np.float64]:
        """Unit vector across the crack, towards its 'right' wall (axis turned clockwise)."""
        return np.array([self.axis[1], -self.axis[0]])

    def walls(self) -> tuple[NDArray, NDArray]:
        """The walls as half-planes: points (2, 2) on them and their normals (2, 2) pointing
        out of the rock, into the crack."""
        e = self.across
        half = 0.5 * self.width
        points = np.stack([self.center + half * e, self.center - half * e])
        return points, np.stack([-e, e])

    def mirrored(self, axis_x: float) -> Crack:
        return replace(
            self,
            center=mirror_point(self.center, axis_x),
            axis=mirror_direction(self.axis),  # the pair of walls maps onto itself
        )

    def to_dict(self) -> dict:
        return {
            "type": "crack",
            "center": self.center.tolist(),
            "axis": self.axis.tolist(),
            "width": self.width,
        }

    def describe(self) -> str:
        return f"crack w = {self.width:.6g}"


@dataclass(frozen=True, eq=False)
class Outline:
    """A planar object of any outline: a simple polygon, vertices (N, 2) in the workspace
    (either orientation), ``label`` naming it in reports (its file and family value)."""

    vertices: NDArray[np.float64]
    label: str = ""
    type: str = "outline"

    @property
    def center(self) -> NDArray[np.float64]:
        """The area centroid."""
        return self._centroid.copy()

    @cached_property
    def _centroid(self) -> NDArray[np.float64]:
        # once per object: the checks read the centre and size of outlines of thousands of
        # vertices per contact
        return centroid(self.vertices)

    @cached_property
    def size(self) -> float:
        """The largest distance of a vertex from the centroid (a disk's radius)."""
        return float(np.max(np.linalg.norm(self.vertices - self.center, axis=1)))

    def mirrored(self, axis_x: float) -> Outline:
        return replace(self, vertices=mirror_point(self.vertices, axis_x))

    def to_dict(self) -> dict:
        return {"type": "outline", "vertices": self.vertices.tolist(), "label": self.label}

    def describe(self) -> str:
        x, y = self.center
        name = self.label or f"{len(self.vertices)}-gon"
        return f"outline {name} at ({x:.6g}, {y:.6g})"


def shape_from_dict(data: dict):
    """An object shape from its design.json form."""
    if data["type"] == "disk":
        return Disk(np.asarray(data["center"], dtype=float), float(data["radius"]))
    if data["type"] == "crack":
        return Crack(
            np.asarray(data["center"], dtype=float),
            np.asarray(data["axis"], dtype=float),
            float(data["width"]),
        )
    if data["type"] == "outline":
        return Outline(np.asarray(data["vertices"], dtype=float), str(data.get("label", "")))
    raise ValueError(f"unknown object type {data['type']!r}; expected disk, crack or outline")


@dataclass(frozen=True)
class ObjectInstance:
    """One object with the contact planned on it for one finger.

    Attributes
    ----------
    target : str
        The target's name.
    family : str
        The contact family whose constraints plan this contact.
    finger : int
        0: the designed finger; 1: its mirror image.
    shape : Disk, Crack or Outline
    parameter : float
        The target's varying quantity for this object (radius, position, lift, width).
    sampled : bool
        Whether the object is one of the family's samples (else between two of them).
    planned_point, planned_normal : (2,) float
        The planned contact on this finger in the workspace: where the finger touches the
        object and the finger's outward normal there (pointing into the object).
    """

    target: str
    family: str
    finger: int
    shape: Disk | Crack | Outline
    parameter: float
    sampled: bool
    planned_point: NDArray[np.float64]
    planned_normal: NDArray[np.float64]

    def to_dict(self) -> dict:
        return {
            **self.shape.to_dict(),
            "family": self.family,
            "finger": self.finger,
            "parameter": self.parameter,
            "sampled": self.sampled,
            "planned_point": self.planned_point.tolist(),
            "planned_normal": self.planned_normal.tolist(),
        }

    @classmethod
    def from_dict(cls, target: str, data: dict) -> ObjectInstance:
        return cls(
            target=target,
            family=str(data.get("family", "")),
            finger=int(data.get("finger", 0)),
            shape=shape_from_dict(data),
            parameter=float(data.get("parameter", np.nan)),
            sampled=bool(data.get("sampled", True)),
            planned_point=np.asarray(data["planned_point"], dtype=float),
            planned_normal=np.asarray(data["planned_normal"], dtype=float),
        )
