"""The MLab Hand's geometry and its five grasps as strips on finger 0 and the objects that
check them (thesis §8.2.3, Fig. 34-39; docs/conventions.md §6).

The palm is a disk of radius P in z = 0; finger k stands at azimuth phi_k on a
``revolute3d`` joint through R_z(phi_k) (P, 0, h) with axis R_z(phi_k) (0, -1, 0), so
t > 0 turns it towards the palm's centre. A contact (p, n) asked of finger k is the
constraint (R_z(-phi_k) p, R_z(-phi_k) n) on finger 0; for objects on the palm's axis
(spheres, upright cylinders) the three fingers ask the same of finger 0; a pinch and the
lying cylinders put a strip of their own on finger 0 for fingers 1 and 2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli.mechanisms.revolute3d import Revolute3D
from shapecli.targets.family import ContactFamily
from shapecli.targets.plan import CHECK_DENSITY

__all__ = [
    "BoxObjects",
    "HandGeometry",
    "HandPlan",
    "RoundObjects",
    "along_radius",
    "enveloping_spheres",
    "fingertip_cylinders",
    "fingertip_spheres",
    "hand_size",
    "lying_cylinders",
    "pinch_length",
    "pinch_on_crown",
    "pinch_prisms",
    "plan_hand",
    "rz",
    "screen_objects",
]


def rz(phi: float) -> NDArray[np.float64]:
    """The rotation by phi about the palm's axis (z)."""
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class HandGeometry:
    """Palm radius, joint height and travel (docs/conventions.md §6 defaults: 2 in, 0.25 in)."""

    palm_radius: float = 2.0
    joint_height: float = 0.25
    travel: tuple[float, float] = (math.radians(-60.0), math.radians(90.0))
    azimuths: tuple[float, ...] = (0.0, 2 * math.pi / 3, 4 * math.pi / 3)

    def finger(self, k: int = 0) -> Revolute3D:
        """Finger k's joint."""
        c, s = math.cos(self.azimuths[k]), math.sin(self.azimuths[k])
        point = (self.palm_radius * c, self.palm_radius * s, self.joint_height)
        axis = (s, -c, 0.0)  # R_z(phi) (0, -1, 0)
        return Revolute3D(point, axis, self.travel)

    def to_finger0(self, k: int, p: NDArray, n: NDArray) -> tuple[NDArray, NDArray]:
        """Finger k's contact as the constraint it puts on finger 0 (rotation R_z(-phi_k))."""
        Rz = rz(-self.azimuths[k])
        return np.asarray(p) @ Rz.T, np.asarray(n) @ Rz.T


def fingertip_cylinders(radii: NDArray, height: float = 3.0):
    """Prismatic fingertip grasp: upright cylinders on the palm's axis, touched square on
    (normal -x for finger 0) at ``height``. Returns (points, normals, axis points) (n, 3).

    Only the contact line's middle is imposed: an exact line contact over a range of sizes
    is not possible for a finger on one revolute joint (the (r, z) patch is incompatible:
    :func:`shapecli.synth.spatial.solve_patch` measures it), so the check reports how well
    the finger meets the rest of the line."""
    r = np.asarray(radii, dtype=float)
    centres = np.stack([np.zeros_like(r), np.zeros_like(r), np.full_like(r, height)], -1)
    points = centres + r[:, None] * np.array([1.0, 0.0, 0.0])
    normals = np.broadcast_to([-1.0, 0.0, 0.0], points.shape).copy()
    return points, normals, centres


def _sphere_strip(radii: NDArray, centre_z: NDArray, psi: float):
    u = np.array([math.cos(psi), 0.0, math.sin(psi)])
    centres = np.stack([np.zeros_like(radii), np.zeros_like(radii), centre_z], -1)
    points = centres + radii[:, None] * u
    return points, np.broadcast_to(-u, points.shape).copy(), centres


