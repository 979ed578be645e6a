"""Where a task file leaves a value free (``{search: [min, max]}`` or ``{search: auto}``):
found in its parsed YAML by the loader (which refuses a free value outside a search) and by
the search space (:mod:`shapecli.config.search`)."""

from __future__ import annotations

__all__ = ["SEARCH_KEY", "free_values"]

SEARCH_KEY = "search"


def free_values(data, prefix: tuple = ()) -> list[tuple[tuple, object]]:
    """Every ``{search: ...}`` mapping in parsed YAML data: (path, what follows search). The
    task's own ``search`` key (at the root) is the search's settings section, not a free
    value."""
    if isinstance(data, dict):
        if SEARCH_KEY in data and prefix:
            return [(prefix, data)]
        return [hit for k, v in data.items() for hit in free_values(v, prefix + (k,))]
    if isinstance(data, list):
        return [hit for i, v in enumerate(data) for hit in free_values(v, prefix + (i,))]
    return []
