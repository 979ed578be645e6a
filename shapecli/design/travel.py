"""The travel a design needs (mechanism ``widen_travel: true``).

A family whose configurations run past an end of the travel is infeasible as written
(thesis §4: the mechanism must reach every contact's configuration). With
``widen_travel`` the task is solved again with the travel at the joint's limit, and the
travel becomes the smallest one that holds the given travel and every family's
configurations with a margin: the first-contact and clearance checks then sweep the
widened travel, and the design reports it. A task that is feasible as written is left
exactly as it is.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from shapecli import tolerances as tol
from shapecli.diagnostics import warning
from shapecli.errors import LeavesTravel
from shapecli.synth import synthesize

__all__ = ["solved_widened", "travel_limit", "widened_travel"]


def travel_limit(task) -> tuple[float, float]:
    """How far the travel may widen: a revolute joint a half turn either way, a slide
    ``TRAVEL_WIDEN_SLIDE_REL`` x the task's size."""
    if task.mechanism.angular:
        return (-math.pi, math.pi)
    reach = tol.TRAVEL_WIDEN_SLIDE_REL * task.size
    return (-reach, reach)


def widened_travel(task):
    """``task`` with its travel widened to what its families need (unchanged when it needs
    nothing more, or does not allow it)."""
    return solved_widened(task)[0]


def solved_widened(task):
    """(:func:`widened_travel` of ``task``, the exact solution of that task, or None where
    ``task`` does not widen and so was not solved): the solve that shows the task solves is
    the one the design is made from, not repeated."""
    if not task.mechanism_spec.get("widen_travel", False):
        return task, None
    try:
        return task, synthesize(task)
    except LeavesTravel as e:
        first = e
    limit = travel_limit(task)
    lo, hi = task.mechanism.travel
    margin = tol.TRAVEL_WIDEN_MARGIN_REL * (hi - lo)
    try:
        solution = synthesize(replace(task, mechanism=_with_travel(task, limit)))
    except LeavesTravel:
        raise first from None  # not even the joint's limit reaches it
    used = np.concatenate([f.t for f in solution.families])
    lo = max(limit[0], min(lo, float(used.min()) - margin))
    hi = min(limit[1], max(hi, float(used.max()) + margin))
    widened = _widened(task, (lo, hi))
    try:  # a chosen start may move with the travel: the widened task must solve too
        return widened, synthesize(widened)
    except LeavesTravel:
        raise first from None


def _with_travel(task, travel: tuple[float, float]):
    return replace(task.mechanism, travel=(float(travel[0]), float(travel[1])))


def _widened(task, travel: tuple[float, float]):
    """``task`` with the mechanism's ``travel`` (rad or length), in its spec too, and a
    note saying so."""
    old = task.mechanism.travel
    if task.mechanism.angular:
        key, shown = "travel_deg", [math.degrees(v) for v in travel]
        before = [math.degrees(v) for v in old]
    else:
        key, shown, before = "travel", list(travel), list(old)
    unit = " deg" if task.mechanism.angular else f" {task.units}"
    note = warning(
        "mechanism",
        "",
        f"travel widened from [{before[0]:.6g}, {before[1]:.6g}]{unit} to "
        f"[{shown[0]:.6g}, {shown[1]:.6g}]{unit}: the families need it (widen_travel)",
    )
    return replace(
        task,
        mechanism=_with_travel(task, travel),
        mechanism_spec=task.mechanism_spec.replace(**{key: shown}),
        notes=tuple(task.notes) + (note,),
    )
