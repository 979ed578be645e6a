"""The grasps figure (plot/grasps.py)."""

from __future__ import annotations

import numpy as np


def test_grasps_figure_shows_the_simulated_contacts(shipped):
    from shapecli.plot.planar import figures

    task = shipped.task("pose_invariant_gripper")
    design = shipped.design("pose_invariant_gripper")
    figs = figures(task, design)
    assert "grasps" in figs
    fig = figs["grasps"]
    panels = [ax for ax in fig.axes if ax.get_visible()]
    assert len(panels) == 4
    dots = [
        np.asarray(line.get_xydata())[0]
        for line in panels[0].get_lines()
        if line.get_marker() == "o"
    ]
    first = next(c for c in design.first_contact if c.instance.finger == 0)
    assert any(np.allclose(d, first.point) for d in dots)
    assert "OK" in panels[0].get_title()
