"""shapecli benchmarks (`make bench`): timings are measured here, never in unit tests.

For each shipped task: the median in-process core time (solver + local verification) and
the median end-to-end `shapecli synth` wall time; then `shapecli --help`. Targets on the
2-core reference machine: core <= 20 ms for a 200-sample
family, CLI end-to-end <= 1.0 s, `--help` <= 0.3 s, `validate` <= 0.5 s (beside a bare
interpreter's start, measured in the same minutes).
"""

from __future__ import annotations

import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHAPECLI = [sys.executable, "-m", "shapecli"]
CORE_TARGET_S, CLI_TARGET_S, HELP_TARGET_S = 0.020, 1.0, 0.3
HAND_TARGET_S = 8.0  # the resolved MLab file end to end on 2 cores
START_TARGET_S = 0.050  # a later family's least-bending start


def median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def run(args: list[str]) -> None:
    subprocess.run(args, check=True, capture_output=True)


def start_choice(tasks: list[Path]) -> bool:
    """A later family's start without a range: the least-bending choice, target <= 50 ms
    (the first candidate, which the solver takes when its family is feasible)."""
    import shapecli.synth.planar as planar
    from shapecli.config import load_task
    from shapecli.synth import synthesize

    print(f"a later family's start (least-bending bridge): target <= {START_TARGET_S * 1e3:.0f} ms")
    ok = True
    choose = planar.choose_start
    for path in tasks:
        task = load_task(path)
        if task.hand is not None or all(s is not None for s in task.starts[1:]):
            continue
        calls = []
        planar.choose_start = lambda *a, calls=calls: calls.append(a) or choose(*a)
        try:
            synthesize(task)
        finally:
            planar.choose_start = choose
        for args in calls:
            elapsed = median_time(lambda args=args: next(choose(*args)[0]), 7)
            ok &= elapsed <= START_TARGET_S
            print(
                f"  {path.stem:<28}family '{args[2].name}': {elapsed * 1e3:.1f} ms "
                f"{'ok' if elapsed <= START_TARGET_S else 'SLOW'}"
            )
    return ok


SIM_TARGET_S = 0.5  # per object and protocol step, one core


def simulate_times() -> bool:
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
    print("simulate (MuJoCo): per object, close + 6 gravity holds + 4 pushes, one core")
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
        print(
            f"  {name:<26}{len(disks)} disks (every 8th), {per:.2f} s each "
            f"({per / SIM_STEPS:.3f} s per step, target <= {SIM_TARGET_S} s) "
            f"{'ok' if step_ok else 'SLOW'}; {held} held"
        )
    return ok & hand_simulation_time()


SIM_STEPS = 11  # close and settle, six gravity holds, four pushes


def hand_simulation_time() -> bool:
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
    print(
        f"  MLab Hand (resolved): {len(rows)} objects, --jobs 2: {wall:.0f} s; "
        f"{per_step:.3f} s per object per step on one core {'ok' if step_ok else 'SLOW'}"
    )
    for target in dict.fromkeys(r["target"] for r in rows):
        mine = [r for r in rows if r["target"] == target]
        gravity = sum(gravity_held(r) for r in mine)
        print(
            f"    {target:<24}{len(mine):>4} objects: gravity x6 held {gravity:>3}, "
            f"every test {sum(r['success'] for r in mine):>3}"
        )
    return step_ok


VALIDATE_TARGET_S = 0.5  # `shapecli validate TASK`, a command that loads the task models


def start_up_times() -> bool:
    """`shapecli --help` and `shapecli validate` against a bare interpreter's start, the
    same minutes (the machine's speed varies by the hour)."""
    bare = median_time(lambda: run([sys.executable, "-c", "pass"]), 7)
    help_time = median_time(lambda: run([*SHAPECLI, "--help"]), 7)
    task = str(ROOT / "tasks" / "climbing_cam.yaml")
    validate = median_time(lambda: run([*SHAPECLI, "validate", task]), 7)
    print(f"start-up (a bare `python -c pass`: {bare:.3f} s)")
    ok = True
    for what, seconds, target in (
        ("shapecli --help", help_time, HELP_TARGET_S),
        ("shapecli validate climbing_cam.yaml", validate, VALIDATE_TARGET_S),
    ):
        met = seconds <= target
        ok &= met
        print(f"  {what}: {seconds:.3f} s (target <= {target} s) {'ok' if met else 'SLOW'}")
    return ok


