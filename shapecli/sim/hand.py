"""The MLab Hand's grasps in MuJoCo (thesis §8).

Each finger is the design's solid cut into convex pieces the way it is built: the slab
(the working surface thickened inwards) cell by cell of a grid over the outline (each
cell the hull of its four front and four back corners, ``HAND_SIM_GRID``: its face is the
surface's chords), and the web with the hub (one convex hull by
construction). The three fingers turn on their joints at 0, 120 and 240 deg about the
palm's axis, each driven from one motor's shaft through a spring (each stops at its own
first contact, as the lying cylinders and the pinch need), on the palm disk; each has the
exported solid's mass and inertia (:class:`HandFinger`). Fingers and the palm touch
objects, not each other.

Per object (the sampled ones of each grasp, as the checks closed finger 0 on them, in W):
close under the stall torque until at rest, finger 0's settled contact against its plan,
then gravity in six directions and pushes in the palm's plane (:class:`Grasp`). A user's
mesh object (a ``type: mesh`` grasp) is a free body of its convex pieces
(:func:`~shapecli.sim.convex_pieces.mesh_convex_pieces`) with its solid's inertia, its size
its farthest vertex from its centroid.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.stops import TravelStop, hand_stop
from shapecli.design.file import DesignFile, as_design_file
from shapecli.design.part import design_mechanism_of
from shapecli.design.records import ContactRecord
from shapecli.geometry.finger_solid import back_offsets, finger_solid
from shapecli.geometry.se3 import rz
from shapecli.sim.convex_pieces import mesh_convex_pieces
from shapecli.sim.drive import (
    add_finger_joint,
    add_finger_piece,
    add_spring_drive,
    close,
    exclude_pairs,
    motor_damping,
    set_inertial,
    solid_inertial,
)
from shapecli.sim.protocol import (
    Grasp,
    GraspRun,
    across,
    finger_contacts,
    first_touches,
    grasp_tests,
    object_frame_error,
    offset_from_plan,
    other_geom,
    phase,
    placed_object,
    placed_overlap,
    settle,
)
from shapecli.sim.world import (
    OBJECT_RGBA,
    PALM_RGBA,
    SimSettings,
    contact_params,
    metres_per_unit,
    new_spec,
)

__all__ = [
    "HAND_SIM_GRID",
    "HandFinger",
    "finger_pieces",
    "fingers_meet",
    "hand_finger",
    "hand_objects",
    "hand_spec",
    "hand_torque",
    "mesh_item",
    "simulate_hand_object",
]

# slab cells across x along; on the MLab finger a cell's face lies at most 4.4e-3 in behind
# the working surface (the knuckle), never in front of it
HAND_SIM_GRID = (13, 61)
SPRING_STRETCH = 0.5  # rad: the springs' stretch at stall (tau_m / k_f)


def finger_pieces(design: DesignFile | dict, grid=HAND_SIM_GRID) -> list[np.ndarray]:
    """Finger 0's convex pieces (each a point set, task units, W at t = 0): the slab's
    cells and the web with the hub."""
    design = as_design_file(design)
    surface = design.surface
    part = design.hand.part
    thickness = part.thickness
    front, normals = surface.grid(*grid)
    back = front - back_offsets(surface, front, thickness)[..., None] * normals
    pieces = []
    ny, nz = grid
    for i in range(ny - 1):
        for j in range(nz - 1):
            cell = (slice(i, i + 2), slice(j, j + 2))
            pieces.append(np.concatenate([front[cell].reshape(-1, 3), back[cell].reshape(-1, 3)]))
    point, axis = design.mechanism.point, design.mechanism.axis
    axis = axis / np.linalg.norm(axis)
    width = surface.outline[1] - surface.outline[0]
    r = part.hub_radius
    e1 = np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    a = np.linspace(0.0, 2 * math.pi, 32, endpoint=False)
    ring = r * (np.cos(a)[:, None] * e1 + np.sin(a)[:, None] * e2)
    ends = [point + s * 0.5 * width * axis for s in (-1.0, 1.0)]
    row = min(3, grid[1] - 1)
    rim = np.concatenate([front[1:-1, row], back[1:-1, row]])
    pieces.append(np.concatenate([rim, ends[0] + ring, ends[1] + ring]))
    return pieces


@dataclass(frozen=True)
class HandFinger:
    """Finger 0's solid as exported (:func:`~shapecli.geometry.finger_solid.finger_solid`):
    vertices in task units, W at t = 0, and triangles; the solid itself (manifold3d)."""

    vertices: np.ndarray
    faces: np.ndarray
    solid: object


_FINGERS: dict = {}  # a few designs' fingers by their digest: hand_spec runs once per object


def hand_finger(design: DesignFile | dict) -> HandFinger:
    """The design's :class:`HandFinger` (built once per design and process)."""
    design = as_design_file(design)
    key = hashlib.sha256(
        json.dumps([design.data.get(k) for k in ("surface", "mechanism", "hand")]).encode()
    ).hexdigest()
    if key not in _FINGERS:
        solid = finger_solid(
            design.surface, design.mechanism.spec, design.hand.part.spec, tol.FINGER_MESH_GRID
        )
        mesh = solid.to_mesh()
        if len(_FINGERS) >= 4:
            _FINGERS.pop(next(iter(_FINGERS)))
        _FINGERS[key] = HandFinger(
            np.asarray(mesh.vert_properties[:, :3], dtype=float),
            np.asarray(mesh.tri_verts, dtype=np.int64),
            solid,
        )
    return _FINGERS[key]


