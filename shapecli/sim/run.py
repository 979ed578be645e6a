"""The physics check run: a design's grasps simulated in MuJoCo, in parallel or on a Dask
cluster, with the summary and the friction search (thesis §7.2)."""

from __future__ import annotations

import math
from dataclasses import replace

from shapecli.design.file import DesignFile, as_design_file
from shapecli.errors import PhysicsError
from shapecli.sim.hand import hand_objects, simulate_hand_object
from shapecli.sim.lift import lift_items, simulate_lift
from shapecli.sim.planar import MODELLED_JOINTS, PlanarGripper, planar_objects, simulate_object
from shapecli.sim.world import SimSettings

__all__ = ["FRICTION_STEPS", "gravity_held", "has_mujoco", "simulate_design", "simulation_plan"]


def has_mujoco() -> bool:
    """Whether the ``sim`` extra (MuJoCo) is installed."""
    import importlib.util

    return importlib.util.find_spec("mujoco") is not None


# the friction a grasp not held under gravity is tried again with (GraspIt!'s table:
# plastic-plastic 0.3, plastic-rubber 1.0, rubber-rubber 2.0; and this tool's default)
FRICTION_STEPS = (0.3, 0.5, 1.0, 2.0)


def simulate_design(
    design: DesignFile | dict,
    part_model,
    settings: SimSettings | None = None,
    objects: str = "sampled",
    progress=None,
    jobs: int = 1,
    scheduler: str | None = None,
    friction_search: bool = False,
) -> dict:
    """``{"objects": [...], "summary": {...}}`` for a gripper's or hand's design file (its
    part from ``part_model``, the file's ``export.part``); ``objects``: ``sampled``,
    ``all`` or ``thesis`` (each target's range ends and middle); ``progress(done,
    total, what)`` after each object (``what``: "objects", or which friction they are
    tried with again); ``jobs`` processes, or the Dask cluster at ``scheduler``
    (each object is simulated alone: the same rows in the same order). What is
    simulated: :func:`simulation_plan`. With ``friction_search`` an object not held
    under gravity in every direction is simulated again with each higher friction of
    ``FRICTION_STEPS`` until it is: its row's ``friction_to_hold`` (None: not even the
    highest)."""
    settings = settings or SimSettings()
    simulate, model, items = simulation_plan(design, part_model, settings, objects)
    rows: list = [None] * len(items)

    def done(k: int, run) -> None:
        # the planned centre the object was placed from (task units) and a hand object's
        # family: what names it
        item = items[k]
        family = {"family": item["family"]} if "family" in item else {}
        rows[k] = {**run.to_dict(), "center": list(item["center"]), **family}
        if progress is not None:
            progress(sum(r is not None for r in rows), len(items), "objects")

    _map(simulate, model, [(item, settings) for item in items], jobs, scheduler, done)
    if friction_search:
        _search_friction(simulate, model, items, rows, settings, jobs, scheduler, progress)
    return {"objects": rows, "summary": _summary(rows, settings)}


def _search_friction(simulate, model, items, rows, settings, jobs, scheduler, progress) -> None:
    """Each row not held under gravity in every direction gets ``friction_to_hold``: the
    least of ``FRICTION_STEPS`` above the settings' friction that holds it (every step
    tried on every such object at once, then the ones still dropped go on)."""
    todo = [k for k, r in enumerate(rows) if not gravity_held(r)]
    for k in range(len(rows)):
        rows[k]["friction_to_hold"] = None if k in todo else settings.friction
    for mu in (m for m in FRICTION_STEPS if m > settings.friction):
        if not todo:
            return
        tried = replace(settings, friction=mu, palm_friction=mu)
        held: list[int] = []
        count = [0]

        def done(j: int, run, mu=mu, held=held, todo=tuple(todo), count=count) -> None:
            if gravity_held(run.to_dict()):
                rows[todo[j]]["friction_to_hold"] = mu
                held.append(todo[j])
            count[0] += 1
            if progress is not None:
                progress(count[0], len(todo), f"objects not held, again at friction {mu:g}")

        _map(simulate, model, [(items[k], tried) for k in todo], jobs, scheduler, done)
        todo = [k for k in todo if k not in held]


def gravity_held(row: dict) -> bool:
    """Whether a simulation row's object was held under gravity in every direction (a
    grasp that never closed was tested in none)."""
    return bool(row["gravity"]) and all(g["held"] for g in row["gravity"].values())


def _map(simulate, model, work: list, jobs: int, scheduler: str | None, done) -> None:
    """``done(k, simulate(model, item, settings))`` for every (item, settings) of ``work``:
    here, on ``jobs`` processes or on the Dask cluster at ``scheduler``."""
    if scheduler is not None:
        _on_cluster(scheduler, simulate, model, work, done)
    elif jobs <= 1:
        for k, (item, settings) in enumerate(work):
            done(k, simulate(model, item, settings))
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor, as_completed

        spawn = multiprocessing.get_context("spawn")  # MuJoCo and BLAS run threads
        with ProcessPoolExecutor(min(jobs, len(work)), mp_context=spawn) as pool:
            futures = {
                pool.submit(simulate, model, item, settings): k
                for k, (item, settings) in enumerate(work)
            }
            for future in as_completed(futures):
                done(futures[future], future.result())