def main() -> int:
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task
    from shapecli.config.search import load_search_space
    from shapecli.errors import ShapeError

    # a specification (free parameters) is searched in `make bench-search`, not here
    tasks = [p for p in sorted((ROOT / "tasks").glob("*.yaml")) if load_search_space(p) is None]
    out = Path(tempfile.mkdtemp(prefix="shapecli-bench-"))
    print(
        f"{'task':<28}{'samples':>8}{'core (ms)':>12}{'cli (s)':>10}   targets: core "
        f"<= {CORE_TARGET_S * 1e3:.0f} ms per family of <= 200 samples, cli (synth "
        f"--no-export) <= {CLI_TARGET_S:.1f} s (tasks without grasp targets)"
    )
    ok = True
    try:
        for path in tasks:
            task = load_task(path)
            if task.hand is not None:
                continue  # spatial: timed below
            synthesize_design(
                task, first_contact=False
            )  # warm caches (imports, scipy's first calls)
            core = median_time(lambda task=task: synthesize_design(task, first_contact=False), 21)
            synth = [*SHAPECLI, "synth", str(path), "--out", str(out / path.stem), "-q"]
            cli = median_time(lambda synth=synth: run([*synth, "--no-export"]), 5)
            formats = task.export.formats
            samples = sum(len(f.l) for f in task.families)
            # 20 ms per family of up to 200 samples (the profile's refinement does not
            # shrink with fewer samples); a later family whose start is searched for the
            # smoothest bridge adds that search, which the target does not cover
            searched = any(start is None for start in task.starts)
            budget = CORE_TARGET_S * sum(max(1.0, len(f.l) / 200) for f in task.families)
            core_ok = core <= budget or searched
            # grasp-target tasks also close the gripper on hundreds of objects (below)
            cli_ok = cli <= CLI_TARGET_S or bool(task.targets)
            ok &= core_ok and cli_ok
            extra = ""
            if formats:
                with_exports = median_time(lambda synth=synth: run(synth), 3)
                extra = f"   with its exports ({', '.join(formats)}): {with_exports:.2f} s"
            print(
                f"{path.stem:<28}{samples:>8}{core * 1e3:>12.1f}{cli:>10.3f}   "
                f"{'ok' if core_ok else 'SLOW core'} {'ok' if cli_ok else 'SLOW cli'}"
                f"{' (core includes the bridge start search)' if searched else ''}{extra}"
            )
        print()
        print(
            "grasp targets: first contact of every object instance (sampled and 3 between "
            "each pair of samples, both fingers);"
        )
        print(
            "bar: normal within 0.05 deg, point within 1e-6 x object size; bridge-choice and "
            "check times are medians of 3"
        )
        print(
            f"{'task':<28}{'target':<12}{'objects':>8}{'failed':>7}{'worst normal (deg)':>20}"
            f"{'worst point/size':>18}{'check (s)':>11}"
        )
        for path in tasks:
            task = load_task(path)
            if not task.targets or task.hand is not None:
                continue
            from shapecli.design import check_targets

            design = synthesize_design(task, first_contact=False)
            check_time = median_time(
                lambda task=task, design=design: check_targets(task.mechanism, design), 3
            )
            checked = design.with_first_contact(check_targets(task.mechanism, design))
            for row in checked.summary_rows():
                worst_ok = (
                    row["failed"] == 0
                    and row["max_normal_error_deg"] <= 0.05
                    and row["max_point_error_rel"] <= 1e-6
                )
                ok &= worst_ok
                print(
                    f"{path.stem:<28}{row['target']:<12}{row['objects']:>8}{row['failed']:>7}"
                    f"{row['max_normal_error_deg']:>20.2e}{row['max_point_error_rel']:>18.2e}"
                    f"{check_time:>11.2f}   {'ok' if worst_ok else 'MISSED'}"
                )
        print()
        print("MLab hand (tasks/mlab_hand.resolved.yaml): `shapecli synth`, target <= 8 s")
        hand_path = ROOT / "tasks" / "mlab_hand.resolved.yaml"
        synth = [*SHAPECLI, "synth", str(hand_path), "--out", str(out / "hand"), "-q"]
        wall = median_time(lambda synth=synth: run(synth), 3)
        hand_ok = wall <= HAND_TARGET_S
        ok &= hand_ok
        hand_task = load_task(hand_path)
        hand = synthesize_design(hand_task)
        stages = ", ".join(f"{k} {v:.2f} s" for k, v in hand.stage_times.items())
        print(f"  wall {wall:.2f} s {'ok' if hand_ok else 'SLOW'} (in process: {stages})")
        print(
            f"  strips {hand.strip_normal_error_deg:.1e} deg; surface at the strip samples "
            f"{hand.max_normal_error_deg:.3g} deg, {hand.max_position_error:.1e} in"
        )
        print(
            f"  {'grasp':<22}{'strip':<16}{'size (in)':>10}{'normal err (deg)':>18}"
            f"{'off geometry (deg)':>20}"
        )
        for fam in dict.fromkeys(c.family for c in hand.first_contact):
            mine = [c for c in hand.first_contact if c.family == fam]
            for c in mine[:: max(1, len(mine) // 8)]:
                print(
                    f"  {c.grasp:<22}{c.family:<16}{c.radius:>10.4f}{c.normal_error_deg:>18.2e}"
                    f"{c.through_centre_deg:>20.2e}{'' if c.ok else '  FAIL'}"
                )
        print()
        print("exact vs the thesis's vector-field method (errors measured by the verifier)")
        print(f"{'task':<24}{'method':<14}{'max normal err (deg)':>22}{'time (ms)':>11}")
        for path in tasks:
            task = load_task(path)
            if task.hand is not None:
                continue
            rows = []
            for method, interp in (("exact", "rbf"), ("field", "rbf"), ("field", "linear")):
                try:
                    design = synthesize_design(task, method, interp, first_contact=False)
                    err = f"{design.max_normal_error_deg:.2e}"
                    elapsed = median_time(
                        lambda task=task, m=method, i=interp: synthesize_design(
                            task, m, i, first_contact=False
                        ),
                        7 if method == "exact" else 3,
                    )
                except ShapeError as e:
                    err, elapsed = type(e).__name__, float("nan")
                label = method if method == "exact" else f"field/{interp}"
                rows.append((label, err, elapsed))
                print(f"{path.stem:<24}{label:<14}{err:>22}{elapsed * 1e3:>11.1f}")
            speedup = rows[1][2] / rows[0][2]
            print(f"{'':<24}exact is {speedup:.0f}x faster than field/rbf")
        print()
        ok &= start_choice(tasks)
        print()
        print("grasp stability (thesis §7.2): designed vs straight fingers' energy wells")
        from shapecli.checks.stability import study

        for name in ("stability_revolute", "stability_hoekens"):
            task = load_task(ROOT / "tasks" / f"{name}.yaml")
            design = synthesize_design(task)
            elapsed = median_time(lambda task=task, design=design: study(task, design), 3)
            result = study(task, design)
            d, s = result.designed, result.straight
            print(
                f"{name:<24}U''(0) {d.curvature():.3f} vs {s.curvature():.3f} "
                f"(x{d.curvature() / s.curvature():.2f}), rise at +-0.1 {d.rise(0.1):.4f} vs "
                f"{s.rise(0.1):.4f} (x{d.rise(0.1) / s.rise(0.1):.2f}), {elapsed:.2f} s"
            )
        print()
        print("exporters (part built once; median of 5 runs each)")
        from shapecli.export import EXPORTERS, export_bytes, part_for_design

        for name in ("climbing_cam", "prismatic_jaw", "scale_invariant_finger"):
            task = load_task(ROOT / "tasks" / f"{name}.yaml")
            design = synthesize_design(task).to_dict()
            build = median_time(lambda d=design, t=task: part_for_design(d, t.export.part), 5)
            part, units = part_for_design(design, task.export.part)
            timings = []
            for fmt in EXPORTERS:

                def one(fmt=fmt, part=part, name=name, units=units):
                    return export_bytes(part, fmt, name, units)

                timings.append(f"{fmt} {median_time(one, 5) * 1e3:.1f} ms")
            times = "  ".join(timings)
            print(f"{name:<24}part {build * 1e3:.1f} ms  {times}")
        from shapecli.export import HAND_FORMATS, export_files

        hand_dict = hand.to_dict()
        timings = [
            f"{fmt} {median_time(lambda f=fmt: export_files(hand_dict, None, (f,)), 3):.2f} s"
            for fmt in HAND_FORMATS
        ]
        print(f"{'mlab_hand (from file)':<24}" + "  ".join(timings) + "  (stl: with the assembly)")
        print("gripper parts with the palm's keep-out (web routed round the palm; median of 3)")
        for name in ("scale_invariant_gripper", "pose_invariant_gripper", "mlab_planar_spheres"):
            task = load_task(ROOT / "tasks" / f"{name}.yaml")
            design = synthesize_design(task).to_dict()
            build = median_time(
                lambda d=design, t=task: part_for_design(d, t.export.part, None, t.mechanism), 3
            )
            print(f"{name:<24}part {build:.2f} s")
        print()
        # Two 50-task batches. The bar (>= 1.7x) is on the gripper sweep: each task is
        # synthesised, closed on 314 disks and exported (~0.2 s of work). The cam sweep's
        # tasks are ~0.1 s each against ~1.5 s that no second core shortens (interpreter
        # start-up, imports in the parent and in each worker, the sweep's expansion), so
        # it tops out near x1.6; it is printed for comparison with earlier runs.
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
        for label, task_file, sweep, is_bar in sweeps:
            print(f"batch of 50 planar tasks: a 50-variant sweep of the {label}")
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
            verdict = ("ok" if batch_ok else "SLOW") if is_bar else "(for comparison)"
            print(
                f"  --jobs 1: {walls[1]:.2f} s, --jobs 2: {walls[2]:.2f} s, speed-up "
                f"x{ratio:.2f} (target >= 1.7) {verdict}"
            )
        ok &= simulate_times()
        ok &= start_up_times()
    finally:
        shutil.rmtree(out, ignore_errors=True)
    print("all targets met" if ok else "some targets missed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
