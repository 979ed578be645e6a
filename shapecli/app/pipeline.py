"""The one pipeline: a resolved task in, its design and every file it writes out.

``shapecli synth``, ``shapecli batch`` and the tests all run :func:`run`: synthesise
(:func:`shapecli.synth.synthesize`), check and assemble the design
(:func:`shapecli.design.build_design`), then the task's exports and renders, in memory; the
caller writes them (atomically) and reports.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from shapecli.app.hand_run import run_hand
from shapecli.design import build_design
from shapecli.design.derive import solved_derived
from shapecli.design.hand import HandDesign
from shapecli.export import export_files
from shapecli.export.hand import hand_default_formats
from shapecli.plot.hand import render_files
from shapecli.synth.task import Task

__all__ = ["Options", "Outcome", "run", "synthesize_design", "task_files"]


@dataclass(frozen=True)
class Options:
    """How to run a task: the solver (``exact`` or the thesis's ``field``), the field
    method's interpolation, whether to make the task's exports, and on how many processes
    a hand's checks and exports may run (:mod:`shapecli.app.hand_run`; the same files)."""

    method: str = "exact"
    interpolation: str = "rbf"
    export: bool = True
    workers: int = 1


@dataclass(frozen=True)
class Outcome:
    """A run's result: the design, its JSON form, the files to write ({name: bytes}, with
    design.json first), the design's diagnostics (:class:`shapecli.diagnostics.Diagnostic`)
    and the time each stage took (s)."""

    design: object
    design_dict: dict
    files: dict
    diagnostics: list = field(default_factory=list)
    stage_times: dict = field(default_factory=dict)


def synthesize_design(
    task: Task, method: str = "exact", interpolation: str = "rbf", first_contact: bool = True
):
    """Synthesise a task and check it: its Design (planar) or HandDesign (its ``auto``
    grasp values found first and its travel widened: the derived task, solved once by
    :func:`shapecli.design.derive.solved_derived`)."""
    return _derived_design(task, method, interpolation, first_contact)[1]


def _derived_design(task: Task, method: str, interpolation: str, first_contact: bool = True):
    """(the derived task, its design): derived and solved once, then checked."""
    task, solution = solved_derived(task, method, interpolation)
    return task, build_design(task, solution, method, first_contact)


def task_files(task: Task, design, design_dict: dict) -> dict[str, bytes]:
    """The exports the task asks for (a hand: the finger, the assembly and the renders)."""
    if isinstance(design, HandDesign):
        files = export_files(design_dict, None, hand_default_formats())
        return {**files, **render_files(task, design, design_dict)}
    spec = task.export
    if not spec.formats:
        return {}
    # the part the clearance check built is the one to export (built once)
    part = getattr(design, "part", None)
    return export_files(design_dict, spec.part, spec.formats, None, spec.annotate, part=part)


def run(task: Task, options: Options | None = None) -> Outcome:
    """Synthesise, check and export a task, in memory.

    Raises the solver's and the exporters' domain errors (:mod:`shapecli.errors`).
    """
    options = options or Options()
    started = time.perf_counter()
    if task.hand is not None and options.export and options.workers > 1:
        design, design_dict, files, solved = run_hand(task, options)  # derives it there
    else:
        task, design = _derived_design(task, options.method, options.interpolation)
        solved = time.perf_counter()
        design_dict = design.to_dict()
        files = {"design.json": design.to_json(design_dict).encode()}
        if options.export:
            files.update(task_files(task, design, design_dict))
    finished = time.perf_counter()
    times = {"synthesis": solved - started, "write": finished - solved}
    if isinstance(design, HandDesign):
        # writing design.json, and the part's files where asked (--no-export: none)
        design.stage_times["export" if options.export else "write"] = finished - solved
        times = dict(design.stage_times)
    return Outcome(design, design_dict, files, list(design.diagnostics), times)