def fingers_meet(design: DesignFile | dict) -> TravelStop | None:
    """Where the hand's fingers, closed together, first meet (or finger 0 first enters
    the palm disk: never on the MLab Hand, whose fingers' roots cross its rim over the
    whole travel): :func:`~shapecli.checks.stops.hand_stop`. Not a joint stop: the
    fingers are sprung apart, and one held open by an object lets the others close on
    (the pinch's finger 0 plans to reach past where the three meet)."""
    design = as_design_file(design)
    solid = hand_finger(design).solid
    return hand_stop(solid, design_mechanism_of(design), design.hand.spec, design.size)


def hand_objects(
    design: DesignFile | dict, which: str = "sampled", cache_dir=None, pieces: bool = True
) -> list[dict]:
    """The objects to close on, in W, one per object of each grasp: spheres, upright and
    lying cylinders (as the checks made them for finger 0), the pinch's prisms (finger
    1's, turned to W) and the user's mesh objects (:func:`mesh_item`), with finger 0's
    planned contact where finger 0 makes one. A cylinder is long enough that every finger
    meets its side where planned, not an end: fingers 1 and 2 meet a lying one ~2.4 in
    along its axis from the palm's centre. ``cache_dir``: where a non-convex mesh's
    convex pieces are cached (:func:`~shapecli.sim.convex_pieces.cache_folder`);
    ``pieces`` False: a mesh object without them (its place and size only, no CoACD)."""
    design = as_design_file(design)
    out = []
    reach = _cylinder_reach(design)
    made: dict = {}  # a mesh grasp's convex pieces, made once per family
    for c in design.contacts:
        pinch = c.kind == "prism"
        if c.per_finger and not pinch and c.finger != 0:
            continue  # fingers 1 and 2's view of the same object
        if pinch and c.finger != 1:
            continue
        if which == "sampled" and not c.sampled:
            continue
        turn = rz(2 * math.pi * c.finger / 3) if pinch else np.eye(3)
        row = {
            "target": c.target,
            "family": c.family,
            "kind": c.kind,
            "center": (turn @ c.center).tolist(),
            "radius": c.radius,
            "planned": None if pinch else c.planned_point.tolist(),
        }
        if c.axis is not None:
            row["axis"] = c.axis.tolist()
        if c.kind == "cylinder":
            row["half_length"] = max(CYLINDER_HALF_LENGTH, reach[_object_key(c)])
        if pinch:
            row["half_sizes"] = c.half_sizes.tolist()
            row["box_axes"] = (turn @ c.box_axes).tolist()
            row["radius"] = float(min(c.half_sizes))
        if c.kind == "mesh":
            if pieces and c.family not in made:
                made[c.family] = mesh_convex_pieces(design.meshes[c.family], cache_dir=cache_dir)
            row.update(mesh_item(design, c, made.get(c.family)))
        out.append(row)
    return out


