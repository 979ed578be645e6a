"""`shapecli stability`: the report and files it writes, the section it needs."""

import json

from shapecli.cli import app
from tests.helpers import ROOT

TASKS = {kind: ROOT / "tasks" / f"stability_{kind}.yaml" for kind in ("revolute", "hoekens")}


def test_stability_command_prints_and_writes(runner, tmp_path):
    result = runner.invoke(app, ["stability", str(TASKS["revolute"]), "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert "designed / straight: curvature x" in result.stdout
    data = json.loads((tmp_path / "stability-revolute-stability.json").read_text())
    assert [c["label"] for c in data["curves"]] == ["designed fingers", "straight fingers"]
    assert min(data["curves"][0]["energy"]) == 0.0
    assert (tmp_path / "stability-revolute-stability.png").read_bytes()[:4] == b"\x89PNG"


def test_stability_command_needs_its_section(runner, tmp_path):
    result = runner.invoke(
        app, ["stability", str(ROOT / "tasks" / "climbing_cam.yaml"), "--out", str(tmp_path)]
    )
    assert result.exit_code == 2
    assert "grasp_stability: missing" in result.stderr
