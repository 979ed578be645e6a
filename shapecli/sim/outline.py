"""A planar gripper's object of the user's own outline in MuJoCo (thesis §7.2's physics
check, on any planar object, not only a disk).

The outline is extruded across the plate, as the disk is (the same share of the plate's
thickness, centred on it), and cut into convex pieces (:mod:`shapecli.geometry.convex`:
MuJoCo collides a mesh by its hull, so the pieces are the outline exactly). They are the
mesh geoms of one free body at the outline's area centroid: ``object``,
``object.piece1``, ... The object's mass is split between the pieces by their area:
uniform over the extruded polygon, so the body's inertia that MuJoCo sums from the
pieces (each convex mesh's own) is the extruded polygon's.

An outline may turn in the grasp, so where the fingers touch it is measured in its own
frame (:func:`object_rotation`): the body's turn about z since it was placed, and the
placement's own turn (``turn_deg``), against where the plan touches the planned object.
Its size for the protocol's relative measures (the settled contact error, the offsets,
a hold's half-size bound) is the outline's :attr:`~shapecli.targets.objects.Outline.size`,
the largest distance of a vertex from the centroid (a disk's radius).
"""

from __future__ import annotations

import math

import numpy as np

from shapecli import tolerances as tol
from shapecli.geometry.convex import convex_pieces
from shapecli.geometry.polygon import centroid, signed_area
from shapecli.sim.world import OBJECT_RGBA, SimSettings, contact_params
from shapecli.targets.objects import Outline

__all__ = ["add_outline_object", "object_rotation", "outline_item", "turned_outline"]


def outline_item(target: str, shape: Outline, planned: list) -> dict:
    """A simulation item of an outline object: its vertices (task units, W), centroid as
    ``center``, size as ``radius`` (the protocol's unit of length), label and the planned
    contacts (finger 0's, finger 1's)."""
    return {
        "target": target,
        "shape": "outline",
        "label": shape.label,
        "vertices": shape.vertices.tolist(),
        "center": shape.center.tolist(),
        "radius": shape.size,
        "planned": [np.asarray(p, dtype=float).tolist() for p in planned],
    }


def turned_outline(item: dict, shift: float, turn_deg: float) -> dict:
    """The outline item moved ``shift`` (task units) along x and turned ``turn_deg`` about
    its centroid (a placement error), with ``turn_deg`` recorded: its own frame is then
    the planned object's turned by it."""
    placed = dict(item)
    v = np.asarray(item["vertices"], dtype=float)
    c = centroid(v)
    a = math.radians(turn_deg)
    rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    v = (v - c) @ rot.T + c + np.array([shift, 0.0])
    placed["vertices"] = v.tolist()
    placed["center"] = centroid(v).tolist()
    placed["turn_deg"] = float(item.get("turn_deg", 0.0)) + float(turn_deg)
    return placed


def add_outline_object(
    spec, item: dict, metres: float, plate: float, share: float, settings: SimSettings
):
    """The outline of ``item`` as a free body ``object`` at its centroid, the plate's
    mid-plane (``plate``: the plate's thickness, m), its convex pieces extruded to
    ``share`` of the plate, each a mesh geom of mass ``settings.object_mass`` x its share
    of the area."""
    import mujoco

    v = np.asarray(item["vertices"], dtype=float)
    c = centroid(v)
    obj = spec.worldbody.add_body(name="object", pos=[c[0] * metres, c[1] * metres, 0.5 * plate])
    obj.add_freejoint()
    extent = float(np.max(np.ptp(v, axis=0)))
    pieces = [
        p
        for p in convex_pieces([v])
        if abs(float(signed_area(p))) >= tol.SIM_PIECE_AREA_REL * extent**2  # no slivers
    ]
    areas = [abs(float(signed_area(p))) for p in pieces]
    total = sum(areas)
    half = 0.5 * share * plate
    for k, (piece, area) in enumerate(zip(pieces, areas, strict=True)):
        name = "object" if k == 0 else f"object.piece{k}"
        xy = (np.asarray(piece, dtype=float) - c) * metres
        n = len(xy)
        verts = np.concatenate([np.c_[xy, np.full(n, -half)], np.c_[xy, np.full(n, half)]])
        spec.add_mesh(name=f"{name}.mesh", uservert=verts.ravel().tolist())
        obj.add_geom(
            name=name,
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=f"{name}.mesh",
            mass=settings.object_mass * area / total,
            rgba=list(OBJECT_RGBA),
            friction=[settings.friction, 0.005, 0.0001],
            **contact_params(settings),
        )
    return spec


def object_rotation(data, body: int, item: dict) -> np.ndarray:
    """The outline's turn (2 x 2) from the planned object's frame to its simulated one:
    the body's turn about z since it was placed (its orientation's yaw, from
    ``data.xmat``) after the placement's ``turn_deg``."""
    m = np.asarray(data.xmat[body], dtype=float).reshape(3, 3)
    a = math.atan2(m[1, 0], m[0, 0]) + math.radians(float(item.get("turn_deg", 0.0)))
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
