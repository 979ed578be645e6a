"""The configuration ODE's failure modes (synth/ode.py, docs/conventions.md §2): each is a
specific error, never a profile."""

import math

import numpy as np
import pytest

from shapecli.errors import InfeasibleFamily
from shapecli.synth import synthesize
from tests.helpers import revolute_task

CAM_NORMAL = [-math.sin(math.radians(13.5)), math.cos(math.radians(13.5))]


def test_wrong_side_normal_names_family_sample_and_flip():
    task = revolute_task([[0, 20], [0, 26]], [-c for c in CAM_NORMAL])
    with pytest.raises(InfeasibleFamily, match=r"sample 0: n \. v < 0.*flip the normal") as e:
        synthesize(task)
    assert e.value.family == "f" and e.value.sample == 0


def test_normal_perpendicular_to_motion_is_singular():
    task = revolute_task([[0, 20], [0, 26]], [0, 1])  # radial normal: v is tangent
    with pytest.raises(InfeasibleFamily, match="perpendicular to the motion field"):
        synthesize(task)


def test_contact_at_the_joint_centre_is_singular():
    task = revolute_task([[0, 0], [0, 6]], CAM_NORMAL)
    with pytest.raises(InfeasibleFamily, match="perpendicular to the motion field"):
        synthesize(task)


def test_family_turning_singular_midway_is_stopped_there():
    # normals turn from the cam's 13.5 deg to radial (90 deg) along the family
    normals = [CAM_NORMAL, [-math.sin(math.radians(-10)), math.cos(math.radians(-10))]]
    task = revolute_task([[0, 20], [0, 26]], None, normals=normals, travel_deg=(-30, 36000))
    with pytest.raises(InfeasibleFamily, match="turns perpendicular to the motion field") as e:
        synthesize(task)
    assert 0 < e.value.sample < 199


@pytest.mark.parametrize("travel, bound", [((-30, 40), "40 deg"), ((-30, 120), None)])
def test_configuration_leaving_the_travel(travel, bound):
    task = revolute_task([[0, 20], [0, 26]], CAM_NORMAL, travel_deg=travel)
    if bound is None:
        assert synthesize(task).families[0].t.max() == pytest.approx(
            math.log(1.3) / math.tan(math.radians(13.5)), rel=1e-10
        )
        return
    with pytest.raises(InfeasibleFamily, match=f"leaves the travel.*ends at {bound}") as e:
        synthesize(task)
    # t(l) = ln(1 + 0.3 l) / tan(beta) reaches 40 deg at l = (exp(40 deg tan b) - 1) / 0.3
    l_exit = (math.exp(math.radians(40) * math.tan(math.radians(13.5))) - 1) / 0.3
    assert e.value.sample == int(np.ceil(l_exit * 199))
