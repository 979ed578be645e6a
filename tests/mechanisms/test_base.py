"""Mechanisms: A(0) = I, SE(2) structure, motion field = d/dt of the pose (thesis §3.1)."""

import numpy as np
import pytest

from shapecli.errors import LinkageError
from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.mechanisms import (
    EllipticTrammel,
    FourBar,
    PoseTable,
    Prismatic,
    Revolute,
)

MECHANISMS = [
    Revolute(center=(3.0, -2.0), travel=(-1.0, 2.0)),
    Prismatic(direction=(0.6, -0.8), travel=(-5.0, 5.0)),
    PoseTable(
        t=(-2.0, -1.0, 0.0, 1.5, 3.0, 4.0),
        xy=((1.0, 2.0), (1.5, 2.2), (2.0, 2.0), (3.0, 1.0), (3.5, 0.0), (3.6, -1.0)),
        theta=(0.3, 0.2, 0.0, -0.4, -0.9, -1.1),
        travel=(-2.0, 4.0),
    ),
    # a crank-rocker (Grashof: 1 + 4 < 3.5 + 3) on both branches
    FourBar(
        crank_pivot=(0.0, 0.0),
        rocker_pivot=(4.0, 0.5),
        crank=1.0,
        coupler=3.5,
        rocker=3.0,
        crank_angle=0.3,
        branch="open",
        travel=(-3.0, 3.0),
    ),
    FourBar(
        crank_pivot=(0.0, 0.0),
        rocker_pivot=(4.0, 0.5),
        crank=1.0,
        coupler=3.5,
        rocker=3.0,
        crank_angle=0.3,
        branch="crossed",
        travel=(-3.0, 3.0),
    ),
    EllipticTrammel(origin=(1.0, -2.0), length=5.0, angle=0.6, travel=(-0.5, 0.9)),
    # the Hoekens preset as a task file builds it (crank 2, coupler and rocker 5, ground 4)
    FourBar(
        crank_pivot=(1.0, 1.0),
        rocker_pivot=(4.684, 2.558),
        crank=2.0,
        coupler=5.0,
        rocker=5.0,
        crank_angle=np.pi,
        branch="open",
        travel=(-1.4, 1.4),
        kind="hoekens",
    ),
]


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


@pytest.mark.parametrize("mech", MECHANISMS, ids=lambda m: m.kind)
def test_identity_at_zero(mech):
    assert np.allclose(mech.pose(0.0), np.eye(3), atol=1e-15)


@pytest.mark.parametrize("mech", MECHANISMS, ids=lambda m: m.kind)
def test_pose_is_rigid_and_vectorised(mech):
    t = np.linspace(*mech.travel, 7).reshape(7, 1)
    A = mech.pose(t)
    assert A.shape == (7, 1, 3, 3)
    R = A[..., :2, :2]
    assert np.allclose(R @ np.swapaxes(R, -1, -2), np.eye(2), atol=1e-14)
    assert np.allclose(np.linalg.det(R), 1.0)
    assert np.allclose(A[..., 2, :], [0, 0, 1])
    assert np.allclose(inverse_pose(A) @ A, np.eye(3), atol=1e-13)


@pytest.mark.parametrize("mech", MECHANISMS, ids=lambda m: m.kind)
def test_velocity_matches_central_difference_of_pose(mech):
    rng = np.random.default_rng(1)
    lo, hi = mech.travel
    t = rng.uniform(lo + 0.1, hi - 0.1, 50)
    p = rng.uniform(-10, 10, (50, 2))
    h = 1e-5
    # The effector particle at p at configuration t is q = A(t)^-1 p; its velocity is
    # d/dt A(t) q, approximated by a central difference (error O(h^2) ~ 1e-10).
    q = apply(inverse_pose(mech.pose(t)), p)
    fd = (apply(mech.pose(t + h), q) - apply(mech.pose(t - h), q)) / (2 * h)
    assert np.max(np.abs(mech.velocity(p, t) - fd)) <= 1e-7


def test_revolute_is_counter_clockwise_about_center():
    mech = Revolute(center=(1.0, 1.0), travel=(-np.pi, np.pi))
    moved = apply(mech.pose(np.pi / 2), np.array([2.0, 1.0]))
    assert np.allclose(moved, [1.0, 2.0])
    assert np.allclose(apply(mech.pose(0.7), np.array([1.0, 1.0])), [1.0, 1.0])


def test_pose_table_reproduces_a_sampled_revolute():
    """A poses table sampled from a revolute joint is that joint, to spline accuracy."""
    c = np.array([2.0, -1.0])
    t = np.linspace(-1.0, 2.0, 61)
    ref = Revolute(center=tuple(c), travel=(-1.0, 2.0))
    frames = ref.pose(t)
    table = PoseTable(
        t=tuple(t), xy=tuple(map(tuple, frames[:, :2, 2])), theta=tuple(t), travel=(-1.0, 2.0)
    )
    ts = np.linspace(-0.9, 1.9, 200)
    assert np.max(np.abs(table.pose(ts) - ref.pose(ts))) < 1e-6
    p = np.random.default_rng(0).uniform(-3, 3, (200, 2))
    assert np.max(np.abs(table.velocity(p, ts) - ref.velocity(p, ts))) < 1e-5


def test_pose_table_normalises_to_identity_at_zero():
    table = PoseTable(
        t=(-1.0, 0.0, 1.0, 2.0),
        xy=((5, 5), (6, 5), (7, 6), (8, 8)),
        theta=(0.1, 0.5, 0.9, 1.0),
        travel=(-1.0, 2.0),
    )
    assert np.allclose(table.pose(0.0), np.eye(3), atol=1e-15)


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


def test_trammel_midpoint_traces_a_circle():
    mech = MECHANISMS[5]
    t = np.linspace(*mech.travel, 1001)
    m = mech.midpoint(t)
    r = np.linalg.norm(m - np.asarray(mech.origin), axis=1)
    assert np.max(np.abs(r - mech.length / 2)) <= 1e-12
    # and the rod's frame origin (moved by the pose from t = 0) is that midpoint
    moved = apply(mech.pose(t), mech.midpoint(0.0))
    assert np.max(np.abs(moved - m)) <= 1e-12
    # rod ends stay on their guides
    p1, p2 = mech.ends(t)
    assert np.allclose(p1[:, 1], mech.origin[1]) and np.allclose(p2[:, 0], mech.origin[0])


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
