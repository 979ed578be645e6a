"""The design search's best candidates closed on in MuJoCo before one is chosen (the physics
check of `shapecli simulate`, thesis §7.2): the holding analysis the screen ran is a
quasi-static LP on the planned contacts; the simulation closes the fingers under the
motor, lets the grasp settle and holds each object under gravity in six directions. Each
grasp's (target's) smallest, middle and largest sampled object is simulated
(``simulate --objects thesis``), only when the ``sim`` extra is installed and the task
judges by holding (``search: {hold: true, simulate: true}``, the default)."""

from __future__ import annotations

import time

from shapecli.app.search_hold import search_holds
from shapecli.config import design_part_model
from shapecli.design.file import as_design_file
from shapecli.errors import ShapeError
from shapecli.sim import gravity_held, has_mujoco, simulate_design
from shapecli.sim.world import settings_of

__all__ = ["SIM_OBJECTS", "simulated", "simulates", "simulation_section"]

# which of a design's objects are simulated (`shapecli simulate --objects`)
SIM_OBJECTS = "thesis"


def simulates(task) -> bool:
    """Whether the search closes its best candidates on in MuJoCo: the task judges by
    holding, does not opt out of the simulation, and MuJoCo is installed."""
    section = getattr(task, "search", None)
    wanted = section is None or bool(section.simulate)
    return search_holds(task) and wanted and has_mujoco()


def simulated(design_dict: dict, jobs: int = 1) -> dict:
    """One candidate's design (its design.json form) simulated: ``held`` (every simulated
    object held under gravity in all six directions), how many were simulated, held under
    gravity and held in every test (gravity and pushes), per gravity direction the objects
    held, and the time (s); a design the simulation refuses (a linkage, no disks) is
    ``held`` None with the reason."""
    started = time.perf_counter()
    try:
        design = as_design_file(design_dict)
        part = None if design.is_hand else design_part_model(design)
        settings = settings_of(design.simulation)
        result = simulate_design(design, part, settings, SIM_OBJECTS, jobs=max(1, jobs))
    except (ShapeError, ValueError, KeyError, TypeError) as e:
        why = str(e).splitlines()[0] if str(e) else type(e).__name__
        return {"held": None, "why": why, "seconds": time.perf_counter() - started}
    rows, summary = result["objects"], result["summary"]
    held = sum(gravity_held(r) for r in rows)
    return {
        "held": held == len(rows),
        "objects": SIM_OBJECTS,
        "simulated": len(rows),
        "held_gravity": held,
        "success": summary["success"],
        "gravity_held": summary["gravity_held"],
        "friction": summary["friction"],
        "seconds": time.perf_counter() - started,
    }


def simulation_section(runs: list[dict], chosen) -> dict:
    """design.json's ``search.simulation``: whether the chosen design was verified in MuJoCo
    and its result, and every candidate simulated (best first)."""
    mine = next((r for r in runs if tuple(r["values"]) == tuple(chosen)), None)
    return {
        "verified": mine is not None and mine["held"] is not None,
        "held": None if mine is None else mine["held"],
        "candidates": runs,
    }
