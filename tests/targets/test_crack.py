"""The crack target (targets/crack.py): the core climbing cam, and its full range refused for
real cracks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapecli.geometry.se2 import rotation
from tests.helpers import ROOT


def test_crack_target_makes_the_core_climbing_cam(shipped):
    """The crack-specified lobe is climbing_cam.yaml's log spiral, turned by -(90 + beta)
    about the axle (the contact ray at -beta instead of +y)."""
    design = shipped.design("climbing_cam_targets")
    core = shipped.design("climbing_cam")
    turned = design.profile_points @ rotation(math.radians(90 + 13.5)).T
    from shapecli.checks.first_contact import point_to_polyline

    distance, _ = point_to_polyline(turned, core.profile_points)
    spacing = np.max(np.linalg.norm(np.diff(core.profile_points, axis=0), axis=1))
    # on the core cam's polyline to within its chords' sag, and exactly at the ends
    assert distance.max() <= spacing**2 / 10
    assert np.allclose(turned[0], core.profile_points[0], atol=1e-9 * 15)
    # Case I closed form: r = 15 exp(theta tan beta) along the lobe
    r = np.linalg.norm(design.profile_points, axis=1)
    assert r.min() == pytest.approx(15, rel=1e-9) and r.max() == pytest.approx(23, rel=1e-9)


@pytest.mark.slow
def test_the_full_core_cam_range_is_reported_infeasible_for_real_cracks(runner, tmp_path):
    """Contacts 15..26 mm: the lobe's tail reaches into the opposite wall of narrow cracks."""
    from shapecli.cli import app

    text = (ROOT / "tasks" / "climbing_cam_targets.yaml").read_text()
    bad = tmp_path / "cam.yaml"
    bad.write_text(text.replace("44.729016338", "50.563235861"))
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert "target 'crack': infeasible for this finger" in result.stdout
    assert "crack w = 29.1711" in result.stdout
    assert "already overlaps the open finger at t_min" in result.stdout
