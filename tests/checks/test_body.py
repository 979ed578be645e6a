"""The finger body's first touches (checks/body.py): exact entry angles against
the screening grid, a body that reaches an object first."""

import json
from types import SimpleNamespace

import numpy as np
import pytest

from shapecli import tolerances as tol
from shapecli.checks.body import body_first_touch, finger_body
from shapecli.cli import app
from tests.helpers import ROOT


@pytest.mark.slow
def test_exact_body_entry_agrees_with_the_screening_grid(shipped):
    """The body check's exact entry angles (revolute joint) against the configuration-grid
    screening it falls back to for other mechanisms: the grid's first touch is never
    earlier and at most one grid step later."""

    task, design = shipped.task("mlab_hand.resolved"), shipped.design("mlab_hand.resolved")
    part = dict(task.hand_spec.part.to_dict(), hub_radius=1.4)
    _, body = finger_body(design.surface, task.mechanism_spec.to_dict(), part)
    obj = task.hand.objects[0]
    never = np.full(len(obj.radii), np.nan)
    exact = body_first_touch(task.mechanism, body, obj, never)
    plain = SimpleNamespace(pose=task.mechanism.pose, travel=task.mechanism.travel)
    grid = body_first_touch(plain, body, obj, never)
    step = (plain.travel[1] - plain.travel[0]) / (tol.FIRST_CONTACT_GRID - 1)
    assert np.all(np.isfinite(exact)) and np.all(np.isfinite(grid))
    assert np.all(grid >= exact - 1e-12) and np.all(grid - exact <= step + 1e-12)


@pytest.mark.slow
def test_the_finger_body_reaching_an_object_first_fails(runner, tmp_path):
    """A hub of radius 1.4 in makes the finger's body (the hub and the web, the hull of hub
    and plate) reach objects before the working surface does: the larger enveloped spheres
    (measured: from 1.27 in, touched with the finger opened furthest) and every lying
    cylinder of fingers 1 and 2 (their flanks are just above the hub) fail, each named; the
    fingertip spheres, far from the hub, pass."""
    text = (
        (ROOT / "tasks" / "mlab_hand.resolved.yaml")
        .read_text()
        .replace("hub_radius: 0.2", "hub_radius: 1.4")
    )
    bad = tmp_path / "hub.yaml"
    bad.write_text(text)
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(bad), "--out", str(out), "--no-export"])
    assert result.exit_code == 1
    checks = json.loads((out / "design.json").read_text())["checks"]["first_contact"]
    body = "the finger's body"
    env = [c for c in checks if c["grasp"] == "circular_enveloping" and not c["ok"]]
    assert len(env) >= 30 and all(body in c["reason"] for c in env)
    assert min(c["radius"] for c in env) >= 1.2
    flanks = [c for c in checks if c["family"] in ("lying.finger1", "lying.finger2")]
    assert len(flanks) == 2 * 77 and all(body in c["reason"] for c in flanks)
    assert all(c["ok"] for c in checks if c["grasp"] == "circular_fingertip")
