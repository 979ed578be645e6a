"""The YAML line index: every node's 1-based line by its path, and paths as messages print them."""

from __future__ import annotations

import re

from shapecli.errors import TaskIssue

__all__ = ["format_path", "index_lines", "index_nodes", "line_of"]


def index_lines(node, prefix: tuple, lines: dict, issues: list) -> None:
    """Record the 1-based line of every YAML node by its path; flag duplicate keys."""
    import yaml

    lines[prefix] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        seen: set = set()
        for key_node, value_node in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                issues.append(
                    TaskIssue(
                        format_path(prefix),
                        "a key is itself a list or mapping (stray braces or brackets?); "
                        "expected plain key names",
                        key_node.start_mark.line + 1,
                    )
                )
                continue
            key = key_node.value
            if key in seen:
                issues.append(
                    TaskIssue(
                        format_path(prefix + (key,)),
                        "duplicate key; each key may appear once",
                        key_node.start_mark.line + 1,
                    )
                )
            seen.add(key)
            index_lines(value_node, prefix + (key,), lines, issues)
            # A key's own line is where a designer looks, also for block values.
            lines[prefix + (key,)] = key_node.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            index_lines(item, prefix + (i,), lines, issues)


def index_nodes(node, prefix: tuple, out: dict) -> None:
    """Record every YAML node by its path (where a value is written: a free parameter's span)."""
    import yaml

    out[prefix] = node
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            if isinstance(key, yaml.ScalarNode):
                index_nodes(value, prefix + (key.value,), out)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            index_nodes(item, prefix + (i,), out)


def format_path(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_-]*", str(part)):
            out += f"[{str(part)!r}]"  # a key with spaces, control characters, or none
        else:
            out += f".{part}" if out else str(part)
    return out


def line_of(loc: tuple, lines: dict) -> int | None:
    for n in range(len(loc), -1, -1):
        if loc[:n] in lines:
            return lines[loc[:n]]
    return None
