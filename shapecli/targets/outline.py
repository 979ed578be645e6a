"""Objects of the user's own outline (a polygon, read from a list, a DXF or an SVG file by
:mod:`shapecli.config.outline`): a family of them resting on the palm, each touched at the
same place on its outline.

The reference outline rests on the palm: its lowest point at the palm's height, its
centroid over x0 (the gripper's axis, or ``position``). A family moves it by a similarity
that keeps the contact geometry invariant, as a disk target's (thesis §6.2):

- ``scale: [s0, s1]`` scales it about its resting point (x0, palm height): a disk of radius
  r is the disk_scale target of radii [s0 r, s1 r];
- ``position: [x0, x1]`` slides it along the palm (disk_pose);
- ``lift: z`` lifts it off the palm by up to z (disk_lift);
- ``angle_deg: [a0, a1]`` turns it about its centroid, resting on the palm at every angle
  (its contacts then lie on a curve, and the contact is the one named at angle 0, carried);
- a list of outlines: each rests on the palm, the family runs through their contacts.

The contact is where finger 0 touches: ``support_deg: A``, where the ray from the centroid
in direction A leaves the outline (a disk's contact angle; its normal is the edge's, or at a
vertex of a flattened curve the bisector of its two chords'; a real corner is refused), or
``point`` on the reference outline in its own coordinates (carried by the placement and
the family's motion) with ``normal`` where
the point is a vertex. Finger 1 touches each object where finger 0 touches the object's
mirror image, mirrored back (a disk's mirror angle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.geometry.polygon import (
    boundary_point,
    centroid,
    edge_normals,
    nearest_on_boundary,
    ray_crossings,
    signed_area,
)
from shapecli.targets.objects import Outline
from shapecli.targets.plan import (
    FamilySpec,
    TargetContext,
    TargetPlan,
    line_target_plan,
    object_instances,
)

__all__ = ["OutlineProblem", "plan", "rest_on_palm"]

# vertices of a turned outline's contact polyline (the family's splines run through them;
# the turn's contacts between them differ from the splines' by ~(turn / 64)^4)
_TURN_POLYLINE = 64


class OutlineProblem(ValueError):
    """An outline target that cannot be planned as written: ``key`` is the YAML path
    inside the target (``("contact",)``), ``message`` why."""

    def __init__(self, index: int, key: tuple, message: str) -> None:
        super().__init__(message)
        self.index, self.key, self.message = index, key, message


def rest_on_palm(vertices: NDArray, x0: float, height: float) -> NDArray[np.float64]:
    """The outline moved so that its lowest point is at ``height`` and its centroid over
    x = ``x0``."""
    v = np.asarray(vertices, dtype=float)
    c = centroid(v)
    return v + np.array([x0 - c[0], height - np.min(v[:, 1])])


def _fmt(p) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


@dataclass(frozen=True)
class _PointRule:
    """A contact carried with the outline: the point ``q`` and the object's outward normal
    ``n`` in the reference's body frame (about its centroid), the reference's vertex
    ``key`` (its farthest from the centroid, at ``r`` from it) fixing the frame.

    An outline of the reference's orientation is the reference scaled by s, turned by a and
    moved: touched at c + s R(a) q. A mirrored one (finger 1's view of it) is touched where
    finger 0 touches the outline it mirrors -- the reference turned by -a: at
    c + s R(-a) q, which is on it when the reference is symmetric about its vertical."""

    q: tuple[float, float]
    n: tuple[float, float]
    key: int
    r: tuple[float, float]
    sign: float

    @classmethod
    def of(cls, v: NDArray, p: NDArray, n: NDArray) -> _PointRule:
        """The rule of the contact at p with the object's outward normal n on outline v."""
        c = centroid(v)
        key = int(np.argmax(np.linalg.norm(v - c, axis=1)))
        return cls(tuple(p - c), tuple(n), key, tuple(v[key] - c), float(np.sign(signed_area(v))))

    def __call__(self, shape: Outline):
        v = shape.vertices
        c = centroid(v)
        w = v[self.key] - c
        flipped = np.sign(signed_area(v)) != self.sign
        if flipped:
            w = np.array([-w[0], w[1]])  # the outline it mirrors
        r = np.asarray(self.r)
        scale = float(np.linalg.norm(w) / np.linalg.norm(r))
        turn = math.atan2(r[0] * w[1] - r[1] * w[0], r @ w)
        turn = -turn if flipped else turn
        rot = np.array([[math.cos(turn), -math.sin(turn)], [math.sin(turn), math.cos(turn)]])
        return c + scale * rot @ np.asarray(self.q), -(rot @ np.asarray(self.n))


def _exit_point(v: NDArray, origin: NDArray, direction: NDArray):
    """The last crossing of the ray (edge, fraction, point) or None."""
    s, edge, frac = ray_crossings(v, origin, direction)
    if len(s) == 0:
        return None
    return int(edge[-1]), float(frac[-1]), origin + s[-1] * direction


def _vertex_near(v: NDArray, edge: int, fraction: float, size: float) -> int | None:
    """The vertex the boundary point (edge, fraction) is at, if any."""
    n = len(v)
    length = float(np.linalg.norm(v[(edge + 1) % n] - v[edge]))
    limit = tol.OUTLINE_VERTEX_REL * size
    if fraction * length <= limit:
        return edge
    if (1.0 - fraction) * length <= limit:
        return (edge + 1) % n
    return None


def _support_contact(index: int, angle_deg: float):
    """Finger 0's contact at ``support_deg``: where the ray from the centroid leaves the
    outline, with the edge's outward normal (a vertex there is refused)."""
    u = np.array([math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))])

    def contact(shape: Outline):
        v = shape.vertices
        c = centroid(v)
        hit = _exit_point(v, c, u)
        if hit is None:  # a centroid outside an outline that the ray misses
            raise OutlineProblem(
                index,
                ("contact", "support_deg"),
                f"the ray at {angle_deg:g} deg from the centroid {_fmt(c)} misses "
                f"{shape.describe()}",
            )
        edge, frac, p = hit
        vertex = _vertex_near(v, edge, frac, shape.size)
        normals = edge_normals(v)
        if vertex is not None:
            before, after = normals[(vertex - 1) % len(v)], normals[vertex]
            turn = math.degrees(math.acos(float(np.clip(before @ after, -1.0, 1.0))))
            convex = (before[0] * after[1] - before[1] * after[0]) * np.sign(signed_area(v)) > 0
            if convex and turn <= tol.OUTLINE_SMOOTH_CORNER_DEG:
                # a point of a flattened curve: its normal bisects the two chords'
                n = (before + after) / np.linalg.norm(before + after)
                _reachable(index, ("contact", "support_deg"), v, v[vertex], n, vertex)
                return v[vertex].copy(), -n
            raise OutlineProblem(
                index,
                ("contact", "support_deg"),
                f"the ray at {angle_deg:g} deg from the centroid meets {shape.describe()} at "
                f"its vertex {_fmt(v[vertex])}, where the normal is undefined; choose another "
                "angle, or give contact: {point: [x, y], normal: [nx, ny]}",
            )
        _reachable(index, ("contact", "support_deg"), v, p, normals[edge], edge)
        return p, -normals[edge]

    return contact


