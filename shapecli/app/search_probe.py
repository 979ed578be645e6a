"""Where to look when a design search finds nothing: each free parameter screened past
the ends of its range, the others at the best candidate's values. A failing candidate's
objective is graded, not exact, so the best value's place in its range can mislead (a best
at the lower end where the passing values lie past the upper one): the probes say which
range, widened, holds a passing candidate."""

from __future__ import annotations

from dataclasses import dataclass

from shapecli import tolerances as tol

__all__ = ["Probe", "probe_beyond"]


@dataclass(frozen=True)
class Probe:
    """One screened candidate past an end of one parameter's range."""

    parameter: str
    end: str  # "lower" | "upper"
    value: float
    passed: bool
    objective: float
    failures: tuple[str, ...]

    def to_dict(self) -> dict:
        return {
            "path": self.parameter,
            "end": self.end,
            "value": self.value,
            "passed": self.passed,
            "objective": self.objective,
            "failures": list(self.failures[:1]),
        }


def probe_beyond(space, best, evaluate) -> list[Probe]:
    """Every parameter of ``space`` (but a normal offset searched in its cone: past it the
    task is invalid) moved past each end of its range by the
    ``SEARCH_PROBE_STEPS_REL`` shares of its span, the others at ``best``; screened in
    one batch by ``evaluate`` (the search's :class:`~shapecli.app.search.Evaluator`)."""
    rows, batch = [], []
    for i, p in enumerate(space.parameters):
        if getattr(p, "cone", False):
            continue  # past its cone a normal offset is a task error, not a candidate
        span = p.hi - p.lo
        for end, edge, sign in (("lower", p.lo, -1.0), ("upper", p.hi, 1.0)):
            for share in tol.SEARCH_PROBE_STEPS_REL:
                values = [float(v) for v in best]
                values[i] = edge + sign * share * span
                rows.append((p.name, end, values[i]))
                batch.append(tuple(values))
    return [
        Probe(name, end, value, e.passed, e.objective, tuple(e.failures))
        for (name, end, value), e in zip(rows, evaluate(batch), strict=True)
    ]
