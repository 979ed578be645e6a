"""A planar design's failures per target (:mod:`shapecli.diagnostics`): the objects whose
first contact fails (verification 2) and those the whole part does not reach cleanly."""

from __future__ import annotations

from shapecli.diagnostics import failure

__all__ = ["first_contact_failures", "part_clearance_failures"]


def first_contact_failures(checks: list):
    """One failure per target whose objects' first contacts fail (verification 2)."""
    failed = [c for c in checks if not c.ok]
    out = []
    for target in dict.fromkeys(c.instance.target for c in failed):  # in check order
        mine = [c for c in failed if c.instance.target == target]
        first = mine[0]
        out.append(
            failure(
                "target",
                target,
                f"infeasible for this finger: {len(mine)} of "
                f"{sum(c.instance.target == target for c in checks)} objects fail their first "
                f"contact; first: {first.instance.shape.describe()} (finger "
                f"{first.instance.finger}): {first.reason}",
            )
        )
    return out


def part_clearance_failures(rows: list):
    """One failure per target whose objects the whole part does not reach cleanly."""
    out = []
    for target in dict.fromkeys(r.target for r in rows if not r.ok):
        mine = [r for r in rows if r.target == target]
        failed = [r for r in mine if not r.ok]
        first = failed[0]
        out.append(
            failure(
                "target",
                target,
                f"{len(failed)} of {len(mine)} objects are not reached cleanly by the whole "
                f"part; first: {first.object} (finger {first.finger}): {first.reason}",
            )
        )
    return out
