"""The SVG export (export/svg.py), read back as XML: true units, the profile, its golden files,
the contacts and camming angle marked."""

import io
import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from shapecli.app.pipeline import synthesize_design
from shapecli.cli import app
from shapecli.export import export_bytes, part_for_design
from tests.helpers import GOLDEN, GOLDEN_TASKS, ROOT, make_task, svg_of

SVG_NS = "{http://www.w3.org/2000/svg}"
NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


def _svg_paths(text):
    root = ET.fromstring(text)
    out = {}
    for path in root.iter(f"{SVG_NS}path"):
        runs = re.split(r"M ", path.get("d"))[1:]
        out[path.get("id")] = [
            np.array(
                [[float(v) for v in xy.split(",")] for xy in re.findall(r"[-0-9.]+,[-0-9.]+", r)]
            )
            for r in runs
        ]
    return root, out


def test_svg_is_in_true_units_and_carries_the_profile(design_of):
    task, design = design_of("climbing_cam")
    part, _ = part_for_design(design, task.export.part)
    text = export_bytes(part, "svg", "climbing-cam", "mm").decode()
    root, paths = _svg_paths(text)
    width = float(root.get("width").removesuffix("mm"))
    # the viewBox in tenths of a millimetre (fonts of many user units); the paths in mm
    assert root.get("width").endswith("mm")
    assert float(root.get("viewBox").split()[2]) == pytest.approx(10 * width, rel=1e-7)
    (edge,) = paths["working-edge"]
    assert np.max(np.abs(edge - np.asarray(design["profile"]["points"]))) <= 1e-6
    assert len(paths["outline"]) == 2  # the plate and the bore
    assert width > np.ptp(edge[:, 0])
    assert "joint" in paths
    # no full-page background rectangle that a laser cutter would cut
    assert not list(root.iter(f"{SVG_NS}rect"))


@pytest.mark.parametrize("name", GOLDEN_TASKS)
def test_svg_matches_its_golden_file(name, design_of):
    """Unintended geometry changes show here; regenerate with python -m tests.regenerate_golden.
    Numbers are compared to 1e-6 units (last-digit noise of the solver is not a change)."""
    new, old = svg_of(*design_of(name)), (GOLDEN / f"{name}.svg").read_text()
    assert NUMBER.sub("#", new) == NUMBER.sub("#", old)
    a = np.array([float(v) for v in NUMBER.findall(new)])
    b = np.array([float(v) for v in NUMBER.findall(old)])
    assert a.shape == b.shape and np.max(np.abs(a - b)) <= 1e-6


def test_svg_annotations_mark_the_contacts_and_the_camming_angle(runner, tmp_path):
    out = tmp_path / "cam"
    runner.invoke(app, ["synth", str(ROOT / "tasks" / "climbing_cam.yaml"), "--out", str(out)])
    plain = (out / "climbing-cam.svg").read_text()
    assert 'id="annotations"' not in plain  # what a laser cutter gets by default
    result = runner.invoke(
        app,
        [
            "export",
            str(out / "design.json"),
            "--svg",
            "--annotate",
            "--out",
            str(tmp_path / "notes"),
        ],
    )
    assert result.exit_code == 0, result.output
    root = ET.parse(tmp_path / "notes" / "climbing-cam.svg").getroot()
    group = [g for g in root.iter(f"{SVG_NS}g") if g.get("id") == "annotations"][0]
    assert len(list(group.iter(f"{SVG_NS}circle"))) == 5
    label = next(group.iter(f"{SVG_NS}text")).text
    assert label == "wall (normal 13.5 deg from the contact line)"


def test_inch_task_exports_in_inches_and_converts_to_mm(runner, tmp_path):
    text = (ROOT / "tasks" / "climbing_cam.yaml").read_text()
    # the same cam drawn in inches: every length / 25.4
    task = make_task(
        {
            "name": "cam-in",
            "units": "in",
            "mechanism": {"type": "revolute", "center": [0, 0], "travel_deg": [-10, 140]},
            "contacts": [
                {
                    "name": "wall",
                    "points": [[0, 15 / 25.4], [0, 26 / 25.4]],
                    "normal": [-0.2334453638559054, 0.9723699203976766],
                }
            ],
            "export": {
                "formats": ["svg", "dxf"],
                "part": {
                    "thickness": 0.25,
                    "back_offset": 0.3,
                    "hub_radius": 0.25,
                    "bore_diameter": 0.16,
                },
            },
        }
    )
    assert "climbing" in text
    design = synthesize_design(task).to_dict()
    part_in, units = part_for_design(design, task.export.part)
    assert units == "in"
    root, paths = _svg_paths(export_bytes(part_in, "svg", "cam-in", "in").decode())
    assert root.get("width").endswith("in")
    part_mm, units = part_for_design(design, task.export.part, "mm")
    root_mm, paths_mm = _svg_paths(export_bytes(part_mm, "svg", "cam-in", "mm").decode())
    assert units == "mm" and root_mm.get("width").endswith("mm")
    assert np.allclose(paths_mm["working-edge"][0], 25.4 * paths["working-edge"][0], atol=1e-5)
    import ezdxf

    doc = ezdxf.read(io.StringIO(export_bytes(part_in, "dxf", "cam-in", "in").decode()))
    assert doc.header["$INSUNITS"] == 1
