"""A planar design's curvature record (design.json ``checks.curvature``, the report and
``shapecli check``) on a closed form: a jaw sliding along +y onto contacts on the x axis
whose normals are those of a circle of radius R is that circle's arc (the jaw's profile
point for x is (x, -t(x)), normal to the circle), bulging towards the object or hollow.
Its plate's back edge, offset w behind it, is the concentric arc of radius R - w (concave
seen from the plate's material) or R + w (convex); ``min_radius`` between them fails the
design where the tighter one is, and ``shapecli check`` finds the same from the file."""

import json
import math

import numpy as np
import pytest
import yaml

from shapecli.app.pipeline import synthesize_design
from shapecli.cli import app
from tests.helpers import make_task

R, W = 10.0, 2.0


def _jaw(hollow: bool, min_radius: float | None = None) -> dict:
    x = np.linspace(-0.5 * R, 0.5 * R, 41)
    # outward normals: away from the circle's centre (below) or towards it (above)
    n = np.stack([(-x if hollow else x) / R, np.sqrt(1 - (x / R) ** 2)], 1)
    task = {
        "name": "arc",
        "mechanism": {"type": "prismatic", "direction": [0, 1], "travel": [-20, 20]},
        "contacts": [
            {
                "name": "arc",
                "points": [[float(a), 0.0] for a in x],
                "normals": n.tolist(),
                "samples": 200,
                "start": 0.0,
            }
        ],
        "export": {"part": {"back_offset": W, "flange_length": 5, "flange_width": 4}},
    }
    if min_radius is not None:
        task["min_radius"] = min_radius
    return task


@pytest.mark.parametrize("hollow", [False, True])
def test_an_arc_jaw_reports_its_radius_and_its_back_edges(hollow):
    design = synthesize_design(make_task(_jaw(hollow)))
    c = design.to_dict()["checks"]["curvature"]
    profile = "concave" if hollow else "convex"
    other = "convex" if hollow else "concave"
    # the design's profile is the arc to the solver's accuracy, its spline's curvature too
    assert c[f"{profile}_radius"] == pytest.approx(R, rel=1e-6)
    assert c[f"{other}_radius"] is None and c[f"{profile}_piece"] == {"family": "arc"}
    # where: a point of the arc, whose centre lies on x = 0 (the jaw starts at x = -R/2)
    x0, y0 = design.profile_points[0]
    centre_y = y0 + (1 if hollow else -1) * math.sqrt(R * R - x0 * x0)
    x, y = c[f"{profile}_at"]
    assert math.hypot(x, y - centre_y) == pytest.approx(R, rel=1e-6)
    # the back edge: the plate's material lies between the two arcs; manifold3d's 1e-8
    # grid rounding moves the circle through three vertices 0.04 apart by ~5e-4 of R
    part = c["part"]
    back = R + W if hollow else R - W
    key = "convex_radius" if hollow else "concave_radius"
    assert part[key] == pytest.approx(back, rel=1e-3)
    # the strip's four ends and the flange's tip turn outwards, the flange's root inwards
    assert part["convex_corners"] == 6 and len(part["concave_corners"]) == 2
    assert "min_radius" not in c and design.passed


def test_min_radius_fails_the_design_where_the_tighter_arc_is(tmp_path, runner):
    ok = synthesize_design(make_task(_jaw(False, R - W - 0.5)))
    assert ok.passed and ok.to_dict()["checks"]["curvature"]["passed"] is True
    task = make_task(_jaw(False, R - W + 0.5))  # the back edge is tighter, the arc convex
    design = synthesize_design(task)
    assert not design.passed and design.curvature_shortfall > 0
    (failure,) = [d for d in design.diagnostics if d.level == "failure"]
    assert failure.location == "part 'outline'"
    assert "below min_radius 8.5 mm by 0.5" in failure.message
    hollow = synthesize_design(make_task(_jaw(True, R + 1.0)))  # the arc itself
    (failure,) = [d for d in hollow.diagnostics if d.level == "failure"]
    assert failure.location == "family 'arc'" and "by 1 mm" in failure.message
    # the file alone: `shapecli check` measures the same and fails the same
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(_jaw(False, R - W + 0.5), sort_keys=False))
    synth = runner.invoke(app, ["synth", str(path), "-o", str(tmp_path / "out"), "--no-export"])
    assert "curvature: working profile's smallest radius convex" in synth.stdout
    assert "min_radius 8.5 mm: FAIL" in synth.stdout
    out = tmp_path / "out" / "design.json"
    recorded = json.loads(out.read_text())["checks"]["curvature"]
    check = runner.invoke(app, ["check", str(out), "--json"])
    assert check.exit_code == 1
    again = json.loads(check.stdout)["curvature"]
    assert again == recorded and json.loads(check.stdout)["passed"] is False
    text = runner.invoke(app, ["check", str(out)])
    assert text.exit_code == 1 and "part 'outline': the part outline's concave radius" in (
        text.stdout + text.stderr
    )


def test_a_file_without_a_curvature_record_is_checked_as_before(tmp_path, runner):
    """A design file written before ``checks.curvature`` (planar) re-checks with its
    curvature reported and no min_radius to fail."""
    design = synthesize_design(make_task(_jaw(False))).to_dict()
    del design["checks"]["curvature"]
    path = tmp_path / "old.json"
    path.write_text(json.dumps(design))
    result = runner.invoke(app, ["check", str(path)])
    assert result.exit_code == 0 and "curvature: working profile's" in result.stdout
