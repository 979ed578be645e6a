"""The tests a simulated grasp goes through (the peers' protocol):
the fingers close on the object until it rests (where each first touched it, while it was
still where placed; where they settle against the plan), then from that grasp gravity in
six directions (DexGraspNet) and pushes in the plane's four (Fit2Form), each held or not.
Shared by the planar gripper (:mod:`shapecli.sim.planar`) and the hand
(:mod:`shapecli.sim.hand`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from shapecli import tolerances as tol
from shapecli.sim.outline import turned_outline
from shapecli.sim.world import SimSettings

__all__ = [
    "DIRECTIONS",
    "Grasp",
    "GraspRun",
    "across",
    "closing_gravity",
    "finger_contacts",
    "first_touches",
    "grasp_tests",
    "object_frame_error",
    "object_size",
    "offset_from_plan",
    "other_geom",
    "phase",
    "placed_object",
    "placed_overlap",
    "settle",
    "step",
]

DIRECTIONS = {"+x": (1, 0, 0), "-x": (-1, 0, 0), "+y": (0, 1, 0), "-y": (0, -1, 0)}
DIRECTIONS |= {"+z": (0, 0, 1), "-z": (0, 0, -1)}
PUSH_SHARE = 0.1  # of a hold the push lasts (Fit2Form: 20 of 200 steps)


@dataclass
class GraspRun:
    """One object's simulation: the settled contacts (task units) of each finger, their
    error from the plan over the object's radius, and per gravity direction whether the
    grasp held, the object's offset from the settled grasp (task units), its creep rate
    (task units/s over the hold's last half) and the deepest penetration (task units).
    ``friction_needed``: the friction that holds the object's weight across the plane
    (gravity along z: the fingers and palm hold it by friction alone, no grasp of a disk
    in the plane is force-closed there) -- its weight over the settled normal forces."""

    target: str
    radius: float
    settled_contacts: list
    settled_contact_error: float
    closed: bool
    friction_needed: float  # to hold the object's weight out of the plane by friction alone
    first_contact_error: float  # where fingers first touched it (still in place): the plan
    shape: str = "disk r"  # what the object is and what its size is
    settled_offset: float = math.nan  # its centre from the planned centre, over its radius
    gravity: dict = field(default_factory=dict)
    pushes: dict = field(default_factory=dict)
    lift: dict | None = None  # a lifted disk: its planned and reached lift, contact error
    # where on the object the fingers settled against where the plan touches it (its own
    # frame: an object the fingers move, e.g. pushed to the centre, is touched as planned)
    settled_contact_error_object: float = math.nan
    # where placed the object overlaps a body (its name and depth, task units): not simulated
    placed_overlap: tuple | None = None
    # an outline object: its vertices and the planned contacts (task units, W), drawn
    outline: dict | None = None
    # the object's name in place of "shape = size" (a mesh object: "mesh scale 1.12")
    label: str | None = None
    # a mesh object: its file, scale, lift and how its convex pieces were made
    mesh: dict | None = None

    @property
    def success(self) -> bool:
        tests = [*self.gravity.values(), *self.pushes.values()]
        return self.closed and all(g["held"] for g in tests)

    def to_dict(self) -> dict:
        g = self.gravity.values()
        return {
            "target": self.target,
            "object": self.label or f"{self.shape} = {self.radius:.4g}",
            "radius": self.radius,
            "finger": 0,
            "success": self.success,
            "settled_contact_error": _finite(self.settled_contact_error),
            "settled_contact_error_object": _finite(self.settled_contact_error_object),
            "first_contact_error": _finite(self.first_contact_error),
            "settled_offset": _finite(self.settled_offset),
            "settled_contacts": [None if c is None else list(c) for c in self.settled_contacts],
            "friction_needed": _finite(self.friction_needed),
            "final_offset": max((x["offset"] for x in g), default=None),
            "creep_rate": max((x["creep_rate"] for x in g), default=None),
            "penetration": max((x["penetration"] for x in g), default=None),
            "gravity": self.gravity,
            "pushes": self.pushes,
            **({} if self.lift is None else {"lift": self.lift}),
            **({} if self.placed_overlap is None else {"placed_overlap": self._overlap()}),
            **({} if self.outline is None else {"outline": self.outline}),
            **({} if self.mesh is None else {"mesh": self.mesh}),
        }

    def _overlap(self) -> dict:
        body, depth = self.placed_overlap
        return {"body": body, "depth": depth}


def _finite(x):
    return x if x is not None and math.isfinite(x) else None


def finger_contacts(model, data, body_ids: list[int], obj_geom: int):
    """Per finger body: the force-weighted mean contact point with the object (m, xy); the
    deepest penetration (m) and the sum of the object's contact normal forces (N).
    ``obj_geom``: a geom of the object (every geom of its body counts: an object made of
    convex pieces)."""
    import mujoco

    sums = {b: [np.zeros(2), 0.0] for b in body_ids}
    deepest, total = 0.0, 0.0
    force = np.zeros(6)
    obj = int(model.geom_bodyid[obj_geom])
    for i in range(data.ncon):
        con = data.contact[i]
        other = other_geom(model, con, obj)
        if other is None:
            continue
        deepest = max(deepest, -float(con.dist))
        mujoco.mj_contactForce(model, data, i, force)
        total += abs(float(force[0]))
        body = int(model.geom_bodyid[other])
        if body not in sums:
            continue
        w = abs(float(force[0])) + 1e-12
        sums[body][0] += w * np.asarray(con.pos[:2], dtype=float)
        sums[body][1] += w
    points = {b: (v[0] / v[1] if v[1] > 1e-9 else None) for b, v in sums.items()}
    return points, deepest, total


def step(model, data, watch=None) -> None:
    """One timestep; ``watch(model, data)`` after it (a video's recorder), if given."""
    import mujoco

    mujoco.mj_step(model, data)
    if watch is not None:
        watch(model, data)


def placed_overlap(model, data, obj_geom: int) -> tuple[str, float]:
    """The body the object overlaps most where placed, and by how much (m; 0 where it
    touches nothing)."""
    worst, body = 0.0, ""
    obj = int(model.geom_bodyid[obj_geom])
    for i in range(data.ncon):
        con = data.contact[i]
        other = other_geom(model, con, obj)
        if other is None or -con.dist <= worst:
            continue
        worst, body = -float(con.dist), model.body(int(model.geom_bodyid[other])).name
    return body, worst


def other_geom(model, con, obj: int) -> int | None:
    """The geom a contact ``con`` touches the object (body ``obj``, any of its geoms)
    with; None for a contact the object is not in."""
    g1, g2 = int(con.geom1), int(con.geom2)
    if model.geom_bodyid[g1] == obj:
        return g2
    return g1 if model.geom_bodyid[g2] == obj else None


def object_size(model, obj_geom: int) -> float:
    """The object's size (m): a primitive's first size (a sphere's, cylinder's radius, a
    box's half side), a mesh piece's bounding radius."""
    import mujoco

    if model.geom_type[obj_geom] == mujoco.mjtGeom.mjGEOM_MESH:
        return float(model.geom_rbound[obj_geom])
    return float(model.geom_size[obj_geom][0])


def first_touches(
    model,
    data,
    bodies: list[int],
    obj_geom: int,
    settings: SimSettings,
    watch=None,
    dims=2,
    size: float | None = None,
):
    """Step while the fingers close until each has touched the object (at most the
    closing time): where each first touched it (m; xy, or xyz with ``dims`` 3), None
    where it never did or did only once another finger had moved the object
    (``SIM_MOVED_REL`` of its size: ``size``, m, else :func:`object_size`): a kinematic
    first contact is planned for the object where it was placed."""

    obj = int(model.geom_bodyid[obj_geom])
    start = data.xpos[obj].copy()
    moved = tol.SIM_MOVED_REL * (object_size(model, obj_geom) if size is None else size)
    out = {b: None for b in bodies}
    late = set()
    for _ in range(int(settings.close_s / settings.timestep)):
        step(model, data, watch)
        if data.ncon == 0:
            continue
        pairs = data.contact.geom[: data.ncon]
        touching = np.any(model.geom_bodyid[pairs] == obj, axis=1)
        if not touching.any():
            continue
        shifted = float(np.linalg.norm(data.xpos[obj] - start)) > moved
        for b in [b for b in bodies if out[b] is None and b not in late]:
            mine = touching & np.any(model.geom_bodyid[pairs] == b, axis=1)
            if mine.any() and shifted:
                late.add(b)
            elif mine.any():
                out[b] = np.mean(data.contact.pos[: data.ncon][mine, :dims], axis=0)
        if all(out[b] is not None or b in late for b in bodies):
            break
    return [out[b] for b in bodies]


def settle(model, data, body: int, radius: float, settings: SimSettings, watch=None) -> bool:
    """Step until the object rests (``SIM_SETTLED_REL`` of its radius per second and rad/s,
    looked at every ``SIM_SETTLE_CHUNK_S``) after at least the closing time, at most
    ``SIM_SETTLE_MAX`` times it; whether it did."""
    chunk = max(1, int(tol.SIM_SETTLE_CHUNK_S / settings.timestep))
    least = int(settings.close_s / settings.timestep)
    steps = 0
    while steps < tol.SIM_SETTLE_MAX * least:
        for _ in range(chunk):
            step(model, data, watch)
        steps += chunk
        adr = model.jnt_dofadr[model.body_jntadr[body]]
        v, w = data.qvel[adr : adr + 3], data.qvel[adr + 3 : adr + 6]
        if steps >= least and np.linalg.norm(v) < tol.SIM_SETTLED_REL * radius:
            if np.linalg.norm(w) < tol.SIM_SETTLED_REL:
                return True
    return False


def placed_object(obj: dict, settings: SimSettings) -> dict:
    """The object where the simulation puts it: its planned centre, moved along x by the
    settings' ``offset`` (a share of its radius: a placement error) and, for a spatial
    object, turned about the palm's normal (z) through its centre by ``turn_deg`` (its
    axis, or a prism's axes, or a mesh object's body: ``turn_deg``; a sphere and an upright
    cylinder look the same). A planar
    outline (``vertices``) is moved by ``offset`` x its size and its vertices turned about
    its centroid by ``turn_deg`` (:func:`~shapecli.sim.outline.turned_outline`)."""
    if not settings.offset and not settings.turn_deg:
        return obj
    if obj.get("vertices") is not None:
        return turned_outline(obj, settings.offset * float(obj["radius"]), settings.turn_deg)
    placed = dict(obj)
    centre = np.asarray(obj["center"], dtype=float).copy()
    centre[0] += settings.offset * float(obj["radius"])
    placed["center"] = centre.tolist()
    c, s = math.cos(math.radians(settings.turn_deg)), math.sin(math.radians(settings.turn_deg))
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    if obj.get("axis") is not None:
        placed["axis"] = (turn @ np.asarray(obj["axis"], dtype=float)).tolist()
    if obj.get("box_axes") is not None:
        placed["box_axes"] = (turn @ np.asarray(obj["box_axes"], dtype=float)).tolist()
    if obj.get("mesh") is not None:  # a mesh object's body is turned by it
        placed["turn_deg"] = float(obj.get("turn_deg", 0.0)) + float(settings.turn_deg)
    return placed


def object_frame_error(
    points, centre, planned, planned_centre, radius: float, axis=None, turn=None
):
    """The largest distance (a share of ``radius``) between where each finger touches the
    object, seen from its centre, and where the plan touches it, seen from the planned
    centre (along a cylinder's ``axis`` not counted); NaN when a finger does not touch.
    ``turn``: the object's rotation from the planned object's frame (an outline that
    turned in the grasp): each found contact is turned back by it, into the object's own
    frame (None: the object's turn is not counted, a disk's)."""
    if not points or any(p is None for p in points):
        return math.nan
    worst = 0.0
    for p, q in zip(points, planned, strict=False):
        seen = np.asarray(p) - np.asarray(centre)
        if turn is not None:
            seen = np.asarray(turn, dtype=float).T @ seen
        off = seen - (np.asarray(q) - np.asarray(planned_centre))
        worst = max(worst, across(off, axis) / radius)
    return worst


def across(off, axis=None) -> float:
    """The length of ``off`` across a cylinder's ``axis`` (all of it without one): a line
    contact is where it is along the axis."""
    off = np.asarray(off, dtype=float)
    if axis is not None:
        a = np.asarray(axis, dtype=float)
        off = off - (off @ a) * a
    return float(np.linalg.norm(off))


def offset_from_plan(where, centre, radius: float) -> float:
    """How far (a share of its radius) the settled object's centre lies from its planned
    one, in the plane of the palm."""
    return (
        float(np.linalg.norm(np.asarray(where)[:2] - np.asarray(centre, dtype=float)[:2])) / radius
    )


class Grasp:
    """A settled grasp to test from: each test starts from the same state, MuJoCo's whole
    integration state (the solver's warm start and the controls too), so the tests' results
    do not depend on their order."""

    def __init__(self, model, data, bodies, body: int, geom: int, metres: float, radius: float):
        import mujoco

        self.model, self.data, self.bodies = model, data, bodies
        self.body, self.geom, self.metres, self.radius = body, geom, metres, radius
        kind = mujoco.mjtState.mjSTATE_INTEGRATION
        self.state = np.empty(mujoco.mj_stateSize(model, kind))
        mujoco.mj_getState(model, data, self.state, kind)
        self.start = data.xpos[body].copy()

    def hold(self, gravity, push, seconds: float, settings: SimSettings, watch=None) -> dict:
        """Gravity (m/s^2) for ``seconds``, and ``push`` (N) on the object over the first
        ``PUSH_SHARE`` of them: whether both fingers still touch it (over the last
        ``SIM_HELD_SHARE`` of the hold) and it moved less than half its radius; its offset
        and creep (task units, per s over the last half) and the deepest penetration
        (task units)."""
        import mujoco

        model, data, s = self.model, self.data, self.metres
        mujoco.mj_setState(model, data, self.state, mujoco.mjtState.mjSTATE_INTEGRATION)
        model.opt.gravity[:] = gravity
        mujoco.mj_forward(model, data)
        steps = int(seconds / settings.timestep)
        deepest, half, touched = 0.0, None, set()
        for n in range(steps):
            data.xfrc_applied[self.body, :3] = push if n < PUSH_SHARE * steps else 0.0
            step(model, data, watch)
            if n == steps // 2:
                half = (data.xpos[self.body].copy(), data.time)
            if n % 10 == 0:
                points, depth, _ = finger_contacts(model, data, self.bodies, self.geom)
                deepest = max(deepest, depth)
                if n >= (1.0 - tol.SIM_HELD_SHARE) * steps:  # a contact may flicker for a step
                    touched |= {b for b, p in points.items() if p is not None}
        data.xfrc_applied[self.body, :3] = 0.0
        model.opt.gravity[:] = 0.0
        offset = float(np.linalg.norm(data.xpos[self.body] - self.start)) / s
        creep = float(np.linalg.norm(data.xpos[self.body] - half[0])) / (data.time - half[1]) / s
        held = touched == set(self.bodies) and offset < 0.5 * self.radius
        return {
            "held": bool(held),
            "offset": offset,
            "creep_rate": creep,
            "penetration": deepest / s,
        }


def closing_gravity(settings: SimSettings, auto: str | None = None) -> np.ndarray:
    """Gravity while the fingers close (m/s^2): the settings' direction, ``auto``'s when
    they say ``auto`` (None: none)."""
    direction = {"auto": auto, "none": None}.get(settings.closing_gravity, settings.closing_gravity)
    if direction is None:
        return np.zeros(3)
    return settings.gravity * np.asarray(DIRECTIONS[direction], dtype=float)


def grasp_tests(run: GraspRun, grasp: Grasp, settings: SimSettings, watch=None) -> None:
    """The settled grasp's tests into ``run``: gravity in each of six directions, then a
    push in each of the plane's four (``watch`` told each test's name: :func:`phase`)."""
    for label, direction in DIRECTIONS.items():
        gravity = settings.gravity * np.asarray(direction, dtype=float)
        phase(watch, f"gravity {label}")
        run.gravity[label] = grasp.hold(gravity, np.zeros(3), settings.hold_s, settings, watch)
    for label, direction in DIRECTIONS.items():
        if label[1] == "z":  # the pushes of Fit2Form's protocol: in the plane
            continue
        push = settings.push_force * np.asarray(direction, dtype=float)
        phase(watch, f"push {label}")
        run.pushes[label] = grasp.hold(np.zeros(3), push, settings.hold_s, settings, watch)


def phase(watch, name: str) -> None:
    """Tell a watcher (a video's recorder) what the simulation does next."""
    if watch is not None:
        watch.phase = name
