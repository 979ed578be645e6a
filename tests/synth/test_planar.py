"""The planar families solved together (synth/planar.py): a self-intersecting profile, families
on one orbit conflict, separate families solve independently."""

import math

import numpy as np
import pytest

from shapecli.errors import ConflictingFamilies, SelfIntersection
from shapecli.geometry.se2 import apply
from shapecli.mechanisms import Revolute
from shapecli.synth import synthesize
from tests.helpers import make_task, revolute_task

CAM_NORMAL = [-math.sin(math.radians(13.5)), math.cos(math.radians(13.5))]


def contacts_for_shape(mech, shape, shape_normals, t):
    """The contacts (p, n) a given t = 0 shape makes at configurations t: p = A(t) alpha."""
    A = mech.pose(t)
    return apply(A, shape), np.einsum("kij,kj->ki", A[:, :2, :2], shape_normals)


def family_dict(name, points, normals, start_deg=0.0, samples=200):
    return {
        "name": name,
        "points": np.asarray(points).tolist(),
        "normals": np.asarray(normals).tolist(),
        "samples": samples,
        "start_deg": start_deg,
    }


def test_self_intersecting_profile_is_reported():
    """A revolute or prismatic profile cannot cross itself while n . v > 0 (its distance to
    the joint, or its extent across the slide, is monotonic). A curvilinear translation
    (a parallelogram linkage, here as a poses table) can: its motion field turns with t, so
    a looping profile meets every contact if t follows the loop's normal."""
    radius = 10.0
    t_rows = np.linspace(-7, 7, 281)
    table = [[float(t), radius * math.cos(t), radius * math.sin(t), 0.0] for t in t_rows]
    s = np.linspace(-1.4, 1.4, 400)
    shape = 10 * np.stack([s**2 - 1, s**3 - s], -1)  # nodal cubic: crosses itself at s = +-1
    d = np.stack([20 * s, 10 * (3 * s**2 - 1)], -1)
    phi = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    psi = phi - np.pi / 2  # the normal on the right of the direction of travel
    normals = np.stack([np.cos(psi), np.sin(psi)], -1)
    t = psi - np.pi / 2  # the motion field x'(t) = r (-sin t, cos t) points along psi
    x = radius * np.stack([np.cos(t), np.sin(t)], -1) - [radius, 0.0]
    task = make_task(
        {
            "name": "loop",
            "mechanism": {"type": "poses", "table": table},
            "contacts": [
                {
                    "name": "loop",
                    "points": (shape + x).tolist(),
                    "normals": normals.tolist(),
                    "samples": 400,
                    "start": float(t[0]),
                }
            ],
        }
    )
    with pytest.raises(SelfIntersection, match="family 'loop': the synthesised profile crosses"):
        synthesize(task)


def test_families_on_the_same_orbit_conflict():
    mech = Revolute(center=(0.0, 0.0), travel=(-np.pi, np.pi))
    # family A: a cam spiral; family B: a straight profile crossing it
    a = revolute_task([[0, 20], [0, 26]], CAM_NORMAL).families[0]
    shape_b = np.stack([np.linspace(5, -2, 50), np.linspace(14, 30, 50)], -1)
    # its normals: perpendicular to the segment, on the side that moves into the contact
    # (n . J alpha > 0: the radius grows along it, so one side works everywhere)
    nb = np.repeat(np.array([[16.0, 7.0]]) / math.hypot(16, 7), 50, axis=0)
    nb *= np.sign(np.sum(nb * (shape_b @ np.array([[0, 1], [-1, 0]])), axis=1))[:, None]
    points_b, normals_b = contacts_for_shape(mech, shape_b, nb, np.full(50, 0.4))
    task = make_task(
        {
            "name": "two",
            "mechanism": {"type": "revolute", "travel_deg": [-180, 180]},
            "contacts": [
                family_dict("spiral", a.points, a.normals),
                family_dict("straight", points_b, normals_b, math.degrees(0.4)),
            ],
        }
    )
    with pytest.raises(
        ConflictingFamilies,
        match="families 'spiral' .* and 'straight' .* claim the same motion orbit",
    ):
        synthesize(task)


def test_separate_families_solve_independently():
    task = make_task(
        {
            "name": "two",
            "mechanism": {"type": "revolute", "travel_deg": [-30, 150]},
            "contacts": [
                {"name": "inner", "points": [[0, 15], [0, 20]], "normal": CAM_NORMAL},
                {
                    "name": "outer",
                    "points": [[0, 30], [0, 34]],
                    "normal": CAM_NORMAL,
                    "start_deg": 10,
                },
            ],
        }
    )
    sol = synthesize(task)
    assert [f.name for f in sol.families] == ["inner", "outer"]
    assert sol.families[1].t[0] == pytest.approx(math.radians(10))
    # one profile: inner, the bridge, outer (junction points shared)
    inner, outer = sol.families
    (bridge,) = sol.bridges
    assert bridge.name == "inner -> outer" and not bridge.start_chosen
    assert np.array_equal(bridge.points[0], inner.profile[-1])
    assert np.array_equal(bridge.points[-1], outer.profile[0])
    assert (
        len(sol.profile_points) == len(inner.profile) + len(bridge.points) + len(outer.profile) - 2
    )
