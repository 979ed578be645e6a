"""`make bench`'s sections on exports, batches, `simulate` and start-up (bench/bench.py
runs them)."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from bench_tables import (
    HELP_TARGET_S,
    ROOT,
    SHAPECLI,
    SIM_STEPS,
    SIM_TARGET_S,
    VALIDATE_TARGET_S,
    Table,
    median_time,
    run,
    verdict,
)

# the MLab Hand's sampled objects held in every test of `shapecli simulate`, at least
_PUSH_BAR = 0.95


def exporters(tables: list, hand_dict: dict | None) -> bool:
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task
    from shapecli.export import EXPORTERS, HAND_FORMATS, export_bytes, export_files, part_for_design

    table = Table(
        "Exporters",
        ["design", "part", *EXPORTERS],
        "A planar part built once, then each format, median of 5.",
    )
    tables.append(table)
    for name in ("climbing_cam", "prismatic_jaw", "scale_invariant_finger"):
        task = load_task(ROOT / "tasks" / f"{name}.yaml")
        design = synthesize_design(task).to_dict()
        build = median_time(lambda d=design, t=task: part_for_design(d, t.export.part), 5)
        part, units = part_for_design(design, task.export.part)
        timings = []
        for fmt in EXPORTERS:

            def one(fmt=fmt, part=part, name=name, units=units):
                return export_bytes(part, fmt, name, units)

            timings.append(f"{median_time(one, 5) * 1e3:.1f} ms")
        table.row(name, f"{build * 1e3:.1f} ms", *timings)
    if hand_dict is not None:
        hand = Table(
            "The MLab Hand's files from its design file",
            list(HAND_FORMATS),
            "Median of 3, seconds; stl with the assembly, svg and dxf the finger's drawing.",
        )
        tables.append(hand)
        hand.row(
            *(
                f"{median_time(lambda f=f: export_files(hand_dict, None, (f,)), 3):.2f}"
                for f in HAND_FORMATS
            )
        )
    parts = Table(
        "Gripper parts with the palm's keep-out",
        ["task", "part (s)"],
        "The web routed round the palm; median of 3.",
    )
    tables.append(parts)
    for name in ("scale_invariant_gripper", "pose_invariant_gripper", "mlab_planar_spheres"):
        task = load_task(ROOT / "tasks" / f"{name}.yaml")
        design = synthesize_design(task).to_dict()
        build = median_time(
            lambda d=design, t=task: part_for_design(d, t.export.part, None, t.mechanism), 3
        )
        parts.row(name, f"{build:.2f}")
    return True


def batches(tables: list, out: Path) -> bool:
    # Two 50-task batches. The bar (>= 1.7x) is on the gripper sweep: each task is
    # synthesised, closed on 314 disks and exported (~0.2 s of work). The cam sweep's
    # tasks are ~0.1 s each against ~1.5 s that no second core shortens (interpreter
    # start-up, imports in the parent and in each worker, the sweep's expansion), so
    # it tops out near x1.6; it is measured for comparison.
    sweeps = (
        (
            "climbing cam (5 exports each)",
            "climbing_cam.yaml",
            "contacts[0].start_deg=0:8:50",
            False,
        ),
        (
            "scale-invariant gripper (314 first contacts, 2 exports + assemblies each)",
            "scale_invariant_gripper.yaml",
            "targets[0].start_deg=10:30:50",
            True,
        ),
    )
    table = Table(
        "Batches of 50 planar tasks",
        ["a 50-variant sweep of the", "--jobs 1 (s)", "--jobs 2 (s)", "speed-up", ""],
        "`shapecli batch TASK --sweep ...`, median of 3; target: x1.7 or more on the "
        "gripper sweep (the cam's ~0.1 s tasks are dominated by ~1.5 s of start-up that "
        "does not parallelise).",
    )
    tables.append(table)
    ok = True
    for label, task_file, sweep, is_bar in sweeps:
        batch = [*SHAPECLI, "batch", str(ROOT / "tasks" / task_file), "-q", "--sweep", sweep]
        walls = {}
        for jobs in (1, 2):
            target = out / f"batch-{task_file}-{jobs}"
            walls[jobs] = median_time(
                lambda jobs=jobs, target=target, batch=batch: run(
                    [*batch, "--out", str(target), "--jobs", str(jobs)]
                ),
                3,
            )
        ratio = walls[1] / walls[2]
        batch_ok = ratio >= 1.7 or not is_bar
        ok &= batch_ok
        table.row(
            label,
            f"{walls[1]:.2f}",
            f"{walls[2]:.2f}",
            f"x{ratio:.2f}",
            verdict(batch_ok) if is_bar else "for comparison",
        )
    return ok


def simulate_times(tables: list) -> bool:
    """`shapecli simulate`'s time per object on the shipped disk grippers (close and settle,
    six gravity holds, four pushes: eleven protocol steps), target <= 0.5 s per object per
    step; then the whole MLab Hand run (:func:`hand_simulation_time`)."""
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import design_part_model, load_task
    from shapecli.sim import has_mujoco
    from shapecli.sim.planar import PlanarGripper, planar_objects, simulate_object
    from shapecli.sim.world import SimSettings

    if not has_mujoco():
        print("simulate: MuJoCo is not installed (the sim extra): not timed")
        return True
    table = Table(
        "`shapecli simulate` (MuJoCo)",
        ["design", "objects", "s per object", "s per object per step", "held", ""],
        f"Per object: close and settle, six gravity holds, four pushes ({SIM_STEPS} "
        f"protocol steps), on one core; target <= {SIM_TARGET_S} s per object per step. "
        "The grippers: every 8th disk; the MLab Hand: every sampled object, --jobs 2 "
        "(per object on one core: 2 x wall / objects).",
    )
    tables.append(table)
    ok = True
    for name in ("scale_invariant_gripper", "pose_invariant_gripper"):
        design = synthesize_design(load_task(ROOT / "tasks" / f"{name}.yaml")).to_dict()
        gripper = PlanarGripper.of(design, design_part_model(design))
        disks = planar_objects(design)[::8]
        start = time.perf_counter()
        runs = [simulate_object(gripper, d, SimSettings()) for d in disks]
        per = (time.perf_counter() - start) / len(disks)
        step_ok = per / SIM_STEPS <= SIM_TARGET_S
        ok &= step_ok
        held = sum(r.success for r in runs)
        table.row(name, len(disks), f"{per:.2f}", f"{per / SIM_STEPS:.3f}", held, verdict(step_ok))
    return ok & hand_simulation_time(tables, table)


def hand_simulation_time(tables: list, table: Table) -> bool:
    """The whole MLab Hand run (resolved design, every sampled object, --jobs 2): wall
    time, time per object per step on one core (2 x wall / objects / steps), and per grasp
    how many objects are held under gravity in all six directions and in every test."""
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task
    from shapecli.sim import gravity_held, simulate_design
    from shapecli.sim.world import SimSettings

    design = synthesize_design(load_task(ROOT / "tasks" / "mlab_hand.resolved.yaml")).to_dict()
    start = time.perf_counter()
    result = simulate_design(design, None, SimSettings(), jobs=2)
    wall = time.perf_counter() - start
    rows = result["objects"]
    per_step = 2 * wall / len(rows) / SIM_STEPS
    step_ok = per_step <= SIM_TARGET_S
    table.row(
        f"MLab Hand (resolved; {wall:.0f} s with --jobs 2)",
        len(rows),
        f"{2 * wall / len(rows):.2f}",
        f"{per_step:.3f}",
        sum(r["success"] for r in rows),
        verdict(step_ok),
    )
    grasps = Table(
        "`shapecli simulate` of the MLab Hand: what holds",
        ["grasp", "objects", "held under gravity in all six directions", "held in every test"],
        "Friction 0.5, grip 2 N, 0.05 kg objects (the defaults). Bars: every object held "
        f"under gravity in all six directions; at least {100 * _PUSH_BAR:g} % of them in every "
        "test (the pushes too).",
    )
    tables.append(grasps)
    for target in dict.fromkeys(r["target"] for r in rows):
        mine = [r for r in rows if r["target"] == target]
        grasps.row(
            target,
            len(mine),
            sum(gravity_held(r) for r in mine),
            sum(r["success"] for r in mine),
        )
    gravity = sum(gravity_held(r) for r in rows)
    every = sum(r["success"] for r in rows)
    held_ok, pushed_ok = gravity == len(rows), every >= _PUSH_BAR * len(rows)
    grasps.row(
        "all",
        len(rows),
        f"{gravity} {verdict(held_ok, 'MISSED')}",
        f"{every} ({100 * every / len(rows):.0f} %) {verdict(pushed_ok, 'MISSED')}",
    )
    return step_ok and held_ok and pushed_ok


def start_up_times(tables: list) -> bool:
    """`shapecli --help` and `shapecli validate` against a bare interpreter's start, the
    same minutes (the machine's speed varies by the hour)."""
    bare = median_time(lambda: run([sys.executable, "-c", "pass"]), 7)
    help_time = median_time(lambda: run([*SHAPECLI, "--help"]), 7)
    task = str(ROOT / "tasks" / "climbing_cam.yaml")
    validate = median_time(lambda: run([*SHAPECLI, "validate", task]), 7)
    table = Table(
        "Start-up",
        ["command", "time (s)", "target (s)", ""],
        "Median of 7, beside a bare interpreter's start measured in the same minutes.",
    )
    tables.append(table)
    table.row("python -c pass", f"{bare:.3f}", "", "")
    ok = True
    for what, seconds, target in (
        ("shapecli --help", help_time, HELP_TARGET_S),
        ("shapecli validate climbing_cam.yaml", validate, VALIDATE_TARGET_S),
    ):
        met = seconds <= target
        ok &= met
        table.row(what, f"{seconds:.3f}", target, verdict(met))
    return ok
