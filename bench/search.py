"""`make bench-search`: the design search on task files it was not tuned for
(bench/search/*.yaml, and the MLab specification changed as a new user would:
:func:`hand_specifications`), and its speed-up from one job to two.

Prints a table: task, evaluations, time, a candidate's mean screen time on one core, margin,
passed; then the speed-up of the search from --jobs 1 to --jobs 2 and the quality bars,
each PASS or FAIL (the exit status counts failing rows and bars). Not part of `make test`
(minutes, and timing).
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
TASKS = sorted((HERE / "search").glob("*.yaml"))
HAND_SPEC = HERE.parent / "tasks" / "mlab_hand.yaml"
SCALAR_LENGTHS = (
    "palm_radius",
    "width",
    "tip_width",
    "crown_radius",
    "height",
    "axis_x",
    "length",
    "thickness",
    "hub_radius",
    "palm_thickness",
)
RANGE_LENGTHS = ("radius", "side", "taper_z", "z", "point")


def _scaled(node, factor: float, key: str = ""):
    """Every length of a hand task's data times ``factor`` (angles, counts, auto kept)."""
    if isinstance(node, dict):
        if "search" in node:  # a free parameter's range: scaled where it is a length
            if key not in SCALAR_LENGTHS and key not in RANGE_LENGTHS:
                return node
            lo, hi = node["search"]
            return {"search": [lo * factor, hi * factor]}
        return {k: _scaled(v, factor, k) for k, v in node.items()}
    if isinstance(node, list) and key in RANGE_LENGTHS:
        return [v * factor if isinstance(v, (int, float)) else v for v in node]
    if isinstance(node, list):
        return [_scaled(v, factor, key) for v in node]
    if key in SCALAR_LENGTHS and isinstance(node, (int, float)) and not isinstance(node, bool):
        return node * factor
    return node


def hand_specifications() -> dict[str, dict]:
    """The MLab specification, and changed as a new user would, as task data: palm radius
    1.75, 2.25 and 2.5 in (the joint moved with it), every object range x0.8 and x1.2, the
    palm 2.2 in with every range x1.1, the task in mm, the three sphere and cylinder grasps
    alone, the pinch alone, the fingertip spheres held at 2.9 in."""
    import yaml

    base = yaml.safe_load(HAND_SPEC.read_text())
    out = {}

    def variant(name, change):
        data = yaml.safe_load(yaml.safe_dump(base))
        change(data)
        data["name"] = f"mlab-{name}"
        out[f"hand_{name}"] = data

    def palm(r):
        def change(d):
            d["hand"]["palm_radius"] = r
            d["mechanism"]["point"][0] = r

        return change

    def ranges(f):
        def change(d):
            for g in d["hand"]["grasps"]:
                key = "side" if g["type"] == "pinch" else "radius"
                g[key] = [v * f for v in g[key]]

        return change

    def only(*types):
        def change(d):
            d["hand"]["grasps"] = [g for g in d["hand"]["grasps"] if g["type"] in types]
            for g in d["hand"]["grasps"]:
                # alone, a pinch has no pad to find its start on or take its height from
                # (the loader says so): the range and the height a user would then give
                if types == ("pinch",) and g["start_deg"] == "auto":
                    g["start_deg"] = {"search": [-8, 8]}
                if types == ("pinch",) and g.get("height") == "auto":
                    g["height"] = 2.0

        return change

    def fingertip_height(h):
        def change(d):
            for g in d["hand"]["grasps"]:
                if g["type"] == "circular_fingertip":
                    g["height"] = h

        return change

    def mm(d):
        # the task's search section is settings, not a free value or a length
        d.update(_scaled({k: v for k, v in d.items() if k not in ("units", "search")}, 25.4))
        d["units"] = "mm"

    variant("spec", lambda d: None)  # the specification itself (the <= 10 min bar)
    variant("palm_1.75", palm(1.75))
    variant("palm_2.25", palm(2.25))
    variant("palm_2.5", palm(2.5))
    variant("ranges_x0.8", ranges(0.8))
    variant("ranges_x1.2", ranges(1.2))
    variant("palm_2.2_x1.1", lambda d: (palm(2.2)(d), ranges(1.1)(d)))
    variant("mm", mm)
    variant(
        "spheres_cylinders",
        only("circular_enveloping", "circular_fingertip", "prismatic_fingertip"),
    )
    variant("pinch_only", only("pinch"))
    variant("fingertip_2.9", fingertip_height(2.9))
    return out


