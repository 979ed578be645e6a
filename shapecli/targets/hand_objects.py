"""The objects that check the hand's strips on finger 0 (in finger 0's frame), 4x denser
than the strips' samples (docs/conventions.md §6): spheres and cylinders
(:class:`RoundObjects`), a pinch's prisms (:class:`BoxObjects`), the user's own mesh
(:class:`MeshObjects`); and the share of them the design search screens a candidate on
(:func:`screen_objects`).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np
from numpy.typing import NDArray

from shapecli.geometry.mesh import ObjectMesh

__all__ = ["BoxObjects", "MeshObjects", "RoundObjects", "screen_objects"]


@dataclass(frozen=True)
class RoundObjects:
    """The spheres that check one grasp family on finger 0, 4x denser than its samples:
    centres (k, 3), radii (k,), the planned contact points and normals (k, 3), and which
    are samples."""

    family: str
    grasp: str
    centres: NDArray[np.float64]
    radii: NDArray[np.float64]
    planned_points: NDArray[np.float64]
    planned_normals: NDArray[np.float64]
    sampled: NDArray[np.bool_]
    axes: NDArray[np.float64] | None = None  # cylinders: the axis through each centre
    finger: int = 0  # the finger that makes these contacts (objects turned onto finger 0)


@dataclass(frozen=True)
class BoxObjects:
    """The prisms that check one pinch strip on finger 0 (in finger 0's frame: the finger
    that makes the strip turned onto finger 0), 4x denser than its samples."""

    family: str
    grasp: str
    finger: int
    sides: NDArray[np.float64]
    centres: NDArray[np.float64]
    half_sizes: NDArray[np.float64]
    box_axes: NDArray[np.float64]
    planned_points: NDArray[np.float64]
    planned_normals: NDArray[np.float64]
    sampled: NDArray[np.bool_]


@dataclass(frozen=True)
class MeshObjects:
    """The instances of a user's mesh that check one mesh-grasp strip on finger 0, 4x
    denser than its samples. ``mesh`` is the object as the finger that makes the strip
    sees it, turned onto finger 0 (in finger 0's frame, task units), standing with its
    centroid over the palm's axis and its lowest point on the palm; instance i is it scaled
    by ``scales[i]`` about the origin (the palm point under its centroid) and lifted by
    ``lifts[i]``. ``facets``: how far off the planned point a facet of each instance lets
    the finger touch first (the longest edge round it), ``facet_deg``: how far its facets
    there turn from the planned normal."""

    family: str
    grasp: str
    finger: int
    mesh: ObjectMesh
    label: str  # the mesh file's name, for reports
    scales: NDArray[np.float64]
    lifts: NDArray[np.float64]
    centres: NDArray[np.float64]
    planned_points: NDArray[np.float64]
    planned_normals: NDArray[np.float64]
    sampled: NDArray[np.bool_]
    facets: NDArray[np.float64]
    facet_deg: float = 0.0

    def instance(self, i: int) -> ObjectMesh:
        """Instance i as a mesh in finger 0's frame."""
        lifted = self.mesh.scaled(float(self.scales[i])).moved((0.0, 0.0, float(self.lifts[i])))
        return lifted


def screen_objects(objects: list) -> list:
    """The objects of each family (:class:`RoundObjects`, :class:`BoxObjects`,
    :class:`MeshObjects`) that are
    samples, and every object between the first two and the last two samples: what the
    design search screens a hand on. (At a range's ends the contact is most sensitive: the
    cradle osculates the smallest enveloped sphere, and a touch between its first samples
    can be off where they are not.)"""
    out = []
    for objs in objects:
        keep = np.asarray(objs.sampled, dtype=bool).copy()
        n = keep.size
        marks = np.flatnonzero(keep)
        if marks.size >= 2:
            keep[marks[0] : marks[1]] = True
            keep[marks[-2] : marks[-1]] = True
        changes = {
            f.name: getattr(objs, f.name)[keep]
            for f in fields(objs)
            if isinstance(getattr(objs, f.name), np.ndarray)
            and getattr(objs, f.name).shape[:1] == (n,)
        }
        out.append(replace(objs, **changes))
    return out
