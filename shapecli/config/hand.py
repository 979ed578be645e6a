"""Task-file sections for spatial tasks: the spatial mechanisms (docs/conventions.md §3) and the
MLab Hand (`hand:`, docs/conventions.md §6; thesis §8.2.3). Pydantic models only."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator
from pydantic_core import PydanticCustomError

from shapecli import tolerances as tol
from shapecli.config.types import (
    MAX_COORDINATE,
    ContactCone,
    ContactCurvatureModel,
    Coordinate,
    PositiveLength,
    Span,
    Strict,
)

__all__ = [
    "ContactCurvatureModel",
    "DoubleRevoluteModel",
    "HandContactModel",
    "HandModel",
    "HandPartModel",
    "MeshGraspModel",
    "MeshSourceModel",
    "OutlineModel",
    "PatchGridModel",
    "PinchGraspModel",
    "Poses3DModel",
    "PrismaticEnvelopingModel",
    "Revolute3DModel",
    "SPATIAL_MECHANISMS",
    "SphereGraspModel",
    "SurfaceFitModel",
    "pinch_height",
]

Vec3 = tuple[Coordinate, Coordinate, Coordinate]
SPATIAL_MECHANISMS = ("revolute3d", "double_revolute", "poses3d")


def _direction3(value):
    big = max(abs(v) for v in value)
    if not big > 0 or math.sqrt(sum(v * v for v in value)) <= tol.NORMAL_MIN_NORM:
        raise PydanticCustomError("zero_vector", "zero vector; expected a direction like [0, 0, 1]")
    scaled = [v / big for v in value]
    norm = math.sqrt(sum(v * v for v in scaled))
    return tuple(v / norm for v in scaled)


class Revolute3DModel(Strict):
    """Spatial revolute: t turns the effector about ``axis`` through ``point`` (right hand)."""

    type: Literal["revolute3d"]
    point: Vec3 = Field(description="a point on the joint axis [x, y, z]")
    axis: Vec3 = Field(description="the joint axis direction")
    travel_deg: Span = Field(description="[min, max] joint angle in degrees; must contain 0")

    _check_axis = field_validator("axis")(_direction3)


class DoubleRevoluteModel(Strict):
    """Two synchronised revolutes in series (thesis Fig. 28): the second, on the first link,
    turns ``ratio`` times as fast."""

    type: Literal["double_revolute"]
    point: Vec3
    axis: Vec3
    point2: Vec3
    axis2: Vec3
    ratio: float = Field(ge=-100.0, le=100.0)
    travel_deg: Span

    _check_axes = field_validator("axis", "axis2")(_direction3)


class Poses3DModel(Strict):
    """Effector poses [t, x, y, z, rx_deg, ry_deg, rz_deg] (rotation vector in degrees)."""

    type: Literal["poses3d"]
    table: list[tuple[Coordinate, Coordinate, Coordinate, Coordinate, float, float, float]] = Field(
        min_length=4, description="rows, t strictly increasing"
    )
    travel: Span | None = None


class OutlineModel(Strict):
    """Finger 0's working surface at t = 0: y in [-width/2, width/2], z in ``z``."""

    width: PositiveLength = Field(1.0, description="across the finger (y), task units")
    tip_width: PositiveLength | None = Field(
        None,
        description="a narrower fingertip: the width from taper_z's end up (omitted: width)",
    )
    taper_z: Span | None = Field(
        None,
        description="[start, end] heights over which the width narrows linearly from width "
        "to tip_width (omitted: the whole of z)",
    )
    z: Span | tuple[Coordinate, Literal["auto"]] | None = Field(
        None,
        description="[min, max] height range of the working surface at t = 0; omitted: "
        "from the lowest to the highest constraint (strips and bridges); [min, auto]: from "
        "min to the highest constraint",
    )


