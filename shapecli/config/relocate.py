"""A task file's object files relative to another folder: the design search writes the
resolved task into its output folder, where the task's relative paths (an outline's
``dxf`` or ``svg``, a hand grasp's ``mesh``, relative to the task file) would no longer lead
to the files."""

from __future__ import annotations

import json
import os
from pathlib import Path

import yaml

from shapecli.config.lines import index_nodes
from shapecli.config.yaml_numbers import task_loader

__all__ = ["FILE_KEYS", "relocated"]

FILE_KEYS = ("dxf", "svg", "mesh")  # the keys of an object's source that name a file
_SECTIONS = (("targets",), ("hand", "grasps"))  # where objects are named


def relocated(text: str, from_dir: Path, to_dir: Path) -> str:
    """``text`` (a task file written for ``from_dir``) with every relative object file
    path of its targets rewritten relative to ``to_dir``; the rest of the text as it is."""
    try:
        root = yaml.compose(text, Loader=task_loader())
    except yaml.YAMLError:
        return text
    if root is None:
        return text
    nodes: dict = {}
    index_nodes(root, (), nodes)
    edits = []
    for path, node in nodes.items():
        if not (
            len(path) >= 4
            and any(path[: len(s)] == s for s in _SECTIONS)
            and "object" in path
            and path[-1] in FILE_KEYS
            and isinstance(node, yaml.ScalarNode)
        ):
            continue
        given = Path(node.value)
        if given.is_absolute():
            continue
        moved = os.path.relpath(Path(from_dir) / given, Path(to_dir))
        if Path(moved) != given:
            edits.append((node.start_mark.index, node.end_mark.index, json.dumps(moved)))
    for start, end, value in sorted(edits, reverse=True):
        text = text[:start] + value + text[end:]
    return text
