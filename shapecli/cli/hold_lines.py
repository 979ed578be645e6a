"""The report's lines on holding (thesis §9.2): the holding analysis per grasp or target,
where each contact given as a cone put its normal, and how far apart in the travel a
hand's fingers first touch its objects."""

from __future__ import annotations

import math

from shapecli import tolerances as tol

__all__ = ["cone_lines", "hold_lines", "planar_hold_lines", "touch_spread_lines"]


def touch_spread_lines(checks) -> list[str]:
    """Per grasp whose fingers have strips of their own: how far apart in the travel they
    first touch its objects (one motor drives them: the first to touch pushes the object
    until the others arrive)."""
    from shapecli.checks.touch_spread import touch_spreads

    lines = []
    for row in touch_spreads(checks):
        spread = row["largest_spread_deg"]
        fingers = ", ".join(
            f"finger {k} at {'-' if v is None else f'{v:.3g}'}" for k, v in row["fingers"].items()
        )
        said = "a finger never touches" if spread is None else f"within {spread:.3g} deg"
        lines.append(
            f"  touch spread {row['grasp']}: the fingers first touch each of its "
            f"{row['objects']} objects {said} of each other (largest at {row['at']}: {fingers} deg)"
        )
    return lines


def hold_lines(holds) -> list[str]:
    """The holding analysis per grasp: how many sampled objects are held under gravity in
    all six directions and against the four pushes, the least epsilon, and the loads that
    fail, with how many objects fail each and the least margin (how much of it is held)."""
    return _hold_rows(
        holds,
        "  holding (thesis §9.2: friction cones, one motor's torque shared by the fingers, "
        "the palm; the physics check's loads):",
    )


def cone_lines(targets) -> list[str]:
    """Where each contact given as a cone (thesis §9.2) put its normal in it."""
    return [
        f"  contact cone {t.name}: normal turned {_turn(t.cone['normal_offset_deg'])} from "
        f"the stated one, within +-{t.cone['half_angle_deg']:.4g} deg"
        for t in targets
        if getattr(t, "cone", None)
    ]


def _turn(offset) -> str:
    """A cone's offset: one angle, or a list along the family from its first object."""
    if isinstance(offset, list):
        return f"{' .. '.join(f'{v:.4g}' for v in offset)} deg along the family"
    return f"{offset:.4g} deg"


def planar_hold_lines(holds) -> list[str]:
    """A planar gripper's holding analysis per target (:mod:`shapecli.checks.planar_hold`):
    as :func:`hold_lines`, its loads the planar physics check's."""
    return _hold_rows(
        holds,
        "  holding (thesis §9.2: friction cones at the first contacts and the palm, the "
        "motor's stall torque through each finger's joint; simulate's loads, gravity along "
        "z by friction across the plate):",
    )


def _hold_rows(holds, header: str) -> list[str]:
    from shapecli.checks.hand_hold import hold_summary

    lines = [header]
    for row in hold_summary(holds):
        mine = [h for h in holds if h.grasp == row["grasp"]]
        worst: dict = {}  # per failing load: its least margin and how many objects fail it
        for h in mine:
            for load in h.loads:
                if not load.held:
                    least, count = worst.get(load.load, (math.inf, 0))
                    worst[load.load] = (min(least, load.margin), count + 1)
        failing = ", ".join(
            f"{k} ({n} of {len(mine)}; held to {_share(v)} of it)" for k, (v, n) in worst.items()
        )
        lines.append(
            f"    {row['grasp']}: {row['held_gravity']} of {row['objects']} held under gravity "
            f"in all six directions, {row['held_pushes']} against the pushes, least epsilon "
            f"{row['least_epsilon']:.3g}"
            + (f"; fails {failing}{_torque_needed(worst)}" if worst else "")
        )
    return lines


def _torque_needed(worst: dict) -> str:
    """How much more torque would hold every failing load (``worst``: each one's least
    margin, below 1, and count): the analysis's only force bound is the motor's torque, so
    the balanced forces scale with it and a load is held from 1/margin times it."""
    least = min(v for v, _ in worst.values())
    factor = 1.0 / least if least > 0.0 else math.inf
    if not math.isfinite(factor) or factor > tol.HOLD_MARGIN_CAP:  # a load no force holds
        return "; no torque holds every load"
    scale = 10.0 ** (2 - math.floor(math.log10(factor)))  # three significant, rounded up
    up = math.ceil(factor * scale * (1.0 - 1e-12)) / scale  # (not up past a round value)
    return f"; every load held from {up:g}x the motor's torque"


def _share(margin: float) -> str:
    """How much of a failing load is held (below 1): three digits, more where they would
    round it up to 1; 0 for none."""
    if not margin > 0.0:
        return "0"
    for digits in range(3, 8):
        text = f"{margin:.{digits}g}"
        if float(text) < 1.0:
            return text
    return text
