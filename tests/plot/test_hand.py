"""The hand's grasp renders (plot/hand.py): the fingers' solids drawn shaded, in order."""

import matplotlib.pyplot as plt
import pytest
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from shapecli import tolerances as tol
from shapecli.geometry.finger_solid import finger_solid, to_trimesh
from shapecli.plot.hand import grasp_renders


@pytest.mark.slow
def test_renders_draw_the_fingers_solids_shaded(shipped):
    """Given the finger's solid, every panel draws it (all its triangles) flat-shaded (the
    faces' brightness varies with their slope to the light) above the palm, the object
    translucent over it and the contact marks on top (fixed drawing order); the panels show
    the thesis's sphere sizes."""

    task = shipped.task("spatial_revolute_example")
    design = shipped.design("spatial_revolute_example")
    mesh = to_trimesh(
        finger_solid(
            design.surface,
            task.mechanism_spec.to_dict(),
            design.hand["part"],
            tol.FINGER_RENDER_GRID,
        )
    )
    figures = grasp_renders(task, design, (mesh.vertices, mesh.faces))
    assert list(figures) == ["enveloping"]
    try:
        # the thesis's sizes (Fig. 37), which are among the checked ones
        titles = [ax.get_title() for ax in figures["enveloping"].axes]
        for title, r in zip(titles, ("0.75", "1.125", "1.5"), strict=True):
            assert f"r = {r} in: OK" in title
        for ax in figures["enveloping"].axes:
            assert ax.computed_zorder is False
            shaded = [c for c in ax.collections if isinstance(c, Poly3DCollection)]
            finger = [c for c in shaded if len(c.get_facecolor()) == len(mesh.faces)]
            assert len(finger) == 1  # one finger (the task's fingers: 1), every triangle
            brightness = finger[0].get_facecolor()[:, :3].sum(axis=1)
            assert brightness.max() >= 1.5 * brightness.min()  # lit: slopes show
            assert finger[0].get_facecolor()[0, 3] == 1.0
            palm, obj = (
                min(shaded, key=lambda c: c.get_zorder()),
                max(shaded, key=lambda c: c.get_zorder()),
            )
            assert palm.get_zorder() < finger[0].get_zorder() < obj.get_zorder()
            assert obj.get_facecolor()[0, 3] < 1.0  # the sphere is translucent
            marks = [c for c in ax.collections if not isinstance(c, Poly3DCollection)]
            assert marks and min(m.get_zorder() for m in marks) > obj.get_zorder()
    finally:
        plt.close("all")
