"""The contacts of the holding analysis (thesis §9.2; :mod:`shapecli.checks.hold`): points,
inward normals, friction, force bounds and the fingers' joints (:class:`Contacts`,
:class:`Joints`), their friction cones as polyhedral pyramids and the cone edges' wrenches
(torque about the centre over the length), the columns of the analysis's LPs and the
points of the grasp wrench space."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from shapecli import tolerances as tol
from shapecli.geometry.se3 import cross

__all__ = [
    "Contacts",
    "Joints",
    "as_3d",
    "cone_edges",
    "contact_frames",
    "contact_wrenches",
    "wrench_basis",
]


@dataclass(frozen=True, eq=False)
class Joints:
    """The fingers that make the contacts, as they are driven (thesis §9.2: the force a
    finger can exert): contact i is on finger ``finger[i]`` (-1: on no finger, e.g. the
    palm), finger j turns about ``axes[j]`` (unit) through ``points[j]``; the contacts'
    forces on the object balance each finger's joint torque tau_j = sum_i ((p_i - o_j) x
    f_i) . a_j, with tau_j >= 0 (a finger pushes, never pulls) and sum_j tau_j <=
    ``torque`` (one motor drives them all through springs: the torques share its stall
    torque). ``jacobians`` (k, 2 or 3), where given, replace the axes: row i is the
    velocity of finger ``finger[i]``'s point at contact i per unit joint speed (closing
    positive), and the finger's generalised force is tau_j = sum_i f_i . J_i (a revolute
    joint's J_i = a_j x (p_i - o_j) gives the moment above; a slide's is its direction,
    tau_j then a force; a linkage's its instantaneous motion field)."""

    finger: np.ndarray
    points: np.ndarray
    axes: np.ndarray
    torque: float
    jacobians: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class Contacts:
    """Point contacts on one object (thesis §9.2's holding question).

    ``points`` (k, 3) or (k, 2) (a 2-D point lies in z = 0), ``normals`` the same shape:
    unit, pointing into the object; ``friction``: mu, one or one per contact;
    ``max_force``: each contact's largest normal force, one or one per contact, ``inf``
    for none (a palm); ``centre``: the point torques are taken about (the object's
    centroid, default the origin); ``length``: the length torques are divided by where
    they meet forces (default the contacts' largest distance from ``centre``); ``planar``:
    wrenches (fx, fy, mz) and two-edge cones in the plane; ``edges``: a spatial cone's
    edge count; ``joints``: the fingers' joints and their motor (:class:`Joints`), which
    bound the contact forces through each finger's moment balance."""

    points: np.ndarray
    normals: np.ndarray
    friction: np.ndarray | float = 0.0
    max_force: np.ndarray | float = math.inf
    centre: np.ndarray | None = None
    length: float | None = None
    planar: bool = False
    edges: int = tol.HOLD_CONE_EDGES
    joints: Joints | None = None
    _basis: tuple = field(init=False, repr=False)

    def __post_init__(self):
        points = as_3d(self.points)
        normals = as_3d(self.normals)
        if points.shape != normals.shape or len(points) == 0:
            raise ValueError("contacts need as many normals as points (at least one)")
        normals = normals / np.linalg.norm(normals, axis=1, keepdims=True)
        k = len(points)
        friction = np.broadcast_to(np.asarray(self.friction, float), (k,)).copy()
        max_force = np.broadcast_to(np.asarray(self.max_force, float), (k,)).copy()
        if np.any(friction < 0) or np.any(max_force < 0):
            raise ValueError("friction and force bounds must not be negative")
        centre = (
            np.zeros(3) if self.centre is None else as_3d(np.asarray(self.centre, float)[None])[0]
        )
        if self.planar and (np.any(points[:, 2] != centre[2]) or np.any(normals[:, 2] != 0)):
            raise ValueError("planar contacts lie in the centre's plane with in-plane normals")
        length = self.length
        if length is None:
            length = float(np.max(np.linalg.norm(points - centre, axis=1)))
        length = length if length > 0 else 1.0
        for name, value in (
            ("points", points),
            ("normals", normals),
            ("friction", friction),
            ("max_force", max_force),
            ("centre", centre),
            ("length", float(length)),
        ):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_basis", _wrench_basis(self))

    @property
    def dim(self) -> int:
        """The wrench's dimension: 3 planar, 6 spatial."""
        return 3 if self.planar else 6


