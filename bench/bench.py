"""shapecli benchmarks (`make bench`): timings are measured here, never in unit tests.

For each shipped task: the median in-process core time (solver + local verification) and
the median end-to-end `shapecli synth` wall time; the grasp targets' first-contact check,
the MLab Hand, the field method, the exporters, batches, `simulate`, and `shapecli --help`.
Targets on the 2-core reference machine: core <= 20 ms for a 200-sample
family, CLI end-to-end <= 1.0 s, `--help` <= 0.3 s, `validate` <= 0.5 s (beside a bare
interpreter's start, measured in the same minutes).

Every section is printed as a markdown table as it is measured; a full run writes them all
to docs/numbers.md (`--out` elsewhere). `--only SECTION ...` runs some sections and writes
only where `--out` says.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

# bench/bench_tables.py and bench/bench_runs.py, beside this script
from bench_objects import object_costs
from bench_runs import batches, exporters, simulate_times, start_up_times
from bench_tables import (
    CLI_TARGET_S,
    CORE_TARGET_S,
    HAND_TARGET_S,
    NUMBERS,
    ROOT,
    SHAPECLI,
    START_TARGET_S,
    Table,
    median_time,
    run,
    verdict,
    write_numbers,
)


def shipped_tasks() -> list[Path]:
    """The shipped tasks without free parameters (a specification is searched in
    `make bench-search`, not here)."""
    from shapecli.config.search import load_search_space

    return [p for p in sorted((ROOT / "tasks").glob("*.yaml")) if load_search_space(p) is None]


def task_times(tables: list, tasks: list[Path], out: Path) -> bool:
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task

    table = Table(
        "Shipped tasks: core and `shapecli synth`",
        ["task", "samples", "core (ms)", "synth --no-export (s)", "synth with its exports (s)", ""],
        f"Core: solve + local verification in process, median of 21; target <= "
        f"{CORE_TARGET_S * 1e3:.0f} ms per family of <= 200 samples (a later family whose "
        f"start is chosen by the least-bending bridge adds that search). `shapecli synth "
        f"--no-export`: median of 5, target <= {CLI_TARGET_S:.1f} s for tasks without grasp "
        "targets; with the task's exports: median of 3. The MLab Hand: its own section.",
    )
    tables.append(table)
    ok = True
    for path in tasks:
        task = load_task(path)
        if task.hand is not None:
            continue  # spatial: timed in hand_times
        synthesize_design(task, first_contact=False)  # warm caches (imports, scipy's first calls)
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
        exports = "–"
        if formats:
            with_exports = median_time(lambda synth=synth: run(synth), 3)
            exports = f"{with_exports:.2f} ({', '.join(formats)})"
        note = "core includes the bridge start search" if searched else ""
        table.row(
            path.stem,
            samples,
            f"{core * 1e3:.1f}",
            f"{cli:.3f}",
            exports,
            f"{verdict(core_ok, 'SLOW core')} {verdict(cli_ok, 'SLOW cli')} {note}".strip(),
        )
    return ok


def target_checks(tables: list, tasks: list[Path]) -> bool:
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task
    from shapecli.design import check_targets

    table = Table(
        "Grasp targets: the first-contact check",
        [
            "task",
            "target",
            "objects",
            "failed",
            "worst normal (deg)",
            "worst point / size",
            "check (s)",
            "",
        ],
        "Every object instance (the sampled ones and 3 between each pair of samples, both "
        "fingers) closed on until first touched. Bar: normal within 0.05 deg, point within "
        "1e-6 x the object's size; check time: median of 3.",
    )
    tables.append(table)
    ok = True
    for path in tasks:
        task = load_task(path)
        if not task.targets or task.hand is not None:
            continue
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
            table.row(
                path.stem,
                row["target"],
                row["objects"],
                row["failed"],
                f"{row['max_normal_error_deg']:.2e}",
                f"{row['max_point_error_rel']:.2e}",
                f"{check_time:.2f}",
                verdict(worst_ok, "MISSED"),
            )
    return ok


def hand_times(tables: list, out: Path) -> tuple[bool, dict]:
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task

    hand_path = ROOT / "tasks" / "mlab_hand.resolved.yaml"
    synth = [*SHAPECLI, "synth", str(hand_path), "--out", str(out / "hand"), "-q"]
    wall = median_time(lambda synth=synth: run(synth), 3)
    hand_ok = wall <= HAND_TARGET_S
    hand = synthesize_design(load_task(hand_path))
    stages = ", ".join(f"{k} {v:.2f} s" for k, v in hand.stage_times.items())
    table = Table(
        "The MLab Hand (tasks/mlab_hand.resolved.yaml)",
        ["what", "measured", ""],
        f"`shapecli synth` with its exports, median of 3, target <= {HAND_TARGET_S:.0f} s; "
        "then each grasp's first contacts (every 8th object of each strip's).",
    )
    tables.append(table)
    table.row("`shapecli synth` wall time", f"{wall:.2f} s", verdict(hand_ok))
    table.row("stages (in process)", stages, "")
    table.row("strips' normal error", f"{hand.strip_normal_error_deg:.1e} deg", "")
    table.row(
        "surface at the strip samples",
        f"{hand.max_normal_error_deg:.3g} deg, {hand.max_position_error:.1e} in",
        "",
    )
    grasps = Table(
        "The MLab Hand: first contacts",
        ["grasp", "strip", "size (in)", "normal error (deg)", "off geometry (deg)", ""],
    )
    tables.append(grasps)
    for fam in dict.fromkeys(c.family for c in hand.first_contact):
        mine = [c for c in hand.first_contact if c.family == fam]
        for c in mine[:: max(1, len(mine) // 8)]:
            grasps.row(
                c.grasp,
                c.family,
                f"{c.size:.4f}",
                f"{c.normal_error_deg:.2e}",
                f"{c.through_centre_deg:.2e}",
                "ok" if c.ok else "FAIL",
            )
    return hand_ok, hand.to_dict()


def field_method(tables: list, tasks: list[Path]) -> bool:
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task
    from shapecli.errors import ShapeError

    table = Table(
        "Exact synthesis against the thesis's vector-field method",
        ["task", "method", "max normal error (deg)", "time (ms)", "exact is faster by"],
        "Errors measured by the same verifier; times: median of 7 (exact) or 3 (field).",
    )
    tables.append(table)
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
            rows.append((method if method == "exact" else f"field/{interp}", err, elapsed))
        for label, err, elapsed in rows:
            speedup = f"x{elapsed / rows[0][2]:.0f}" if label != "exact" else ""
            table.row(path.stem, label, err, f"{elapsed * 1e3:.1f}", speedup)
    return True


def start_choice(tables: list, tasks: list[Path]) -> bool:
    """A later family's start without a range: the least-bending choice, target <= 50 ms
    (the first candidate, which the solver takes when its family is feasible)."""
    import shapecli.synth.planar as planar
    from shapecli.config import load_task
    from shapecli.synth import synthesize

    table = Table(
        "A later family's start (the least-bending bridge)",
        ["task", "family", "time (ms)", ""],
        f"The first candidate start, median of 7; target <= {START_TARGET_S * 1e3:.0f} ms.",
    )
    tables.append(table)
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
            table.row(
                path.stem, args[2].name, f"{elapsed * 1e3:.1f}", verdict(elapsed <= START_TARGET_S)
            )
    return ok


def stability(tables: list) -> bool:
    from shapecli.app.pipeline import synthesize_design
    from shapecli.checks.stability import study
    from shapecli.config import load_task

    table = Table(
        "Grasp stability (thesis §7.2): designed against straight fingers",
        [
            "task",
            "U''(0) designed",
            "straight",
            "ratio",
            "rise at +-0.1 designed",
            "straight",
            "ratio",
            "time (s)",
        ],
    )
    tables.append(table)
    for name in ("stability_revolute", "stability_hoekens"):
        task = load_task(ROOT / "tasks" / f"{name}.yaml")
        design = synthesize_design(task)
        elapsed = median_time(lambda task=task, design=design: study(task, design), 3)
        result = study(task, design)
        d, s = result.designed, result.straight
        table.row(
            name,
            f"{d.curvature():.3f}",
            f"{s.curvature():.3f}",
            f"x{d.curvature() / s.curvature():.2f}",
            f"{d.rise(0.1):.4f}",
            f"{s.rise(0.1):.4f}",
            f"x{d.rise(0.1) / s.rise(0.1):.2f}",
            f"{elapsed:.2f}",
        )
    return True


SECTIONS = (
    "tasks",
    "targets",
    "objects",
    "hand",
    "field",
    "starts",
    "stability",
    "exporters",
    "batch",
    "simulate",
    "startup",
)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", nargs="+", choices=SECTIONS, help="run these sections only")
    parser.add_argument(
        "--out",
        type=Path,
        help=f"where to write the tables (default: {NUMBERS.relative_to(ROOT)} on a full "
        "run; with --only, nowhere unless given)",
    )
    args = parser.parse_args(argv)
    chosen = set(args.only or SECTIONS)
    out_file = args.out or (None if args.only else NUMBERS)
    tasks = shipped_tasks()
    out = Path(tempfile.mkdtemp(prefix="shapecli-bench-"))
    tables: list[Table] = []
    ok, hand_dict = True, None
    try:
        if "tasks" in chosen:
            ok &= task_times(tables, tasks, out)
        if "targets" in chosen:
            ok &= target_checks(tables, tasks)
        if "objects" in chosen:
            ok &= object_costs(tables)
        if "hand" in chosen:
            hand_ok, hand_dict = hand_times(tables, out)
            ok &= hand_ok
        if "field" in chosen:
            ok &= field_method(tables, tasks)
        if "starts" in chosen:
            ok &= start_choice(tables, tasks)
        if "stability" in chosen:
            ok &= stability(tables)
        if "exporters" in chosen:
            ok &= exporters(tables, hand_dict)
        if "batch" in chosen:
            ok &= batches(tables, out)
        if "simulate" in chosen:
            ok &= simulate_times(tables)
        if "startup" in chosen:
            ok &= start_up_times(tables)
    finally:
        shutil.rmtree(out, ignore_errors=True)
    result = "all targets met" if ok else "some targets missed"
    print(f"\n{result}")
    if out_file is not None:
        write_numbers(out_file, tables, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