def enveloping_spheres(radii: NDArray, psi_deg: float = 20.0):
    """Circular enveloping grasp: spheres resting on the palm, centre (0, 0, r), touched in
    finger 0's radial plane at elevation psi above the equator.

    Returns (points, normals, centres), each (n, 3): the constraints on finger 0 and the
    spheres that check them.
    """
    r = np.asarray(radii, dtype=float)
    return _sphere_strip(r, r, math.radians(psi_deg))


def fingertip_spheres(radii: NDArray, height: float = 2.2, psi_deg: float = -15.0):
    """Circular fingertip grasp: spheres held with their centre at (0, 0, height), touched
    at elevation psi (below the equator: the fingertips hold them from beneath)."""
    r = np.asarray(radii, dtype=float)
    return _sphere_strip(r, np.full_like(r, height), math.radians(psi_deg))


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


def pinch_prisms(sides: NDArray, height: float, offset: float, length: float, finger: int):
    """Pinch grasp (docs/conventions.md §6 item 5): upright square prisms between fingers 1 and 2,
    finger ``finger`` (1: +y face, 2: -y face) touching at ``height`` with the point
    ``offset`` off its centre line. Returns, in finger 0's frame (the constraint finger
    ``finger`` puts on finger 0): points, normals (n, 3), and the prisms as boxes:
    centres (n, 3), half sizes (n, 3) and box axes (n, 3, 3) (columns)."""
    a = np.asarray(sides, dtype=float)
    side = 1.0 if finger == 1 else -1.0
    x_c = -(offset + a / 4.0) / math.cos(math.radians(30.0))
    points = np.stack([x_c, side * a / 2.0, np.full_like(a, height)], -1)
    normals = np.broadcast_to([0.0, -side, 0.0], points.shape).copy()
    centres = np.stack([x_c, np.zeros_like(a), np.full_like(a, length / 2.0)], -1)
    half = np.stack([a / 2.0, a / 2.0, np.full_like(a, length / 2.0)], -1)
    geometry = HandGeometry()
    p0, n0 = geometry.to_finger0(finger, points, normals)
    c0, axes = geometry.to_finger0(finger, centres, np.eye(3))
    return p0, n0, c0, half, np.broadcast_to(axes.T, (len(a), 3, 3)).copy()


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
class HandPlan:
    """The hand's grasps as strips on finger 0 and the spheres that check them."""

    families: list
    starts: list[float]
    objects: list[RoundObjects]
    crowns: list = None  # per family: curvature across its strip (pinch), or None
    patches: list = None  # explicit patches: (name, points (m, k, 3), normals, start)
    seconds: float = 0.0  # how long planning took (the "targets" stage)


def plan_hand(model) -> HandPlan:
    """Strips and check objects for every grasp and explicit contact of a ``hand`` section."""

    families, starts, objects, crowns = [], [], [], []
    for i, grasp in enumerate(model.grasps):
        name = grasp.name or f"{grasp.type}-{i}"
        if grasp.type == "pinch":
            # auto: its start is found on the finger made without its strips
            # (shapecli.design.derive), which plans this grasp again with its value
            if grasp.start_deg != "auto":
                _plan_pinch(grasp, name, families, starts, objects)
                crowns += [1.0 / grasp.crown_radius] * 2
            continue
        if grasp.type == "prismatic_enveloping":
            shared = next((g for g in model.grasps if g.name and g.name == grasp.finger0), None)
            added = _plan_prismatic_enveloping(grasp, name, families, starts, objects, shared)
            crowns += [None] * added
            continue
        lo, hi = grasp.radius
        if grasp.type == "circular_enveloping":
            values = (lo, hi)  # away from the joint: small spheres touch the proximal part

            def strip(r, g=grasp):
                return enveloping_spheres(r, g.elevation_deg)
        elif grasp.type == "circular_fingertip":
            values = (hi, lo)

            def strip(r, g=grasp):
                return fingertip_spheres(r, g.height, g.elevation_deg)
        else:
            values = (hi, lo)

            def strip(r, g=grasp):
                return fingertip_cylinders(r, g.height)

        ends = np.array(values)
        p, n, _ = strip(ends)
        families.append(ContactFamily.from_polyline(name, p, n, grasp.samples))
        crowns.append(None)
        starts.append(None if grasp.start_deg is None else math.radians(grasp.start_deg))
        count = CHECK_DENSITY * (grasp.samples - 1) + 1
        radii = np.linspace(values[0], values[1], count)
        pp, nn, centres = strip(radii)
        sampled = np.arange(count) % CHECK_DENSITY == 0
        axes = (
            np.broadcast_to([0.0, 0.0, 1.0], centres.shape).copy()
            if grasp.type == "prismatic_fingertip"
            else None
        )
        objects.append(RoundObjects(name, grasp.type, centres, radii, pp, nn, sampled, axes))
    patches = []
    for c in model.contacts:  # explicit strips and patches (no objects to close on)
        if c.grid is None:
            families.append(ContactFamily.from_polyline(c.name, c.points, c.normals, c.samples))
            starts.append(None if c.start_deg is None else math.radians(c.start_deg))
            crowns.append(None)
        else:
            normals = np.asarray(c.grid.normals, dtype=float)
            normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
            patches.append(
                (c.name, np.asarray(c.grid.points, dtype=float), normals, math.radians(c.start_deg))
            )
    return HandPlan(families, starts, objects, crowns, patches)


