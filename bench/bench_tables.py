"""`make bench`'s shared parts: its targets, timing helpers, and the tables it prints and
writes to docs/numbers.md (each section a markdown table, printed row by row as it is
measured; the file headed by the machine and the date)."""

from __future__ import annotations

import datetime
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NUMBERS = ROOT / "docs" / "numbers.md"
SHAPECLI = [sys.executable, "-m", "shapecli"]
CORE_TARGET_S, CLI_TARGET_S, HELP_TARGET_S = 0.020, 1.0, 0.3
HAND_TARGET_S = 8.0  # the resolved MLab file end to end on 2 cores
START_TARGET_S = 0.050  # a later family's least-bending start
SIM_TARGET_S = 0.5  # per object and protocol step, one core
SIM_STEPS = 11  # close and settle, six gravity holds, four pushes
VALIDATE_TARGET_S = 0.5  # `shapecli validate TASK`, a command that loads the task models


def median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def run(args: list[str]) -> None:
    subprocess.run(args, check=True, capture_output=True)


def verdict(ok: bool, missed: str = "SLOW") -> str:
    return "ok" if ok else missed


HEADER = """# Numbers

Measured by `make bench` (`bench/bench.py`), which writes this file: do not edit it, run
`make bench` again. Times are wall-clock medians on the machine below, whose speed varies
with its load (a shared machine's by up to ~2x from hour to hour); "ok" marks a target met,
"SLOW" or "MISSED" one missed. `make bench-search` measures the design search (docs/search.md).
"""


def machine() -> str:
    """The machine the numbers were measured on, and when."""
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    return (
        f"- machine: {platform.platform()}, {platform.machine()}, {os.cpu_count()} CPUs "
        f"({platform.processor() or 'processor unknown'})\n"
        f"- python: {sys.version.split()[0]} ({platform.python_implementation()})\n"
        f"- date: {now}\n"
    )


class Table:
    """One section: a title, a note under it, a header row and the rows measured."""

    def __init__(self, title: str, headers: list[str], note: str = ""):
        self.title, self.headers, self.note = title, headers, note
        self.rows: list[list[str]] = []
        print(f"\n## {title}\n")
        if note:
            print(note + "\n")
        print(self._line(headers))
        print(self._line(["---"] * len(headers)))

    @staticmethod
    def _line(cells) -> str:
        return "| " + " | ".join(str(c) for c in cells) + " |"

    def row(self, *cells) -> None:
        assert len(cells) == len(self.headers), (self.title, cells)
        self.rows.append([str(c) for c in cells])
        print(self._line(cells), flush=True)

    def markdown(self) -> str:
        lines = [f"## {self.title}", ""]
        if self.note:
            lines += [self.note, ""]
        lines += [self._line(self.headers), self._line(["---"] * len(self.headers))]
        lines += [self._line(r) for r in self.rows]
        return "\n".join(lines) + "\n"


def write_numbers(path: Path, tables: list[Table], verdict: str) -> None:
    text = HEADER + "\n" + machine() + f"- result: {verdict}\n"
    for table in tables:
        text += "\n" + table.markdown()
    path.write_text(text, encoding="utf-8")
    print(f"\nwrote {path}")