class SurfaceFitModel(Strict):
    """The least-squares bicubic x = F(y, z) (shapecli.geometry.surface)."""

    intervals: tuple[int, int] = Field((4, 32), description="knot intervals across, along")
    smoothing: float = Field(
        1e-7, gt=0.0, le=1.0, description="thin-plate weight x (part size / 1 in)^2, in any units"
    )
    crown_radius: PositiveLength | None = Field(
        None,
        description="the finger's cross-sections where no contact shapes them: parabolas "
        "x = y^2 / (2 crown_radius) (omitted: straight). A crowned finger is convex across, "
        "so a flat face (a pinch) is touched at the point whose slope across matches it",
    )
    lead_deg: float = Field(
        10.0,
        ge=0.0,
        lt=45.0,
        description="where the outline reaches below the lowest centre-line strip, the centre "
        "line leads into that strip along a G2 curve from a line turned this far away from "
        "the palm (shapecli.synth.centre_line.lead_in)",
    )


class HandPartModel(Strict):
    """The finger as a solid: the working surface thickened inwards, a hub on the joint."""

    thickness: PositiveLength = Field(0.2, description="finger plate thickness behind the surface")
    hub_radius: PositiveLength = Field(0.2, description="hub round the joint axis")
    palm_thickness: PositiveLength = Field(0.25, description="the palm disk (assembly)")


class SphereGraspModel(ContactCone):
    """A grasp of spheres (circular, thesis Fig. 34, 37) or of upright cylinders
    (prismatic fingertip, Fig. 38: touched along the cylinder's line at ``height``)."""

    type: Literal["circular_enveloping", "circular_fingertip", "prismatic_fingertip"]
    name: str | None = Field(None, min_length=1)
    radius: Span = Field(description="[min, max] sphere or cylinder radius")
    elevation_deg: float | None = Field(
        None,
        description="circular grasps: where each finger touches, elevation above the "
        "equator in its plane",
    )
    height: PositiveLength | None = Field(
        None,
        description="fingertip grasps: the sphere centre's or the cylinder contact's height "
        "above the palm (enveloping: r)",
    )
    samples: int = Field(40, ge=10, le=10_000)
    start_deg: float | None = Field(
        None,
        description="t (deg) at which the first object is touched; omitted: the first grasp "
        "starts at 0, a later one where the bridge from the grasp before it bends least",
    )
    curvature: ContactCurvatureModel | None = Field(
        None,
        description="circular grasps: the finger's curvature at each sampled sphere's "
        "planned contact: {max_rel: K} a bound relative to the sphere's, {equals: K} or a "
        "number exactly (omitted: free)",
    )

    @field_validator("curvature")
    @classmethod
    def _spheres_only(cls, value, info):
        if value is not None and info.data.get("type") == "prismatic_fingertip":
            raise PydanticCustomError(
                "curvature_spheres_only",
                "a curvature bound is for spheres (circular_enveloping, circular_fingertip); "
                "expected no curvature on a prismatic_fingertip grasp",
            )
        return value


def pinch_height(hand, grasp) -> float | None:
    """A pinch's contact height: its own, or with ``height: auto`` the one
    prismatic_fingertip grasp's (the pad the pinch shares); None: there is not exactly one
    with a height."""
    if grasp.height != "auto":
        return float(grasp.height)
    pads = [g for g in hand.grasps if g.type == "prismatic_fingertip"]
    if len(pads) != 1 or pads[0].height is None:
        return None
    return float(pads[0].height)


