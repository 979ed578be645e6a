"""Physics check (issue "Physics check"; thesis §7.2): a design's grasps simulated in
MuJoCo -- close until the motor stalls, where the grasp settles against the plan, and
whether it holds under gravity in six directions. Needs the ``sim`` extra (``mujoco``).

A design file in, a report out (``simulate_design``); the command line writes it.
"""

from __future__ import annotations

import math

from shapecli.errors import ExportError
from shapecli.sim.world import SimSettings

__all__ = ["SimSettings", "has_mujoco", "simulate_design", "simulation_plan"]


def has_mujoco() -> bool:
    """Whether the ``sim`` extra (MuJoCo) is installed."""
    import importlib.util

    return importlib.util.find_spec("mujoco") is not None


def simulate_design(
    design: dict,
    part_model,
    settings: SimSettings | None = None,
    objects: str = "sampled",
    progress=None,
    jobs: int = 1,
    scheduler: str | None = None,
) -> dict:
    """``{"objects": [...], "summary": {...}}`` for a gripper's or hand's design file (its
    part from ``part_model``, the file's ``export.part``); ``objects``: ``sampled`` or
    ``all``; ``progress(done, total)`` after each object; ``jobs`` processes, or the Dask
    cluster at ``scheduler`` (each object is simulated alone: the same rows in the same
    order). What is simulated: :func:`simulation_plan`."""
    settings = settings or SimSettings()
    simulate, model, items = simulation_plan(design, part_model, settings, objects)
    rows: list = [None] * len(items)

    def done(k: int, run) -> None:
        rows[k] = run.to_dict()
        if progress is not None:
            progress(sum(r is not None for r in rows), len(items))

    if scheduler is not None:
        _on_cluster(scheduler, simulate, model, items, settings, done)
    elif jobs <= 1:
        for k, item in enumerate(items):
            done(k, simulate(model, item, settings))
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor, as_completed

        spawn = multiprocessing.get_context("spawn")  # MuJoCo and BLAS run threads
        with ProcessPoolExecutor(min(jobs, len(items)), mp_context=spawn) as pool:
            futures = {
                pool.submit(simulate, model, item, settings): k for k, item in enumerate(items)
            }
            for future in as_completed(futures):
                done(futures[future], future.result())
    return {"objects": rows, "summary": _summary(rows, settings)}


def simulation_plan(design: dict, part_model, settings: SimSettings, objects: str = "sampled"):
    """(simulate, model, items): ``simulate(model, item, settings[, watch])`` gives each
    item's :class:`~shapecli.sim.protocol.GraspRun`. A hand design (``part_model`` unused)
    is closed on its objects of every grasp (:mod:`shapecli.sim.hand`); a gripper on its
    disks, a ``disk_lift`` target's disk lifted (:mod:`shapecli.sim.lift`). A linkage, or
    a gripper with no disks, is refused (:class:`~shapecli.errors.ExportError`) with the
    reason."""
    from shapecli.sim.lift import lift_items
    from shapecli.sim.planar import PlanarGripper, planar_objects

    if design.get("hand") is not None:
        from shapecli.sim.hand import hand_objects, simulate_hand_object

        return simulate_hand_object, design, hand_objects(design, objects)
    if design["mechanism"]["type"] not in ("revolute", "prismatic"):
        raise ExportError(
            f"simulate: a {design['mechanism']['type']} mechanism is not simulated; expected "
            "a revolute or prismatic joint"
        )
    if design["mechanism"]["type"] == "prismatic" and math.isfinite(settings.stiffness):
        raise ExportError(
            "simulate: simulation.motor.stiffness springs a revolute finger to its motor; "
            "a prismatic gripper is geared rigidly (leave the stiffness out)"
        )
    lifting = {t["name"] for t in design.get("targets", []) if t["type"] == "disk_lift"}
    disks = [d for d in planar_objects(design, objects) if d["target"] not in lifting]
    items = disks + lift_items(design)
    if not items:
        raise ExportError("simulate: the design has no disks to close on (no disk targets)")
    return _simulate_planar, PlanarGripper.of(design, part_model), items


def _simulate_planar(gripper, item: dict, settings: SimSettings, watch=None):
    """A disk grasped, or lifted (a ``disk_lift`` target: :mod:`shapecli.sim.lift`)."""
    from shapecli.sim.lift import simulate_lift
    from shapecli.sim.planar import simulate_object

    if "lift" in item:
        return simulate_lift(gripper, item, settings, watch)
    return simulate_object(gripper, item, settings, watch)


def _on_cluster(address: str, simulate, model, items: list, settings, done) -> None:
    """Every item on the Dask cluster at ``address`` (the model sent once to every
    worker); an unusable cluster is refused with the reason."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise ExportError(
            "--scheduler needs dask.distributed: pip install 'shapecli[distributed]'"
        ) from None
    try:
        client = Client(address, timeout="3s")
    except OSError as e:
        raise ExportError(f"--scheduler {address}: cannot connect ({e})") from None
    with client:
        shared = client.scatter(model, broadcast=True)
        futures = {
            client.submit(simulate, shared, item, settings, pure=False): k
            for k, item in enumerate(items)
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
        "settings": settings.to_dict(),
    }
