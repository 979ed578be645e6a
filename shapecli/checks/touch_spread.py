"""How far apart in the travel the hand's fingers first touch each object (thesis §8.2: one
motor closes all three fingers through springs, so a finger that touches first pushes the
object until the others arrive): per grasp whose fingers meet its objects on strips of
their own, the largest spread of the fingers' first-touch configurations over its sampled
objects. A grasp every finger meets alike (one shared strip) touches with all at once."""

from __future__ import annotations

import math

from shapecli.checks.hand_object import strips_by_grasp

__all__ = ["touch_spreads"]


def touch_spreads(checks) -> list[dict]:
    """Per grasp with per-finger strips (``NAME.fingerJ``): its sampled objects, the largest
    spread of their fingers' first touches (deg; NaN where a finger never touches) and the
    object and each finger's touch (deg) where it is largest (``checks``:
    :class:`shapecli.checks.hand.HandObjectCheck`, finger 0's frame)."""
    out = []
    for grasp, lists in strips_by_grasp(checks).items():
        if len(lists) < 2:
            continue
        worst, at = -1.0, None
        count = 0
        for i, first in enumerate(lists[0]):
            if not first.sampled:
                continue
            touches = [s[i] for s in lists if i < len(s)]
            count += 1
            t = [math.degrees(c.t) for c in touches]
            spread = max(t) - min(t) if all(math.isfinite(x) for x in t) else math.nan
            if not spread <= worst:  # the largest, a NaN first
                worst, at = spread, (first, touches, t)
                if math.isnan(spread):
                    break
        if at is None:
            continue
        first, touches, t = at
        out.append(
            {
                "grasp": grasp,
                "objects": count,
                "largest_spread_deg": worst if math.isfinite(worst) else None,
                "at": f"{_kind(first)} {first.size_label} = {first.size:.4g}",
                "fingers": {
                    str(c.finger): x if math.isfinite(x) else None
                    for c, x in zip(touches, t, strict=True)
                },
            }
        )
    return out


def _kind(check) -> str:
    """What the object is, for the record (a check's kind, else its axis says)."""
    return check.kind or ("cylinder" if check.axis is not None else "sphere")