def _reachable(index: int, key: tuple, v: NDArray, p: NDArray, n: NDArray, edge: int) -> None:
    """Refuse a contact whose outward normal ray meets the outline again: the point lies in
    a concavity the finger cannot reach with that normal."""
    size = float(np.max(np.linalg.norm(v - centroid(v), axis=1)))
    start = p + tol.OUTLINE_VERTEX_REL * size * n
    s, edges, _ = ray_crossings(v, start, n)
    n_v = len(v)
    own = {edge % n_v, (edge - 1) % n_v, (edge + 1) % n_v}
    far = [k for k, e in zip(s, edges, strict=True) if int(e) not in own or k > 1e-3 * size]
    if far:
        q = start + far[0] * n
        raise OutlineProblem(
            index,
            key,
            f"the contact at {_fmt(p)} lies in a concavity the finger cannot reach: the "
            f"outline crosses its normal {_fmt(n)} again at {_fmt(q)}",
        )


def _point_rule(index: int, contact, v: NDArray, offset_deg: float = 0.0) -> _PointRule:
    """The carried contact of ``contact: {point, normal}`` on the reference outline ``v``
    as read (the point in the outline's own coordinates: the file's, the polygon's); at a
    vertex the given normal turned by the cone's ``offset_deg`` (counter-clockwise)."""
    size = float(np.max(np.linalg.norm(v - centroid(v), axis=1)))
    point = np.asarray(contact.point, dtype=float)
    dist, edge, frac = nearest_on_boundary(point, v)
    dist, edge, frac = float(dist[0]), int(edge[0]), float(frac[0])
    key = ("contact", "point")
    if dist > tol.OUTLINE_ON_REL * size:
        nearest = boundary_point(v, edge, frac)
        raise OutlineProblem(
            index,
            key,
            f"{_fmt(point)} is not on the outline (the nearest outline point is "
            f"{_fmt(nearest)}, {dist:.4g} away)",
        )
    normals = edge_normals(v)
    vertex = _vertex_near(v, edge, frac, size)
    if vertex is None:
        n = normals[edge]
        if offset_deg != 0.0:
            raise OutlineProblem(
                index,
                ("normal_offset_deg",),
                f"{offset_deg:g}: {_fmt(point)} is on an edge, whose normal is the edge's; a "
                "normal offset turns the normal at a vertex contact (contact: {point, normal})",
            )
        if contact.normal is not None:
            given = np.asarray(contact.normal, dtype=float)
            off = math.degrees(math.acos(float(np.clip(given @ n, -1.0, 1.0))))
            if off > tol.OUTLINE_NORMAL_DEG:
                raise OutlineProblem(
                    index,
                    ("contact", "normal"),
                    f"the outline's outward normal at {_fmt(point)} (on an edge) is "
                    f"{_fmt(n)}, {off:.3g} deg from the given one; a normal is given only "
                    "at a vertex",
                )
    else:
        edge, frac = vertex, 0.0
        if contact.normal is None:
            raise OutlineProblem(
                index,
                key,
                f"{_fmt(point)} is a vertex of the outline, where the normal is undefined; "
                "give contact.normal, the object's outward normal there",
            )
        c, s = math.cos(math.radians(offset_deg)), math.sin(math.radians(offset_deg))
        n = np.array([[c, -s], [s, c]]) @ np.asarray(contact.normal, dtype=float)
        before, after = normals[(vertex - 1) % len(v)], normals[vertex]
        cross = before[0] * after[1] - before[1] * after[0]
        if cross * np.sign(signed_area(v)) < 0:
            raise OutlineProblem(
                index,
                key,
                f"{_fmt(point)} is a concave corner of the outline: a finger touches it only "
                "with two edges at once",
            )
        # inside the normal cone: a positive combination of the two edges' normals
        a, b = np.linalg.solve(np.stack([before, after], 1), n)
        if a < -1e-12 or b < -1e-12:
            raise OutlineProblem(
                index,
                ("contact", "normal"),
                f"{_fmt(n)} is no outward normal of the corner {_fmt(point)}: expected a "
                f"direction between its edges' normals {_fmt(before)} and {_fmt(after)}",
            )
    p = boundary_point(v, edge, frac)
    _reachable(index, key, v, p, n, edge)
    return _PointRule.of(v, p, n)


