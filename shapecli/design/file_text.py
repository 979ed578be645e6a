"""design.json's text: objects indented one space a level, as ``json.dumps(indent=1)``,
but a *record* (a small object of numbers, strings and short lists: an object's check, a
sample) on one line, a list of numbers on one line and a table (a list of such lists: a
mesh's vertices and faces, a spline's coefficients) a row a line. The file reads as its
structure (``grep '"ok": false'`` lists the failing objects, one a line), a hand's is a
sixtieth of the lines, and the records and rows go through json's C encoder (the indenting
encoder is pure Python: half a second on the MLab Hand's 3.8 MB). Numbers are written as
json writes them (``repr``), so the file parses to the same values."""

from __future__ import annotations

import json

__all__ = ["design_text"]

_SCALARS = (int, float, str, bool, type(None))
# an object with at most this many numbers and strings, nested in objects and lists of
# numbers, is a record: one line
RECORD_LEAVES = 64


def _flat(items: list) -> bool:
    return all(isinstance(x, _SCALARS) for x in items)


def _leaves(value, budget: int) -> int:
    """How many numbers and strings ``value`` holds if it can be a record's part, within
    ``budget``; more than ``budget`` if it cannot (too big, or a list of objects or
    tables' tables)."""
    if isinstance(value, _SCALARS):
        return 1
    if isinstance(value, list):
        if _flat(value):
            return len(value)
        if all(isinstance(row, list) and _flat(row) for row in value):
            return sum(len(row) for row in value)
        return budget + 1
    if isinstance(value, dict):
        used = 0
        for v in value.values():
            used += _leaves(v, budget - used)
            if used > budget:
                break
        return used
    return budget + 1


def _text(value, level: int) -> str:
    pad = " " * level
    inner = pad + " "
    if isinstance(value, dict) and value:
        if _leaves(value, RECORD_LEAVES) <= RECORD_LEAVES:
            return json.dumps(value, allow_nan=False)
        items = [f"{json.dumps(str(k))}: {_text(v, level + 1)}" for k, v in value.items()]
        return "{\n" + inner + (",\n" + inner).join(items) + "\n" + pad + "}"
    if isinstance(value, list) and value:
        if _flat(value):
            return json.dumps(value, allow_nan=False)
        if all(isinstance(row, list) and _flat(row) for row in value):
            if any(isinstance(x, str) for row in value for x in row):
                rows = [json.dumps(row, allow_nan=False) for row in value]
            else:  # one C call: rows of numbers hold no "], ["
                rows = json.dumps(value, allow_nan=False)[2:-2].split("], [")
                rows = [f"[{row}]" for row in rows]
            return "[\n" + inner + (",\n" + inner).join(rows) + "\n" + pad + "]"
        items = [_text(v, level + 1) for v in value]
        return "[\n" + inner + (",\n" + inner).join(items) + "\n" + pad + "]"
    return json.dumps(value, allow_nan=False)


def design_text(design: dict) -> str:
    """The design file's text (ends with a newline); NaN or infinity is refused
    (ValueError), as the file must be strict JSON."""
    return _text(design, 0) + "\n"
