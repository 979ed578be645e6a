"""The hand's first-contact checks (checks/first_contact3d.py) on the shipped MLab finger,
against brute-force sweeps: the closest point, cylinders, boxes, the clearance skip."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from shapecli.checks.body import body_first_touch, finger_body
from shapecli.checks.first_contact3d import _closest, first_touch_boxes, first_touch_spheres
from shapecli.checks.screen import box_distances
from shapecli.geometry.se2 import apply
from shapecli.geometry.surface import HeightSurface


def test_the_closest_point_leaves_a_saddle_of_the_distance():
    """x = -z^2 / 2 (a cylinder of radius 1 bending towards -x) seen from q = (-1.02, 0,
    0), just beyond its centre of curvature: z = 0 is a saddle of the distance (its
    curvature there -0.02), the closest points are at z = +-0.2 (d^2 = 1.0404 - 0.02 z^2 +
    z^4 / 4). Started 1e-6 from the saddle, Gauss-Newton would move 2 % a step (64 steps:
    4e-6); the step with the Hessian's eigenvalues made absolute doubles its distance."""
    knots = np.r_[[0.0] * 4, [1.0] * 4]
    bezier = np.array([-2.0, 2.0 / 3.0, 2.0 / 3.0, -2.0])  # -z^2 / 2 on [-2, 2]
    surface = HeightSurface(
        knots - 0.5, knots * 4 - 2, np.tile(bezier, (4, 1)), (-0.4, 0.4, -2.0, 2.0), None
    )
    assert surface.point(0.1, 1.0)[0] == pytest.approx(-0.5, abs=1e-14)
    q = np.array([[-1.02, 0.0, 0.0], [-1.02, 0.0, 0.0]])
    yz = _closest(surface, q, np.array([[0.0, 1e-6], [0.05, -1e-3]]))
    assert np.allclose(yz, [[0.0, 0.2], [0.0, -0.2]], atol=1e-9)


@pytest.mark.slow
def test_cylinder_first_contact_matches_a_brute_force_sweep(shipped):
    """Upright cylinders (prismatic fingertip grasp) against the MLab finger: the first
    touch found by screening + Levenberg-Marquardt on the smooth surface agrees with a
    brute-force sweep of a dense vertex grid over the travel."""

    design = shipped.design("mlab_hand.resolved")
    mech = shipped.task("mlab_hand.resolved").mechanism
    radii = np.array([0.5, 0.3, 0.15])
    centres = np.array([[0.0, 0.0, 3.0]] * 3)
    axes = np.array([[0.0, 0.0, 1.0]] * 3)
    touch = first_touch_spheres(mech, design.surface, centres, radii, axes=axes)
    verts, _ = design.surface.grid(81, 401)
    verts = verts.reshape(-1, 3)
    ts = np.linspace(*mech.travel, 3001)
    for i, r in enumerate(radii):
        first = None
        for t in ts:
            x = apply(mech.pose(t), verts)
            if np.min(np.hypot(x[:, 0], x[:, 1])) <= r:
                first = t
                break
        assert first is not None
        # within one sweep step plus the dense grid's chord sag
        assert touch.t[i] == pytest.approx(first, abs=2 * (ts[1] - ts[0]))
        assert math.hypot(touch.point[i][0], touch.point[i][1]) == pytest.approx(r, abs=1e-6)
        # the contact normal is square to the axis: the closest point is converged along the
        # line contact (Gauss-Newton without the surface's curvature stalled 0.26 deg off)
        assert abs(touch.normal[i][2]) <= 1e-7


@pytest.mark.slow
def test_box_first_contact_matches_a_brute_force_sweep(shipped):
    """Prisms (pinch grasp) against the MLab finger, checked by a sweep of a dense vertex
    grid over the travel: face-on touches (boxes square to the finger) agree within two
    sweep steps and lie on the box; where a box's edge touches first (boxes turned by 0.3
    rad) the face-separation test is conservative: never later than the sweep, measured
    0.06-0.6 deg earlier (the check then reports the touch as off its plan)."""

    task, design = shipped.task("mlab_hand.resolved"), shipped.design("mlab_hand.resolved")
    mech = task.mechanism
    # the first box reaches 0.1 in above the cylinder pad's support point (2.11 in up on
    # the shipped finger): a box ending at the pad's height is touched by its top edge; the
    # third and fourth stand taller than the finger (3.07 in), whose tip touches them
    centres = np.array([[-0.2, 0.0, 1.11], [0.1, 0.1, 1.3], [-0.5, -0.1, 1.6], [-0.3, 0.0, 1.6]])
    half = np.array([[0.3, 0.3, 1.11], [0.2, 0.4, 1.3], [0.5, 0.25, 1.6], [0.2, 0.2, 1.6]])
    verts, _ = design.surface.grid(61, 301)
    verts = verts.reshape(-1, 3)
    ts = np.linspace(*mech.travel, 1501)
    step = ts[1] - ts[0]
    c, s = np.cos(0.3), np.sin(0.3)
    square = np.array([np.eye(3)] * 4)
    turned = np.array([[[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]] * 4)
    for axes in (square, turned):
        touch = first_touch_boxes(mech, design.surface, centres, half, axes)
        for i in range(4):
            box = (centres[i : i + 1], axes[i : i + 1], half[i : i + 1])
            first = next(
                t for t in ts if box_distances(apply(mech.pose(t), verts), *box).min() <= 0
            )
            if axes is square:
                assert touch.t[i] == pytest.approx(first, abs=2 * step)
                on_box = box_distances(touch.point[i][None], *box)
                assert abs(float(on_box[0, 0])) <= 1e-6
            else:
                assert touch.t[i] <= first + step


@pytest.mark.slow
def test_skipping_by_clearance_changes_no_first_touch(shipped):
    """The screening skips the configurations an object's clearance rules out (the finger
    points' speed about the joint, first_contact3d.first_entries): every first touch of the
    working surface and of the body is the one found trying every configuration (a
    mechanism that gives no speed), on every fifth object of every grasp."""

    task = shipped.derived("mlab_hand.resolved")  # with its pinch's prisms
    mech, surface = task.mechanism, shipped.design("mlab_hand.resolved").surface
    plain = SimpleNamespace(pose=mech.pose, travel=mech.travel)
    _, body = finger_body(surface, task.mechanism_spec.to_dict(), task.hand_spec.part.to_dict())
    boxes = spheres = 0
    for obj in task.hand.objects:
        if hasattr(obj, "half_sizes"):
            some = SimpleNamespace(
                centres=obj.centres[::5], half_sizes=obj.half_sizes[::5], box_axes=obj.box_axes[::5]
            )
            args = (some.centres, some.half_sizes, some.box_axes)
            touches = [first_touch_boxes(m, surface, *args) for m in (mech, plain)]
            boxes += len(some.centres)
        else:
            axes = None if obj.axes is None else obj.axes[::5]
            some = SimpleNamespace(centres=obj.centres[::5], radii=obj.radii[::5], axes=axes)
            touches = [
                first_touch_spheres(m, surface, some.centres, some.radii, axes=axes)
                for m in (mech, plain)
            ]
            spheres += len(some.centres)
        assert np.array_equal(touches[0].t, touches[1].t, equal_nan=True)
        assert np.all(np.isfinite(touches[0].t))
        if getattr(some, "axes", 0) is not None:  # spheres: exact entry angles instead
            never = np.full(len(some.centres), np.nan)
            early = [body_first_touch(m, body, some, never) for m in (mech, plain)]
            assert np.array_equal(early[0], early[1], equal_nan=True)
    assert boxes > 60 and spheres > 100
