"""Re-check a spatial (hand) design from its design.json alone (DESIGN.md §4; issue "Spatial
synthesis", scope 6: "so the check can be re-run by anyone").

The file holds finger 0's joint (``mechanism``), the working surface as its spline
(``surface``: knots, coefficients, outline, taper) and every object instance of every grasp
with its planned contact (``targets``; spheres, upright cylinders, pinched prisms in finger
0's frame). From these alone the same first-contact simulation as ``synth``'s
(:func:`shapecli.synth.hand.first_contact_checks`) is run again.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from shapecli import tolerances as tol

__all__ = ["check_hand_design_file"]


def _surface(data: dict):
    from shapecli.geometry.surface import HeightSurface

    taper = data.get("taper")
    return HeightSurface(
        np.asarray(data["knots_y"], dtype=float),
        np.asarray(data["knots_z"], dtype=float),
        np.asarray(data["coefficients"], dtype=float),
        tuple(float(v) for v in data["outline"]),
        None if taper is None else tuple(float(v) for v in taper),
    )


def _objects(targets: list) -> list:
    """SphereObjects / BoxObjects per strip from the file's object instances."""
    from shapecli.targets.mlab_hand import BoxObjects, SphereObjects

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
                SphereObjects(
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


def check_hand_design_file(design: dict) -> list:
    """The first-contact checks (:class:`shapecli.synth.hand.SphereCheck`) of a hand
    design, re-run from the file.

    Raises
    ------
    KeyError, TypeError, ValueError
        The dict is not a shapecli hand design (the CLI reports it as a bad file).
    """
    from pydantic import TypeAdapter

    from shapecli.checks.body import finger_body
    from shapecli.mechanisms.revolute3d import Revolute3D
    from shapecli.synth.hand import first_contact_checks
    from shapecli.config.hand import Revolute3DModel

    mechanism = Revolute3D.from_model(
        TypeAdapter(Revolute3DModel).validate_python(design["mechanism"])
    )
    size = design.get("size")
    if size is None:  # files before "size" was written: the tolerance it set
        size = design["checks"]["tolerances"]["position_error"] / tol.SURFACE_POSITION_REL
    hand = design["hand"]
    task = SimpleNamespace(
        mechanism=mechanism,
        size=float(size),
        hand=SimpleNamespace(objects=_objects(design.get("targets", []))),
        model=SimpleNamespace(hand=SimpleNamespace(fingers=int(hand.get("fingers", 3)))),
    )
    surface = _surface(design["surface"])
    body = finger_body(surface, design["mechanism"], hand["part"])
    return first_contact_checks(task, surface, body)
