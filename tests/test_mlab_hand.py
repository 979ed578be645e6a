"""The MLab Hand's sphere grasps as strips on finger 0 and one fitted surface through them
(issue "Spatial synthesis", groundwork; DESIGN.md §6)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shapecli.constraints import ContactFamily
from shapecli.errors import InfeasibleFamily
from shapecli.mechanisms.base import apply
from shapecli.surface import fit_surface
from shapecli.synth.spatial import solve_strip
from shapecli.targets.mlab_hand import HandGeometry, enveloping_spheres, fingertip_spheres
from tests.conftest import ROOT


def _strip(name, mech, points, normals, samples=60):
    fam = ContactFamily.from_polyline(name, points[[0, -1]], normals[[0, -1]], samples)
    return fam, solve_strip(mech, fam, 0.0, 4.0)


def test_three_fingers_put_the_same_sphere_constraint_on_finger_0():
    hand = HandGeometry()
    p0, n0, c = enveloping_spheres(np.array([1.0]))
    for k in (1, 2):
        c_, s_ = math.cos(hand.azimuths[k]), math.sin(hand.azimuths[k])
        Rz = np.array([[c_, -s_, 0.0], [s_, c_, 0.0], [0.0, 0.0, 1.0]])
        pk, nk = p0 @ Rz.T, n0 @ Rz.T  # finger k's contact on the same sphere
        q, m = hand.to_finger0(k, pk, nk)
        assert np.allclose(q, p0, atol=1e-15) and np.allclose(m, n0, atol=1e-15)
        # and finger k's joint is finger 0's, turned the same way
        finger = hand.finger(k)
        assert np.allclose(finger.point, Rz @ np.asarray(hand.finger(0).point), atol=1e-15)


def test_design_default_joint_height_puts_the_enveloping_strip_on_a_cusp():
    """DESIGN.md §6's h = 0.25 in: the enveloping contacts first approach the joint, then
    recede (distances 1.50 -> 1.49 -> 1.85 in): the contact line touches a motion orbit."""
    hand = HandGeometry(joint_height=0.25)
    p, n, _ = enveloping_spheres(np.array([0.75, 1.5]))
    with pytest.raises(InfeasibleFamily, match="motion orbit"):
        _strip("enveloping", hand.finger(0), p, n)


def test_sphere_strips_are_exact_and_one_surface_holds_both():
    """With the joint 0.5 in below the palm (as tasks/mlab_planar_spheres.yaml; at palm
    level the enveloping strip starts almost on a cusp and bends too sharply for the fit)
    both sphere grasps are exact strips (issue bar: <= 1e-6 deg before fitting), and one
    bicubic surface through them meets every strip sample within 0.25 deg and 0.01 in
    (issue bar after fitting; measured 0.002 deg, 4e-6 in)."""
    hand = HandGeometry(joint_height=-0.5)
    finger = hand.finger(0)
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


def test_lying_cylinders_are_touched_where_planned_by_each_finger():
    """Prismatic enveloping (DESIGN.md §6 item 4): finger 0's contact in its own plane on
    the +x side; fingers 1, 2 on the -x side, turned onto finger 0: every contact lies on
    its cylinder with the normal square to the axis and through it, finger 1's at the
    finger's -offset across, finger 2's its mirror image."""
    from types import SimpleNamespace

    from shapecli.targets.mlab_hand import lying_cylinders

    grasp = SimpleNamespace(axis_x=-0.2, elevation_deg=20.0, oblique_elevation_deg=40.0, offset=0.3)
    radii = np.linspace(0.5, 1.0, 6)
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
        else:
            assert p[:, 1] == pytest.approx(-0.3 if finger == 1 else 0.3)
    p1, n1, *_ = lying_cylinders(radii, grasp, 1)
    p2, n2, *_ = lying_cylinders(radii, grasp, 2)
    mirror = np.array([1.0, -1.0, 1.0])
    assert np.allclose(p2, p1 * mirror) and np.allclose(n2, n1 * mirror)


def test_an_unholdable_prismatic_enveloping_is_reported_at_its_grasp(runner, tmp_path):
    """On tasks/mlab_hand.yaml's finger, fingers 1 and 2's contacts with a lying cylinder
    turn onto finger 0 leaning 60 deg sideways and then, over the sizes, past what the
    graph x = F(y, z) can hold: exit 2, naming the grasp, the strip and the sample."""
    from shapecli.cli import app

    text = (ROOT / "tasks" / "mlab_hand.yaml").read_text() + (
        "    - type: prismatic_enveloping\n      name: logs\n      radius: [0.5, 1.0]\n"
        "      samples: 10\n      oblique_start_deg: 0\n      oblique_elevation_deg: 60\n"
    )
    task = tmp_path / "logs.yaml"
    task.write_text(text)
    result = runner.invoke(app, ["synth", str(task), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "hand.grasps[4]: family 'logs.finger1'" in result.stderr
    assert "cannot hold it" in result.stderr
    assert not (tmp_path / "o").exists()