def pinch_on_crown(grasp, crown_radius):
    """A pinch with its ``auto`` offset and crown radius found on the finger's crown
    x = y^2 / (2 R): the prism's faces (normals +-y in W) meet fingers 1 and 2, turned by
    120 deg, at 30 deg across, where the crown's slope y / R is tan 30 deg; there its radius
    of curvature is R (1 + tan^2 30 deg)^(3/2). Applied when the task loads
    (:mod:`shapecli.config.resolve`), so :func:`plan_hand` sees numbers."""
    slope = math.tan(math.radians(30.0))
    changes = {}
    if grasp.offset == "auto":
        changes["offset"] = crown_radius * slope
    if grasp.crown_radius == "auto":
        changes["crown_radius"] = crown_radius * (1.0 + slope**2) ** 1.5
    return grasp.replace(**changes) if changes else grasp


def pinch_length(grasp) -> float:
    """A pinch's prisms' height: the grasp's, or twice its contact height."""
    return grasp.length or 2.0 * grasp.height


def _plan_pinch(grasp, name: str, families: list, starts: list, objects: list) -> None:
    """The two strips a pinch puts on finger 0 (fingers 1 and 2) and their prisms."""

    length = pinch_length(grasp)
    count = CHECK_DENSITY * (grasp.samples - 1) + 1
    sides = np.linspace(*grasp.side, count)
    sampled = np.arange(count) % CHECK_DENSITY == 0
    for finger in (1, 2):
        fam = f"{name}.finger{finger}"
        p, n, *_ = pinch_prisms(np.array(grasp.side), grasp.height, grasp.offset, length, finger)
        families.append(ContactFamily.from_polyline(fam, p, n, grasp.samples))
        starts.append(math.radians(grasp.start_deg))
        pp, nn, centres, half, axes = pinch_prisms(
            sides, grasp.height, grasp.offset, length, finger
        )
        objects.append(
            BoxObjects(fam, "pinch", finger, sides, centres, half, axes, pp, nn, sampled)
        )


def along_radius(grasp, value, radii: NDArray) -> NDArray[np.float64]:
    """A grasp parameter given as one number or as a list of values from the smallest to
    the largest radius (at evenly spaced radii, linear between), at ``radii``."""
    r = np.asarray(radii, dtype=float)
    if np.ndim(value) == 0:
        return np.full(r.shape, float(value))
    lo, hi = grasp.radius
    return np.interp(r, np.linspace(lo, hi, len(value)), np.asarray(value, dtype=float))


