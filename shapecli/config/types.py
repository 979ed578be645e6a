"""Field types and the strict base model shared by every task-file section (docs/conventions.md §3).

A module of its own so that every section's models (models.py, hand.py, targets.py,
simulation.py) share the same rules: unknown keys are errors, NaN/inf rejected, coordinates
bounded.
"""

from __future__ import annotations

import math
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator
from pydantic_core import PydanticCustomError

from shapecli import tolerances as tol
from shapecli.config.plain import NotAsWritten, plain_problem

__all__ = [
    "MAX_COORDINATE",
    "ContactCone",
    "Coordinate",
    "Direction",
    "PositiveLength",
    "ContactCurvatureModel",
    "Span",
    "Vec2",
    "Strict",
    "direction",
]


class Strict(BaseModel):
    """Unknown keys are errors, NaN/inf rejected, and numbers and switches taken only as
    written (a quoted number or a 1 for true is reported: :mod:`shapecli.config.plain`)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=False)

    @model_validator(mode="before")
    @classmethod
    def _as_written(cls, value):
        # a value not as written is swapped for a NotAsWritten, which fails its field's
        # validation where it is (its message then reported): the mapping's other keys are
        # still checked, each error at its own line
        if not isinstance(value, dict):
            return value
        out = value
        for key, given in value.items():
            field = cls.model_fields.get(key) if isinstance(key, str) else None
            problem = None if field is None else plain_problem(field.annotation, given)
            if problem:
                out = dict(out) if out is value else out
                out[key] = NotAsWritten.put(given, *problem)
        return out


def direction(value: tuple[float, float] | None) -> tuple[float, float] | None:
    """A nonzero direction, returned as a unit vector (scaled first, so no overflow)."""
    if value is None:  # optional directions (`normal:` left empty)
        return value
    big = max(abs(value[0]), abs(value[1]))
    if not big > 0 or math.hypot(*value) <= tol.NORMAL_MIN_NORM:
        raise PydanticCustomError("zero_vector", "zero vector; expected a direction like [0, 1]")
    x, y = value[0] / big, value[1] / big
    norm = math.hypot(x, y)
    return (x / norm, y / norm)


# Lengths beyond a kilometre in mm (1e9 units) are typos or junk, and squaring them would
# overflow float64 in the geometry; within it every computation keeps ~1e-7 relative
# precision to spare.
MAX_COORDINATE = 1e9
Coordinate = Annotated[float, Field(ge=-MAX_COORDINATE, le=MAX_COORDINATE)]
Vec2 = tuple[Coordinate, Coordinate]
Direction = Annotated[
    tuple[float, float], Field(description="a direction [dx, dy]; need not be unit length")
]
Span = Annotated[tuple[Coordinate, Coordinate], Field(description="[min, max]")]
PositiveLength = Annotated[float, Field(gt=0, le=MAX_COORDINATE)]
NormalOffset = Annotated[float, Field(ge=-90.0, le=90.0)]


class ContactCurvatureModel(Strict):
    """The finger's curvature at each planned contact, bounded or exact (thesis §9.2).

    A curvature constraint beside the tangent one: at every sampled sphere's (disk's)
    planned contact the working surface (profile) is hollow, in its most hollow direction,
    at most ``max_rel`` times the object's curvature 1 / r (so that an object meant to be
    touched at a point is not cradled), and/or exactly ``equals`` (1 / length, within 5 % of
    the object's curvature: a flat pad 0). ``curvature: K`` alone is ``{equals: K}``."""

    max_rel: float | None = Field(
        None,
        ge=0.0,
        le=1000.0,
        description="the finger's hollow curvature at each planned contact over the "
        "object's, at most: below 1 the object is touched at a point (1: the finger may "
        "osculate it; 0: no hollow at the contacts)",
    )
    equals: float | None = Field(
        None,
        ge=-1.0e6,
        le=1.0e6,
        description="the finger's hollow curvature at each planned contact, exactly (1 / the "
        "task's length unit; 0: flat, negative: convex towards the object), within 5 % of "
        "the object's curvature",
    )

    @model_validator(mode="before")
    @classmethod
    def _number_is_equals(cls, value):
        plain = isinstance(value, int | float) and not isinstance(value, bool)
        if plain:
            return {"equals": value}
        if not isinstance(value, dict | ContactCurvatureModel):
            raise PydanticCustomError(
                "curvature_form",
                "expected a number (the finger's exact hollow curvature, 1 / length) or "
                "{max_rel: K} and/or {equals: K}",
            )
        return value

    @model_validator(mode="after")
    def _one_given(self):
        if self.max_rel is None and self.equals is None:
            raise PydanticCustomError(
                "curvature_empty",
                "a curvature constraint needs max_rel (a bound relative to the object's) or "
                "equals (an exact curvature, 1 / length); expected one of them",
            )
        return self


class ContactCone(Strict):
    """A contact given as a cone instead of an exact normal (thesis §9.2: "replacing the
    imposed contact normals by friction cones"): the contact may move on the object so
    that its normal turns by ``normal_offset_deg`` from the stated one, within
    ``normal_tolerance_deg`` (or atan ``friction``) of it; ``normal_offset_deg: {search:
    auto}`` lets the design search choose it within the cone."""

    normal_tolerance_deg: float | None = Field(
        None, gt=0.0, lt=90.0, description="the contact's cone: its half-angle about the normal"
    )
    friction: float | None = Field(
        None,
        gt=0.0,
        description=(
            "the contact's cone as a friction coefficient (atan friction): the normal's freedom "
            "only; the holding analysis and simulate use the simulation section's friction"
        ),
    )
    normal_offset_deg: NormalOffset | tuple[NormalOffset, ...] = Field(
        0.0,
        description="the normal turned by this (counter-clockwise, -90 .. 90 deg) from the "
        "stated one, within the cone; a list (disk_scale, disk_pose, sphere grasps): from "
        "the smallest disk or sphere (a disk_pose: its first position) to the largest (its "
        "last), evenly spaced, linear between; {search: auto} (or a list of them): the "
        "search chooses it in the cone",
    )

    @field_validator("normal_offset_deg")
    @classmethod
    def _two_or_more(cls, value):
        if isinstance(value, tuple) and len(value) < 2:
            raise PydanticCustomError(
                "offset_list_short",
                "a list of normal offsets runs along the family, from its smallest object "
                "(or first place) to its largest (or last); expected at least two values "
                "(or one number)",
            )
        return value
