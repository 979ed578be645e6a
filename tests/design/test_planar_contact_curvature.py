"""A disk target's curvature bound (checks/contact_curvature.py, planar): parallel jaws
closing on disks at a fixed contact angle are straight (thesis §6.2.1: the jaw's normal
is the disk's at every radius), so the profile's hollow curvature at every planned contact
is 0; the scale-invariant gripper's finger is hollow at its contacts, by as much as the
circle through the profile's vertices there says (an independent estimate); a bound below
that fails the design, the search's candidate and `shapecli check`."""

import json

import numpy as np
import pytest
import yaml

from shapecli.app.pipeline import synthesize_design
from shapecli.app.search import screen
from shapecli.cli import app
from shapecli.config.search import parse_search_space
from tests.app.test_search import JAWS
from tests.helpers import TASKS, make_task


def _bounded(data: dict, max_rel: float) -> dict:
    data["targets"][0]["curvature"] = {"max_rel": max_rel}
    return data


def _check_fails_the_same(runner, tmp_path, data: dict) -> None:
    """The task synthesised from its file alone fails, and `shapecli check` of its
    design.json re-measures the same contact curvature rows."""
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    out = tmp_path / "out"
    runner.invoke(app, ["synth", str(path), "-o", str(out), "--no-export"])
    check = runner.invoke(app, ["check", str(out / "design.json"), "--json"])
    assert check.exit_code == 1
    recorded = json.loads((out / "design.json").read_text())["checks"]["contact_curvature"]
    assert json.loads(check.stdout)["contact_curvature"] == recorded


def test_straight_jaws_are_not_hollow_at_their_contacts():
    task = yaml.safe_load(JAWS.replace("{search: [10, 40]}", "25"))
    design = synthesize_design(make_task(_bounded(task, 0.0)))
    bends = design.contact_bends
    assert len(bends) == 6 and {b.kind for b in bends} == {"disk"}
    assert [b.radius for b in bends] == pytest.approx(np.linspace(10, 25, 6))
    assert max(abs(b.rel) for b in bends) < 1e-6  # spline round-off on a straight jaw


def _circumradius(a, b, c) -> float:
    ab, bc, ca = np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(a - c)
    cross = abs((b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0])
    return ab * bc * ca / (2 * cross)


@pytest.mark.slow
def test_a_hollow_finger_fails_a_bound_below_its_contacts(tmp_path, runner):
    data = yaml.safe_load((TASKS / "scale_invariant_gripper.yaml").read_text())
    design = synthesize_design(make_task(_bounded(data, 0.65)))
    points = design.profile_points
    # the samples are profile vertices; at the inner ones the circle through a vertex and
    # its neighbours (0.6 mm apart) agrees with the spline to 2e-6 (the ends have no
    # circle centred on them)
    for b in design.contact_bends[1:-1]:
        k = int(np.argmin(np.linalg.norm(points - b.at, axis=1)))
        assert np.allclose(points[k], b.at)
        radius = _circumradius(points[k - 1], points[k], points[k + 1])
        assert b.hollow == pytest.approx(1 / radius, rel=1e-5)
    over = [b for b in design.contact_bends if b.rel > 0.65]
    assert 0 < len(over) < len(design.contact_bends) and not design.passed
    (fail,) = [d for d in design.diagnostics if d.level == "failure"]
    assert fail.location == "target 'disks'"
    assert fail.message.startswith(f"{len(over)} of 40 sampled disks meet a finger hollower")
    row = design.to_dict()["checks"]["contact_curvature"][0]
    assert row["failed"] == len(over) and row["max_rel"] == 0.65
    # the file alone: the bound is in its targets, `shapecli check` measures the same
    _check_fails_the_same(runner, tmp_path, data)


def test_a_candidate_over_its_bound_fails_the_screen():
    """The scale-invariant gripper with its joint's height free: at the shipped -15 its
    finger meets the disks at up to 0.685 of their curvature (the design above), so a bound
    of 0.5 fails the candidate with every disk graded, 1.0 passes it."""
    text = (TASKS / "scale_invariant_gripper.yaml").read_text()
    text = text.replace("center: [40, -15]", "center: [40, {search: [-20, -10]}]")
    for bound, passes in ((0.5, False), (1.0, True)):
        bounded = text.replace("samples: 40", f"samples: 40\n    curvature: {{max_rel: {bound}}}")
        e = screen(parse_search_space(bounded, "g.yaml"), [-15.0])
        assert e.passed is passes
        if not passes:
            assert 1.0 < e.objective < 2.0
            assert e.failures[0].startswith("target 'disks': 40 of 40 sampled disks")


def test_straight_jaws_meet_an_exact_flat_curvature_and_not_another(tmp_path, runner):
    """``curvature: 0`` (flat at every contact) on straight jaws passes; ``curvature: 0.02``
    (a hollow of radius 50 mm) misses every disk by 0.2-0.5 of its curvature (r 10..25 mm,
    beyond the 5 % allowed), fails the design with where and by how much, and `shapecli
    check` re-measures the same from the file."""
    flat = yaml.safe_load(JAWS.replace("{search: [10, 40]}", "15"))
    flat["targets"][0]["curvature"] = 0
    design = synthesize_design(make_task(flat))
    assert design.passed and {b.equals for b in design.contact_bends} == {0.0}
    hollow = yaml.safe_load(JAWS.replace("{search: [10, 40]}", "15"))
    hollow["targets"][0]["curvature"] = 0.02
    design = synthesize_design(make_task(hollow))
    misses = [b.miss for b in design.contact_bends]
    assert misses == pytest.approx([0.02 * b.radius for b in design.contact_bends], abs=1e-6)
    assert not design.passed and not any(b.ok for b in design.contact_bends)
    (fail,) = [d for d in design.diagnostics if d.level == "failure"]
    assert "6 of 6 sampled disks meet a finger whose hollow curvature is not the 0.02" in (
        fail.message
    )
    row = design.to_dict()["checks"]["contact_curvature"][0]
    assert row["equals"] == 0.02 and row["failed"] == 6 and row["max_rel"] is None
    _check_fails_the_same(runner, tmp_path, hollow)