def _on_outline(index: int, contact):
    """A point contact, checked to lie on the outline it is planned on (finger 1's mirror
    contact on an outline not symmetric about its centroid's vertical does not)."""

    def checked(shape: Outline):
        p, n = contact(shape)
        dist = float(nearest_on_boundary(p, shape.vertices)[0][0])
        if dist > tol.OUTLINE_ON_REL * shape.size:
            raise OutlineProblem(
                index,
                ("contact", "point"),
                f"finger 1's mirror contact {_fmt(p)} is not on {shape.describe()} (it is not "
                "symmetric about its centroid's vertical); use contact: {support_deg: A}, "
                "or gripper.fingers: 1",
            )
        return p, n

    return checked


def plan(model, index: int, context: TargetContext) -> TargetPlan:
    """The family and the object instances of an outline target (see the module notes).

    ``model.outlines`` holds the reference outline(s) as read, task units; ``model.labels``
    their names for reports."""
    h = context.palm_height
    outlines = [np.asarray(o, dtype=float) for o in model.outlines]
    labels = list(model.labels)
    position = model.position
    sliding = isinstance(position, tuple)
    x0 = context.axis_x if position is None else (position[0] if sliding else float(position))
    refs = [rest_on_palm(v, x0, h) for v in outlines]
    offset = model.normal_offset_deg
    if model.contact.support_deg is not None:
        if offset != 0.0:
            raise OutlineProblem(
                index,
                ("normal_offset_deg",),
                f"{offset:g}: a support_deg contact takes the edge's normal; a normal offset "
                "turns the normal at a vertex contact (contact: {point, normal})",
            )
        contact = _support_contact(index, model.contact.support_deg)
    else:
        rule = _point_rule(index, model.contact, outlines[0], offset)
        contact = _on_outline(index, rule)
    if len(refs) > 1:
        return _listed_plan(model, index, context, refs, labels, contact)
    ref, label = refs[0], labels[0]
    if model.angle_deg is not None:
        return _turned_plan(model, index, context, outlines[0], label, x0, contact)
    if model.scale is not None:
        anchor = np.array([x0, h])

        def shape_at(s: float) -> Outline:
            return Outline(anchor + s * (ref - anchor), f"{label} x {s:.6g}")

        values = tuple(model.scale)
    elif sliding:

        def shape_at(x: float) -> Outline:
            return Outline(ref + np.array([x - x0, 0.0]), f"{label} at x = {x:.6g}")

        values = tuple(position)
    else:  # lift (the checks of the model ask for exactly one)

        def shape_at(z: float) -> Outline:
            return Outline(ref + np.array([0.0, z]), f"{label} lifted {z:.6g}")

        values = (0.0, float(model.lift))
    return line_target_plan(model, index, context, shape_at, contact, values)


