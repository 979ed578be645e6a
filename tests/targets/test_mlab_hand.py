"""The MLab Hand's sphere grasps as strips on finger 0 and one fitted surface through them
(docs/conventions.md §6)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapecli.errors import InfeasibleFamily
from shapecli.geometry.se2 import apply
from shapecli.geometry.surface import fit_surface
from shapecli.synth.spatial import solve_strip
from shapecli.targets.family import ContactFamily
from shapecli.targets.hand_frame import FINGER_AZIMUTHS, finger_joint, to_finger0
from shapecli.targets.hand_grasps import enveloping_spheres, fingertip_spheres
from tests.helpers import ROOT

# docs/conventions.md §6: a palm of radius 2 in, the joints' travel -60 .. 90 deg
PALM, TRAVEL = 2.0, (math.radians(-60.0), math.radians(90.0))


def _strip(name, mech, points, normals, samples=60):
    fam = ContactFamily.from_polyline(name, points[[0, -1]], normals[[0, -1]], samples)
    return fam, solve_strip(mech, fam, 0.0, 4.0)


def test_three_fingers_put_the_same_sphere_constraint_on_finger_0():
    p0, n0, c = enveloping_spheres(np.array([1.0]))
    for k in (1, 2):
        c_, s_ = math.cos(FINGER_AZIMUTHS[k]), math.sin(FINGER_AZIMUTHS[k])
        Rz = np.array([[c_, -s_, 0.0], [s_, c_, 0.0], [0.0, 0.0, 1.0]])
        pk, nk = p0 @ Rz.T, n0 @ Rz.T  # finger k's contact on the same sphere
        q, m = to_finger0(k, pk, nk)
        assert np.allclose(q, p0, atol=1e-15) and np.allclose(m, n0, atol=1e-15)
        # and finger k's joint is finger 0's, turned the same way
        finger = finger_joint(k, PALM, 0.25, TRAVEL)
        first = finger_joint(0, PALM, 0.25, TRAVEL)
        assert np.allclose(finger.point, Rz @ np.asarray(first.point), atol=1e-15)


def test_design_default_joint_height_puts_the_enveloping_strip_on_a_cusp():
    """docs/conventions.md §6's h = 0.25 in: the enveloping contacts first approach the joint, then
    recede (distances 1.50 -> 1.49 -> 1.85 in): the contact line touches a motion orbit."""
    p, n, _ = enveloping_spheres(np.array([0.75, 1.5]))
    with pytest.raises(InfeasibleFamily, match="motion orbit"):
        _strip("enveloping", finger_joint(0, PALM, 0.25, TRAVEL), p, n)


def test_sphere_strips_are_exact_and_one_surface_holds_both():
    """With the joint 0.5 in below the palm (as tasks/mlab_planar_spheres.yaml; at palm
    level the enveloping strip starts almost on a cusp and bends too sharply for the fit)
    both sphere grasps are exact strips (the bar: <= 1e-6 deg before fitting), and one
    bicubic surface through them meets every strip sample within 0.25 deg and 0.01 in
    (the bar after fitting; measured 0.002 deg, 4e-6 in)."""
    finger = finger_joint(0, PALM, -0.5, TRAVEL)
    env_p, env_n, _ = enveloping_spheres(np.array([0.75, 1.5]), psi_deg=30.0)
    tip_p, tip_n, _ = fingertip_spheres(np.array([0.75, 0.375]), height=2.5)
    strips = [
        _strip("enveloping", finger, env_p, env_n)[1],
        _strip("fingertip", finger, tip_p, tip_n)[1],
    ]
    for strip in strips:
        assert strip.normal_error_deg.max() <= 1e-6
        moved = np.stack(
            [apply(finger.pose(t), a) for t, a in zip(strip.t, strip.shape, strict=True)]
        )
        assert np.allclose(moved, strip.points, atol=1e-12)
    points = np.concatenate([s.shape for s in strips])
    normals = np.concatenate([s.shape_normals for s in strips])
    # the strips lie in the finger's plane y = 0; the outline is 1 in wide
    assert np.allclose(points[:, 1], 0.0, atol=1e-14)
    z0, z1 = points[:, 2].min() - 0.2, points[:, 2].max() + 0.2
    surface = fit_surface(points, normals, (-0.5, 0.5, z0, z1), (4, 32), 1e-7, 3.0)
    on = surface.point(points[:, 1], points[:, 2])
    point_error = np.abs(on[:, 0] - points[:, 0])
    n_fit = surface.normal(points[:, 1], points[:, 2])
    normal_error = np.degrees(np.arccos(np.clip(np.sum(n_fit * normals, 1), -1, 1)))
    assert point_error.max() <= 0.01 and normal_error.max() <= 0.25


@pytest.mark.slow
def test_lying_cylinders_are_touched_where_planned_by_each_finger():
    """Prismatic enveloping (docs/conventions.md §6 item 4): finger 0's contact in its own plane on
    the +x side; fingers 1, 2 on the -x side, turned onto finger 0: every contact lies on
    its cylinder with the normal square to the axis and through it, finger 1's at the
    finger's -offset across, finger 2's its mirror image; with the elevations and the
    offset given per radius ([smallest, largest]), the same at every radius between."""
    from types import SimpleNamespace

    from shapecli.targets.hand_grasps import lying_cylinders

    constant = SimpleNamespace(
        axis_x=-0.2, elevation_deg=20.0, oblique_elevation_deg=40.0, offset=0.3
    )
    # the same with every angle and the offset varying linearly over the radii
    varying = SimpleNamespace(
        axis_x=0.25,
        radius=(0.5, 1.0),
        elevation_deg=(16.0, 8.0),
        oblique_elevation_deg=(20.0, 5.0),
        offset=(0.26, 0.34),
    )
    radii = np.linspace(0.5, 1.0, 6)
    for grasp in (constant, varying):
        offsets = np.interp(radii, [0.5, 1.0], np.broadcast_to(grasp.offset, 2))
        for finger in (0, 1, 2):
            p, n, c, a = lying_cylinders(radii, grasp, finger)
            d = p - c
            along = np.sum(d * a, axis=1)
            radial = d - along[:, None] * a
            assert np.linalg.norm(radial, axis=1) == pytest.approx(radii, abs=1e-12)
            assert np.abs(np.sum(n * a, axis=1)).max() <= 1e-12  # square to the axis
            outward = radial / np.linalg.norm(radial, axis=1, keepdims=True)
            assert np.allclose(n, -outward, atol=1e-12)  # the finger pushes towards the axis
            if finger == 0:
                assert np.abs(p[:, 1]).max() <= 1e-12
                elevation = np.degrees(np.arcsin(-n[:, 2]))
                psi = np.interp(radii, [0.5, 1.0], np.broadcast_to(grasp.elevation_deg, 2))
                assert elevation == pytest.approx(psi, abs=1e-9)
            else:
                assert p[:, 1] == pytest.approx(offsets * (-1.0 if finger == 1 else 1.0))
        p1, n1, *_ = lying_cylinders(radii, grasp, 1)
        p2, n2, *_ = lying_cylinders(radii, grasp, 2)
        mirror = np.array([1.0, -1.0, 1.0])
        assert np.allclose(p2, p1 * mirror) and np.allclose(n2, n1 * mirror)


@pytest.mark.slow
def test_an_unholdable_prismatic_enveloping_is_reported_at_its_grasp(runner, tmp_path):
    """On tasks/mlab_hand.yaml's finger, a second lying-cylinder grasp whose fingers 1 and 2
    touch 60 deg up the cylinders from t = 0 asks for contacts off the finger's outline
    (they would need a side wall): exit 2, naming the grasp, the strip and the sample, and
    no files."""
    from shapecli.cli import app

    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text() + (
        "    - type: prismatic_enveloping\n      name: logs\n      radius: [0.75, 1.0]\n"
        "      finger0: enveloping\n      samples: 10\n      oblique_start_deg: 0\n"
        "      oblique_elevation_deg: 60\n"
    )
    task = tmp_path / "logs.yaml"
    task.write_text(text)
    result = runner.invoke(app, ["synth", str(task), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "hand.grasps[5]: family 'logs.finger1', sample 4:" in result.stderr
    assert "lies outside the finger's outline" in result.stderr
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            ("      finger0: enveloping", "      finger0: cradle"),
            r"hand.grasps\[4\].finger0: 'cradle': expected the name of a circular_enveloping "
            r"grasp \('enveloping'\)",
        ),
        (
            ("      finger0: enveloping", "      finger0: enveloping\n      axis_x: 0.2"),
            r"hand.grasps\[4\].axis_x: 0.2: finger 0 shares the strip of 'enveloping'",
        ),
        (
            ("      finger0: enveloping", "      finger0: enveloping\n      axis_x: [0.1, 0.2]"),
            r"hand.grasps\[4\].axis_x: \[0.1, 0.2\]: finger 0 shares the strip of 'enveloping'",
        ),
        (
            ("      finger0: enveloping", "      finger0: enveloping\n      elevation_deg: 20"),
            r"hand.grasps\[4\].elevation_deg: finger 0 shares the strip of 'enveloping'",
        ),
        (
            ("      oblique_start_deg: auto", "      oblique_start_deg: -35"),
            r"hand.grasps\[4\]: .*auto together.*expected all three auto or none",
        ),
        (
            ("crown_radius: 0.173, ", ""),
            r"hand: .*pinch's offset or crown_radius auto.*expected surface.crown_radius",
        ),
        (
            ("      radius: [0.75, 1.0]", "      radius: [0.5, 1.0]"),
            r"hand.grasps\[4\].radius: \[0.5, 1\]: finger 0 shares the strip of 'enveloping'; "
            r"expected radii within its \[0.75, 1.5\]",
        ),
    ],
)
def test_a_shared_strip_must_be_the_cylinders_circles(runner, tmp_path, change, message):
    """Lying cylinders whose finger 0 shares the enveloping strip (``finger0``): the named
    grasp must exist and its spheres' circles must be the cylinders' (on the palm's axis,
    its elevation, radii within its range); anything else is a clear error, exit 2."""
    text = _shared_lying((ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text())
    _refused(runner, tmp_path, text, change, message)


def test_a_shared_strip_takes_the_palm_axis_as_a_list_too():
    """``axis_x: [0, 0]`` with ``finger0`` naming the enveloping grasp is the palm's axis:
    accepted (the rule refuses any other axis)."""
    from shapecli.config.load import load_text

    text = _shared_lying((ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text())
    text = text.replace(
        "      finger0: enveloping", "      finger0: enveloping\n      axis_x: [0, 0]"
    )
    task = load_text(text, "shared.yaml")
    lying = next(g for g in task.hand_spec.grasps if g.type == "prismatic_enveloping")
    assert lying.axis_x == (0.0, 0.0)


def _refused(runner, tmp_path, text: str, change: tuple, message: str) -> None:
    """``text`` with ``change`` made is refused by ``shapecli synth``: exit 2, ``message``
    (a regex) on stderr, no output folder."""
    import re

    from shapecli.cli import app

    assert change[0] in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace(*change, 1))
    result = runner.invoke(app, ["synth", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert re.search(message, result.stderr), result.stderr
    assert not (tmp_path / "o").exists()


def _shared_lying(text: str) -> str:
    """The resolved MLab task with its lying cylinders on the palm's axis, finger 0 sharing
    the enveloping strip (instead of ``axis_x: auto``, ``finger0: auto``)."""
    import re

    found = r"      axis_x: auto[^\n]*\n      finger0: auto[^\n]*\n"
    shared, n = re.subn(found, "      finger0: enveloping\n", text)
    assert n == 1
    return shared


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            ("      finger0: auto", "      finger0: enveloping  #"),
            r"hand.grasps\[4\]: axis_x: auto lays each cylinder where every finger first "
            r"touches it at once.*expected finger0, oblique_elevation_deg, offset and "
            r"oblique_start_deg auto too",
        ),
        (
            ("      finger0: auto", "      elevation_deg: 20\n      finger0: auto"),
            r"hand.grasps\[4\]: finger0: auto: .*so its elevation_deg is found, not given; "
            r"expected none",
        ),
    ],
)
def test_a_found_axis_needs_every_finger_found(runner, tmp_path, change, message):
    """``axis_x: auto`` needs finger 0's and fingers 1 and 2's contacts auto (all come from
    one finger made without the grasp's strips), and ``finger0: auto`` takes no elevation:
    a clear error at the grasp, exit 2, no files."""
    text = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()
    _refused(runner, tmp_path, text, change, message)


@pytest.mark.slow
def test_shared_strip_plans_finger_0_on_the_spheres_circles(tmp_path):
    """With ``finger0`` the lying cylinders add no strip of finger 0's own (two strips:
    fingers 1 and 2), and finger 0's planned contact with each cylinder is the enveloping
    strip's contact with the sphere of that radius."""
    from shapecli.config import load_task
    from shapecli.design.derive import derived_task

    path = tmp_path / "shared.yaml"
    path.write_text(_shared_lying((ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text()))
    task = derived_task(load_task(path))
    names = [f.name for f in task.families]
    assert "lying.finger0" not in names and {"lying.finger1", "lying.finger2"} <= set(names)
    objects = {o.family: o for o in task.hand.objects}
    cyl, env = objects["lying.finger0"], objects["enveloping"]
    enveloping = next(g for g in task.hand_spec.grasps if g.type == "circular_enveloping")
    p, n, _ = enveloping_spheres(cyl.radii, enveloping.elevation_deg)
    assert np.allclose(cyl.planned_points, p, atol=1e-14)
    assert np.allclose(cyl.planned_normals, n, atol=1e-14)
    # the same circles as the spheres' of those radii
    assert np.allclose(cyl.centres[:, [0, 2]], np.stack([0 * cyl.radii, cyl.radii], -1))
    assert env.radii.min() <= cyl.radii.min() and cyl.radii.max() <= env.radii.max()


@pytest.mark.slow
def test_auto_oblique_contacts_are_the_first_touches_without_them(shipped):
    """``oblique_elevation_deg: auto``: fingers 1 and 2's plan is where finger 1 first
    touches the lying cylinders (at the found axis) on the finger made without those
    strips, at the grasp's sample radii; nothing is left to derive."""
    from shapecli.checks.first_contact3d import first_touch_spheres
    from shapecli.config import load_task
    from shapecli.design.derive import derived_task
    from shapecli.targets.hand_grasps import along_radius, lying_cylinders

    raw = load_task(ROOT / "tasks" / "mlab_hand.resolved.yaml")
    assert not any(f.name.startswith("lying.") for f in raw.families)
    task = shipped.derived("mlab_hand.resolved")  # derived_task(raw), made once for the run
    lying = next(g for g in task.hand_spec.grasps if g.type == "prismatic_enveloping")
    radii = np.linspace(*lying.radius, lying.samples)
    assert len(lying.oblique_elevation_deg) == len(lying.offset) == lying.samples
    without = shipped.solution("mlab_hand.resolved").surface  # synthesize_hand(raw)
    x0 = along_radius(lying, lying.axis_x, radii)
    centres = np.stack([x0, 0 * radii, radii], -1)
    c, a = to_finger0(1, centres, np.broadcast_to([0.0, 1.0, 0.0], centres.shape))
    touch = first_touch_spheres(raw.mechanism, without, c, radii, axes=a)
    planned, *_ = lying_cylinders(radii, lying, 1)  # finger 1's plan, in finger 0's frame
    assert np.abs(planned - touch.point).max() < 1e-6  # the touch's own precision
    assert abs(lying.oblique_start_deg - math.degrees(touch.t[0])) < 1e-12
    assert derived_task(task) is task  # nothing left to derive


@pytest.mark.slow
def test_auto_pinch_start_is_where_the_pad_first_touches_the_prism(shipped):
    """``start_deg: auto``: the pinch's strips are planned from where finger 1 first touches
    the smallest prism on the finger made without them. That finger touches it at the
    pinch's planned point (its height and crown offset, to 2e-3 in, a fifth of the check's
    position limit: 1.02e-3 in on the shipped finger): the pad the cylinders shape is where
    the pinch lands (searched instead, the start passed only within a window of ~0.1 deg)."""
    from shapecli.checks.first_contact3d import first_touch_boxes
    from shapecli.config import load_task
    from shapecli.targets.hand_grasps import pinch_length, pinch_prisms
    from shapecli.targets.hand_objects import BoxObjects

    raw = load_task(ROOT / "tasks" / "mlab_hand.resolved.yaml")
    pinch = next(g for g in raw.hand_spec.grasps if g.type == "pinch")
    assert pinch.start_deg == "auto"
    assert not any(f.name.startswith("pinch.") for f in raw.families)
    assert not any(isinstance(o, BoxObjects) for o in raw.hand.objects)
    task = shipped.derived("mlab_hand.resolved")  # derived_task(raw), made once for the run
    derived = next(g for g in task.hand_spec.grasps if g.type == "pinch")
    assert {"pinch.finger1", "pinch.finger2"} <= {f.name for f in task.families}
    # the finger without the auto grasps' strips (as loaded), closed on the smallest prism
    without = shipped.solution("mlab_hand.resolved").surface  # synthesize_hand(raw)
    p, _, c, half, axes = pinch_prisms(
        np.array([pinch.side[0]]), pinch.height, derived.offset, pinch_length(pinch), 1
    )
    touch = first_touch_boxes(raw.mechanism, without, c, half, axes)
    assert abs(math.degrees(touch.t[0]) - derived.start_deg) < 1e-9
    assert np.linalg.norm(touch.point[0] - p[0]) < 2e-3


@pytest.mark.slow
def test_pinch_offset_and_crown_from_the_finger_crown():
    """A pinch's auto offset is where the crown x = y^2 / (2 R) slopes tan 30 deg, its crown
    radius the parabola's radius of curvature there (closed forms)."""
    from shapecli.spec import Spec
    from shapecli.targets.hand_grasps import pinch_on_crown

    R = 0.173
    g = pinch_on_crown(Spec({"offset": "auto", "crown_radius": "auto"}), R)
    y = g.offset
    assert abs(y / R - math.tan(math.radians(30))) < 1e-15
    slope, curvature = y / R, 1.0 / R  # x' and x'' of the parabola at y
    assert abs(g.crown_radius - (1 + slope**2) ** 1.5 / curvature) < 1e-15
    kept = pinch_on_crown(Spec({"offset": 0.2, "crown_radius": 0.3}), R)
    assert (kept.offset, kept.crown_radius) == (0.2, 0.3)


@pytest.mark.slow
def test_the_mlab_specification_is_what_its_resolved_file_fills_in():
    """tasks/mlab_hand.yaml states the hand: the enveloping elevation, the pads' heights,
    the starts that pass only within a fraction of a degree to a few degrees and the
    fingertip cone's normal offset are free ({search: ...}), the values the finger
    decides are auto, and no grasp carries a measured list or a start to the hundredth.
    tasks/mlab_hand.resolved.yaml is the search's output for it (seed 0): the same text with
    the chosen values written in, each inside its range, and nothing else changed."""
    import yaml

    from shapecli.config.search import load_search_space

    spec = ROOT / "tasks" / "mlab_hand.yaml"
    space = load_search_space(spec)
    assert [p.name for p in space.parameters] == [
        "hand.grasps[0].elevation_deg",
        "hand.grasps[1].height",  # the cylinder pad's (the pinch's too: height auto)
        "hand.grasps[1].start_deg",
        "hand.grasps[2].height",
        "hand.grasps[2].normal_offset_deg",  # the fingertip contact: a friction cone
        "hand.grasps[2].start_deg",
    ]
    header, body = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text().split("\n", 1)
    assert header.startswith("# tasks/mlab_hand.yaml with the values chosen by ")
    assert "--seed 0 --budget 300" in header
    grasps = yaml.safe_load(body)["hand"]["grasps"]
    values = [grasps[p.path[2]][p.path[3]] for p in space.parameters]
    assert all(p.lo <= v <= p.hi for p, v in zip(space.parameters, values, strict=True))
    assert space.text_at(values) == body
    data = yaml.safe_load(spec.read_text())
    assert data["hand"]["outline"]["z"][1] == "auto"
    lying = next(g for g in data["hand"]["grasps"] if g["type"] == "prismatic_enveloping")
    assert lying["oblique_elevation_deg"] == lying["offset"] == "auto"
    pinch = next(g for g in data["hand"]["grasps"] if g["type"] == "pinch")
    assert pinch["offset"] == pinch["crown_radius"] == pinch["start_deg"] == "auto"
    assert pinch["height"] == "auto"
