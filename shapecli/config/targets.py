"""Task-file sections for grasp targets and the gripper (thesis §6.2,
§1.1, §8.2.2). Pydantic models only: they mirror the YAML; :mod:`shapecli.targets` turns
them into contact families and object instances.

Conventions (docs/conventions.md §1): the palm's surface is the line y = ``gripper.palm.height``
(default 0) and objects rest on it from above; the designed finger is finger 0, driven by
the task's mechanism; with ``symmetry: mirror`` finger 1 is its mirror image about the line
x = ``gripper.axis_x``. A contact angle is measured on the object about its centre from +x,
counter-clockwise: where finger 0 touches it (finger 1 touches the mirror angle,
180 deg - angle).
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal

from pydantic import Field, field_validator

from shapecli.config.types import (
    ContactCone,
    ContactCurvatureModel,
    Coordinate,
    Direction,
    PositiveLength,
    Span,
    Strict,
    Vec2,
    direction,
)

__all__ = [
    "CrackModel",
    "DiskLiftModel",
    "DiskPoseModel",
    "DiskScaleModel",
    "GripperModel",
    "OutlineContactModel",
    "OutlineTargetModel",
    "OutlineSourceModel",
    "PalmModel",
    "SphereGraspModel",
    "SpheresPlanarModel",
    "TARGET_TYPES",
    "TargetModel",
]

# Samples of a generated family: the constraints the local check verifies. The shape itself
# does not depend on it (the solver's dense output fills in the profile), and the
# first-contact check adds CHECK_DENSITY - 1 objects between samples, so 40 samples mean
# 157 simulated objects per family.
TARGET_SAMPLES = 40

Samples = Annotated[
    int, Field(TARGET_SAMPLES, ge=2, le=10_000, description="sampled object instances")
]
Angle = Annotated[float, Field(ge=-360.0, le=360.0)]


class _Start(Strict):
    """The configuration at which the family's first object is touched."""

    start_deg: float | None = Field(
        None, description="angular mechanisms: t (deg) at which the first object is touched"
    )
    start: float | None = Field(None, description="other mechanisms: t of the first object")


class _Disks(_Start, ContactCone):
    """The disks' curvature bound, shared by the disk targets."""

    curvature: ContactCurvatureModel | None = Field(
        None,
        description="the finger's curvature at each sampled disk's planned contact: "
        "{max_rel: K} a bound relative to the disk's, {equals: K} or a number exactly "
        "(omitted: free)",
    )


class DiskScaleModel(_Disks):
    """Disks of every radius in ``radius`` resting on the palm at x = ``position``, touched
    at a fixed angle on the disk: scale-invariant grasping (thesis §6.2.1, Fig. 19, 21a).
    The default 30 deg with the palm at -90 deg and finger 1 at 150 deg is the equilateral
    triangular grasp of Fig. 19."""

    type: Literal["disk_scale"]
    name: str = Field("disk-scale", min_length=1, description="target name, used in reports")
    radius: Span = Field(description="[min, max] disk radius, task units")
    position: Coordinate | None = Field(
        None, description="x where the disks touch the palm (default: the gripper's axis)"
    )
    contact_angle_deg: Angle = Field(30.0, description="where finger 0 touches the disk")
    samples: Samples


class DiskPoseModel(_Disks):
    """A disk of fixed radius anywhere along a segment of the palm, touched at a fixed angle:
    pose-invariant grasping (thesis §6.2.2, Fig. 20, 21b)."""

    type: Literal["disk_pose"]
    name: str = Field("disk-pose", min_length=1)
    radius: PositiveLength = Field(description="disk radius, task units")
    position: Span = Field(description="[min, max] x of the disk's centre along the palm")
    contact_angle_deg: Angle = Field(30.0, description="where finger 0 touches the disk")
    samples: Samples


class DiskLiftModel(_Disks):
    """A disk lifted off the ground (the palm line) by the closing fingers, the contact
    geometry invariant during the lift: the pick-up tool (thesis §6.2.3, Fig. 22). The
    disk's centre rises from radius to radius + lift above the ground as t grows."""

    type: Literal["disk_lift"]
    name: str = Field("disk-lift", min_length=1)
    radius: PositiveLength = Field(description="disk radius, task units")
    position: Coordinate | None = Field(
        None, description="x of the disk's centre (default: the gripper's axis)"
    )
    lift: PositiveLength = Field(description="how high the disk is lifted, task units")
    contact_angle_deg: Angle = Field(-40.0, description="where finger 0 touches the disk")
    samples: Samples


