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

__all__ = ["STARTERS", "PLANNED_STARTERS", "starter", "starter_file"]

# kind -> its file in shapecli/starters/ (and tasks/)
STARTERS = {
    "cam": "climbing_cam.yaml",
    "gripper": "scale_invariant_gripper.yaml",
    "linkage": "hoekens_pusher.yaml",
    "mlab-hand": "mlab_hand.resolved.yaml",
}
# Kinds planned but not yet written (none left).
PLANNED_STARTERS: tuple[str, ...] = ()
_NAME = re.compile(r"^name: .*$", re.M)


def starter_file(kind: str) -> str:
    """The shipped task file of ``kind``, as packaged."""
    return (files("shapecli") / "starters" / STARTERS[kind]).read_text(encoding="utf-8")


def starter(kind: str, name: str) -> str:
    """The starter text of ``kind`` with its task name set to ``name``."""
    text = starter_file(kind)
    if STARTERS[kind].endswith(".resolved.yaml"):
        text = text.split("\n", 1)[1]
    return _NAME.sub(lambda _: f"name: {name}", text, count=1)