def mesh_item(design: DesignFile, c: ContactRecord, pieces) -> dict:
    """A mesh contact row's object as :func:`hand_objects` gives it: ``center`` its solid's
    centroid in W (the body's origin), ``radius`` its size (its farthest vertex from the
    centroid: an icosphere's is its sphere's radius, an outline's size is measured the
    same way), and ``mesh``: the instance's triangles and convex pieces (``pieces``, the
    grasp's :class:`~shapecli.sim.convex_pieces.MeshPieces` at scale 1 in finger 0's
    frame, scaled and lifted as the check placed the instance; None: none) about the
    centroid, its file, scale and lift, how the pieces were made."""
    spec = c.spec
    scale, lift = float(spec["scale"]), float(spec["lift"])
    mesh = design.mesh_object(c, world=True)
    centre = mesh.centroid
    turn = rz(2 * math.pi * c.finger / 3)  # finger 0's rows: the identity
    placed = [
        (scale * p + [0.0, 0.0, lift]) @ turn.T - centre
        for p in (() if pieces is None else pieces.pieces)
    ]
    size = float(np.max(np.linalg.norm(mesh.vertices - centre, axis=1)))
    return {
        "center": centre.tolist(),
        "radius": size,
        "mesh": {
            "file": str(spec.get("mesh") or ""),
            "scale": scale,
            "lift": lift,
            "vertices": mesh.vertices - centre,
            "faces": np.asarray(mesh.faces),
            "pieces": placed,
            "method": None if pieces is None else pieces.method,
        },
    }


def _object_key(c: ContactRecord) -> tuple:
    """One object of a grasp, whichever finger's view of it ``c`` is."""
    return c.target, c.strip, c.radius, float(c.center[2])


def _cylinder_reach(design: DesignFile) -> dict:
    """Per cylinder: how far along its axis its planned contacts reach from its centre
    (every finger's), plus the finger's width (its side then ends clear of the cylinder's
    ends)."""
    outline = design.surface.outline
    width = float(outline[1] - outline[0])
    reach: dict = {}
    for c in design.contacts:
        if c.kind != "cylinder" or c.planned_point is None:
            continue
        far = abs(float((c.planned_point - c.center) @ c.axis)) + width
        key = _object_key(c)
        reach[key] = max(reach.get(key, 0.0), far)
    return reach


def hand_torque(design: DesignFile, obj: dict | None, settings: SimSettings) -> float:
    """The motor's stall torque (N m): the settings' stall torque, or their grip force at
    ``obj``'s centre's distance from finger 0's joint (1 N m without an object)."""
    if not math.isnan(settings.stall_torque):
        return settings.stall_torque
    if obj is None:
        return 1.0
    point = design.mechanism.point
    lever = float(np.linalg.norm(np.asarray(obj["center"]) - point)) * metres_per_unit(design.units)
    return settings.grip_force * lever


