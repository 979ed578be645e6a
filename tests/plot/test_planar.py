"""The planar figures (plot/planar.py) show the design's geometry."""

import numpy as np

from shapecli.plot.planar import figures


def test_shape_figure_draws_the_synthesised_profile(shipped):
    task, design = shipped.task("climbing_cam"), shipped.design("climbing_cam")
    fig = figures(task, design, which=("shape",))["shape"]
    ax = fig.axes[0]
    drawn = [np.asarray(line.get_xydata()) for line in ax.get_lines()]
    assert any(
        d.shape == design.profile_points.shape and np.allclose(d, design.profile_points)
        for d in drawn
    )
    assert ax.get_xlabel() == "x (mm)" and "climbing-cam" in ax.get_title()