class CrackModel(_Start):
    """A rock crack of every width in ``width``: two parallel walls at x = c_x +- w/2 about
    the cam's axle c (the task's revolute centre), met by the lobe at the camming angle
    (thesis §1.1, §6.1.1): the lobe's contact normal is the wall's normal (+x) and the line
    from the axle to the contact makes the angle beta with it, below the axle."""

    type: Literal["crack"]
    name: str = Field("crack", min_length=1)
    width: Span = Field(description="[min, max] crack width, task units")
    camming_angle_deg: float = Field(
        13.5, gt=0.0, lt=90.0, description="beta (Jardine's cam: 13.5 deg)"
    )
    samples: Samples


class SphereGraspModel(Strict):
    """One grasp type of :class:`SpheresPlanarModel`."""

    radius: Span = Field(description="[min, max] sphere radius, task units")
    contact_angle_deg: Angle = Field(description="where finger 0 touches the sphere")
    height: PositiveLength | None = Field(
        None,
        description="fingertip grasps: height of the sphere's centre above the palm "
        "(enveloping grasps: the spheres rest on the palm)",
    )
    samples: Samples
    start_deg: float | None = Field(
        None,
        description="t (deg) at which this grasp's first sphere is touched; fingertip: "
        "default chosen for the smoothest bridge",
    )


class SpheresPlanarModel(Strict):
    """The MLab Hand's planar example (thesis §8.2.2, Fig. 31-33): spheres (disks in the
    finger's plane) in enveloping contact on the proximal part of the finger, resting on the
    palm, and smaller ones in fingertip contact on the distal part, held at a fixed height.
    Two families on one finger, joined by a smooth bridge. The enveloping family runs from
    the smallest sphere to the largest, the fingertip family from the largest to the
    smallest, so that both run away from the joint."""

    type: Literal["spheres_planar"]
    name: str = Field("spheres", min_length=1)
    position: Coordinate | None = Field(
        None, description="x of the spheres' centres (default: the gripper's axis)"
    )
    enveloping: SphereGraspModel
    fingertip: SphereGraspModel


class OutlineSourceModel(Strict):
    """One outline: a polygon in the task file or a closed outline in a DXF or SVG file
    (paths relative to the task file)."""

    polygon: list[Vec2] | None = Field(
        None, min_length=3, description="vertices [[x, y], ...], task units (closed implicitly)"
    )
    dxf: str | None = Field(None, min_length=1, description="a DXF file")
    layer: str | None = Field(
        None, min_length=1, description="DXF: the layer of the outline (default: every layer)"
    )
    svg: str | None = Field(None, min_length=1, description="an SVG file")
    id: str | None = Field(None, min_length=1, description="SVG: the id of the outline's element")
    units: Literal["mm", "cm", "m", "in"] | None = Field(
        None, description="the file's units where it declares none (DXF $INSUNITS = 0)"
    )


class OutlineContactModel(Strict):
    """Where finger 0 touches the outline."""

    support_deg: Angle | None = Field(
        None,
        description="where the ray from the centroid in this direction leaves the outline "
        "(a disk's contact angle); the normal is the edge's there",
    )
    point: Vec2 | None = Field(
        None,
        description="a point on the reference outline, in its own coordinates (the file's or "
        "the polygon's; task units)",
    )
    normal: Direction | None = Field(
        None, description="at a vertex: the object's outward normal there (required)"
    )

    _check_normal = field_validator("normal")(direction)