def as_3d(a) -> np.ndarray:
    """Rows of 2-D or 3-D vectors as float64 (k, 3), a 2-D row in z = 0."""
    a = np.atleast_2d(np.asarray(a, dtype=float))
    if a.shape[1] == 2:
        a = np.hstack([a, np.zeros((len(a), 1))])
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"expected rows of 2-D or 3-D vectors, got shape {a.shape}")
    return a


def contact_frames(normals: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangents (t1, t2), each (k, 3), completing the normals to right-handed frames
    (t1, t2, n): t1 = z x n normalised (x x n where n is within 26 deg of z), t2 = n x t1.
    A contact on a sphere's side gets t1 along its parallel and t2 up its meridian."""
    n = as_3d(normals)
    helper = np.where((np.abs(n[:, 2]) < 0.9)[:, None], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    t1 = cross(helper, n)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, cross(n, t1)


def _directions(contacts: Contacts) -> np.ndarray:
    """The cone edges' unit tangential directions (k, m, 3): planar, the in-plane tangent
    either way; spatial, ``edges`` directions evenly around (t1 at angle 0)."""
    n = contacts.normals
    if contacts.planar:
        t = np.stack([-n[:, 1], n[:, 0], np.zeros(len(n))], axis=1)
        return np.stack([t, -t], axis=1)
    t1, t2 = contact_frames(n)
    angle = 2.0 * np.pi * np.arange(contacts.edges) / contacts.edges
    return np.cos(angle)[None, :, None] * t1[:, None] + np.sin(angle)[None, :, None] * t2[:, None]


def cone_edges(contacts: Contacts, friction=None) -> np.ndarray:
    """The friction cones' edges (k, m, 3) with unit normal force, n + mu d (thesis §9.2:
    the polyhedral cone inscribed in |f_t| <= mu f_n); ``friction`` overrides the
    contacts' mu (one or one per contact)."""
    mu = (
        contacts.friction
        if friction is None
        else np.broadcast_to(friction, (len(contacts.points),))
    )
    return contacts.normals[:, None] + np.asarray(mu, float)[:, None, None] * _directions(contacts)


def _wrench(contacts: Contacts, forces: np.ndarray) -> np.ndarray:
    """Wrenches (..., D) of forces (..., k, 3) at the contacts: the force and its torque
    about the centre over the length (planar: fx, fy, mz / length)."""
    r = (contacts.points - contacts.centre) / contacts.length
    r = r.reshape((len(r),) + (1,) * (forces.ndim - 2) + (3,))
    torque = cross(r, forces)
    if contacts.planar:
        return np.concatenate([forces[..., :2], torque[..., 2:]], axis=-1)
    return np.concatenate([forces, torque], axis=-1)


def _wrench_basis(contacts: Contacts) -> tuple[np.ndarray, np.ndarray]:
    """The unit normal force's wrench (k, D) and the unit tangential directions' (k, m, D):
    an edge's wrench with friction mu is the first plus mu times the second (linear)."""
    directions = _directions(contacts)
    return _wrench(contacts, contacts.normals), _wrench(contacts, directions)


def wrench_basis(contacts: Contacts, edges: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The unit normal force's wrench (k, D) and the cone edges' unit tangential ones (k,
    m, D) (an edge's wrench with friction mu: the first plus mu times the second).
    ``edges``: a spatial cone of that many edges instead, every (``Contacts.edges`` /
    ``edges``)-th of the contacts' own (it must divide them: the pyramid inscribed in
    theirs, built once)."""
    normal, tangential = contacts._basis
    if edges is not None and not contacts.planar and edges != contacts.edges:
        if contacts.edges % edges:
            raise ValueError(f"{edges} cone edges are not every k-th of {contacts.edges}")
        tangential = tangential[:, :: contacts.edges // edges]
    return normal, tangential


def contact_wrenches(contacts: Contacts, edges: int | None = None) -> np.ndarray:
    """The cone edges' wrenches with unit normal force, (k m, D), torque over the length:
    the points whose convex hull is the L1 grasp wrench space (Ferrari & Canny 1992).
    ``edges``: a coarser spatial cone (:func:`wrench_basis`)."""
    normal, tangential = wrench_basis(contacts, edges)
    mu = contacts.friction[:, None, None]
    return (normal[:, None] + mu * tangential).reshape(-1, contacts.dim)
