"""A hand design's per-contact curvature bound end to end: synth records every bounded
sphere's ratio in design.json (``checks.contact_curvature``) and fails the design where
one exceeds it; ``shapecli check`` measures the same from the file alone."""

import json

import pytest
import yaml

from shapecli.cli import app
from tests.app.test_search import HAND


@pytest.mark.slow
def test_the_bound_fails_the_design_and_the_file_check(runner, tmp_path):
    task = yaml.safe_load(HAND)
    task["hand"]["outline"]["z"][0] = 0.3
    task["hand"]["grasps"][0].update(elevation_deg=40.0, curvature={"max_rel": 0.65})
    path = tmp_path / "hand.yaml"
    path.write_text(yaml.safe_dump(task, sort_keys=False))
    out = tmp_path / "out"
    synth = runner.invoke(app, ["synth", str(path), "-o", str(out), "--no-export"])
    assert "enveloping: the finger's hollow curvature at the planned contacts" in synth.stdout
    design = json.loads((out / "design.json").read_text())
    (row,) = design["checks"]["contact_curvature"]
    assert row["family"] == "enveloping" and row["max_rel"] == 0.65
    assert (row["checked"], row["failed"]) == (30, 8) and not design["checks"]["passed"]
    rel = [o["rel"] for o in row["objects"]]
    assert rel == pytest.approx([o["radius"] * o["hollow_curvature"] for o in row["objects"]])
    check = runner.invoke(app, ["check", str(out / "design.json"), "--json"])
    assert check.exit_code == 1
    again = json.loads(check.stdout)
    assert again["contact_curvature"] == design["checks"]["contact_curvature"]
    assert again["passed"] is False