OUTLINE_NOTES = """
```yaml
targets:
  - type: outline
    name: nuts
    object: {dxf: parts/hex-nut.dxf, layer: OUTLINE}  # or {polygon: [[x, y], ...]}
                                 # or {svg: FILE, id: NAME}
    scale: [1.0, 3.0]            # or position: [min, max], lift: z, angle_deg: [min, max],
                                 # or object: a list of outlines
    contact: {support_deg: 30}   # or {point: [x, y]} (with normal: [nx, ny] at a vertex)
    samples: 40
    start_deg: 20
```

The reference outline rests on the palm: its lowest point at `gripper.palm.height`, its
centroid over the gripper's axis (or over `position`). `scale` scales it about the point of
the palm under its centroid, `position: [min, max]` slides it along the palm, `lift` lifts it
off the palm (the `disk_scale`, `disk_pose` and `disk_lift` families: a circle's outline
gives their designs), `angle_deg` turns it about its centroid (resting on the palm at every
angle; the contact, named at angle 0, turns with it); a list of outlines is touched in the
order listed. Finger 0 touches where the ray from the centroid in direction `support_deg`
leaves the outline, with the edge's outward normal (a sharp corner there is refused), or at
`point` on the reference outline in its own coordinates, carried by the placement and the
family (at a vertex `normal` is required and must lie between the two edges' normals).
Finger 1 makes the mirror contact (a `point` contact needs an outline symmetric about its
centroid's vertical). A contact whose outward normal meets the outline again lies in a
concavity the finger cannot reach, and is refused. Files are relative to the task file.
DXF: closed LWPOLYLINE, POLYLINE (bulges are arcs), SPLINE, CIRCLE, ELLIPSE, or chains of
LINEs, ARCs, elliptical arcs and open polylines joined end to end, on `layer` (default:
all), in the units of `$INSUNITS` (`units` where it is 0); SVG: the element `id` (path,
polygon, rect with rx/ry, circle, ellipse; its and its groups' transforms applied), its
true size from the root's `width`/`height` units and viewBox (preserveAspectRatio
honoured). Curves are flattened from their exact geometry to chords (sagitta 1.2e-5 of the
outline); inner loops (a nut's bore) are holes and ignored. A missing file, an open or
self-intersecting outline, a missing or empty layer or id, a drawing without units and a
degenerate shape (a zero radius, a rect of no width) are task errors naming the file, the
element and the reason. The first-contact
check closes the fingers on the polygon itself; a touch off the planned point passes when
the planned point is within 1e-4 of the object's size of the finger then (a finger
slightly concave across the planned edge touches its ends first and seats the object
where planned).
"""


class OutlineTargetModel(_Start, ContactCone):
    """Objects of the user's own outline resting on the palm, all touched at the same place
    on the outline: scaled about the point under the centroid (``scale``), slid along the
    palm (``position: [min, max]``), lifted (``lift``), turned (``angle_deg``), or several
    outlines listed in ``object``. A circle's outline is the disk targets' disk."""

    reference_notes: ClassVar[str] = OUTLINE_NOTES

    type: Literal["outline"]
    name: str = Field("outline", min_length=1)
    object: OutlineSourceModel | list[OutlineSourceModel] = Field(
        description="the reference outline, or a list of outlines (a discrete family)"
    )
    scale: Span | None = Field(None, description="[min, max] scale of the reference outline")
    position: Coordinate | Span | None = Field(
        None,
        description="x of the centroid (default: the gripper's axis), or [min, max]: slid "
        "along the palm",
    )
    lift: PositiveLength | None = Field(None, description="lifted off the palm by up to this")
    angle_deg: Span | None = Field(
        None,
        description="[min, max] turn about the centroid (counter-clockwise), resting on the "
        "palm at every angle; the contact is named at angle 0 and turns with the outline",
    )
    contact: OutlineContactModel = Field(
        OutlineContactModel(support_deg=30.0), description="where finger 0 touches"
    )
    samples: Samples


TargetModel = Annotated[
    DiskScaleModel
    | DiskPoseModel
    | DiskLiftModel
    | CrackModel
    | SpheresPlanarModel
    | OutlineTargetModel,
    Field(discriminator="type"),
]
TARGET_TYPES = ("disk_scale", "disk_pose", "disk_lift", "crack", "spheres_planar", "outline")


class PalmModel(Strict):
    """The palm: its surface is the line y = ``height``; objects rest on it."""

    height: Coordinate = Field(0.0, description="y of the palm's surface")
    half_width: PositiveLength | None = Field(
        None,
        description="the palm spans |x - axis_x| <= half_width (default: unbounded, e.g. "
        "the ground under a pick-up tool)",
    )
    thickness: PositiveLength = Field(5.0, description="drawn and exported below the surface")


class GripperModel(Strict):
    """The whole gripper: finger 0 (the task's mechanism), its mirror image, the palm."""

    fingers: Literal[1, 2] = Field(2, description="1: the designed finger alone")
    symmetry: Literal["mirror"] = Field(
        "mirror", description="finger 1 is finger 0 mirrored about x = axis_x"
    )
    axis_x: Coordinate = Field(0.0, description="the gripper's axis of symmetry x = axis_x")
    palm: PalmModel | None = Field(None, description="the palm (omit for a cam or a tool)")
    coplanar: bool = Field(
        True,
        description="the fingers move in one plane, so closed on an object they must not "
        "cross each other; false for side-by-side fingers (a cam's lobes on one axle)",
    )
