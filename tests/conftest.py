"""Shared helpers for the shapecli tests."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import settings

# CI runs the property tests on a fixed sequence of examples, so that a submission's result
# does not depend on the draw; locally they explore new examples each run
# (SHAPECLI_EXAMPLES=5000 for a long search).
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

ROOT = Path(__file__).resolve().parent.parent
TASKS = ROOT / "tasks"
# planar tasks (every test of the planar pipeline runs on them) and spatial hand tasks
SHIPPED = sorted(p for p in TASKS.glob("*.yaml") if "\nhand:" not in p.read_text())
SPATIAL = sorted(p for p in TASKS.glob("*.yaml") if "\nhand:" in p.read_text())


def make_task(data: dict, source: str = "<test>"):
    """Validate and resolve a task given as a dict (as if read from YAML)."""
    from shapecli.config import parse_task, resolve

    model, lines = parse_task(yaml.safe_dump(data, sort_keys=False), source)
    return resolve(model, source, lines)


def revolute_task(
    points, normal, travel_deg=(-180, 180), center=(0, 0), start_deg=0.0, samples=200, normals=None
):
    contact = {
        "name": "f",
        "points": [list(map(float, p)) for p in points],
        "samples": samples,
        "start_deg": float(start_deg),
    }
    if normals is None:
        contact["normal"] = list(map(float, normal))
    else:
        contact["normals"] = [list(map(float, n)) for n in normals]
    return make_task(
        {
            "name": "t",
            "mechanism": {
                "type": "revolute",
                "center": list(map(float, center)),
                "travel_deg": list(map(float, travel_deg)),
            },
            "contacts": [contact],
        }
    )


def rigid(theta: float, shift, scale: float = 1.0):
    """A similarity transform x -> scale * R(theta) x + shift, for points and directions."""
    c, s = np.cos(theta), np.sin(theta)
    R = np.array([[c, -s], [s, c]])
    shift = np.asarray(shift, dtype=float)
    return (lambda x: scale * np.asarray(x) @ R.T + shift), (lambda d: np.asarray(d) @ R.T), R


@pytest.fixture
def runner():
    from typer.testing import CliRunner

    return CliRunner()
