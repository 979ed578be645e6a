"""Holding in the design search (thesis §9.2: "being able to produce a given contact normal
does not mean the effector will be able to exert enough force"): a candidate whose sampled
objects all pass their first-contact check passes the screen only when the holding
analysis (:mod:`shapecli.checks.hold`) holds every one of them under gravity in all six
directions at the task's friction and grip; a passing candidate's least epsilon and the
share of the pushes it holds add to its margin. A task opts out with
``search: {hold: false}`` (first contact alone)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.hand_hold import gravity_drops
from shapecli.checks.hold_conditions import HoldConditions
from shapecli.checks.shortfall import hold_shortfall
from shapecli.design.build import holds_of
from shapecli.design.hand import hand_holds_of

__all__ = ["HoldVerdict", "hold_verdict", "holding", "search_holds"]


def search_holds(task) -> bool:
    """Whether the search judges ``task``'s candidates by holding (its ``search`` section's
    ``hold``, default on)."""
    section = getattr(task, "search", None)
    return True if section is None else bool(section.hold)


def holding(task, design, objects=None):
    """The candidate's holding verdict, to reach once its contacts pass (a callable giving
    its :class:`HoldVerdict`), or None: the task opts out, or a planar task without a
    gripper (no holding analysis: a finger alone, as synth's)."""
    if not search_holds(task):
        return None
    if task.hand is None and task.gripper is None:
        return None
    simulation = None if task.simulation is None else task.simulation.to_dict()
    friction = HoldConditions.of(simulation, task.units).friction

    def verdict() -> HoldVerdict:
        # gravity judges a candidate; the pushes (the same LPs) only rank passing ones
        if task.hand is not None:
            return hold_verdict(hand_holds_of(task, design, objects, screen=True), friction)
        return hold_verdict(holds_of(task, design), friction)

    return verdict


@dataclass(frozen=True)
class HoldVerdict:
    """Whether every analysed object is held under gravity, the mean shortfall from it
    (:func:`shapecli.checks.shortfall.hold_shortfall`), the least epsilon (NaN: no object
    analysed), the mean over the objects of their least push margin capped at 1 (NaN: no
    pushes analysed) and, when not held, which objects and loads fail."""

    held: bool
    shortfall: float
    epsilon: float
    failures: tuple[str, ...] = ()
    pushes: float = math.nan

    def margin(self, margin: float, cap: float) -> float:
        """The search's margin of a passing candidate: its check margin (up to ``cap``) plus
        ``SEARCH_EPSILON_WEIGHT`` x its least epsilon plus ``SEARCH_PUSH_WEIGHT`` x its
        pushes' share held (each left out where none is analysed)."""
        bonus = tol.SEARCH_EPSILON_WEIGHT * self.epsilon if math.isfinite(self.epsilon) else 0.0
        if math.isfinite(self.pushes):
            bonus += tol.SEARCH_PUSH_WEIGHT * self.pushes
        return min(margin, cap) + bonus


def hold_verdict(holds, friction: float | None = None) -> HoldVerdict:
    """The verdict on a candidate's holding analysis (``friction``: the task's, named in the
    failure)."""
    holds = list(holds)
    dropped = [h for h in holds if not h.held_gravity]
    least = min((h.epsilon for h in holds if not math.isnan(h.epsilon)), default=math.nan)
    if not dropped:
        return HoldVerdict(True, 0.0, least, pushes=_pushes_held(holds))
    return HoldVerdict(False, hold_shortfall(holds), least, tuple(gravity_drops(holds, friction)))


def _pushes_held(holds) -> float:
    """The mean over the objects of their least push margin, capped at 1 (1: every push
    held; NaN: no push analysed)."""
    least = [
        min(x.margin for x in pushes)
        for pushes in ([x for x in h.loads if x.load.startswith("push")] for h in holds)
        if pushes
    ]
    return float(np.mean(np.minimum(least, 1.0))) if least else math.nan