class PinchGraspModel(Strict):
    """Two-finger pinch of upright square prisms (thesis Fig. 34, 39; docs/conventions.md §6
    item 5): prisms of side ``side`` standing on the palm between fingers 1 and 2, their faces
    of normal +-y pinched at ``height`` above the palm, each finger touching with the point of
    its working surface ``offset`` off its centre line (finger 1 on its +y side, finger 2
    mirrored). Every prism sits where that happens: centred on the x axis at x = -(offset + side
    / 4) / cos 30 deg."""

    type: Literal["pinch"]
    name: str | None = Field(None, min_length=1)
    side: Span = Field(description="[min, max] side of the square prisms")
    height: PositiveLength | Literal["auto"] = Field(
        description="the contacts' height above the palm; auto: the prismatic_fingertip "
        "grasp's (the pad it shapes, which the pinch shares off its centre line)"
    )
    length: PositiveLength | None = Field(
        None, description="the prisms' height (omitted: twice the contact height)"
    )
    offset: PositiveLength | Literal["auto"] = Field(
        0.25,
        description="the contacts' distance from the finger's centre line (across); auto: "
        "where the crown (surface.crown_radius) slopes as the face, at 30 deg",
    )
    crown_radius: PositiveLength | Literal["auto"] = Field(
        0.3,
        description="the finger's radius across its pinch region: a flat face is touched "
        "at the planned point only where the finger is convex across; auto: the crown's "
        "(surface.crown_radius) radius of curvature at the offset",
    )
    samples: int = Field(40, ge=10, le=10_000)
    start_deg: float | Literal["auto"] = Field(
        description="t (deg) at which the smallest prism is touched (the pinch strips lie off "
        "the finger's centre plane: no bridge chooses it); auto: where finger 1 first "
        "touches it on the finger made without the pinch's strips (the pad the other "
        "grasps shape)"
    )


Elevation = Annotated[float, Field(gt=-90.0, lt=90.0)]


class PrismaticEnvelopingModel(Strict):
    """Prismatic enveloping grasp (thesis Fig. 34; docs/conventions.md §6 item 4): cylinders of
    radius ``radius`` lying on the palm, axis along y through x = ``axis_x``. Finger 0 touches
    the +x side in its own plane at ``elevation_deg`` above the axis' height; fingers 1 and 2
    touch the -x side at ``oblique_elevation_deg`` with the point ``offset`` off their centre
    line (their normals turned onto finger 0 lean 60 deg sideways: a side bevel).

    With ``finger0`` naming a circular_enveloping grasp, finger 0 puts no strip of its own:
    in finger 0's plane a cylinder lying along y on the palm's axis is the circle of the
    sphere of its radius, so that grasp's strip makes its contact (axis_x 0, the grasp's
    elevation, radii within its range; no separate strip to conflict with it). With
    ``finger0: auto`` finger 0 puts none either: it touches where the finger the other grasps
    shape first meets the cylinder. ``axis_x: auto`` (with ``finger0`` and fingers 1 and 2's
    contacts auto) lays each cylinder where all three fingers first touch it at once (one
    motor closes them: a finger that arrives first pushes the object off its plan)."""

    type: Literal["prismatic_enveloping"]
    name: str | None = Field(None, min_length=1)
    radius: Span = Field(description="[min, max] cylinder radius")
    elevation_deg: Elevation | Annotated[list[Elevation], Field(min_length=2)] = Field(
        20.0,
        description="finger 0: one angle, or a list from the smallest to the largest radius "
        "(evenly spaced radii, linear between)",
    )
    oblique_elevation_deg: (
        Elevation | Annotated[list[Elevation], Field(min_length=2)] | Literal["auto"] | None
    ) = Field(
        None,
        description="fingers 1, 2: one angle, or a list from the smallest to the largest "
        "radius (evenly spaced radii, linear between; omitted: elevation_deg); auto: where "
        "fingers 1 and 2 first touch the cylinders on the finger made without these strips "
        "(offset and oblique_start_deg auto too)",
    )
    axis_x: Coordinate | Annotated[list[Coordinate], Field(min_length=2)] | Literal["auto"] = Field(
        0.0,
        description="x of the cylinders' axis: one number, or a list from the smallest to "
        "the largest radius (evenly spaced radii, linear between); auto: where finger 0 "
        "and fingers 1, 2 first touch each cylinder at the same configuration, on the "
        "finger made without this grasp's strips (finger0 and fingers 1, 2's contacts auto)",
    )
    offset: (
        PositiveLength | Annotated[list[PositiveLength], Field(min_length=2)] | Literal["auto"]
    ) = Field(
        0.3,
        description="fingers 1, 2: contact off the centre line; one length, or a list from "
        "the smallest to the largest radius (evenly spaced radii, linear between); auto: "
        "with oblique_elevation_deg",
    )
    samples: int = Field(40, ge=10, le=10_000)
    start_deg: float | None = Field(
        None, description="finger 0's strip (in its centre plane: may be bridge-chosen)"
    )
    oblique_start_deg: float | Literal["auto"] = Field(
        description="t (deg) of fingers 1, 2 at the first size; auto: with oblique_elevation_deg"
    )
    finger0: str | None = Field(
        None,
        min_length=1,
        description="the circular_enveloping grasp whose strip finger 0 shares (omitted: "
        "finger 0 has a strip of its own); auto: finger 0 has none, it touches where the "
        "finger the other grasps shape first meets the cylinders (elevation_deg found so)",
    )

    @model_validator(mode="after")
    def _auto_together(self):
        values = (self.oblique_elevation_deg, self.offset, self.oblique_start_deg)
        autos = [v == "auto" for v in values]
        if any(autos) and not all(autos):
            raise PydanticCustomError(
                "auto_together",
                "oblique_elevation_deg, offset and oblique_start_deg are auto together (one "
                "first-contact run gives all three); expected all three auto or none",
            )
        if self.axis_x == "auto" and not (self.finger0 == "auto" and all(autos)):
            raise PydanticCustomError(
                "auto_axis",
                "axis_x: auto lays each cylinder where every finger first touches it at once, "
                "found on the finger made without this grasp's strips; expected finger0, "
                "oblique_elevation_deg, offset and oblique_start_deg auto too",
            )
        if self.finger0 == "auto" and self.oblique_elevation_deg is None:
            raise PydanticCustomError(
                "auto_finger0_oblique",
                "finger0: auto: fingers 1 and 2 cannot take finger 0's elevation (it is found "
                "on the finger made with theirs); expected oblique_elevation_deg (a value or "
                "auto)",
            )
        if self.finger0 == "auto":
            given = [k for k in ("elevation_deg", "start_deg") if k in self.model_fields_set]
            if given:
                raise PydanticCustomError(
                    "auto_finger0",
                    "finger0: auto: finger 0 touches where the finger first meets the "
                    "cylinders, so its {keys} is found, not given; expected none",
                    {"keys": " and ".join(given)},
                )
        return self


