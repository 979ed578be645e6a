"""Length units of the exports (which unit each format is written in:
:mod:`shapecli.formats`), and whether the optional STEP writer (OCP) is installed."""

from __future__ import annotations

from importlib.util import find_spec

from shapecli.geometry.units import METRES, UNIT_SCALE

__all__ = ["METRES", "UNIT_SCALE", "has_ocp"]


def has_ocp() -> bool:
    """OCP is the optional ``step`` extra; without it the other formats are complete."""
    return find_spec("OCP") is not None
