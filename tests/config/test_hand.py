"""A task's hand section (config/hand.py): wrong values, a hand on a planar mechanism,
a spatial mechanism without a hand, an outline above the strips: located errors."""

from __future__ import annotations

import pytest

from shapecli.cli import app
from tests.helpers import ROOT


@pytest.mark.slow
@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            ("      height: 3.231303591839969      # the sphere pad beyond the cylinders'\n", ""),
            "missing height: the held spheres' centre above the palm",
        ),
        (("radius: [0.75, 1.5]", "radius: [1.5, 0.75]"), r"\[1.5, 0.75\]: expected 0 < min < max"),
        (
            ("tip_width: 0.4", "tip_width: 1.2"),
            r"hand.outline.tip_width: 1.2: expected at most the width \(0.8\)",
        ),
        (("tip_width: 0.4, ", ""), r"hand.outline.taper_z: given without a tip_width"),
        (
            (
                "  grasps:",
                "  contacts:\n    - {name: c, points: [[1, 0, 1], [1, 0, 2]], "
                "normals: [[-1, 0, 0], [-1, 0, 0], [-1, 0, 0]]}\n  grasps:",
            ),
            r"hand.contacts\[0\].normals: 3 normals for 2 points: expected one each",
        ),
        (
            (
                "  grasps:",
                "  contacts:\n    - name: c\n      grid: {points: [[[1, 0, 1], [1, 0.1, 1], "
                "[1, 0.2, 1]], [[1, 0, 2], [1, 0.1, 2], [1, 0.2, 2]], [[1, 0, 3], [1, 0.1, 3], "
                "[1, 0.2, 3]]], normals: [[[-1, 0, 0], [-1, 0, 0], [-1, 0, 0]], [[-1, 0, 0], "
                "[-1, 0, 0], [-1, 0, 0]], [[-1, 0, 0], [-1, 0, 0], [-1, 0, 0]]]}\n  grasps:",
            ),
            r"hand.contacts\[0\]: a patch needs start_deg",
        ),
    ],
)
def test_bad_hand_tasks_are_clear_errors(runner, tmp_path, change, message):
    import re

    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    assert change[0] in text, change[0]
    bad = tmp_path / "h.yaml"
    bad.write_text(text.replace(*change, 1))
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert re.search(message, result.stderr), result.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_hand_on_a_planar_mechanism_is_explained(runner, tmp_path):
    bad = tmp_path / "p.yaml"
    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    start = text.index("mechanism:")
    end = text.index("hand:")
    bad.write_text(
        text[:start] + "mechanism:\n  type: revolute\n  center: [2, 0]\n"
        "  travel_deg: [-60, 90]\n" + text[end:]
    )
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "the hand is spatial; expected a revolute3d mechanism" in result.stderr


def test_spatial_mechanism_without_a_hand_is_explained(runner, tmp_path):
    bad = tmp_path / "s.yaml"
    bad.write_text(
        "name: s\nmechanism:\n  type: revolute3d\n  point: [0, 0, 0]\n  axis: [0, 0, 1]\n"
        "  travel_deg: [-10, 10]\n"
    )
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "hand: missing; a spatial mechanism's task needs a hand section" in result.stderr


@pytest.mark.slow
def test_an_outline_from_z_up_to_auto_must_start_below_the_strips(runner, tmp_path):
    """`outline.z: [min, auto]` reaches from min to the highest strip; a min above every
    strip is a located error, exit 2, nothing written."""
    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    assert "z: [0.3, auto]}" in text
    bad = tmp_path / "h.yaml"
    bad.write_text(text.replace("z: [0.3, auto]}", "z: [3.5, auto]}"))
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(bad), "--out", str(out), "--no-export"])
    assert result.exit_code == 2
    assert "hand.outline.z: [3.5, auto]: the highest constraint is at" in result.stderr
    assert "expected min below it" in result.stderr and not out.exists()