def simulation_plan(
    design: DesignFile | dict, part_model, settings: SimSettings, objects: str = "sampled"
):
    """(simulate, model, items): ``simulate(model, item, settings[, watch])`` gives each
    item's :class:`~shapecli.sim.protocol.GraspRun`. A hand design (``part_model`` unused)
    is closed on its objects of every grasp (:mod:`shapecli.sim.hand`); a gripper on its
    disks, a ``disk_lift`` target's disk lifted (:mod:`shapecli.sim.lift`). A linkage, a
    gripper with no disks or a hand of one finger is refused
    (:class:`~shapecli.errors.PhysicsError`) with the reason."""

    which = "all" if objects == "all" else "sampled"
    design = as_design_file(design)
    if design.is_hand:
        if design.hand.fingers < 2:
            raise PhysicsError(
                "simulate: a hand of one finger holds nothing: no finger opposes it, so it "
                "pushes each object across the palm (hand.fingers: 1; expected 2 or 3)"
            )

        return simulate_hand_object, design, _chosen(hand_objects(design, which), objects)
    kind = design.mechanism.type
    if kind not in MODELLED_JOINTS:
        raise PhysicsError(
            f"simulate: a {kind} mechanism is not simulated; expected a revolute or prismatic joint"
        )
    if kind == "prismatic" and math.isfinite(settings.stiffness):
        raise PhysicsError(
            "simulate: simulation.motor.stiffness springs a revolute finger to its motor; "
            "a prismatic gripper is geared rigidly (leave the stiffness out)"
        )
    lifting = {t.name for t in design.targets if t.type == "disk_lift"}
    disks = [d for d in planar_objects(design, which) if d["target"] not in lifting]
    items = _chosen(disks, objects) + lift_items(design)
    if not items:
        raise PhysicsError("simulate: the design has no disks to close on (no disk targets)")
    return _simulate_planar, PlanarGripper.of(design, part_model), items


def _chosen(items: list[dict], objects: str) -> list[dict]:
    """``thesis``: of each target's sampled objects (in the order of its sizes or
    positions) the first, the middle and the last: the ends of the range the thesis
    gives and its middle; otherwise every item."""
    if objects != "thesis":
        return items
    out = []
    for target in dict.fromkeys(i["target"] for i in items):
        mine = [i for i in items if i["target"] == target]
        picks = sorted({0, len(mine) // 2, len(mine) - 1})
        out += [mine[k] for k in picks]
    return out


def _simulate_planar(gripper, item: dict, settings: SimSettings, watch=None):
    """A disk grasped, or lifted (a ``disk_lift`` target: :mod:`shapecli.sim.lift`)."""

    if "lift" in item:
        return simulate_lift(gripper, item, settings, watch)
    return simulate_object(gripper, item, settings, watch)


def _on_cluster(address: str, simulate, model, work: list, done) -> None:
    """Every (item, settings) of ``work`` on the Dask cluster at ``address`` (the model
    sent once to every worker); an unusable cluster is refused with the reason."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise PhysicsError(
            "--scheduler needs dask.distributed: pip install 'shapecli[distributed]'"
        ) from None
    try:
        client = Client(address, timeout="3s")
    except OSError as e:
        raise PhysicsError(f"--scheduler {address}: cannot connect ({e})") from None
    with client:
        shared = client.scatter(model, broadcast=True)
        futures = {
            client.submit(simulate, shared, item, settings, pure=False): k
            for k, (item, settings) in enumerate(work)
        }
        for future in as_completed(futures):
            done(futures[future], future.result())


def _summary(rows: list[dict], settings: SimSettings) -> dict:
    errors = [r["settled_contact_error"] for r in rows if r["settled_contact_error"] is not None]
    on_object = [
        r["settled_contact_error_object"]
        for r in rows
        if r["settled_contact_error_object"] is not None
    ]
    offsets = [r["settled_offset"] for r in rows if r["settled_offset"] is not None]
    directions = {}
    for r in rows:
        for label, g in r["gravity"].items():
            directions.setdefault(label, []).append(g["held"])
    pushes = {}
    for r in rows:
        for label, g in r["pushes"].items():
            pushes.setdefault(label, []).append(g["held"])
    needed = [r["friction_needed"] for r in rows if r.get("friction_needed") is not None]
    return {
        "objects": len(rows),
        "success": sum(r["success"] for r in rows),
        "max_settled_contact_error": max(errors) if errors else None,
        "max_settled_contact_error_object": max(on_object) if on_object else None,
        "max_settled_offset": max(offsets) if offsets else None,
        "offset": settings.offset,
        "turn_deg": settings.turn_deg,
        "gravity_held": {k: sum(v) for k, v in directions.items()},
        "pushes_held": {k: sum(v) for k, v in pushes.items()},
        "friction": settings.friction,
        "friction_needed_out_of_plane": max(needed) if needed else None,
        **_friction_to_hold(rows),
        "settings": settings.to_dict(),
    }


def _friction_to_hold(rows: list[dict]) -> dict:
    """Per target, the friction that holds every object under gravity in every direction
    (None: not the highest tried); absent when it was not searched."""
    if not rows or "friction_to_hold" not in rows[0]:
        return {}
    out: dict = {}
    for target in dict.fromkeys(r["target"] for r in rows):
        values = [r["friction_to_hold"] for r in rows if r["target"] == target]
        out[target] = None if None in values else max(values)
    return {"friction_to_hold": out}
