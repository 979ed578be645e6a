"""Physics check (issue "Physics check"; thesis §7.2): a design's grasps simulated in
MuJoCo -- close until the motor stalls, where the grasp settles against the plan, and
whether it holds under gravity in six directions. Needs the ``sim`` extra (``mujoco``).

A design file in, a report out (``simulate_design``); the command line writes it.
"""

from __future__ import annotations

import math

from shapecli.errors import ExportError
from shapecli.sim.world import SimSettings

__all__ = ["SimSettings", "has_mujoco", "simulate_design"]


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
) -> dict:
    """``{"objects": [...], "summary": {...}}`` for a gripper's or hand's design file (its
    part from ``part_model``, the file's ``export.part``); ``objects``: ``sampled`` or
    ``all``; ``progress(done, total)`` after each object; ``jobs`` processes (each object
    is simulated alone: the same rows in the same order). A linkage, or a gripper
    with no disks, is refused (:class:`~shapecli.errors.ExportError`) with the reason. A
    hand design (``part_model`` unused) is closed on its sampled objects of every grasp
    (:mod:`shapecli.sim.hand`)."""
    from shapecli.sim.lift import lift_items
    from shapecli.sim.planar import PlanarGripper, planar_objects

    settings = settings or SimSettings()
    if design.get("hand") is not None:
        from shapecli.sim.hand import hand_objects, simulate_hand_object

        return _run(
            simulate_hand_object, design, hand_objects(design, objects), settings, progress, jobs
        )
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
    gripper = PlanarGripper.of(design, part_model)
    return _run(_simulate_planar, gripper, items, settings, progress, jobs)


def _simulate_planar(gripper, item: dict, settings: SimSettings):
    """A disk grasped, or lifted (a ``disk_lift`` target: :mod:`shapecli.sim.lift`)."""
    from shapecli.sim.lift import simulate_lift
    from shapecli.sim.planar import simulate_object

    if "lift" in item:
        return simulate_lift(gripper, item, settings)
    return simulate_object(gripper, item, settings)


def _run(simulate, model, items: list, settings: SimSettings, progress, jobs: int) -> dict:
    """``simulate(model, item, settings)`` for every item, on ``jobs`` processes: the rows
    in the items' order and their summary."""
    rows: list = [None] * len(items)

    def done(k: int, run) -> None:
        rows[k] = run.to_dict()
        if progress is not None:
            progress(sum(r is not None for r in rows), len(items))

    if jobs <= 1:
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


def _summary(rows: list[dict], settings: SimSettings) -> dict:
    errors = [r["settled_contact_error"] for r in rows if r["settled_contact_error"] is not None]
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
        "max_settled_offset": max(offsets) if offsets else None,
        "offset": settings.offset,
        "gravity_held": {k: sum(v) for k, v in directions.items()},
        "pushes_held": {k: sum(v) for k, v in pushes.items()},
        "friction": settings.friction,
        "friction_needed_out_of_plane": max(needed) if needed else None,
        "settings": settings.to_dict(),
    }