def _synth(task: Path, out: Path, jobs: int, budget: int, seed: int) -> tuple[int, float, str]:
    started = time.perf_counter()
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "shapecli",
            "synth",
            str(task),
            "--out",
            str(out),
            "--jobs",
            str(jobs),
            "--budget",
            str(budget),
            "--seed",
            str(seed),
            "--no-export",
            "-q",
        ],
        capture_output=True,
        text=True,
    )
    return done.returncode, time.perf_counter() - started, done.stderr


def _speedup(task: Path, tmp: Path, budget: int, seed: int, known: dict | None = None) -> float:
    """The search's wall time (its own clock) with --jobs 1 and --jobs 2, same candidates:
    the speed-up. ``known``: jobs -> a time already measured (not searched again)."""
    times = dict(known or {})
    for jobs in (j for j in (1, 2) if j not in times):
        out = tmp / f"speedup-{task.stem}-{jobs}"
        _synth(task, out, jobs, budget, seed)
        times[jobs] = json.loads((out / "design.json").read_text())["search"]["time_s"]
    print(
        f"\nsearch of {task.stem}, {budget} candidates: --jobs 1 {times[1]:.1f} s, --jobs 2 "
        f"{times[2]:.1f} s: speed-up x{times[1] / times[2]:.2f}"
    )
    return times[1] / times[2]


def _seeded(task: Path, out: Path, jobs: int, budget: int, seed: int) -> tuple[bool, str]:
    """Search ``task`` with ``seed``: whether its design passes, and a line saying so (its
    margin and values, or why it fails)."""
    _, seconds, stderr = _synth(task, out, jobs, budget, seed)
    if not (out / "design.json").exists():
        why = stderr.strip().splitlines()[-1] if stderr.strip() else "no design"
        return False, f"seed {seed}: FAIL in {seconds:.0f} s ({why})"
    design = json.loads((out / "design.json").read_text())
    ok = design["checks"]["passed"]
    margin = (design["checks"].get("margin") or {}).get("value")
    m = "-" if margin is None else f"{margin:.4g}"
    values = ", ".join(f"{p['value']:.4g}" for p in design["search"]["parameters"])
    why = "" if ok else " (" + "; ".join(design["checks"]["warnings"][:2]) + ")"
    verdict = "pass" if ok else "FAIL"
    return ok, f"seed {seed}: {verdict} in {seconds:.0f} s, margin {m}, values {values}{why}"


