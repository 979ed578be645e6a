"""Commented starter task files for `shapecli new KIND NAME.yaml`, valid as written.

Each starter is a shipped task, kept once as package data in ``shapecli/starters/`` (so
`shapecli new` works from a wheel as from the checkout), with its task name replaced;
tasks/ holds the same files for the checkout's users, and a test keeps them identical.
A resolved file (``NAME.resolved.yaml``, written by the design search) starts without the
search's one-line header, which names the specification it was resolved from.
"""

from __future__ import annotations

import re
from importlib.resources import files

__all__ = [
    "PLANNED_STARTERS",
    "STARTERS",
    "STARTER_PARTS",
    "starter",
    "starter_file",
    "starter_parts",
]

# kind -> its file in shapecli/starters/ (and tasks/)
STARTERS = {
    "cam": "climbing_cam.yaml",
    "gripper": "scale_invariant_gripper.yaml",
    "linkage": "hoekens_pusher.yaml",
    "mlab-hand": "mlab_hand.resolved.yaml",
    "outline-gripper": "outline_gripper.resolved.yaml",
}
# kind -> the object files its task reads, relative to it (written beside the starter)
STARTER_PARTS = {"outline-gripper": ("parts/hex-nut.dxf",)}
# Kinds planned but not yet written (none left).
PLANNED_STARTERS: tuple[str, ...] = ()
_NAME = re.compile(r"^name: .*$", re.M)


def starter_file(kind: str) -> str:
    """The shipped task file of ``kind``, as packaged."""
    return (files("shapecli") / "starters" / STARTERS[kind]).read_text(encoding="utf-8")


def starter_parts(kind: str) -> dict[str, bytes]:
    """{path relative to the starter: bytes} of the object files ``kind``'s task reads."""
    root = files("shapecli") / "starters"
    out = {}
    for rel in STARTER_PARTS.get(kind, ()):
        node = root
        for piece in rel.split("/"):
            node = node / piece
        out[rel] = node.read_bytes()
    return out


def starter(kind: str, name: str) -> str:
    """The starter text of ``kind`` with its task name set to ``name``."""
    text = starter_file(kind)
    if STARTERS[kind].endswith(".resolved.yaml"):
        text = text.split("\n", 1)[1]
    return _NAME.sub(lambda _: f"name: {name}", text, count=1)
