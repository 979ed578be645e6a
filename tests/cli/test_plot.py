"""`shapecli plot`: a PNG and an SVG for every figure, an unknown format refused."""

import xml.etree.ElementTree as ET

from shapecli.cli import app
from shapecli.plot.planar import FIGURES
from tests.helpers import ROOT


def test_plot_writes_png_and_svg_for_every_figure(runner, tmp_path):
    result = runner.invoke(
        app, ["plot", str(ROOT / "tasks" / "hoekens_pusher.yaml"), "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    for name in FIGURES:
        png = tmp_path / f"hoekens-pusher-{name}.png"
        svg = tmp_path / f"hoekens-pusher-{name}.svg"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        root = ET.parse(svg).getroot()
        assert root.tag.endswith("svg")
        assert "hoekens" in svg.read_text()


def test_plot_rejects_unknown_format(runner, tmp_path):
    result = runner.invoke(
        app,
        [
            "plot",
            str(ROOT / "tasks" / "climbing_cam.yaml"),
            "--out",
            str(tmp_path),
            "--formats",
            "png,bmp",
        ],
    )
    assert result.exit_code == 2
    assert "--formats: 'png,bmp'; expected" in result.stderr
    assert not list(tmp_path.iterdir())