def _bars(bars: list[tuple[str, bool]]) -> int:
    """Print the quality bars, each PASS or FAIL; how many fail."""
    if bars:
        print("\nbars:")
    for text, ok in bars:
        print(f"  {'PASS' if ok else 'FAIL'}  {text}")
    return sum(not ok for _, ok in bars)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--budget", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--speedup-task", default="disk_scale_revolute")
    parser.add_argument("--hand-budget", type=int, default=300)
    parser.add_argument(
        "--only", choices=("planar", "hands"), default=None, help="one table (default: both)"
    )
    parser.add_argument(
        "--hands", default="", help="comma-separated hand rows to run, e.g. spec,mm (default: all)"
    )
    parser.add_argument(
        "--hand-seeds",
        default="1,2",
        help="other seeds the MLab specification is searched with (comma-separated; '': none)",
    )
    parser.add_argument(
        "--hand-speedup-budget",
        type=int,
        default=None,
        help="candidates of the MLab specification searched with --jobs 1 and 2 (default: "
        "--hand-budget, whose --jobs 2 time is the specification's row; 0: skip)",
    )
    args = parser.parse_args()
    rows, failed = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        tasks = [] if args.only == "hands" else list(TASKS)
        budgets = {t: args.budget for t in tasks}
        if args.only != "planar":
            import yaml

            chosen = {f"hand_{h}" for h in args.hands.split(",") if h}
            for name, data in hand_specifications().items():
                if chosen and name not in chosen:
                    continue
                path = Path(tmp) / f"{name}.yaml"
                path.write_text(yaml.safe_dump(data, sort_keys=False))
                tasks.append(path)
                budgets[path] = args.hand_budget
        print(f"{'task':<24} {'evals':>6} {'time s':>8} {'s/cand.':>9} {'margin':>8}  passed")
        for task in tasks:
            out = Path(tmp) / task.stem
            code, seconds, stderr = _synth(task, out, args.jobs, budgets[task], args.seed)
            if not (out / "design.json").exists():
                why = stderr.strip().splitlines()[-1] if stderr.strip() else f"exit {code}"
                print(f"{task.stem:<24} {'-':>6} {seconds:8.1f} {'-':>9} {'-':>8}  NO: {why}")
                failed += 1
                continue
            design = json.loads((out / "design.json").read_text())
            search = design["search"]
            margin = (design["checks"].get("margin") or {}).get("value")
            passed = design["checks"]["passed"]
            failed += not passed
            per = (search.get("screen_s") or {}).get("mean", math.nan)  # on one core
            rows.append((task.stem, search["evaluations"], seconds, margin, passed, per))
            m = "-" if margin is None else f"{margin:.4f}"
            why = "yes" if passed else "NO: " + "; ".join(design["checks"]["warnings"][:2])
            print(
                f"{task.stem:<24} {search['evaluations']:>6} {seconds:8.1f} {per:9.2f} "
                f"{m:>8}  {why}"
            )
        print(f"{len(tasks) - failed} of {len(tasks)} tasks pass")
        bars = []
        hands = [r for r in rows if r[0].startswith("hand_")]
        spec = [r for r in hands if r[0] == "hand_spec"]
        if spec and args.jobs == 2:
            bars.append(
                (f"the MLab specification in {spec[0][2]:.0f} s <= 600 s", spec[0][2] <= 600)
            )
        if hands:
            worst = max(r[5] for r in hands)
            bars.append(
                (f"a hand candidate's screen: mean {worst:.2f} s (worst row) <= 1 s", worst <= 1)
            )
        for seed in [int(v) for v in args.hand_seeds.split(",") if v] if hands else []:
            out = Path(tmp) / f"hand-seed-{seed}"
            ok, line = _seeded(HAND_SPEC, out, args.jobs, args.hand_budget, seed)
            print(f"MLab specification, {line}")
            bars.append((f"the MLab specification passes with seed {seed}", ok))
        speedup_budget = args.hand_speedup_budget
        if speedup_budget is None:
            speedup_budget = args.hand_budget
        if args.only != "planar" and speedup_budget:
            known = {}
            if spec and args.jobs == 2 and speedup_budget == args.hand_budget:
                row = json.loads((Path(tmp) / "hand_spec" / "design.json").read_text())
                known[2] = row["search"]["time_s"]  # the same search: not run again
            x = _speedup(HAND_SPEC, Path(tmp), speedup_budget, args.seed, known)
            bars.append((f"hand search speed-up x{x:.2f} >= 1.7", x >= 1.7))
        if args.only == "hands":
            return failed + _bars(bars)
        task = HERE / "search" / f"{args.speedup_task}.yaml"
        x = _speedup(task, Path(tmp), 60, args.seed)
        bars.append((f"{task.stem} search speed-up x{x:.2f} >= 1.7", x >= 1.7))
        for seed in (1, 2, 3):
            ok, line = _seeded(task, Path(tmp) / f"seed-{seed}", args.jobs, 100, seed)
            print(f"{task.stem}, 100 candidates, {line}")
            bars.append((f"{task.stem} passes with seed {seed}", ok))
        failed += _bars(bars)
    return failed


if __name__ == "__main__":
    raise SystemExit(main())
