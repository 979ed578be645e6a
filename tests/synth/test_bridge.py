"""G2 bridges between families, measured independently."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shapecli import tolerances as tol
from shapecli.geometry.profile import ProfileCurve
from shapecli.synth.bridge import _least_bending, end_jet
from shapecli.synth.bridge_start import least_measures, start_jet, start_jets
from tests.helpers import ROOT


@pytest.fixture
def mlab(shipped):
    return shipped.task("mlab_planar_spheres"), shipped.design("mlab_planar_spheres")


def test_bridge_is_g2_at_both_junctions(mlab):
    """Tangent and curvature at each junction, measured on each side from the polylines
    alone (each piece's own profile spline): the bridge's quintic is G2 by construction,
    its polyline samples it every ~0.002 in, so the measured curvatures agree to the
    sampling's resolution of a curvature that changes fast in the bridge."""
    _, design = mlab
    (bridge,) = design.bridges
    env, tip = design.families
    assert np.array_equal(bridge.points[0], env.profile[-1])
    assert np.array_equal(bridge.points[-1], tip.profile[0])
    for piece, bridge_end in (
        (
            end_jet(env.profile, env.profile_normals, True),
            end_jet(bridge.points, bridge.normals, False),
        ),
        (
            end_jet(tip.profile, tip.profile_normals, False),
            end_jet(bridge.points, bridge.normals, True),
        ),
    ):
        assert math.degrees(math.acos(min(1.0, float(piece.tangent @ bridge_end.tangent)))) < 1e-3
        assert bridge_end.curvature == pytest.approx(piece.curvature, rel=2e-2)
        assert piece.side == bridge_end.side
    # the bridge itself bends (a knuckle between the proximal and the distal region)
    assert bridge.bending > 0 and 0 < bridge.length < 0.5


def test_quintic_meets_the_jets_exactly():
    """The Hermite data: position, tangent and curvature at s = 0 and 1 (G2)."""
    from shapecli.synth.bridge import EndJet, _controls, _hermite

    j0 = EndJet(np.array([0.0, 0.0]), np.array([1.0, 0.0]), 0.7, 1.0)
    j1 = EndJet(np.array([2.0, 1.0]), np.array([0.0, 1.0]), -0.3, 1.0)
    a, b, _ = _least_bending(j0, j1)
    C = _controls(a, b, j0, j1)
    for s, jet in ((0.0, j0), (1.0, j1)):
        p = _hermite(np.array([s]), 0) @ C
        d1 = (_hermite(np.array([s]), 1) @ C)[0]
        d2 = (_hermite(np.array([s]), 2) @ C)[0]
        assert np.allclose(p[0], jet.point, atol=1e-14)
        assert np.allclose(d1 / np.hypot(*d1), jet.tangent, atol=1e-14)
        kappa = (d1[0] * d2[1] - d1[1] * d2[0]) / np.hypot(*d1) ** 3
        assert kappa == pytest.approx(jet.curvature, rel=1e-12)


def _measure_at(task, j0, t2, scale):
    """The least measure at start t2 by scipy's Nelder-Mead (the final bridge's minimiser,
    independent of the start search's batched Newton)."""
    return _least_bending(j0, start_jet(task.mechanism, task.families[1], t2), scale)[2]


def test_chosen_start_is_the_least_bending_one(mlab):
    """The chosen start against the measure's minimum found independently: the vertex of
    its parabola through t* +- h (the measure by Nelder-Mead), Richardson-extrapolated
    from h = 4e-4 and 2e-4 rad (the vertex moves as h^2). Within the search's tolerance,
    BRIDGE_START_XTOL x the travel (3.7e-8 rad)."""
    task, design = mlab
    env = design.families[0]
    j0 = end_jet(env.profile, env.profile_normals, at_end=True)
    t2 = design.families[1].start
    (bridge,) = design.bridges
    assert bridge.start_chosen
    grid = np.linspace(*task.mechanism.travel, tol.BRIDGE_START_CANDIDATES + 2)[1:-1]
    jets = [j for j in start_jets(task.mechanism, task.families[1], grid) if j is not None]
    scale = min(float(np.hypot(*(j.point - j0.point))) for j in jets if j.side == j0.side)

    def vertex(h):
        em, e0, ep = (_measure_at(task, j0, t2 + d, scale) for d in (-h, 0.0, h))
        assert e0 < em and e0 < ep
        return t2 - h * (ep - em) / (2 * (ep - 2 * e0 + em))

    best = (4 * vertex(2e-4) - vertex(4e-4)) / 3
    lo, hi = task.mechanism.travel
    assert abs(best - t2) < tol.BRIDGE_START_XTOL * (hi - lo)


def test_batched_measures_agree_with_nelder_mead(mlab):
    """Every candidate start's least measure (batched Newton) against Nelder-Mead, for the
    candidates within 5x of the best measure (18 of 48; the ones at the end of the travel
    bridge close to a cusp, where the two may settle in different local minima: they never
    rank first)."""
    task, design = mlab
    env = design.families[0]
    j0 = end_jet(env.profile, env.profile_normals, at_end=True)
    grid = np.linspace(*task.mechanism.travel, tol.BRIDGE_START_CANDIDATES + 2)[1:-1]
    jets = start_jets(task.mechanism, task.families[1], grid)
    usable = [j for j in jets if j is not None and j.side == j0.side]
    assert len(usable) > 40
    scale = min(float(np.hypot(*(j.point - j0.point))) for j in usable)
    batched, _ = least_measures(j0, usable, scale)
    near = batched <= 5 * batched.min()
    assert near.sum() >= 15
    reference = np.array(
        [_least_bending(j0, j, scale)[2] for j, n in zip(usable, near, strict=True) if n]
    )
    assert np.allclose(batched[near], reference, rtol=1e-10, atol=0)
    # a batch gives each candidate's jet as one call for it alone does
    for k in (0, 20, 40):
        one = start_jet(task.mechanism, task.families[1], grid[k])
        if one is None:
            assert jets[k] is None
            continue
        assert np.allclose(one.point, jets[k].point, rtol=0, atol=1e-14)
        assert one.curvature == pytest.approx(jets[k].curvature, rel=1e-12)


def test_start_jet_matches_the_solved_family(mlab):
    """The jet the start search uses agrees with the solved profile's own start."""
    task, design = mlab
    tip = design.families[1]
    jet = start_jet(task.mechanism, task.families[1], tip.start)
    solved = end_jet(tip.profile, tip.profile_normals, at_end=False)
    assert np.allclose(jet.point, solved.point, atol=1e-12)
    assert float(jet.tangent @ solved.tangent) > 1 - 1e-12
    assert jet.curvature == pytest.approx(solved.curvature, rel=1e-6)


@pytest.mark.slow
def test_bridge_that_touches_first_is_reported_with_the_object(runner, tmp_path):
    """Give the fingertip family a start far from the smooth one: its bridge sweeps into
    the held spheres before the fingertip does."""
    from shapecli.cli import app

    text = (ROOT / "tasks" / "mlab_planar_spheres.yaml").read_text()
    bad = tmp_path / "b.yaml"
    bad.write_text(
        text.replace(
            "contact_angle_deg: -15, samples: 40}",
            "contact_angle_deg: -15, samples: 40, start_deg: 96}",
        )
    )
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(bad), "--out", str(out), "--no-export"])
    assert result.exit_code == 1, result.output
    assert "target 'spheres': infeasible for this finger" in result.stdout
    checks = json.loads((out / "design.json").read_text())["checks"]["first_contact"]
    by_bridge = [c for c in checks if c["touched_by"] == "spheres.enveloping -> spheres.fingertip"]
    assert by_bridge and all(not c["ok"] for c in by_bridge)
    assert all(c["family"] == "spheres.fingertip" for c in by_bridge)
    assert (
        "first touched by 'spheres.enveloping -> spheres.fingertip', not the planned family "
        "'spheres.fingertip'" in by_bridge[0]["reason"]
    )
    assert by_bridge[0]["object"] == "disk r = 0.75 at (0, 2.5)"


def test_bridge_curve_is_smooth_between_its_points(mlab):
    """The bridge's polyline turns by at most the profile's limit between points."""
    _, design = mlab
    (bridge,) = design.bridges
    curve = ProfileCurve(bridge.points, bridge.normals)
    n = curve.normal(curve.u)
    turn = np.degrees(np.arccos(np.clip(np.sum(n[1:] * n[:-1], axis=1), -1, 1)))
    assert turn.max() <= 0.5 + 1e-9
    assert bridge.length == pytest.approx(curve.length, rel=1e-3)
