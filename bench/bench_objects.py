"""``make bench``'s objects section: the first-contact check's cost per object, the user's
outlines against the disks they stand for (the same gripper, the same family)."""

from __future__ import annotations

import numpy as np
import yaml
from bench_tables import Table, median_time, verdict

__all__ = ["object_costs"]

# the scale-invariant gripper of tasks/scale_invariant_gripper.yaml, on disks and on
# regular polygons standing for them (an edge's middle where the disk is touched)
_MECHANISM = {"type": "revolute", "center": [40, -15], "travel_deg": [-20, 90]}
_GRIPPER = {"fingers": 2, "axis_x": 0, "palm": {"height": 0, "half_width": 40, "thickness": 6}}
_R = 20.0
_BAR = 5.0  # an outline's check costs at most this many times a disk's, per object


def _polygon(n: int) -> list:
    a = np.radians(30.0) + (np.arange(n) + 0.5) * 2 * np.pi / n
    return np.stack([_R * np.cos(a), _R * np.sin(a)], 1).tolist()


def _task(target: dict):
    from shapecli.config.load import parse_task
    from shapecli.config.resolve import resolve

    data = {"name": "bench", "mechanism": _MECHANISM, "targets": [target], "gripper": _GRIPPER}
    model, lines = parse_task(yaml.safe_dump(data, sort_keys=False), "<bench>")
    return resolve(model, "<bench>", lines)


def object_costs(tables: list) -> bool:
    from shapecli.app.pipeline import synthesize_design
    from shapecli.design import check_targets

    table = Table(
        "Objects: the first-contact check per object",
        ["object", "edges", "objects", "failed", "per object (ms)", "x disk", ""],
        f"The scale-invariant gripper closed on every object (radius 15..30 mm, both "
        f"fingers) of a disk target and of outline targets of regular polygons standing for "
        f"the disks; median of 3. Bar: an outline at most {_BAR:g} x a disk's time per object.",
    )
    tables.append(table)
    base = {"name": "o", "samples": 40, "start_deg": 20}
    cases = [("disk", 0, {"type": "disk_scale", "radius": [15, 30], **base})]
    for n in (256, 2000):
        outline = {
            "type": "outline",
            "object": {"polygon": _polygon(n)},
            "scale": [15 / _R, 30 / _R],
            "contact": {"support_deg": 30},
            **base,
        }
        cases.append((f"{n}-gon", n, outline))
    ok, disk_ms = True, None
    for label, edges, target in cases:
        task = _task(target)
        design = synthesize_design(task, first_contact=False)
        checks = check_targets(task.mechanism, design)
        seconds = median_time(lambda t=task, d=design: check_targets(t.mechanism, d), 3)
        ms = 1e3 * seconds / len(checks)
        disk_ms = ms if disk_ms is None else disk_ms
        ratio = ms / disk_ms
        within = label == "disk" or ratio <= _BAR
        ok &= within
        table.row(
            label,
            edges or "-",
            len(checks),
            sum(not c.ok for c in checks),
            f"{ms:.2f}",
            f"x{ratio:.1f}",
            verdict(within),
        )
    return ok