class MeshSourceModel(Strict):
    """A user's object as a mesh file, its path relative to the task file."""

    mesh: str = Field(min_length=1, description="an STL, OBJ or PLY file (a closed solid)")
    units: Literal["mm", "in"] | None = Field(
        None,
        description="the units of the file's numbers (an STL has none); omitted: the file's "
        "own where it says (OBJ, PLY), else the task's",
    )


ScaleOrSpan = PositiveLength | Span


class MeshGraspModel(Strict):
    """A grasp of the user's own object, a closed mesh (thesis §8.2; docs/mlab-hand.md
    "Your own object"): it stands on the palm with its centroid over the palm's axis
    (its lowest point at ``lift`` above the palm), in the mesh file's own orientation, and
    each finger touches it at its support point along that finger's closing direction,
    raised ``elevation_deg`` out of the palm's plane (the point of the smooth surface the
    mesh tessellates where its normal is that direction). The family: the object scaled
    about the palm point under its centroid (``scale: [min, max]``) and/or lifted
    (``lift: [min, max]``), both running together from their first value to their
    last. A mesh unchanged by the hand's 120 deg turn is met alike by every finger (one
    strip); any other gets a strip per finger."""

    type: Literal["mesh"]
    name: str | None = Field(None, min_length=1)
    object: MeshSourceModel
    scale: ScaleOrSpan = Field(
        1.0, description="the object's scale, or [first, last] over the family"
    )
    lift: Coordinate | Span = Field(
        0.0,
        description="its lowest point's height above the palm, or [first, last] over the "
        "family (0: it rests on the palm)",
    )
    elevation_deg: Annotated[float, Field(gt=-90.0, lt=90.0)] = Field(
        20.0,
        description="each finger's closing direction's elevation above the palm's plane "
        "(positive: the finger presses down on the object, towards the palm)",
    )
    points: list[Vec3] | None = Field(
        None,
        min_length=1,
        max_length=3,
        description="instead of elevation_deg, where the fingers touch the object, in the "
        "mesh file's coordinates and units (object.units, else the task's): one point, "
        "finger 0's, for an object the hand's turn leaves unchanged, else one per finger; "
        "each finger's normal is the object's surface normal there",
    )
    samples: int = Field(20, ge=10, le=10_000)
    start_deg: float | None = Field(
        None,
        description="t (deg) at which the first object is touched; omitted: as for the other "
        "grasps (the first grasp at 0, a later one where its bridge bends least)",
    )


