"""Batch runs: many task files (and sweeps of one task) synthesised, checked and exported.

The pieces are plain functions so that a process pool (or, later, a cluster) can run them:
:func:`collect_tasks` finds the task files, :func:`expand_sweeps` turns one task into a
grid of variants, :func:`run_task` does one task from its YAML text to its outputs, landed
atomically in ``OUT/NAME/`` (written to a hidden temporary folder, then renamed), and
:func:`junit_xml` renders the results for CI systems.
"""

from __future__ import annotations

import glob
import hashlib
import itertools
import math
import os
import re
import shutil
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from shapecli import __version__
from shapecli.app.pipeline import Options, run
from shapecli.config import load_text
from shapecli.config.yaml_numbers import task_loader
from shapecli.errors import ShapeError, TaskError

__all__ = [
    "BatchItem",
    "TaskResult",
    "collect_tasks",
    "expand_sweeps",
    "parse_sweep",
    "run_task",
    "junit_xml",
    "task_hash",
]


@dataclass(frozen=True)
class BatchItem:
    """One unit of batch work: a task's YAML text under a (unique) name."""

    name: str
    source: str
    text: str


@dataclass
class TaskResult:
    """What happened to one batch item (JSON-ready)."""

    task: str
    source: str
    status: str  # passed | failed | error | skipped
    hash: str
    message: str = ""
    max_normal_error_deg: float | None = None
    max_position_error: float | None = None
    time_s: float = 0.0
    outputs: list[str] = field(default_factory=list)
    sweep: dict = field(default_factory=dict)
    # the design's first-contact checks (docs/conventions.md §2, "global"): objects checked /
    # failed; zero checked for a design without grasp targets
    first_contact_checked: int = 0
    first_contact_failed: int = 0

    def to_dict(self) -> dict:
        return asdict(self)


def task_hash(text: str) -> str:
    """Hash of a task's text and the shapecli version: unchanged hash, unchanged result."""

    return hashlib.sha256(f"{__version__}\n{text}".encode()).hexdigest()


def collect_tasks(specs: list[str]) -> list[Path]:
    """Task files from folders (every *.yaml / *.yml below), globs, files, or list files
    (``.txt``: one path per line, ``#`` comments). Sorted, duplicates removed."""
    found: list[Path] = []
    for spec in specs:
        path = Path(spec)
        if path.is_dir():
            found += sorted(p for p in path.rglob("*") if p.suffix in (".yaml", ".yml"))
        elif path.suffix == ".txt" and path.is_file():
            for line in path.read_text().splitlines():
                line = line.split("#", 1)[0].strip()
                if line:
                    entry = Path(line)
                    found.append(entry if entry.is_absolute() else path.parent / entry)
        elif any(ch in spec for ch in "*?["):
            found += sorted(Path(p) for p in glob.glob(spec, recursive=True))
        else:
            found.append(path)
    unique: dict[str, Path] = {}
    for p in found:
        unique.setdefault(str(p), p)
    return list(unique.values())


_SWEEP = re.compile(
    r"^(?P<key>[A-Za-z_][\w.\[\]]*)=(?P<start>[^:]+):(?P<stop>[^:]+):(?P<count>\d+)$"
)


def parse_sweep(spec: str) -> tuple[tuple, list[float]]:
    """``key=start:stop:count`` -> (YAML path, values). Keys are dotted, with [i] indices:
    ``mechanism.center[0]=-5:5:3``."""
    import numpy as np

    m = _SWEEP.match(spec.strip())
    if not m:
        raise ValueError(
            f"--sweep {spec!r}: expected key=start:stop:count, e.g. contacts[0].start_deg=0:20:5"
        )
    count = int(m["count"])
    if count < 1:
        raise ValueError(f"--sweep {spec!r}: count must be at least 1")
    start, stop = float(m["start"]), float(m["stop"])
    path: list = []
    for part in m["key"].split("."):
        name, *indices = re.split(r"\[(\d+)\]", part)
        if name:
            path.append(name)
        path += [int(i) for i in indices if i != ""]
    return tuple(path), [float(v) for v in np.linspace(start, stop, count)]


def expand_sweeps(name: str, source: str, text: str, sweeps: list[str]) -> list[BatchItem]:
    """The grid of variants of one task (every combination of the sweeps), each named
    ``NAME--key-value--...`` deterministically (the key's path dotted, e.g.
    ``cam--contacts.0.start_deg-5``), a valid task name. Without sweeps: the task itself."""

    import yaml

    if not sweeps:
        return [BatchItem(name, source, text)]
    axes = [parse_sweep(s) for s in sweeps]
    data = yaml.load(text, Loader=task_loader())
    # libyaml's dumper when present: the variants are written in the parent, serially, and
    # the pure-Python one took 4 ms each (a fifth of a 50-variant batch's serial time)
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    items = []
    for combo in itertools.product(*[values for _, values in axes]):
        variant = _deep_copy(data)
        labels = []
        for (path, _), value in zip(axes, combo, strict=True):
            _set(variant, path, value, source)
            labels.append(f"{'.'.join(map(str, path))}-{value:g}")
        variant_name = _safe(f"{name}--{'--'.join(labels)}")
        if isinstance(variant, dict):
            variant["name"] = variant_name
        items.append(
            BatchItem(variant_name, source, yaml.dump(variant, Dumper=dumper, sort_keys=False))
        )
    return items


