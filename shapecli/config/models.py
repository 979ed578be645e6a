"""The task file (docs/conventions.md §3): pydantic models that mirror the YAML.

The models are strict (unknown keys are errors, NaN/inf rejected) and know nothing of the
core; :func:`shapecli.config.resolve.resolve` turns a validated model into the core's Task.
Their field descriptions are the task-file reference (``docs/task-file.md``).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import (
    Field,
    field_validator,
)

from shapecli.config.hand import (
    SPATIAL_MECHANISMS,
    DoubleRevoluteModel,
    HandModel,
    Poses3DModel,
    Revolute3DModel,
)
from shapecli.config.search_settings import SearchSettingsModel
from shapecli.config.simulation import SimulationModel
from shapecli.config.targets import GripperModel, TargetModel
from shapecli.config.types import (
    MAX_COORDINATE,
    Coordinate,
    Direction,
    PositiveLength,
    Span,
    Vec2,
)
from shapecli.config.types import Strict as _Strict
from shapecli.config.types import direction as _direction
from shapecli.formats import PLANAR_FORMATS

__all__ = [
    "TaskModel",
    "RevoluteModel",
    "PrismaticModel",
    "PosesModel",
    "FourBarModel",
    "HoekensModel",
    "EllipticTrammelModel",
    "MechanismModel",
    "ANGULAR_MECHANISMS",
    "MECHANISM_TYPES",
    "ContactModel",
    "GraspStabilityModel",
    "ExportModel",
    "PartModel",
    "EXPORT_FORMATS",
    "GENERATED_STABILITY_FAMILY",
    "PLANNED_MECHANISMS",
]

# Mechanism types planned but not in this version (docs/conventions.md §3); named so that a
# task using one gets "not available in this version" rather than "unknown type".
PLANNED_MECHANISMS: tuple[str, ...] = ()


class RevoluteModel(_Strict):
    """Planar revolute joint; t turns the effector counter-clockwise about ``center``."""

    type: Literal["revolute"]
    center: Vec2 = Field((0.0, 0.0), description="joint centre [x, y], task units")
    travel_deg: Span = Field(description="[min, max] joint angle in degrees; must contain 0")
    widen_travel: bool = Field(
        False,
        description="where a family needs configurations past the travel, widen it to "
        "them (at most to [-180, 180]); the design reports the widened travel",
    )


class PrismaticModel(_Strict):
    """Planar prismatic joint; t translates the effector along ``direction``."""

    type: Literal["prismatic"]
    direction: Direction
    travel: Span = Field(description="[min, max] displacement, task units; must contain 0")
    widen_travel: bool = Field(
        False,
        description="where a family needs displacements past the travel, widen it to them "
        "(at most to 10 x the task's size either way); the design reports the widened travel",
    )

    _check_direction = field_validator("direction")(_direction)


class FourBarModel(_Strict):
    """Four-bar linkage, effector on the coupler; t turns the crank counter-clockwise."""

    type: Literal["four_bar"]
    crank_pivot: Vec2 = Field(description="ground pivot A of the crank [x, y]")
    rocker_pivot: Vec2 = Field(description="ground pivot D of the rocker [x, y]")
    crank: PositiveLength = Field(description="crank length |AB|")
    coupler: PositiveLength = Field(description="coupler length |BC|")
    rocker: PositiveLength = Field(description="rocker length |DC|")
    crank_angle_deg: float = Field(0.0, description="crank angle at t = 0, from +x")
    branch: Literal["open", "crossed"] = Field(
        "open", description="assembly mode: C left (open) or right (crossed) of B -> D"
    )
    travel_deg: Span = Field(description="[min, max] crank rotation in degrees; contains 0")


class HoekensModel(_Strict):
    """Hoekens straight-line linkage: a four-bar with links 1 : 2.5 : 2.5 and ground 2."""

    type: Literal["hoekens"]
    origin: Vec2 = Field((0.0, 0.0), description="crank pivot [x, y]")
    scale: PositiveLength = Field(description="crank length; the other links scale with it")
    rotation_deg: float = Field(0.0, description="direction of the rocker pivot from origin")
    crank_angle_deg: float = Field(0.0, description="crank angle at t = 0, from +x")
    branch: Literal["open", "crossed"] = "open"
    travel_deg: Span = Field(description="[min, max] crank rotation in degrees; contains 0")


class EllipticTrammelModel(_Strict):
    """A rod whose ends slide on the x and y guides through ``origin``."""

    type: Literal["elliptic_trammel"]
    origin: Vec2 = Field((0.0, 0.0), description="where the guides cross [x, y]")
    length: PositiveLength = Field(description="rod length")
    angle_deg: float = Field(45.0, description="rod angle parameter q at t = 0")
    travel_deg: Span = Field(description="[min, max] change of q in degrees; contains 0")


class PosesModel(_Strict):
    """Effector poses [t, x, y, theta_deg] at tabulated t, interpolated C² in t."""

    type: Literal["poses"]
    table: list[tuple[Coordinate, Coordinate, Coordinate, Coordinate]] = Field(
        min_length=2, description="rows [t, x, y, theta_deg], t strictly increasing"
    )
    travel: Span | None = Field(None, description="[min, max] t; default the table's range")


MechanismModel = Annotated[
    RevoluteModel
    | PrismaticModel
    | FourBarModel
    | HoekensModel
    | EllipticTrammelModel
    | PosesModel
    | Revolute3DModel
    | DoubleRevoluteModel
    | Poses3DModel,
    Field(discriminator="type"),
]
# Mechanisms whose configuration t is an angle (task files: `travel_deg`, `start_deg`).
ANGULAR_MECHANISMS = (
    "revolute",
    "four_bar",
    "hoekens",
    "elliptic_trammel",
    "revolute3d",
    "double_revolute",
)
MECHANISM_TYPES = (
    "revolute",
    "prismatic",
    "four_bar",
    "hoekens",
    "elliptic_trammel",
    "poses",
    *SPATIAL_MECHANISMS,
)


class ContactModel(_Strict):
    """One contact family: a polyline of contact points with their normals (docs/conventions.md
    §1)."""

    name: str = Field(min_length=1, description="family name, used in reports")
    points: list[Vec2] = Field(
        min_length=2, description="polyline through the contact points, task units"
    )
    normal: Direction | None = Field(
        None, description="one effector-outward normal for all points (n.v > 0)"
    )
    normals: list[Direction] | None = Field(None, description="one normal per point")
    samples: int = Field(200, ge=10, le=100_000, description="resampled constraints")
    start_deg: float | None = Field(
        None, description="angular mechanisms: t (deg) at which points[0] is contacted"
    )
    start: float | None = Field(
        None, description="other mechanisms: t at which points[0] is contacted"
    )

    _check_normal = field_validator("normal")(_direction)

    @field_validator("normals")
    @classmethod
    def _check_normals(cls, value):
        return None if value is None else [_direction(n) for n in value]


class GraspStabilityModel(_Strict):
    """The grasp-stability study of thesis §7.2 (Fig. 23-26), dimensionless as there.

    A two-fingered gripper with a flat palm (y = 0, from -palm_half_width to
    +palm_half_width) grasps a disk resting on the palm at lateral position x. The task's
    mechanism drives the right finger; the left finger is its mirror image about x = 0.
    The right finger's contact constraints follow the thesis's three rules: at the central
    grasp it touches the disk at ``central_contact_deg`` (angle about the disk's centre,
    from +x); a disk displaced towards it (x > 0) is touched nearer the equator, where the
    finger pushes it back easily; a disk displaced away (x < 0) higher up, where pushing
    it further away is hard: the contact angle is central_contact_deg - contact_slope_deg x.
    """

    disk_radius: PositiveLength = Field(0.5, description="disk radius (diameter 1 in §7.2)")
    palm_half_width: PositiveLength = Field(1.0, description="palm radius (1 in §7.2)")
    finger_stiffness: PositiveLength = Field(1.0, description="k_f of eq. (16)")
    stall_torque: PositiveLength = Field(1.0, description="tau_m of eq. (16)")
    central_contact_deg: float = Field(30.0, gt=0, lt=90)
    contact_slope_deg: float = Field(60.0, description="deg of contact angle per unit x")
    displacement: PositiveLength = Field(0.25, description="disk positions x in [-d, d]")
    samples: int = Field(200, ge=10, le=100_000)
    start_deg: float = Field(0.0, description="t at which the disk at x = -d is touched")


GENERATED_STABILITY_FAMILY = "grasp-stability"

EXPORT_FORMATS = PLANAR_FORMATS  # the registry's: shapecli/formats.py


class PartModel(_Strict):
    """How the working profile becomes a part (a plate), all lengths in task units."""

    thickness: PositiveLength = Field(5.0, description="extrusion depth of the plate")
    back_offset: PositiveLength = Field(
        4.0, description="width of the plate behind the working edge (offset along -n)"
    )
    hub_radius: float = Field(
        6.0, ge=0, le=MAX_COORDINATE, description="revolute: hub round the joint (0: none)"
    )
    bore_diameter: float = Field(
        4.0, ge=0, le=MAX_COORDINATE, description="revolute: bore at the joint (0: none)"
    )
    flange_length: float = Field(
        10.0,
        ge=0,
        le=MAX_COORDINATE,
        description="other mechanisms: mounting tab behind the plate's middle (0: none)",
    )
    flange_width: PositiveLength = Field(8.0, description="width of the mounting tab")


class ExportModel(_Strict):
    """Which files `shapecli synth` writes beside design.json, and the part they show."""

    formats: list[Literal["svg", "dxf", "stl", "3mf", "step", "glb"]] = Field(
        default_factory=list,
        description="export formats (glb: the whole gripper as a glTF scene, in metres)",
    )
    part: PartModel = Field(default_factory=PartModel)
    annotate: bool = Field(
        False, description="SVG: mark where each family's contacts are made (not for cutting)"
    )


class TaskModel(_Strict):
    """A shapecli task file."""

    name: str = Field(
        pattern=r"^[A-Za-z0-9][A-Za-z0-9._-]*$",
        description="task name, used for output file names",
    )
    units: Literal["mm", "in"] = "mm"
    mechanism: MechanismModel
    contacts: list[ContactModel] = Field(default_factory=list)
    grasp_stability: GraspStabilityModel | None = None
    targets: list[TargetModel] = Field(
        default_factory=list, description="grasp targets: objects and the grasps wanted on them"
    )
    gripper: GripperModel | None = Field(
        None, description="the whole gripper: mirrored fingers and the palm"
    )
    hand: HandModel | None = Field(
        None, description="spatial: the MLab Hand's grasps on finger 0 (docs/conventions.md §6)"
    )
    export: ExportModel = Field(default_factory=ExportModel)
    simulation: SimulationModel | None = Field(
        None,
        description=(
            "how the grasps are tested: the holding analysis of synth, check and the "
            "search, and `shapecli simulate` (kept in design.json)"
        ),
    )
    min_radius: PositiveLength | None = Field(
        None,
        description="the smallest concave radius of curvature the working profile (a "
        "hand's surface) and the part's outline may have, task units: the radius of the "
        "cutter or nozzle that makes the part (inside corners where the part's pieces "
        "meet are filleted by it and only reported); none: curvature is reported only",
    )
    search: SearchSettingsModel | None = Field(
        None, description="how `shapecli synth` judges the candidates of a design search"
    )


# ----------------------------------------------------------------------------- loading


# ----------------------------------------------------------------------------- resolving