def _carried(contact, shape: Outline) -> _PointRule:
    """The contact ``contact`` makes on ``shape``, as a rule carried with the outline."""
    p, n = contact(shape)
    return _PointRule.of(shape.vertices, p, -n)


def _turned_plan(model, index, context, outline, label, x0, contact) -> TargetPlan:
    """An outline turned about its centroid through ``angle_deg`` (counter-clockwise),
    resting on the palm at every angle, touched at the place on it the contact names at
    angle 0 (carried with the turn): a curved family, given by a dense polyline."""
    h = context.palm_height
    c = centroid(outline)

    def shape_at(a: float) -> Outline:
        t = math.radians(a)
        rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
        return Outline(rest_on_palm((outline - c) @ rot.T, x0, h), f"{label} turned {a:.6g} deg")

    rule = _on_outline(index, _carried(contact, shape_at(0.0)))
    values = tuple(float(a) for a in model.angle_deg)
    dense = np.linspace(*values, max(model.samples, _TURN_POLYLINE))
    points, normals = zip(*(rule(shape_at(float(a))) for a in dense), strict=True)
    family = FamilySpec(
        name=model.name,
        points=np.stack(points),
        normals=np.stack(normals),
        samples=model.samples,
        start=model.start_deg if context.angular else model.start,
        describe=lambda a: shape_at(a).describe(),
        parameter=values,
    )
    objects = object_instances(
        model.name, model.name, values, model.samples, shape_at, rule, context
    )
    return TargetPlan(model.name, model.type, index, [family], objects)


def _listed_plan(model, index, context, refs, labels, contact) -> TargetPlan:
    """Discrete outlines, each resting on the palm: the family runs through their contacts
    in the order listed; the objects checked are the listed ones."""
    shapes = [Outline(v, label) for v, label in zip(refs, labels, strict=True)]
    contacts = [contact(s) for s in shapes]
    points = np.stack([p for p, _ in contacts])
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    if np.any(steps <= tol.OUTLINE_ON_REL * max(s.size for s in shapes)):
        k = int(np.argmin(steps))
        raise OutlineProblem(
            index,
            ("object", k + 1),
            f"touched at the same point {_fmt(points[k])} as object[{k}]; expected the "
            "contacts of consecutive outlines to differ",
        )
    family = FamilySpec(
        name=model.name,
        points=points,
        normals=np.stack([n for _, n in contacts]),
        samples=model.samples,
        start=model.start_deg if context.angular else model.start,
        describe=lambda k: shapes[min(int(round(k)), len(shapes) - 1)].describe(),
        parameter=(0.0, float(len(shapes) - 1)),
    )
    objects = []
    for k, shape in enumerate(shapes):
        objects += object_instances(
            model.name, model.name, (float(k), float(k)), 2, lambda _v, s=shape: s, contact, context
        )[: context.fingers]  # the first object: finger 0's, then finger 1's
    return TargetPlan(model.name, model.type, index, [family], objects)
