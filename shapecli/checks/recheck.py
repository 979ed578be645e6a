"""Re-check a design from its design.json alone (docs/conventions.md §4: "so the check can be
re-run by anyone"), planar or hand.

A planar file holds the mechanism, the profile with its segments and every object instance
with its planned contact; the same first-contact simulation as ``synth``'s is run again
(:func:`shapecli.checks.grasp.check_objects`). A hand file holds finger 0's joint
(``mechanism``), the working surface as its spline
(``surface``: knots, coefficients, outline, taper) and every object instance of every grasp
with its planned contact (``targets``; spheres, upright cylinders, pinched prisms in finger
0's frame). From these alone the same first-contact simulation as ``synth``'s
(:func:`shapecli.checks.hand.first_contact_checks`) is run again.
"""

from __future__ import annotations

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.body import finger_body
from shapecli.checks.grasp import GripperGeometry, ObjectCheck, check_objects
from shapecli.checks.hand import HandSetting, first_contact_checks
from shapecli.geometry.surface import HeightSurface
from shapecli.targets.mlab_hand import BoxObjects, RoundObjects
from shapecli.targets.objects import ObjectInstance

__all__ = ["check_design_file", "check_hand_design_file"]


def _objects(targets: list) -> list:
    """RoundObjects / BoxObjects per strip from the file's object instances."""

    out = []
    for target in targets:
        objs = target["objects"]
        if not objs:
            continue

        def col(key, objs=objs):
            return np.asarray([o[key] for o in objs], dtype=float)

        sampled = np.asarray([bool(o["sampled"]) for o in objs])
        grasp = objs[0]["grasp"]
        kind = objs[0]["type"]
        if kind == "prism":
            out.append(
                BoxObjects(
                    target["name"],
                    grasp,
                    int(objs[0]["finger"]),
                    col("side"),
                    col("center"),
                    col("half_sizes"),
                    col("box_axes"),
                    col("planned_point"),
                    col("planned_normal"),
                    sampled,
                )
            )
        else:
            out.append(
                RoundObjects(
                    target["name"],
                    grasp,
                    col("center"),
                    col("radius"),
                    col("planned_point"),
                    col("planned_normal"),
                    sampled,
                    col("axis") if kind == "cylinder" else None,
                    finger=int(objs[0].get("finger", 0)),
                )
            )
    return out


def check_hand_design_file(design: dict, mechanism) -> list:
    """The first-contact checks (:class:`shapecli.checks.hand.HandObjectCheck`) of a hand
    design, re-run from the file with finger 0's joint ``mechanism`` (built from the file's
    ``mechanism`` section).

    Raises
    ------
    KeyError, TypeError, ValueError
        The dict is not a shapecli hand design (the CLI reports it as a bad file).
    """
    size = design.get("size")
    if size is None:  # files before "size" was written: the tolerance it set
        size = design["checks"]["tolerances"]["position_error"] / tol.SURFACE_POSITION_REL
    hand = design["hand"]
    setting = HandSetting(
        mechanism=mechanism,
        size=float(size),
        objects=_objects(design.get("targets", [])),
        fingers=int(hand.get("fingers", 3)),
        units=design.get("units", ""),
    )
    surface = HeightSurface.from_dict(design["surface"])
    body = finger_body(surface, design["mechanism"], hand["part"])
    return first_contact_checks(setting, surface, body)


def check_design_file(design: dict, mechanism) -> list[ObjectCheck]:
    """Re-run the planar first-contact check from a design file's contents alone
    (docs/conventions.md §4): its mechanism (built from the file's section), profile (with its
    segments) and target object instances.

    Raises
    ------
    KeyError, TypeError, ValueError
        The dict is not a shapecli design (the CLI reports it as a bad file).
    """
    points = np.asarray(design["profile"]["points"], dtype=float)
    normals = np.asarray(design["profile"]["normals"], dtype=float)
    segments = design["profile"].get("segments") or [
        {"family": "profile", "start": 0, "stop": len(points)}
    ]
    pieces = [
        (
            seg.get("family") or seg.get("bridge") or "",
            points[seg["start"] : seg["stop"]],
            normals[seg["start"] : seg["stop"]],
        )
        for seg in segments
    ]
    instances = [
        ObjectInstance.from_dict(t["name"], o)
        for t in design.get("targets", [])
        for o in t["objects"]
    ]
    return check_objects(
        mechanism, pieces, instances, GripperGeometry.from_dict(design.get("gripper"))
    )
