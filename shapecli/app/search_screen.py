"""A design search's candidate **screened** (thesis §9.2; :mod:`shapecli.app.search`):
synthesised, checked locally, closed on its *sampled* objects only and, when those pass,
its whole part closed on them too (:func:`screen`), and scored by one objective that the
search minimises.

Objective: a candidate that cannot be made scores ``UNMADE``; a gripper whose objects fail
their first contact 3 + their mean shortfall (:mod:`shapecli.checks.shortfall`: how many
decades each misses its limits by; its part, checked only after, counts as failing), 1
more if a family fails its local check (its part unchecked too: 4 at least); one whose
part fails (first contacts passing) 1 + its part rows' mean shortfall (by their
overlaps), 2 when the part cannot be built; its curvature's shortfall (min_radius, a
contact's bound; at most 1) added to each; a hand 1 + its objects', its surface's and its
curvature's shortfalls; one whose contacts pass but which does not hold every
sampled object under gravity, its hold shortfall (0..1; :mod:`shapecli.app.search_hold`);
one that passes scores minus its margin (at most 1), a share of its holding epsilon and
the share of the pushes it holds.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from shapecli import tolerances as tol
from shapecli.app.search_hold import holding
from shapecli.checks.shortfall import excess_shortfall, mean_shortfall, object_shortfall
from shapecli.design import build_design, close_on_targets
from shapecli.design.derive import solved_derived
from shapecli.design.hand import hand_design
from shapecli.errors import ShapeError, TaskError
from shapecli.targets.hand_objects import screen_objects

__all__ = ["MARGIN_CAP", "PART_UNBUILT", "UNMADE", "Evaluation", "screen"]

# objective of a candidate the task loader or the solver refuses: above every graded
# failure (a planar one's at most 1 + 2 for its part unchecked + 1 for its first contacts
# + 1 for its local check + 1 for its curvature, capped)
UNMADE = 7.0
# ... and of one whose profile makes its first contacts but whose part cannot be built
# (export.part): as bad as a part that overlaps everything, better than a first contact
# missed
PART_UNBUILT = 2.0
# a passing candidate's margin counts up to this (an infinite margin: nothing to keep clear)
MARGIN_CAP = 1.0


@dataclass(frozen=True)
class Evaluation:
    """One screened candidate: its values, objective, whether it passed, its margin and,
    when it failed, why (the first failures' messages)."""

    values: tuple[float, ...]
    objective: float
    passed: bool
    margin: float
    failures: tuple[str, ...] = ()
    seconds: float = 0.0
    epsilon: float = math.nan  # the least holding epsilon (NaN: not analysed)
    pushes: float = math.nan  # the pushes' share held (search_hold.HoldVerdict; NaN: none)

    def to_dict(self) -> dict:
        held = {"epsilon": self.epsilon} if math.isfinite(self.epsilon) else {}
        if math.isfinite(self.pushes):
            held["pushes"] = self.pushes
        return {
            "values": list(self.values),
            "objective": self.objective,
            "passed": self.passed,
            "margin": self.margin if math.isfinite(self.margin) else None,
            **held,
            "failures": list(self.failures),
        }


def screen(space, values) -> Evaluation:
    """Screen one candidate of a :class:`shapecli.config.search.SearchSpace` (pure: the
    same values give the same evaluation), on one BLAS thread: the same arithmetic whatever
    ``--jobs``, and parallel candidates do not oversubscribe the cores."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return _screened(space, values)


def _screened(space, values) -> Evaluation:

    started = time.perf_counter()
    values = tuple(float(v) for v in values)

    def done(
        objective, passed=False, margin=-math.inf, failures=(), epsilon=math.nan, pushes=math.nan
    ):
        seconds = time.perf_counter() - started
        return Evaluation(
            values, objective, passed, margin, tuple(failures), seconds, epsilon, pushes
        )

    try:
        task, solution = solved_derived(space.task_at(values))
        if task.hand is not None:
            objects = screen_objects(task.hand.objects)
            design = hand_design(task, solution, objects, tol.SEARCH_CONTACT_GRID)
            return _judged(done, design, holding(task, design, objects))
        design = build_design(task, solution, "exact", first_contact=False)
    except (TaskError, ShapeError) as e:
        return done(UNMADE, failures=[str(e).splitlines()[0]])
    local_failed = not design.local_passed
    if task.targets:
        # the whole part, once the profile passes, on a coarser sweep
        step = tol.SEARCH_PART_STEP_REL * task.size
        try:
            design = close_on_targets(task, design, True, not local_failed, step)
        except ShapeError as e:  # a part the task's dimensions cannot build
            return done(PART_UNBUILT, failures=[str(e).splitlines()[0]])
    failed = design.first_contact_failed + design.part_clearance_failed
    bend = design.curvature_shortfall  # a concave radius below the task's min_radius
    if local_failed or failed or not design.part_routed or bend:
        reasons = [str(d) for d in design.diagnostics if d.level == "failure"][:3]
        # the curvature's shortfall (a profile's and a contact's, each up to 1) capped at 1:
        # the tiers 1 + part and 3 + first contacts stay apart
        score = 1.0 + _planar_shortfall(design, not local_failed) + float(local_failed)
        score += min(bend, 1.0)
        return done(score, failures=reasons)
    return _passing(done, design, holding(task, design))


def _planar_shortfall(design, part_checked: bool) -> float:
    """How far a gripper's candidate is from passing (:mod:`shapecli.checks.shortfall`),
    first contacts first: with an object missing its first contact, or a family failing
    its local check (its whole part not checked then: counted as failing, 2), 2 + its
    objects' mean shortfall against the check's limits; else its whole-part clearance
    rows' mean shortfall (0..1), each graded by its largest overlap over the check's
    limit (``PART_SHORTFALL_DECADES``: the search follows a hub or a plate out of the
    palm), at least the floor when the part cannot be kept out."""
    if design.first_contact_failed or not part_checked:
        return 2.0 + mean_shortfall(
            object_shortfall(
                c.ok,
                (
                    c.normal_error_deg / tol.FIRST_CONTACT_NORMAL_DEG,
                    c.point_error / (tol.FIRST_CONTACT_POINT_REL * c.instance.shape.size),
                ),
            )
            for c in design.first_contact
        )
    part = mean_shortfall(
        object_shortfall(r.ok, (r.overlap / r.limit,), tol.PART_SHORTFALL_DECADES)
        for r in design.part_clearance
    )
    return part if design.part_routed else max(part, tol.SHORTFALL_FLOOR)


def _judged(done, design, hold=None):
    """A hand candidate, closed on its sampled objects: 1 + its objects' mean shortfall +
    the surface's (how far it misses its strips; :mod:`shapecli.checks.shortfall`), or
    minus its margin (:func:`shapecli.checks.margin.hand_margin`: the check's slack); a
    concave radius below the task's min_radius adds its shortfall."""
    bend = design.curvature_shortfall
    if design.first_contact_failed or not design.surface_passed or bend:
        reasons = [str(d) for d in design.diagnostics if d.level == "failure"][:3]
        point_limit = tol.SURFACE_POSITION_REL * design.size
        objects = mean_shortfall(
            object_shortfall(c.ok, c.limit_shares(design.size)) for c in design.first_contact
        )
        surface = max(
            excess_shortfall(design.strip_normal_error_deg, tol.STRIP_NORMAL_DEG),
            excess_shortfall(design.max_normal_error_deg, tol.SURFACE_NORMAL_DEG),
            excess_shortfall(design.max_position_error, point_limit),
        )
        return done(1.0 + objects + surface + bend, failures=reasons)
    return _passing(done, design, hold)


def _passing(done, design, hold=None):
    """A candidate whose contacts pass scores minus its margin (infinite without one:
    capped); with ``hold`` (:func:`shapecli.app.search_hold.holding`) it passes only when
    it holds every object under gravity, else scores its hold shortfall (0..1: between
    failing and passing), and its least epsilon and the share of the pushes it holds add to
    its margin."""
    margin = design.margin.value if design.margin is not None else math.inf
    if hold is None:
        return done(-min(margin, MARGIN_CAP), True, margin)
    verdict = hold()
    if not verdict.held:
        return done(verdict.shortfall, failures=verdict.failures, epsilon=verdict.epsilon)
    return done(
        -verdict.margin(margin, MARGIN_CAP),
        True,
        margin,
        epsilon=verdict.epsilon,
        pushes=verdict.pushes,
    )