# the hand's grasp types (thesis §8.2, Fig. 34), as ``hand.grasps[k].type`` names them
GRASP_TYPES = (
    "circular_enveloping",
    "circular_fingertip",
    "prismatic_fingertip",
    "prismatic_enveloping",
    "pinch",
    "mesh",
)

GraspModel = Annotated[
    SphereGraspModel | PinchGraspModel | PrismaticEnvelopingModel | MeshGraspModel,
    Field(discriminator="type"),
]


class PatchGridModel(Strict):
    """A 2-parameter contact family on a grid: rows (lam) of points (mu) and their normals."""

    points: list[list[Vec3]] = Field(min_length=3, description="rows of contact points")
    normals: list[list[Vec3]] = Field(min_length=3, description="one normal per point")


class HandContactModel(Strict):
    """An explicit spatial contact family on finger 0 (docs/conventions.md §2 "Spatial families"):
    a strip (``points`` + ``normals``, a polyline) or a patch (``grid``). Contacts are in
    W, normals effector-outward (n . v > 0); ``start_deg`` is t at the first point (a strip
    in the joint's plane after another one may leave it to the bridge; a patch anchors its
    least-squares configuration field there)."""

    name: str = Field(min_length=1)
    points: list[Vec3] | None = Field(None, min_length=2, description="strip: polyline")
    normals: list[Vec3] | None = Field(None, min_length=2, description="strip: one per point")
    grid: PatchGridModel | None = None
    samples: int = Field(40, ge=10, le=10_000, description="strip: resampled constraints")
    start_deg: float | None = None


class HandModel(Strict):
    """The MLab Hand (docs/conventions.md §6): three fingers at 120 deg, finger 0 on the task's
    ``revolute3d`` joint, the palm a disk of radius ``palm_radius`` in z = 0."""

    palm_radius: PositiveLength = Field(2.0, le=MAX_COORDINATE)
    fingers: Literal[1, 2, 3] = 3
    outline: OutlineModel
    surface: SurfaceFitModel = Field(default_factory=SurfaceFitModel)
    part: HandPartModel = Field(default_factory=HandPartModel)
    grasps: list[GraspModel] = Field(default_factory=list)
    contacts: list[HandContactModel] = Field(
        default_factory=list, description="explicit strips and patches (besides the grasps)"
    )

    @model_validator(mode="after")
    def _pad_for_auto_pinch(self):
        if any(g.type == "pinch" and g.start_deg == "auto" for g in self.grasps) and all(
            g.type == "pinch" for g in self.grasps
        ):
            raise PydanticCustomError(
                "auto_needs_pad",
                "a pinch's start_deg auto is found on the finger the other grasps shape; "
                "expected another grasp, or a start_deg (a number or {search: [min, max]})",
            )
        return self

    @model_validator(mode="after")
    def _crowned_for_auto(self):
        for g in self.grasps:
            if g.type == "pinch" and "auto" in (g.offset, g.crown_radius):
                if self.surface.crown_radius is None:
                    raise PydanticCustomError(
                        "auto_needs_crown",
                        "a pinch's offset or crown_radius auto follows from the finger's "
                        "crown; expected surface.crown_radius to be given",
                    )
        return self
