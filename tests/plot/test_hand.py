"""The hand's grasp renders (plot/hand.py): the fingers' solids drawn shaded, in order; a
user's mesh drawn at each shown instance, from a design in memory or its file."""

import io

import matplotlib.pyplot as plt
import numpy as np
import pytest
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

import shapecli.plot.hand as hand_plot
from shapecli import tolerances as tol
from shapecli.cli import app
from shapecli.design.file import read_design
from shapecli.geometry.finger_solid import finger_solid, to_trimesh
from shapecli.geometry.se3 import rz
from shapecli.plot.hand import design_render_figures, grasp_renders, render_files
from tests.helpers import small_mesh_hand_design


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


@pytest.fixture(scope="module")
def mesh_hand(tmp_path_factory):
    """A small hand design enveloping the user's mesh
    (:func:`tests.helpers.small_mesh_hand_design`),
    synthesised once for this module."""
    return small_mesh_hand_design(tmp_path_factory.mktemp("mesh-hand"))


def _drawn(monkeypatch):
    """Every shaded collection the renders draw, as (triangles, alpha, zorder)."""
    calls = []
    original = hand_plot._shaded

    def record(ax, triangles, colour, alpha=1.0, zorder=2):
        calls.append((ax, np.array(triangles), alpha, zorder))
        original(ax, triangles, colour, alpha, zorder)

    monkeypatch.setattr(hand_plot, "_shaded", record)
    return calls


@pytest.mark.slow
def test_a_mesh_grasp_render_draws_the_mesh_instances(mesh_hand, monkeypatch):
    """Each panel of a mesh grasp draws its instance (the file's mesh at the panel's scale,
    in W: every triangle, translucent, over the fingers), the three fingers and their
    contact marks; the titles give the scale (a ratio: no unit)."""
    task, design, path = mesh_hand
    drawn = _drawn(monkeypatch)
    file = read_design(path)
    figures = design_render_figures(file)
    try:
        assert list(figures) == ["enveloping"]
        fig = figures["enveloping"]
        assert fig._suptitle.get_text().startswith("mesh-hand: enveloping, ball.stl")
        rows = [c for c in file.contacts if c.kind == "mesh"]
        for ax, scale in zip(fig.axes, ("0.75", "1.125", "1.5"), strict=True):
            assert ax.get_title() == f"mesh, scale = {scale}: OK"
            row = next(c for c in rows if f"{c.spec['scale']:.4g}" == scale)
            instance = file.mesh_object(row)
            mine = [(tri, a, z) for a_, tri, a, z in drawn if a_ is ax]
            obj = [(tri, a, z) for tri, a, z in mine if len(tri) == len(instance.faces)]
            assert len(obj) == 1
            tri, alpha, zorder = obj[0]
            assert np.allclose(tri, instance.triangles, atol=1e-12)
            assert alpha < 1.0 and zorder > 2  # translucent, drawn over the fingers
            marks = [c for c in ax.collections if not isinstance(c, Poly3DCollection)]
            assert len(marks) == 3  # a contact mark per finger
            # the marks are the contacts in W: finger k's turned by its azimuth
            for k, mark in enumerate(marks):
                x, y, z = (np.ravel(v)[0] for v in mark._offsets3d)
                point = np.array([x, y, z])
                assert np.allclose(point, rz(2 * np.pi * k / 3) @ row.spec["point"])
    finally:
        plt.close("all")
    # the in-memory design (synth's renders) draws the same instances
    drawn.clear()
    coarse = to_trimesh(
        finger_solid(
            design.surface, file.mechanism.spec, design.hand["part"], tol.FINGER_RENDER_GRID
        )
    )
    try:
        (fig,) = grasp_renders(task, design, (coarse.vertices, coarse.faces)).values()
        objects = [tri for _, tri, a, _ in drawn if a < 0.5 and len(tri) == 1280]
        assert len(objects) == 3
        sizes = [np.ptp(tri.reshape(-1, 3)[:, 2]) for tri in objects]
        assert np.allclose(np.array(sizes) / sizes[0], (1.0, 1.5, 2.0), rtol=1e-9)
    finally:
        plt.close("all")


@pytest.mark.slow
def test_plot_draws_a_hand_design_file_as_synth_renders_it(mesh_hand, shipped, runner, tmp_path):
    """``shapecli plot DESIGN.json`` writes the renders synth writes (PNG, the same pixels
    as the in-memory design's); a planar design file is refused (its figures need its
    task)."""
    import matplotlib.image

    task, design, path = mesh_hand
    result = runner.invoke(app, ["plot", str(path), "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mesh-hand-enveloping.png"]
    ours = matplotlib.image.imread(tmp_path / "mesh-hand-enveloping.png")
    synth = render_files(task, design, design.to_dict())["mesh-hand-enveloping.png"]
    theirs = matplotlib.image.imread(io.BytesIO(synth), format="png")
    assert ours.shape == theirs.shape and np.array_equal(ours, theirs)
    folder, _ = shipped.synth("climbing_cam")
    args = ["plot", str(folder / "design.json"), "--out", str(tmp_path / "p")]
    refused = runner.invoke(app, args)
    assert refused.exit_code == 2 and "shapecli plot TASK.yaml" in refused.stderr
    assert not (tmp_path / "p").exists()