def _deep_copy(obj):
    import copy

    return copy.deepcopy(obj)


def _set(data, path: tuple, value: float, source: str) -> None:
    node = data
    for key in path[:-1]:
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            raise ValueError(f"{source}: --sweep: {_path_label(path)} is not in the task") from None
    try:
        node[path[-1]]  # the swept key must exist: a sweep does not invent keys
        node[path[-1]] = value
    except (KeyError, IndexError, TypeError):
        raise ValueError(f"{source}: --sweep: {_path_label(path)} is not in the task") from None


def _path_label(path: tuple) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
    return out


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name)


def run_task(item: BatchItem, out_root: str, export: bool = True) -> TaskResult:
    """Load, synthesise, check and export one task; its outputs land in OUT/NAME atomically.

    Never raises for a problem with the task: it is reported in the result (status
    ``error`` for a task that cannot be used, ``failed`` for a design failing its checks).
    """
    start = time.perf_counter()
    result = TaskResult(
        task=item.name, source=item.source, status="error", hash=task_hash(item.text)
    )
    try:
        task = load_text(item.text, item.source)
        outcome = run(task, Options(export=export))
        design, files = outcome.design, outcome.files
    except TaskError as e:
        result.message = str(e)
    except ShapeError as e:
        result.message = f"{item.source}: {e}"
    except Exception as e:  # noqa: BLE001 - one bad task must not stop the batch
        result.message = f"{item.source}: internal error: {type(e).__name__}: {e}"
    else:
        result.status = "passed" if design.passed else "failed"
        if not design.passed:
            failures = [str(d) for d in outcome.diagnostics if d.level == "failure"]
            result.message = "; ".join(failures) or "fails its checks"
        result.first_contact_checked = len(design.first_contact)
        result.first_contact_failed = sum(not c.ok for c in design.first_contact)
        result.max_normal_error_deg = _finite(design.max_normal_error_deg)
        result.max_position_error = _finite(design.max_position_error)
        target = Path(out_root) / item.name
        _land(target, files)
        result.outputs = [str(target / name) for name in files]
    result.time_s = time.perf_counter() - start
    return result


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _land(target: Path, files: dict[str, bytes]) -> None:
    """Write files into a hidden temporary folder beside ``target``, then swap it in."""
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        for name, data in files.items():
            (tmp / name).write_bytes(data)
        old = None
        if target.exists():
            old = target.parent / f".{target.name}.old-{os.getpid()}"
            os.replace(target, old)
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def junit_xml(results: list[TaskResult], not_run: list[str]) -> str:
    """A JUnit XML report: one test case per task; failures and errors with messages."""
    from xml.sax.saxutils import escape, quoteattr

    failures = sum(r.status == "failed" for r in results)
    errors = sum(r.status == "error" for r in results)
    skipped = sum(r.status == "skipped" for r in results) + len(not_run)
    total = len(results) + len(not_run)
    seconds = sum(r.time_s for r in results)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<testsuites tests="{total}" failures="{failures}" errors="{errors}" '
        f'skipped="{skipped}" time="{seconds:.3f}">',
        f'  <testsuite name="shapecli batch" tests="{total}" failures="{failures}" '
        f'errors="{errors}" skipped="{skipped}" time="{seconds:.3f}">',
    ]
    for r in results:
        head = (
            f'    <testcase classname="shapecli" name={quoteattr(r.task)} '
            f'file={quoteattr(r.source)} time="{r.time_s:.3f}"'
        )
        if r.status == "passed":
            lines.append(head + "/>")
        elif r.status == "skipped":
            lines.append(head + '><skipped message="unchanged since the last run"/></testcase>')
        else:
            tag = "failure" if r.status == "failed" else "error"
            lines.append(
                head + f"><{tag} message={quoteattr(r.message[:200])}>"
                f"{escape(r.message)}</{tag}></testcase>"
            )
    for name in not_run:
        lines.append(
            f'    <testcase classname="shapecli" name={quoteattr(name)}>'
            '<skipped message="did not run (batch interrupted)"/></testcase>'
        )
    lines += ["  </testsuite>", "</testsuites>"]
    return "\n".join(lines) + "\n"
