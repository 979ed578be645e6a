"""A hand grasp of the user's own object, a closed mesh (thesis §8.2: the hand's fingers
meet each object where its supporting plane along their closing direction does; §9.2:
designing for objects of any shape), as strips on finger 0 and the mesh instances that
check them (:class:`shapecli.targets.hand_objects.MeshObjects`).

The object stands on the palm in its file's orientation, its centroid over the palm's
axis and its lowest point on the palm; the family scales it about the palm point under its
centroid and/or lifts it. Finger k closes along R_z(phi_k) (-cos e, 0, -sin e) (e the
grasp's ``elevation_deg``), so it touches the object at its support point along
d_k = R_z(phi_k) (cos e, 0, sin e) (:func:`shapecli.geometry.mesh_support.smooth_support`),
the finger's normal there -d_k. Turned onto finger 0 that is the support point of the
object turned by R_z(-phi_k) along d_0; a point within the fit's accuracy of finger 0's
plane (``MESH_PLANE_SNAP_REL``) is put in it, so that the strip is solved and joined as a
centre-line strip (a G2 bridge to the next). Scaling about a palm point and lifting keep the
support direction's point the same point of the object, so each strip is straight.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.mesh import ObjectMesh
from shapecli.geometry.mesh_support import smooth_support, surface_at, turn_symmetric
from shapecli.geometry.se3 import rz
from shapecli.targets.family import ContactFamily
from shapecli.targets.hand_frame import FINGER_AZIMUTHS, strip_name
from shapecli.targets.hand_objects import MeshObjects
from shapecli.targets.plan import CHECK_DENSITY

__all__ = ["MeshContactProblem", "closing_direction", "mesh_strips", "placed_on_palm"]


class MeshContactProblem(ValueError):
    """A contact given on a mesh that cannot be planned: the grasp's index in
    ``hand.grasps``, the key (``points``) and why."""

    def __init__(self, index: int, key: tuple, message: str):
        super().__init__(message)
        self.index, self.key, self.message = index, key, message


def placed_on_palm(mesh: ObjectMesh) -> ObjectMesh:
    """The mesh moved so that its centroid is over the palm's axis (x = y = 0) and its
    lowest point on the palm (z = 0), in its own orientation: the lowest point of the
    smooth surface it tessellates (its facets then clear the palm by their sag; a flat
    bottom's face is its lowest point)."""
    c = mesh.centroid
    low = float(smooth_support(mesh, (0.0, 0.0, -1.0)).point[2])
    return mesh.moved((-c[0], -c[1], -low))


def closing_direction(elevation_deg: float) -> NDArray[np.float64]:
    """d_0: the direction from the object towards finger 0 along which it is touched (the
    object's outward normal at the contact)."""
    e = math.radians(elevation_deg)
    return np.array([math.cos(e), 0.0, math.sin(e)])


def _along(value, u: NDArray) -> NDArray[np.float64]:
    """A grasp value (a number, or [first, last]) at the family parameters u in [0, 1]."""
    if isinstance(value, (tuple, list)):
        lo, hi = (float(v) for v in value)
        return lo + (hi - lo) * u
    return np.full(u.shape, float(value))


def _given_contact(seen: ObjectMesh, point, finger: int, placement, index: int):
    """(point, normal) of a contact the user gives at ``point`` (the file's frame, task
    units), on the object as finger ``finger`` sees it; refused off the surface or facing
    away from the finger."""
    p = rz(-FINGER_AZIMUTHS[finger]) @ (np.asarray(point, dtype=float) + placement)
    on, normal, gap = surface_at(seen, p)
    key = ("points", finger)
    if gap > tol.MESH_ON_REL * seen.size:
        raise MeshContactProblem(
            index,
            key,
            f"{list(point)} is {gap:.3g} from the object's surface (expected on it, within "
            f"{tol.MESH_ON_REL:g} of its size)",
        )
    if not normal[0] > 0.0:
        raise MeshContactProblem(
            index,
            key,
            f"the object's surface at {list(point)} faces away from finger {finger} (its "
            "normal turned onto finger 0 is "
            f"{np.round(normal, 3).tolist()}; expected a point the closing finger can reach)",
        )
    return on, normal


def mesh_strips(grasp, name: str, mesh: ObjectMesh, fingers: int, index: int = 0):
    """The strips a mesh grasp (``hand.grasps[index]``) puts on finger 0 and the instances
    that check them: ([ContactFamily], [MeshObjects]). One strip (named ``name``) when the
    object is unchanged by the hand's 120 deg turn (every finger meets it alike);
    otherwise one per finger, ``NAME.fingerJ``, each from the object as that finger sees
    it. Each contact is the object's support point along the finger's closing direction,
    or the point the grasp gives (``points``, the file's frame) with the object's normal."""
    placed = placed_on_palm(mesh)
    placement = placed.vertices[0] - mesh.vertices[0]
    symmetric = fingers == 1 or turn_symmetric(placed, (0.0, 0.0, 0.0))
    given = getattr(grasp, "points", None)
    strips = 1 if symmetric else fingers
    if given is not None and len(given) != strips:
        raise MeshContactProblem(
            index,
            ("points",),
            f"{len(given)} point(s) for {strips} strip(s): expected "
            + (
                "one, finger 0's (the hand's turn leaves the object unchanged)"
                if symmetric
                else f"one per finger ({fingers}): the hand's turn changes the object"
            ),
        )
    count = CHECK_DENSITY * (grasp.samples - 1) + 1
    u = np.linspace(0.0, 1.0, count)
    ends = np.array([0.0, 1.0])
    scales, lifts = _along(grasp.scale, u), _along(grasp.lift, u)
    sampled = np.arange(count) % CHECK_DENSITY == 0
    d0 = closing_direction(grasp.elevation_deg)
    label = Path(grasp.object.mesh).name
    families, objects = [], []
    for finger in range(strips):
        seen = placed.turned(rz(-FINGER_AZIMUTHS[finger]))
        if given is None:
            support = smooth_support(seen, d0)
            point, normal = support.point.copy(), d0
        else:
            on, normal = _given_contact(seen, given[finger], finger, placement, index)
            support, point = on, on.point.copy()
        if abs(point[1]) <= tol.MESH_PLANE_SNAP_REL * seen.size and (
            abs(math.degrees(math.asin(min(abs(normal[1]), 1.0)))) <= tol.MESH_PLANE_SNAP_DEG
        ):
            # in finger 0's plane as far as the fit can tell
            point[1] = 0.0
            normal = np.array([normal[0], 0.0, normal[2]]) / math.hypot(normal[0], normal[2])
        fam = name if symmetric else strip_name(name, finger)

        def points(s: NDArray, lift: NDArray, p=point) -> NDArray[np.float64]:
            return s[:, None] * p + lift[:, None] * np.array([0.0, 0.0, 1.0])

        p_ends = points(_along(grasp.scale, ends), _along(grasp.lift, ends))
        n_ends = np.broadcast_to(-normal, p_ends.shape).copy()
        families.append(ContactFamily.from_polyline(fam, p_ends, n_ends, grasp.samples))
        centres = points(scales, lifts, seen.centroid)
        planned = points(scales, lifts)
        objects.append(
            MeshObjects(
                fam,
                "mesh",
                finger,
                seen,
                label,
                scales,
                lifts,
                centres,
                planned,
                np.broadcast_to(-normal, planned.shape).copy(),
                sampled,
                scales * support.facet,
                support.facet_deg,
            )
        )
    return families, objects
