"""Length units: the factors between a task's units and the exports' (mm, in, metres)."""

from __future__ import annotations

__all__ = ["METRES", "UNIT_SCALE"]

# inches and millimetres: 1 in = 25.4 mm exactly
UNIT_SCALE = {("mm", "mm"): 1.0, ("in", "in"): 1.0, ("in", "mm"): 25.4, ("mm", "in"): 1 / 25.4}

# one task unit in metres (glTF's unit)
METRES = {"mm": 1e-3, "in": 0.0254}
