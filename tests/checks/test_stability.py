"""Grasp stability (thesis §7.2): first-contact simulation, eq. (16), the designed wells."""

import json
import math

import numpy as np
import pytest

from shapecli.checks.first_contact import first_contact_disk, point_to_polyline
from shapecli.checks.stability import grasp_energy, study
from shapecli.cli import app
from shapecli.mechanisms import Revolute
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


def test_first_contact_of_a_straight_finger_matches_geometry():
    """A radial finger along +y turning about the origin first touches a disk of radius 1
    at (-3, 5) when its line is at distance 1 from the centre: 3 cos t - 5 sin t = 1."""
    mech = Revolute(center=(0.0, 0.0), travel=(0.0, 1.5))
    finger = np.stack([np.zeros(500), np.linspace(1, 10, 500)], -1)
    hit = first_contact_disk(mech, finger, np.array([-3.0, 5.0]), 1.0)
    expected = math.acos(1 / math.sqrt(34)) - math.atan2(5, 3)
    assert abs(hit.t - expected) <= 1e-9 * 1.5
    direction = np.array([-math.sin(expected), math.cos(expected)])
    assert abs(np.linalg.norm(hit.point - np.array([-3.0, 5.0])) - 1.0) <= 1e-9
    assert abs(hit.normal @ direction) <= 1e-9  # normal perpendicular to the finger


def test_point_to_polyline_matches_brute_force():
    rng = np.random.default_rng(4)
    s = np.linspace(0, 3, 300)
    poly = np.stack([s, np.sin(s)], -1)
    q = rng.uniform(-1, 4, (500, 2))
    d, p = point_to_polyline(q, poly)
    a, b = poly[:-1], poly[1:]
    ab = b - a
    u = np.clip(np.einsum("mkj,kj->mk", q[:, None] - a, ab) / np.sum(ab * ab, 1), 0, 1)
    brute = np.linalg.norm(q[:, None] - (a + u[..., None] * ab), axis=-1).min(axis=1)
    # exact for points off the curve by more than its sampling; all of these are
    far = brute > 0.05
    assert np.allclose(d[far], brute[far], atol=1e-12)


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


def test_stability_command_prints_and_writes(runner, tmp_path):
    result = runner.invoke(app, ["stability", str(TASKS["revolute"]), "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    assert "designed / straight: curvature x" in result.stdout
    data = json.loads((tmp_path / "stability-revolute-stability.json").read_text())
    assert [c["label"] for c in data["curves"]] == ["designed fingers", "straight fingers"]
    assert min(data["curves"][0]["energy"]) == 0.0
    assert (tmp_path / "stability-revolute-stability.png").read_bytes()[:4] == b"\x89PNG"


def test_stability_command_needs_its_section(runner, tmp_path):
    result = runner.invoke(
        app, ["stability", str(ROOT / "tasks" / "climbing_cam.yaml"), "--out", str(tmp_path)]
    )
    assert result.exit_code == 2
    assert "grasp_stability: missing" in result.stderr
