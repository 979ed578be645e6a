"""``shapecli batch``: many tasks in parallel, with a progress bar and a summary."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from shapecli import __version__
from shapecli.app.batch import (
    TaskResult,
    collect_tasks,
    expand_sweeps,
    junit_xml,
    task_hash,
)
from shapecli.app.executors import (
    Interrupted,
    SchedulerError,
    run_in_pool,
    run_on_cluster,
    run_serial,
)
from shapecli.atomic import write_atomic
from shapecli.cli.options import JsonOption, QuietOption, VerboseOption, emit_json, fail
from shapecli.cli.root import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, app
from shapecli.cli.tables import batch_table

__all__ = ["batch"]


@app.command()
def batch(
    specs: Annotated[
        list[str], typer.Argument(help="Task folders, globs, task files or .txt lists of them.")
    ],
    out: Annotated[
        Path, typer.Option("--out", "-o", help="Output root: OUT/NAME/ per task.")
    ] = Path("out"),
    jobs: Annotated[int, typer.Option("--jobs", "-j", min=1, help="Worker processes.")] = 1,
    sweep: Annotated[
        list[str] | None,
        typer.Option("--sweep", help="key=start:stop:count, repeatable: a grid of variants."),
    ] = None,
    rank_by: Annotated[
        str, typer.Option("--rank-by", help="Summary order: task, max_normal_error_deg, time_s.")
    ] = "task",
    changed_only: Annotated[
        bool, typer.Option("--changed-only", help="Skip tasks unchanged since the last run.")
    ] = False,
    junit: Annotated[
        Path | None, typer.Option("--junit", help="Also write a JUnit XML report here.")
    ] = None,
    no_export: Annotated[bool, typer.Option("--no-export", help="design.json only.")] = False,
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            help="Run on a Dask cluster (tcp://HOST:8786); needs shapecli[distributed]. "
            "Default: a local process pool.",
        ),
    ] = None,
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Synthesise, check and export many tasks in parallel; write OUT/summary.json.

    Exit code 0 when every task passes, 1 when any fails its checks, 2 when any task file
    cannot be used (the others still run). Each task's outputs land atomically in
    OUT/NAME/. Interrupted (Ctrl-C), it keeps the finished tasks, lists the rest as not
    run in summary.json, and exits 130; a rerun with --changed-only completes them.
    """

    if rank_by not in ("task", "max_normal_error_deg", "time_s"):
        raise fail(f"--rank-by: {rank_by!r}; expected task, max_normal_error_deg or time_s")
    paths = collect_tasks(specs)
    if not paths:
        raise fail(f"{' '.join(specs)}: no task files found")
    items, results = [], []
    stems = [p.stem for p in paths]
    for path in paths:
        # OUT/NAME: the file's stem, or parent-stem where two files share a stem
        name = path.stem if stems.count(path.stem) == 1 else f"{path.parent.name}-{path.stem}"
        try:
            text = path.read_text(encoding="utf-8")
            items += expand_sweeps(name, str(path), text, sweep or [])
        except (OSError, UnicodeDecodeError) as e:
            results.append(TaskResult(path.stem, str(path), "error", "", f"{path}: {e}"))
        except ValueError as e:
            raise fail(str(e)) from None
    previous = {}
    summary_path = out / "summary.json"
    if changed_only and summary_path.exists():
        try:
            old = json.loads(summary_path.read_text())
            previous = {t["task"]: t for t in old.get("tasks", [])}
        except (OSError, ValueError):
            previous = {}
    todo = []
    for item in items:
        before = previous.get(item.name)
        if (
            before
            and before.get("hash") == task_hash(item.text)
            and before["status"] in ("passed", "skipped")
        ):
            skipped = TaskResult(**{**before, "status": "skipped"})
            results.append(skipped)
        else:
            todo.append(item)
    progress = _BatchProgress(len(todo), quiet or json_out)
    not_run: list[str] = []
    interrupted = False
    try:
        if scheduler is not None:
            results += run_on_cluster(scheduler, todo, str(out), not no_export, progress)
        elif jobs == 1:
            results += run_serial(todo, str(out), not no_export, progress)
        else:
            results += run_in_pool(jobs, todo, str(out), not no_export, progress)
    except SchedulerError as e:
        raise fail(str(e)) from None
    except Interrupted as e:
        interrupted = True
        results += e.finished
    except KeyboardInterrupt:
        interrupted = True
    finally:
        progress.close()
    if interrupted:
        finished = {r.task for r in results}
        not_run = [item.name for item in todo if item.name not in finished]
    key = {
        "task": lambda r: r.task,
        "max_normal_error_deg": lambda r: (
            r.max_normal_error_deg is None,
            r.max_normal_error_deg or 0.0,
        ),
        "time_s": lambda r: r.time_s,
    }[rank_by]
    results.sort(key=key)
    summary = {
        "shapecli_version": __version__,
        "tasks": [r.to_dict() for r in results],
        "not_run": not_run,
        "interrupted": interrupted,
    }
    write_atomic(summary_path, json.dumps(summary, indent=1) + "\n")
    if junit is not None:
        write_atomic(junit, junit_xml(results, not_run))
    if json_out:
        emit_json(summary)
    elif not quiet:
        typer.echo(batch_table(results, not_run, verbose))
        typer.echo(f"wrote {summary_path}" + (f" and {junit}" if junit else ""))
    for r in results:
        if r.status in ("error", "failed"):
            typer.echo(r.message.splitlines()[0] if r.message else r.task, err=True)
    if interrupted:
        raise typer.Exit(130)
    statuses = {r.status for r in results}
    if "error" in statuses:
        raise typer.Exit(EXIT_BAD_INPUT)
    if "failed" in statuses:
        raise typer.Exit(EXIT_CHECK_FAILED)


class _BatchProgress:
    """A rich progress bar on a terminal, plain lines otherwise (CI logs)."""

    def __init__(self, total: int, quiet: bool) -> None:

        self.total, self.count, self.failed, self.quiet = total, 0, 0, quiet
        self.bar = None
        if not quiet and sys.stdout.isatty() and total:
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeRemainingColumn,
            )

            self.bar = Progress(
                TextColumn("{task.description}"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("failed: {task.fields[failed]}"),
                TimeRemainingColumn(),
            )
            self.bar.start()
            self.task = self.bar.add_task("batch", total=total, failed=0)

    def start(self, name: str) -> None:
        if self.bar is not None:
            self.bar.update(self.task, description=name)

    def done(self, result) -> None:
        self.count += 1
        self.failed += result.status in ("failed", "error")
        if self.bar is not None:
            self.bar.update(self.task, advance=1, failed=self.failed, description=result.task)
        elif not self.quiet:
            typer.echo(
                f"[{self.count}/{self.total}] {result.status:<7} {result.task} "
                f"({result.time_s:.2f} s)"
            )

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()
