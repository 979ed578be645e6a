"""simulate's picture for outline objects: the outline at its planned grasp beside the
settled contact errors and the tests held, against the object's size."""

import pytest

pytest.importorskip("matplotlib")

from shapecli.plot.simulation import simulation_figure  # noqa: E402


def _row(scale: float, success: bool) -> dict:
    hexagon = [
        [5.0 * scale * c, 5.0 * scale * s + 5.0]
        for c, s in [(1, 0), (0.5, 0.866), (-0.5, 0.866), (-1, 0), (-0.5, -0.866), (0.5, -0.866)]
    ]
    held = {"held": success, "offset": 0.0, "creep_rate": 0.0, "penetration": 0.0}
    return {
        "target": "nuts",
        "object": f"outline nut x {scale}, size = {5 * scale}",
        "radius": 5.0 * scale,
        "success": success,
        "settled_contact_error": 0.01,
        "settled_offset": 0.0,
        "settled_contacts": [[4.3 * scale, 7.5], None if not success else [-4.3 * scale, 7.5]],
        "gravity": {k: held for k in ("+x", "-x", "+y", "-y", "+z", "-z")},
        "pushes": {k: held for k in ("+x", "-x", "+y", "-y")},
        "outline": {"vertices": hexagon, "planned": [[4.3 * scale, 7.5], [-4.3 * scale, 7.5]]},
    }


def test_the_picture_of_outline_rows_has_a_third_panel_with_the_outline(monkeypatch):
    """Three panels (two without outline rows); the third draws the first object not held:
    its polygon, two planned contacts, its one settled contact."""
    import matplotlib.figure

    drawn = []
    monkeypatch.setattr(
        "shapecli.plot.simulation.figure_bytes", lambda fig, *a, **k: drawn.append(fig) or b""
    )
    summary = {"success": 1, "objects": 2, "friction": 0.5, "settings": {"grip_force": 2.0}}
    result = {"objects": [_row(1.0, False), _row(2.0, True)], "summary": summary}
    simulation_figure(result, "mm")
    fig = drawn[-1]
    assert isinstance(fig, matplotlib.figure.Figure) and len(fig.axes) == 3
    left, _, grasp = fig.axes
    assert left.get_xlabel() == "object size (mm)"
    assert "not held" in grasp.get_title()
    (poly,) = grasp.patches
    assert poly.get_xy().shape == (7, 2)  # the hexagon, closed
    lines = {line.get_label(): line for line in grasp.get_lines()}
    assert "planned contact" in lines and "settled contact" in lines
    for row in result["objects"]:
        del row["outline"]
    simulation_figure(result, "mm")
    assert len(drawn[-1].axes) == 2 and drawn[-1].axes[0].get_xlabel() == "object radius (mm)"


def test_the_picture_is_png_bytes():
    """An empty result (no rows) draws to PNG bytes."""
    summary = {"success": 0, "objects": 0, "friction": 0.5, "settings": {"grip_force": 2.0}}
    png = simulation_figure({"objects": [], "summary": summary}, "mm")
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