def lying_cylinders(radii, grasp, finger: int):
    """Prismatic enveloping (docs/conventions.md §6 item 4): cylinders on the palm, axis along y
    through x = axis_x, touched by ``finger``. Returns, in finger 0's frame: contact points,
    normals, axis points (n, 3) and axis directions (n, 3)."""
    r = np.asarray(radii, dtype=float)
    x0 = float(grasp.axis_x)
    centres = np.stack([np.full_like(r, x0), np.zeros_like(r), r], -1)
    axis = np.broadcast_to([0.0, 1.0, 0.0], centres.shape).copy()
    if finger == 0:
        psi = np.radians(along_radius(grasp, grasp.elevation_deg, r))
        u = np.stack([np.cos(psi), np.zeros_like(r), np.sin(psi)], -1)
        return centres + r[:, None] * u, -u, centres, axis
    geometry = HandGeometry()
    oblique = grasp.oblique_elevation_deg
    beta = np.radians(along_radius(grasp, grasp.elevation_deg if oblique is None else oblique, r))
    offset = along_radius(grasp, grasp.offset, r)
    phi = geometry.azimuths[finger]
    x = x0 - r * np.cos(beta)
    side = -1.0 if finger == 1 else 1.0  # where the turned normal leans: the bevel's side
    # the contact's lateral coordinate on the finger: y' = sin(-phi) x + cos(-phi) y_c
    y_c = (side * offset - math.sin(-phi) * x) / math.cos(-phi)
    points = np.stack([x, y_c, r + r * np.sin(beta)], -1)
    normals = np.stack([np.cos(beta), np.zeros_like(r), -np.sin(beta)], -1)
    p0, n0 = geometry.to_finger0(finger, points, normals)
    c0, a0 = geometry.to_finger0(finger, centres, axis)
    return p0, n0, c0, a0


def _plan_prismatic_enveloping(grasp, name, families, starts, objects, shared=None) -> int:
    """The strips on finger 0 (its own contacts and fingers 1, 2 turned onto it; finger 0's
    none when it shares the ``shared`` circular_enveloping grasp's strip) and the cylinders
    that check every finger. Returns how many strips it added."""

    lo, hi = grasp.radius
    count = CHECK_DENSITY * (grasp.samples - 1) + 1
    radii = np.linspace(lo, hi, count)
    sampled = np.arange(count) % CHECK_DENSITY == 0
    if shared is not None:  # finger 0 touches the circles of the shared grasp's spheres
        grasp = grasp.replace(elevation_deg=shared.elevation_deg)
    added = 0
    # auto: fingers 1 and 2's contacts are found on the finger made without them
    # (shapecli.design.derive), which plans this grasp again with their values
    fingers = (0,) if grasp.oblique_elevation_deg == "auto" else (0, 1, 2)
    for finger in fingers:
        fam = f"{name}.finger{finger}"
        pp, nn, centres, axes = lying_cylinders(radii, grasp, finger)
        objects.append(
            RoundObjects(fam, grasp.type, centres, radii, pp, nn, sampled, axes, finger=finger)
        )
        if finger == 0 and shared is not None:
            continue
        # the strip through its contacts at the sample radii (exactly straight when the
        # elevation and offset are constant: from_polyline keeps a straight polyline so)
        p, n, _, _ = lying_cylinders(np.linspace(lo, hi, grasp.samples), grasp, finger)
        families.append(ContactFamily.from_polyline(fam, p, n, grasp.samples))
        start = grasp.start_deg if finger == 0 else grasp.oblique_start_deg
        starts.append(None if start is None else math.radians(start))
        added += 1
    return added


def hand_size(plan: HandPlan, joint_point) -> float:
    """A hand task's size: the diagonal of the box round every strip, patch and the joint."""
    pts = np.concatenate(
        [f.points for f in plan.families]
        + [p[1].reshape(-1, 3) for p in plan.patches]
        + [np.atleast_2d(np.asarray(joint_point, dtype=float))]
    )
    return float(np.linalg.norm(np.ptp(pts, axis=0)))


def screen_objects(objects: list) -> list:
    """The objects of each family (:class:`RoundObjects`, :class:`BoxObjects`) that are
    samples, and every object between the first two and the last two samples: what the
    design search screens a hand on. (At a range's ends the contact is most sensitive: the
    cradle osculates the smallest enveloped sphere, and a touch between its first samples
    can be off where they are not.)"""
    from dataclasses import fields, replace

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
