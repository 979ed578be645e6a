"""How far a failing design is from passing: a graded score, so the
search can tell a candidate whose contacts miss their plan by a hair from one that misses
by a mile. A share of failing objects is flat over most of a range (every candidate fails
every object) and gives differential evolution nothing to follow.

Each object's shortfall is 0 when it passes; when it fails, how many decades its worst
error exceeds the check's limit (``SHORTFALL_DECADES`` or more count as 1; a failure with
no error to measure -- never touched, the body or palm first, a collision -- counts 1),
from a floor of ``SHORTFALL_FLOOR`` so that any failure weighs more than none.
"""

from __future__ import annotations

import math

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.hand_hold import least_gravity

__all__ = ["object_shortfall", "mean_shortfall", "excess_shortfall", "hold_shortfall"]


def excess_shortfall(value: float, limit: float, decades: float = tol.SHORTFALL_DECADES) -> float:
    """0 when ``value`` <= ``limit``, else the floor plus its decades over the limit (1 from
    ``decades`` on)."""
    if not math.isfinite(value):
        return 1.0
    if value <= limit:
        return 0.0
    over = math.log10(value / limit) if limit > 0 else math.inf
    spread = 1.0 - tol.SHORTFALL_FLOOR
    return tol.SHORTFALL_FLOOR + spread * min(1.0, over / decades)


def object_shortfall(ok: bool, ratios, decades: float = tol.SHORTFALL_DECADES) -> float:
    """One object's shortfall from its errors over their limits (``ratios``: error / limit;
    none or NaN where the failure has nothing to measure)."""
    if ok:
        return 0.0
    finite = [r for r in ratios if math.isfinite(r)]
    worst = max(finite, default=math.inf)
    # a failure whose errors all lie within their limits failed on something else
    return excess_shortfall(worst, 1.0, decades) if worst > 1.0 else 1.0


def mean_shortfall(values) -> float:
    """The mean over the objects (0 with none)."""
    values = np.asarray(list(values), dtype=float)
    return float(values.mean()) if values.size else 0.0


def hold_shortfall(holds) -> float:
    """How far a candidate's objects (:class:`shapecli.checks.hand_hold.ObjectHold`) are
    from being held under gravity in all six directions (thesis §9.2): the mean over them of
    1 - the least of the object's gravity load margins (each the largest factor its load
    can grow by and still be balanced), 0 for an object held, 1 for one whose worst load
    cannot be balanced at all; 0 with none."""
    return mean_shortfall(
        0.0 if h.held_gravity else 1.0 - min(1.0, max(0.0, least_gravity(h).margin)) for h in holds
    )
