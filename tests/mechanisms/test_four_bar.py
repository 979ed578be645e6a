"""The four-bar linkage (mechanisms/four_bar.py): the loop closes on both branches, the Hoekens
coupler point runs straight, linkages that cannot move are refused."""

import numpy as np
import pytest

from shapecli.errors import LinkageError
from shapecli.mechanisms import (
    FourBar,
)
from tests.helpers import MECHANISMS


def hoekens(scale=1.0, origin=(0.0, 0.0), rotation=0.0):
    from shapecli.mechanisms.four_bar import hoekens_geometry

    a, d = hoekens_geometry(origin, scale, rotation)
    return FourBar(
        crank_pivot=a,
        rocker_pivot=d,
        crank=scale,
        coupler=2.5 * scale,
        rocker=2.5 * scale,
        crank_angle=np.pi,
        branch="open",
        travel=(-np.pi, np.pi),
        kind="hoekens",
    )


@pytest.mark.parametrize(
    "mech", [m for m in MECHANISMS if m.kind == "four_bar"], ids=lambda m: m.branch
)
def test_four_bar_loop_closes(mech):
    t = np.linspace(*mech.travel, 2001)
    B, C, _ = mech.joints(t)
    A, D = np.asarray(mech.crank_pivot), np.asarray(mech.rocker_pivot)
    assert np.max(np.abs(np.linalg.norm(B - A, axis=1) - mech.crank)) <= 1e-12
    assert np.max(np.abs(np.linalg.norm(C - B, axis=1) - mech.coupler)) <= 1e-12
    assert np.max(np.abs(np.linalg.norm(C - D, axis=1) - mech.rocker)) <= 1e-12
    # the branch is kept: C stays on one side of B -> D over the whole travel
    side = np.sign(np.cross(np.c_[D - B, np.zeros(len(t))], np.c_[C - B, np.zeros(len(t))])[:, 2])
    assert np.all(side == side[0])


def test_branches_are_mirror_assemblies():
    open_, crossed = MECHANISMS[3], MECHANISMS[4]
    _, c_open, _ = open_.joints(0.0)
    _, c_crossed, _ = crossed.joints(0.0)
    assert not np.allclose(c_open, c_crossed)


def test_hoekens_coupler_point_runs_straight():
    """The point 5 crank lengths along the coupler runs straight while the crank turns
    through the half circle away from the rocker pivot (crank angle 90..270 deg)."""
    mech = hoekens(scale=2.0, origin=(1.0, 1.0), rotation=0.4)
    t = np.radians(np.linspace(-90, 90, 400))  # crank_angle = 180 deg at t = 0
    B, C, _ = mech.joints(t)
    P = B + 2.0 * (C - B)
    centred = P - P.mean(axis=0)
    _, _, vt = np.linalg.svd(centred)
    length = np.ptp(centred @ vt[0])
    assert np.max(np.abs(centred @ vt[1])) <= 0.01 * length
    assert length > 3.5 * 2.0  # it is a long stroke, not a short arc


def test_linkage_that_cannot_assemble_is_refused():
    with pytest.raises(LinkageError, match="cannot be assembled at t = 0 .*cannot reach"):
        FourBar(
            crank_pivot=(0, 0),
            rocker_pivot=(10, 0),
            crank=1,
            coupler=3,
            rocker=3,
            crank_angle=0.0,
            branch="open",
            travel=(-0.1, 0.1),
        )


def test_linkage_through_a_dead_point_is_refused():
    # a triple-rocker driven by its "crank" reaches coupler-rocker alignment
    with pytest.raises(LinkageError, match="dead point near t = -?[0-9.]+ deg"):
        FourBar(
            crank_pivot=(0, 0),
            rocker_pivot=(3, 0),
            crank=2,
            coupler=2,
            rocker=2,
            crank_angle=0.0,
            branch="open",
            travel=(-np.pi, np.pi),
        )


@pytest.mark.parametrize(
    "mech", [m for m in MECHANISMS if isinstance(m, FourBar)], ids=lambda m: f"{m.kind}-{m.branch}"
)
def test_four_bar_scalar_velocity_equals_the_vectorised_one(mech):
    rng = np.random.default_rng(7)
    lo, hi = mech.travel
    for _ in range(20):
        p, t = rng.uniform(-5, 5, 2), rng.uniform(lo, hi)
        assert np.allclose(
            mech.velocity(p, t), mech.velocity(p[None], np.array([t]))[0], rtol=0, atol=1e-13
        )
