"""Where along one stage's parameter no two grasps claim one part of the finger
(:mod:`shapecli.synth.claims`).

A hand stage whose start passes only in a window a fraction of a degree wide (the MLab
Hand's cylinder pad: below it the pad lies inside the enveloped spheres, above it the
cradle inside the upright cylinders) is hard to find by sampling the whole range. The
strips alone tell where the window can be: solving them (~10 ms a candidate, no surface,
no objects closed on) on a grid of the parameter, and more densely where the claim changes,
gives the values at which no strip lies inside another grasp's objects.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from shapecli.errors import ShapeError, TaskError
from shapecli.synth.claims import claims
from shapecli.synth.spatial import solve_strip

__all__ = ["CLAIM_SCAN_GRID", "claim_free", "narrowed", "scanned"]

# the parameter's range in 80 steps (0.25 deg on a start's usual 20 deg), and 8 more values
# between two steps whose claims differ: a window where neither grasp claims the other's
# part of the finger is found down to ~0.03 deg
CLAIM_SCAN_GRID = 81
CLAIM_SCAN_REFINE = 8


def claim_free(space, at=None) -> list[float] | None:
    """The values of a hand ``space``'s (a stage's) start at which no strip lies inside
    another grasp's objects, or None when the strips cannot tell (no start, not a hand, the
    stage's own strip never solved). A stage of one parameter scans it; of several, its
    one ``start_deg`` (:func:`scanned`), the others at ``at`` (values of every parameter,
    the scanned one's ignored; default: their ranges' middles)."""
    k = scanned(space)
    if k is None:
        return None
    p = space.parameters[k]
    rest = list(at) if at is not None else [0.5 * (q.lo + q.hi) for q in space.parameters]

    def label(x):
        return _label(space, [*rest[:k], float(x), *rest[k + 1 :]])

    xs = np.linspace(p.lo, p.hi, CLAIM_SCAN_GRID)
    labels = [label(x) for x in xs]
    if all(lab is None for lab in labels):
        return None
    free = [float(x) for x, lab in zip(xs, labels, strict=True) if lab == ()]
    for a, b, la, lb in zip(xs, xs[1:], labels, labels[1:], strict=False):
        if la != lb and la and lb:  # the claim changes: a window may lie between
            for x in np.linspace(a, b, CLAIM_SCAN_REFINE + 2)[1:-1]:
                if label(x) == ():
                    free.append(float(x))
    return sorted(free)


def scanned(space) -> int | None:
    """Which of a stage's parameters the claim scan moves: its only one, or of several the
    one start (``...start_deg``); None when there is none or more than one."""
    if len(space.parameters) == 1:
        return 0
    starts = [i for i, p in enumerate(space.parameters) if p.name.endswith("start_deg")]
    return starts[0] if len(starts) == 1 else None


def narrowed(space, free: list[float]):
    """``space`` with its scanned parameter's range (:func:`scanned`) cut to ``free``'s
    span and a grid step around it (within the original range)."""
    k = scanned(space)
    p = space.parameters[k]
    step = (p.hi - p.lo) / (CLAIM_SCAN_GRID - 1)
    lo, hi = max(p.lo, min(free) - step), min(p.hi, max(free) + step)
    parameters = list(space.parameters)
    parameters[k] = replace(p, lo=lo, hi=hi)
    return replace(space, parameters=tuple(parameters))


def _label(space, values: list[float]):
    """Which strips claim which grasps' objects at ``values`` (() when none; None when the
    stage's task has no hand or its strips cannot be solved there)."""

    try:
        task = space.task_at(values)
        if task.hand is None:
            return None
        strips = [
            solve_strip(task.mechanism, f, start, task.size)
            for f, start in zip(task.families, task.starts, strict=True)
            if start is not None
        ]
    except (TaskError, ShapeError):
        return None
    found = claims(task.mechanism, strips, task.hand.objects, task.size)
    return tuple(sorted((grasp, strip) for _, _, _, grasp, strip in found))
