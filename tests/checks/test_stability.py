"""Grasp stability (checks/stability.py, thesis §7.2): eq. (16), the designed wells."""

import numpy as np
import pytest

from shapecli.checks.stability import grasp_energy, study
from shapecli.targets.stability import disk_contact
from tests.helpers import ROOT

TASKS = {kind: ROOT / "tasks" / f"stability_{kind}.yaml" for kind in ("revolute", "hoekens")}


@pytest.fixture(scope="module")
def studies(shipped):
    out = {}
    for kind, path in TASKS.items():
        task, design = shipped.task(path.stem), shipped.design(path.stem)
        out[kind] = (task, design, study(task, design))
    return out


def test_energy_formula_matches_direct_minimisation():
    """Eq. (16) minimised over the motor position numerically equals the closed form."""
    from scipy.optimize import minimize_scalar

    theta_r = np.array([0.3, 0.5, 0.7])
    theta_l = np.array([0.7, 0.5, 0.2])
    k, tau = 1.3, 0.8
    u = grasp_energy(theta_r, theta_l, k, tau)
    direct = []
    for a, b in zip(theta_r, theta_l, strict=True):
        res = minimize_scalar(
            lambda t, a=a, b=b: -tau * t + 0.5 * k * ((t - a) ** 2 + (t - b) ** 2)
        )
        direct.append(res.fun)
    direct = np.array(direct) - min(direct)
    assert np.allclose(u, direct, atol=1e-9)


@pytest.mark.parametrize("kind", ["revolute", "hoekens"])
def test_designed_fingers_make_the_planned_contacts(studies, kind):
    task, design, result = studies[kind]
    assert design.passed
    planned, _ = disk_contact(task.stability, result.designed.x)
    # first contacts by simulation, disks between the samples included
    assert np.max(np.linalg.norm(result.designed.contacts - planned, axis=1)) <= 1e-3


@pytest.mark.parametrize("kind", ["revolute", "hoekens"])
def test_designed_wells_are_sharper_than_straight_fingers(studies, kind):
    _, _, result = studies[kind]
    designed, straight = result.designed, result.straight
    assert designed.minimum_x == pytest.approx(0.0, abs=1e-12)
    assert designed.curvature() > 1.2 * straight.curvature()
    assert designed.rise(0.1) > 1.2 * straight.rise(0.1)


def test_revolute_and_hoekens_designs_make_the_same_contacts(studies):
    """Thesis §7.2: two mechanisms, two shapes, one contact pattern with the disk."""
    rev = studies["revolute"][2].designed.contacts
    hoek = studies["hoekens"][2].designed.contacts
    assert np.max(np.linalg.norm(rev - hoek, axis=1)) <= 1e-3
