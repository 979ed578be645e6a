"""Spatial mechanisms (docs/conventions.md §3): A(0) = I, SE(3) stacks, motion field = dA/dt
A^-1 p."""

from __future__ import annotations

import numpy as np
import pytest

from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.geometry.se3 import axis_rotation
from shapecli.mechanisms.double_revolute import DoubleRevolute
from shapecli.mechanisms.poses3d import PoseTable3D
from shapecli.mechanisms.revolute3d import Revolute3D


def _mechanisms():
    travel = (-1.0, 2.0)
    finger = Revolute3D((2.0, 0.0, 0.25), (0.0, -1.0, 0.0), travel)
    wrist = Revolute3D((2.0, 0.0, 1.0), (0.0, 0.0, 1.0), travel)
    rng = np.random.default_rng(3)
    t = np.linspace(-1.0, 2.0, 9)
    rows_o = rng.normal(size=(9, 3))
    rows_r = 0.4 * rng.normal(size=(9, 3))
    return {
        "revolute3d": finger,
        "double_revolute": DoubleRevolute(finger, wrist, 0.5, travel),
        "poses3d": PoseTable3D(
            tuple(t), tuple(map(tuple, rows_o)), tuple(map(tuple, rows_r)), travel
        ),
    }


@pytest.mark.parametrize("name", ["revolute3d", "double_revolute", "poses3d"])
def test_reference_configuration_is_identity(name):
    mech = _mechanisms()[name]
    assert np.allclose(mech.pose(0.0), np.eye(4), atol=1e-14)
    T = mech.pose(np.linspace(*mech.travel, 7))
    assert T.shape == (7, 4, 4)
    R = T[:, :3, :3]
    assert np.allclose(R @ np.swapaxes(R, 1, 2), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0)


@pytest.mark.parametrize("name", ["revolute3d", "double_revolute", "poses3d"])
def test_motion_field_is_the_pose_derivative(name):
    """v(p, t) = dA/dt A^-1 p by central differences (h = 1e-6: error ~h^2, round-off
    ~eps/h, both below 1e-8 here)."""
    mech = _mechanisms()[name]
    rng = np.random.default_rng(5)
    p = rng.normal(size=(6, 3)) * 2.0
    h = 1e-6
    for t in (-0.7, 0.0, 0.4, 1.3):
        A_inv = inverse_pose(mech.pose(t))
        q = apply(A_inv, p)  # the effector points at p at configuration t
        fd = (apply(mech.pose(t + h), q) - apply(mech.pose(t - h), q)) / (2 * h)
        assert np.allclose(mech.velocity(p, np.full(len(p), t)), fd, atol=1e-7)


def test_revolute3d_closes_the_mlab_finger_towards_the_palm():
    """docs/conventions.md §6: axis R_z(phi)(0, -1, 0) through the rim: t > 0 turns the upright
    finger towards the palm's centre."""
    finger = _mechanisms()["revolute3d"]
    tip = np.array([2.0, 0.0, 3.0])
    moved = apply(finger.pose(0.3), tip)
    assert moved[0] < 2.0 and moved[1] == pytest.approx(0.0, abs=1e-15)
    assert np.linalg.norm(moved - [2, 0, 0.25]) == pytest.approx(2.75, rel=1e-14)


def test_double_revolute_is_the_series_composition():
    mech = _mechanisms()["double_revolute"]
    t = 0.8
    # carry the second axis with the first link, then turn about it by ratio t
    A1 = mech.first.pose(t)
    k2 = A1[:3, :3] @ np.asarray(mech.second.axis)
    c2 = apply(A1, np.asarray(mech.second.point))
    R2 = axis_rotation(k2, 0.5 * t)
    p = np.array([1.0, 2.0, 3.0])
    expected = c2 + R2 @ (apply(A1, p) - c2)
    assert np.allclose(apply(mech.pose(t), p), expected, atol=1e-14)
