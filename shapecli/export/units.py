"""Length units of the exports, and whether the optional STEP writer (OCP) is installed."""

from __future__ import annotations

from importlib.util import find_spec

__all__ = ["METRES", "UNIT_SCALE", "has_ocp"]

# inches and millimetres: 1 in = 25.4 mm exactly
UNIT_SCALE = {("mm", "mm"): 1.0, ("in", "in"): 1.0, ("in", "mm"): 25.4, ("mm", "in"): 1 / 25.4}

# one task unit in metres (glTF's unit)
METRES = {"mm": 1e-3, "in": 0.0254}


def has_ocp() -> bool:
    """OCP is the optional ``step`` extra; without it the other formats are complete."""
    return find_spec("OCP") is not None