def hand_spec(design: DesignFile | dict, obj: dict | None, settings: SimSettings, torque: float):
    """The hand, with ``obj`` (if any) free where the checks put it."""
    import mujoco

    design = as_design_file(design)
    s = metres_per_unit(design.units)
    spec = new_spec(settings)
    hand = design.hand
    palm_r, palm_th = hand.palm_radius, hand.part.palm_thickness
    root = spec.worldbody.add_body(name="palm")
    root.add_geom(
        name="palm",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        pos=[0.0, 0.0, -0.5 * palm_th * s],
        size=[palm_r * s, 0.5 * palm_th * s],
        rgba=list(PALM_RGBA),
        friction=[settings.palm, 0.005, 0.0001],
        priority=1,
        **contact_params(settings),
    )
    point, axis = design.mechanism.point, design.mechanism.axis
    axis = axis / np.linalg.norm(axis)
    lo, hi = np.radians(design.mechanism.travel_deg)
    damping = motor_damping(torque, hi - lo, settings)
    pieces = finger_pieces(design)
    fingers = hand.fingers
    solid = hand_finger(design)
    for k in range(fingers):
        R = rz(2 * math.pi * k / 3)
        c = R @ point
        body = root.add_body(name=f"finger{k}", pos=(c * s).tolist())
        add_finger_joint(body, f"finger{k}.joint", True, R @ axis, (lo, hi), damping, settings)
        verts = (solid.vertices @ R.T - c) * s
        set_inertial(body, *solid_inertial(verts, solid.faces, settings.density))
        for j, piece in enumerate(pieces):
            add_finger_piece(spec, body, f"finger{k}.piece{j}", ((piece @ R.T) - c) * s, settings)
    stiffness = (
        abs(torque) / SPRING_STRETCH if math.isnan(settings.stiffness) else settings.stiffness
    )
    exclude_pairs(spec, ["palm", *(f"finger{k}" for k in range(fingers))])
    add_spring_drive(spec, (lo, hi), fingers, torque, stiffness, damping, settings, root)
    if obj is not None:
        _add_object(spec, obj, s, settings)
    return spec


def _add_object(spec, obj: dict, s: float, settings: SimSettings) -> None:
    import mujoco

    body = spec.worldbody.add_body(name="object", pos=(np.asarray(obj["center"]) * s).tolist())
    body.add_freejoint()
    common = {
        "name": "object",
        "mass": settings.object_mass,
        "rgba": list(OBJECT_RGBA),
        "friction": [settings.friction, 0.005, 0.0001],
        **contact_params(settings),
    }
    r = float(obj["radius"]) * s
    if obj["kind"] == "sphere":
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r], **common)
    elif obj["kind"] == "cylinder":
        quat = np.zeros(4)
        mujoco.mju_quatZ2Vec(quat, np.asarray(obj["axis"], dtype=float))
        half = float(obj.get("half_length", CYLINDER_HALF_LENGTH)) * s
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[r, half], quat=quat, **common)
    elif obj["kind"] == "mesh":
        _add_mesh_pieces(spec, body, obj, s, common, settings)
    else:
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.asarray(obj["box_axes"], dtype=float).ravel())
        half = (np.asarray(obj["half_sizes"], dtype=float) * s).tolist()
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=half, quat=quat, **common)


def _add_mesh_pieces(spec, body, obj: dict, s: float, common: dict, settings) -> None:
    """A mesh object's convex pieces on its ``body`` (at its centroid, turned by the item's
    ``turn_deg``), mesh geoms ``object``, ``object.piece1``, ...; the body's mass the
    settings' object mass, its centre of mass and inertia the mesh's solid's (not the
    pieces' hulls', which overlap and may fill a concavity)."""
    import mujoco

    mesh = obj["mesh"]
    turn = math.radians(float(obj.get("turn_deg", 0.0)))
    if turn:
        body.quat = [math.cos(0.5 * turn), 0.0, 0.0, math.sin(0.5 * turn)]
    geom = {k: v for k, v in common.items() if k not in ("name", "mass")}
    for k, piece in enumerate(mesh["pieces"]):
        name = "object" if k == 0 else f"object.piece{k}"
        spec.add_mesh(name=f"{name}.mesh", uservert=(np.asarray(piece) * s).ravel().tolist())
        body.add_geom(name=name, type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"{name}.mesh", **geom)
    mass, centre, inertia = solid_inertial(np.asarray(mesh["vertices"]) * s, mesh["faces"], 1.0)
    share = settings.object_mass / mass
    set_inertial(body, settings.object_mass, centre, share * inertia)


CYLINDER_HALF_LENGTH = 1.5  # task units: a cylinder's least half length (an upright one's)


