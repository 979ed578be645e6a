"""`shapecli export` and synth's exports: the formats asked for, a bad design file."""

import json

from shapecli.cli import app
from tests.helpers import ROOT


def test_synth_writes_the_requested_exports_and_export_rewrites_them(runner, tmp_path):
    out = tmp_path / "cam"
    result = runner.invoke(
        app, ["synth", str(ROOT / "tasks" / "climbing_cam.yaml"), "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    for ext in ("svg", "dxf", "stl", "3mf"):
        assert (out / f"climbing-cam.{ext}").stat().st_size > 0
    design = json.loads((out / "design.json").read_text())
    assert design["export"]["part"]["bore_diameter"] == 4
    again = tmp_path / "again"
    result = runner.invoke(
        app,
        [
            "export",
            str(out / "design.json"),
            "--stl",
            "--svg",
            "--out",
            str(again),
            "--units",
            "in",
        ],
    )
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in again.iterdir()) == ["climbing-cam.stl", "climbing-cam.svg"]
    assert 'width="' in (again / "climbing-cam.svg").read_text()
    assert 'in" height' in (again / "climbing-cam.svg").read_text()


def test_export_of_a_bad_design_file_is_a_clear_error(runner, tmp_path):
    bad = tmp_path / "design.json"
    bad.write_text("{not json")
    result = runner.invoke(app, ["export", str(bad), "--svg"])
    assert result.exit_code == 2
    assert "not a shapecli design file" in result.stderr
