"""`make bench-search`: the design search on task files it was not tuned for
(bench/search/*.yaml), and its speed-up from one job to two.

Prints a table: task, evaluations, time, margin, passed; then the screen's time per
candidate and the speed-up of the search from --jobs 1 to --jobs 2 on one task. Not part
of `make test` (minutes, and timing).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
TASKS = sorted((HERE / "search").glob("*.yaml"))


def _synth(task: Path, out: Path, jobs: int, budget: int, seed: int) -> tuple[int, float]:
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
    if done.returncode not in (0, 1):
        print(done.stderr, file=sys.stderr)
    return done.returncode, time.perf_counter() - started


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--budget", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--speedup-task", default="disk_scale_revolute")
    args = parser.parse_args()
    rows, failed = [], 0
    with tempfile.TemporaryDirectory() as tmp:
        print(f"{'task':<24} {'evals':>6} {'time s':>8} {'per eval':>9} {'margin':>8}  passed")
        for task in TASKS:
            out = Path(tmp) / task.stem
            code, seconds = _synth(task, out, args.jobs, args.budget, args.seed)
            if not (out / "design.json").exists():
                print(f"{task.stem:<24} {'-':>6} {seconds:8.1f} {'-':>9} {'-':>8}  error")
                failed += 1
                continue
            design = json.loads((out / "design.json").read_text())
            search = design["search"]
            margin = (design["checks"].get("margin") or {}).get("value")
            passed = design["checks"]["passed"]
            failed += not passed
            per = search["time_s"] / max(search["evaluations"], 1) * args.jobs
            rows.append((task.stem, search["evaluations"], seconds, margin, passed))
            m = "-" if margin is None else f"{margin:.4f}"
            why = "yes" if passed else "NO: " + "; ".join(design["checks"]["warnings"][:2])
            print(
                f"{task.stem:<24} {search['evaluations']:>6} {seconds:8.1f} {per:9.2f} "
                f"{m:>8}  {why}"
            )
        task = HERE / "search" / f"{args.speedup_task}.yaml"
        times = {}
        for jobs in (1, 2):
            out = Path(tmp) / f"speedup-{jobs}"
            _synth(task, out, jobs, 60, args.seed)
            times[jobs] = json.loads((out / "design.json").read_text())["search"]["time_s"]
        print(
            f"\nsearch of {task.stem}, 60 candidates: --jobs 1 {times[1]:.1f} s, --jobs 2 "
            f"{times[2]:.1f} s: speed-up x{times[1] / times[2]:.2f}"
        )
        seeds = []
        for seed in (1, 2, 3):
            out = Path(tmp) / f"seed-{seed}"
            _synth(task, out, args.jobs, 100, seed)
            design = json.loads((out / "design.json").read_text())
            margin = (design["checks"].get("margin") or {}).get("value")
            seeds.append(
                f"seed {seed}: {'pass' if design['checks']['passed'] else 'FAIL'}, "
                f"margin {margin:.4f}"
                if margin is not None
                else f"seed {seed}: -"
            )
        print(f"{task.stem}, 100 candidates per seed: " + "; ".join(seeds))
    print(f"{len(TASKS) - failed} of {len(TASKS)} tasks pass")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