def simulate_hand_object(
    design: DesignFile | dict, obj: dict, settings: SimSettings, watch=None
) -> GraspRun:
    """Close the hand on one object, finger 0's settled contact against its plan, then
    the gravity and push tests."""
    import mujoco

    design = as_design_file(design)
    s = metres_per_unit(design.units)
    torque = hand_torque(design, obj, settings)
    model = hand_spec(design, placed_object(obj, settings), settings, torque).compile()
    data = mujoco.MjData(model)
    lo = math.radians(design.mechanism.travel_deg[0])
    fingers = design.hand.fingers
    for name in ["motor.joint", *(f"finger{k}.joint" for k in range(fingers))]:
        data.qpos[model.jnt_qposadr[model.joint(name).id]] = lo
    mujoco.mj_forward(model, data)
    body, geom = model.body("object").id, model.geom("object").id
    r = float(obj["radius"])
    shape = f"{obj['kind']} r" if obj["kind"] != "prism" else "prism half side"
    mesh = obj.get("mesh")
    if mesh is not None:
        shape = "mesh size"
    blocker, depth = placed_overlap(model, data, geom)
    if depth > tol.SIM_PLACED_OVERLAP_REL * r * s:  # e.g. a turned long cylinder in the open hand
        run = GraspRun(obj["target"], r, [None] * fingers, math.nan, False, math.nan, math.nan)
        run.shape, run.placed_overlap = shape, (blocker, depth / s)
        _name_mesh(run, mesh)
        return run
    close(model, data)
    bodies = [model.body(f"finger{k}").id for k in range(fingers)]
    phase(watch, "closing")
    size = None if mesh is None else r * s  # a mesh's pieces: the whole object's size
    first = first_touches(model, data, bodies, geom, settings, watch, dims=3, size=size)[0]
    settle(model, data, body, r * s, settings, watch)
    points, _, normal = finger_contacts(model, data, bodies, geom)
    touching = [b for b in bodies if points[b] is not None]
    error = on_object = first_error = math.nan
    p0 = points[bodies[0]]
    axis = obj.get("axis") if obj["kind"] == "cylinder" else None  # a line contact: across it
    if obj["planned"] is not None and p0 is not None:
        found = _contact_3d(model, data, bodies[0], geom) / s
        error = across(found - np.asarray(obj["planned"]), axis) / r
        # a mesh object's own frame turns with its body (seen from it, as an outline's)
        turn = None if mesh is None else data.xmat[body].reshape(3, 3)
        on_object = object_frame_error(
            [found], data.xpos[body] / s, [obj["planned"]], obj["center"], r, axis, turn
        )
    if obj["planned"] is not None and first is not None:
        first_error = across(first / s - np.asarray(obj["planned"]), axis) / r
    closed = len(touching) >= 2
    run = GraspRun(
        obj["target"],
        r,
        [None if points[b] is None else (points[b] / s).tolist() for b in bodies],
        error,
        closed,
        settings.object_mass * settings.gravity / normal if normal > 0 else math.inf,
        first_error,
        shape,
    )
    run.settled_offset = offset_from_plan(data.xpos[body] / s, obj["center"], r)
    run.settled_contact_error_object = on_object
    _name_mesh(run, mesh)
    if not closed:
        return run
    grasp_tests(run, Grasp(model, data, touching, body, geom, s, r), settings, watch)
    return run


def _name_mesh(run: GraspRun, mesh: dict | None) -> None:
    """A mesh object's row: named by its scale ("mesh scale 1.12"; its grasp is the row's
    target), with its file, scale, lift and pieces."""
    if mesh is None:
        return
    run.label = f"mesh scale {mesh['scale']:.4g}"
    run.mesh = {
        "file": mesh["file"],
        "scale": mesh["scale"],
        "lift": mesh["lift"],
        "pieces": len(mesh["pieces"]),
        "method": mesh["method"],
    }


def _contact_3d(model, data, body: int, geom: int) -> np.ndarray:
    """The force-weighted mean point (m, 3D) where finger ``body`` touches the object."""
    import mujoco

    total, weight, force = np.zeros(3), 0.0, np.zeros(6)
    obj = int(model.geom_bodyid[geom])
    for i in range(data.ncon):
        con = data.contact[i]
        other = other_geom(model, con, obj)
        if other is None or int(model.geom_bodyid[other]) != body:
            continue
        mujoco.mj_contactForce(model, data, i, force)
        w = abs(float(force[0])) + 1e-12
        total += w * np.asarray(con.pos, dtype=float)
        weight += w
    return total / weight
