"""Spatial strips and patches (docs/conventions.md §2 "Spatial families"), against independent
references: the planar closed form, surfaces made up front, the constraints themselves."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shapecli.cli import app
from shapecli.geometry.se2 import apply
from shapecli.mechanisms.revolute3d import Revolute3D
from shapecli.synth.spatial import solve_patch, solve_strip
from shapecli.targets.family import ContactFamily
from tests.helpers import ROOT

BETA = math.radians(13.5)


def test_strip_in_a_plane_is_the_climbing_cams_log_spiral():
    """A revolute3d about +z through the origin, the cam's contact line in z = 0: the
    strip is Case I's logarithmic spiral (thesis §6.1.1)."""
    mech = Revolute3D((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (math.radians(-10), math.radians(140)))
    n = [-math.sin(BETA), math.cos(BETA), 0.0]
    fam = ContactFamily.from_polyline("wall", [[0, 15, 0], [0, 26, 0]], [n, n], 200)
    strip = solve_strip(mech, fam, 0.0, 26.0)
    r = np.linalg.norm(strip.shape[:, :2], axis=1)
    assert np.allclose(strip.shape[:, 2], 0.0, atol=1e-14)
    # Case I: r = C exp(theta tan beta) along the contact line, r(t) = 15 exp(t tan beta)
    assert np.allclose(r, 15.0 * np.exp(strip.t * math.tan(BETA)), rtol=1e-10)
    assert strip.normal_error_deg.max() <= 1e-6


@pytest.mark.slow
def test_mlab_enveloping_strip_is_exact():
    """Spheres r in [0.75, 1.5] in on the palm, touched 20 deg above the equator in finger
    0's plane (docs/conventions.md §6), finger on a rim joint 0.5 in below the palm (at DESIGN's
    0.25 in above it the strip has a cusp: tests/targets/test_mlab_hand.py): normal error
    <= 1e-6 deg (the bar)."""
    finger = Revolute3D((2.0, 0.0, -0.5), (0.0, -1.0, 0.0), (math.radians(-60), math.radians(90)))
    psi = math.radians(20)
    u = np.array([math.cos(psi), 0.0, math.sin(psi)])
    pts = [r * u + [0, 0, r] for r in (0.75, 1.5)]
    fam = ContactFamily.from_polyline("enveloping", pts, [-u, -u], 100)
    strip = solve_strip(finger, fam, 0.0, 2.0)
    assert strip.normal_error_deg.max() <= 1e-6
    # each shape point, moved to its configuration, is the requested contact
    moved = np.stack([apply(finger.pose(t), a) for t, a in zip(strip.t, strip.shape, strict=True)])
    assert np.allclose(moved, fam.points, atol=1e-12)


def _made_patch(mech, t_field):
    """Contacts produced by a known surface at a known configuration field: compatible."""
    lam = np.linspace(0.0, 1.0, 21)
    mu = np.linspace(0.0, 1.0, 17)
    L, M = np.meshgrid(lam, mu, indexing="ij")
    # a bumpy surface in front of the joint, outward normal towards -x
    S = np.stack([1.2 + 0.1 * np.sin(2 * L) * M, 0.4 * M - 0.2, 1.0 + 1.5 * L], -1)
    S_l = np.stack([0.2 * np.cos(2 * L) * M, 0 * L, 1.5 + 0 * L], -1)
    S_m = np.stack([0.1 * np.sin(2 * L), 0.4 + 0 * L, 0 * L], -1)
    n0 = np.cross(S_m, S_l)
    n0 /= np.linalg.norm(n0, axis=-1, keepdims=True)
    T = t_field(L, M)
    A = mech.pose(T)
    P = apply(A, S)
    N = np.einsum("...ij,...j->...i", A[..., :3, :3], n0)
    return S, n0, T, P, N


def test_compatible_patch_recovers_its_configuration_field():
    mech = Revolute3D((2.0, 0.0, 0.25), (0.0, -1.0, 0.0), (-1.0, 1.5))
    # t must make n . v > 0: the surface faces -x, the joint turns it towards -x
    S, n0, T, P, N = _made_patch(mech, lambda L, M: 0.3 * L - 0.2 * M + 0.1 * L * M)
    if np.any(np.sum(N * mech.velocity(P.reshape(-1, 3), T.ravel()).reshape(P.shape), -1) <= 0):
        N = -N
    sol = solve_patch("made", mech, P, N, float(T[0, 0]))
    # second-order differences on a 21 x 17 grid: errors of order h^2 ~ 3e-3 of the field's
    # curvature, far below the incompatible patch's below
    assert np.max(np.abs(sol.t - T)) <= 2e-4
    assert sol.gradient_residual <= 1e-5
    assert np.max(sol.normal_error_deg) <= 0.05


def test_incompatible_patch_is_measured():
    """A cylinder's line contact with a fixed normal (docs/conventions.md §6, prismatic fingertip),
    as a (r, z) patch: t_r = -1 / (z - 0.25) depends on z, so no configuration field fits;
    worse, every mapped point stays in the finger's plane y = 0, so the patch is a planar
    region whose normal (+-y) is 90 deg from the requested in-plane normals."""
    mech = Revolute3D((2.0, 0.0, 0.25), (0.0, -1.0, 0.0), (-1.0, 1.5))
    r = np.linspace(0.125, 0.5, 9)
    z = np.linspace(2.0, 3.5, 9)
    R, Z = np.meshgrid(r, z, indexing="ij")
    P = np.stack([R, 0 * R, Z], -1)
    N = np.broadcast_to([-1.0, 0.0, 0.0], P.shape).copy()
    sol = solve_patch("cylinders", mech, P, N, 0.0, (0.125, 0.5), (2.0, 3.5))
    assert sol.gradient_residual > 1e-3
    assert np.max(sol.normal_error_deg) == pytest.approx(90.0, abs=1e-6)
    # a thin band (z within 0.1 in of 3 in, the default) is nearly compatible
    Zb = np.linspace(2.9, 3.1, 9)
    R2, Z2 = np.meshgrid(r, Zb, indexing="ij")
    band = solve_patch(
        "band", mech, np.stack([R2, 0 * R2, Z2], -1), N, 0.0, (0.125, 0.5), (2.9, 3.1)
    )
    assert band.gradient_residual < sol.gradient_residual / 5


def test_patch_with_wrong_side_normals_is_infeasible():
    from shapecli.errors import InfeasibleFamily

    mech = Revolute3D((2.0, 0.0, 0.25), (0.0, -1.0, 0.0), (-1.0, 1.5))
    R, Z = np.meshgrid(np.linspace(0.1, 0.5, 5), np.linspace(2, 3, 5), indexing="ij")
    P = np.stack([R, 0 * R, Z], -1)
    N = np.broadcast_to([1.0, 0.0, 0.0], P.shape).copy()
    with pytest.raises(InfeasibleFamily, match=r"n \. v <= 0 at grid point \(0, 0\)"):
        solve_patch("wrong", mech, P, N, 0.0)


@pytest.mark.slow
def test_explicit_strip_and_patch_are_solved_and_fitted(runner, tmp_path):
    """tasks/spatial_contacts_example.yaml: the patch was built from a known surface
    x = 0.55 + 0.12 (z - 1.2) + 0.15 y^2 met row by row at t = 0.25 (z - 1.2): the
    least-squares configuration field and the fitted surface give both back."""
    out = tmp_path / "o"
    task = ROOT / "tasks" / "spatial_contacts_example.yaml"
    result = runner.invoke(app, ["synth", str(task), "--out", str(out), "--no-export"])
    assert result.exit_code == 0, result.output
    design = json.loads((out / "design.json").read_text())
    assert design["checks"]["passed"] is True
    (patch,) = design["patches"]
    t = np.radians(np.asarray(patch["t_deg"]))
    z = np.linspace(1.2, 1.8, 5)
    # the contacts are rounded to 1e-6 in the file: t back to ~2e-5 rad
    assert np.abs(t - 0.25 * (z - 1.2)[:, None]).max() <= 5e-5
    assert patch["gradient_residual"] <= 1e-4 and patch["mapped_normal_error_deg"] <= 0.05
    shape = np.asarray(patch["shape"]).reshape(-1, 3)
    known = 0.55 + 0.12 * (shape[:, 2] - 1.2) + 0.15 * shape[:, 1] ** 2
    assert np.abs(shape[:, 0] - known).max() <= 1e-4  # the t error x ~2.3 in from the joint
    assert "patch side" in result.stdout and "no objects to close" in result.stdout


@pytest.mark.slow
def test_an_incompatible_patch_is_reported(runner, tmp_path):
    """The prismatic-fingertip line contact swept over cylinder sizes (docs/conventions.md §6
    item 3) as an explicit patch: every mapped contact stays in the finger's plane, so the
    patch's own surface is ~90 deg off its normals and the fitted finger cannot hold them."""
    rows = []
    normals = []
    for r in np.linspace(0.125, 0.5, 4):
        rows.append([[float(r), 0.0, float(z)] for z in (1.9, 2.0, 2.1)])
        normals.append([[-1.0, 0.0, 0.0]] * 3)
    text = (
        (ROOT / "tasks" / "spatial_contacts_example.yaml").read_text().split("  contacts:")[0]
        + "  contacts:\n    - name: line\n      start_deg: 0\n      grid:\n"
        + f"        points: {json.dumps(rows)}\n        normals: {json.dumps(normals)}\n"
    )
    task = tmp_path / "line.yaml"
    task.write_text(text)
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(task), "--out", str(out), "--no-export"])
    assert result.exit_code == 1, result.output
    design = json.loads((out / "design.json").read_text())
    (patch,) = design["patches"]
    assert patch["mapped_normal_error_deg"] >= 60.0
    assert design["checks"]["passed"] is False
