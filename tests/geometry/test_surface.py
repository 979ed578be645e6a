"""The spatial working surface: a least-squares bicubic graph through points and normals."""

from __future__ import annotations

import numpy as np
import pytest

from shapecli.errors import SurfaceError
from shapecli.geometry.surface import fit_surface


def _known(y, z):
    """A smooth reference surface x = F(y, z) and its slopes."""
    f = 0.3 * np.sin(1.3 * z) + 0.2 * y**2 - 0.1 * y * z
    fy = 0.4 * y - 0.1 * z
    fz = 0.39 * np.cos(1.3 * z) - 0.1 * y
    return f, fy, fz


def _samples(n=400, seed=1):
    rng = np.random.default_rng(seed)
    y = rng.uniform(-0.5, 0.5, n)
    z = rng.uniform(1.0, 3.5, n)
    f, fy, fz = _known(y, z)
    normals = np.stack([-np.ones(n), fy, fz], -1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return np.stack([f, y, z], -1), normals


def test_fit_recovers_a_known_surface_and_its_normals():
    points, normals = _samples()
    surf = fit_surface(points, normals, (-0.5, 0.5, 1.0, 3.5), (6, 12), 1e-8, 3.5, across=1.0)
    Y, Z = np.meshgrid(np.linspace(-0.45, 0.45, 9), np.linspace(1.1, 3.4, 15), indexing="ij")
    f, fy, fz = _known(Y, Z)
    assert np.max(np.abs(surf.point(Y, Z)[..., 0] - f)) <= 1e-4
    n = surf.normal(Y, Z)
    ref = np.stack([-np.ones_like(fy), fy, fz], -1)
    ref /= np.linalg.norm(ref, axis=-1, keepdims=True)
    angle = np.degrees(np.arccos(np.clip(np.sum(n * ref, -1), -1, 1)))
    # the fit favours points over slopes (SURFACE_POINT_WEIGHT): 0.087 deg measured, against
    # 0.026 deg with equal weights; the product's bar is 0.25 deg
    assert angle.max() <= 0.1


def test_smoothing_fills_between_separate_regions():
    """Constraints only in two bands of z: the fill between them stays smooth (no wiggle
    beyond the bands' own slopes)."""
    points, normals = _samples(800)
    band = (points[:, 2] < 1.8) | (points[:, 2] > 2.8)
    surf = fit_surface(
        points[band], normals[band], (-0.5, 0.5, 1.0, 3.5), (6, 12), 1e-4, 3.5, across=1.0
    )
    z = np.linspace(1.0, 3.5, 101)
    x = surf.point(np.zeros_like(z), z)[:, 0]
    curvature = np.abs(np.diff(x, 2)) / (z[1] - z[0]) ** 2
    assert curvature.max() < 2.0  # the reference's own |F_zz| <= 0.51


def test_fit_is_the_same_in_any_unit():
    """The same constraints in mm (x 25.4) give the inch fit scaled: every row of the
    least squares is dimensionless once the thin-plate term is measured in inches (a mm
    MLab hand failed one fingertip sphere by 0.006 deg when it was not). Strong smoothing,
    so that a unit-dependent weight would show."""
    points, normals = _samples(300)
    args = ((6, 12), 1e-3)
    inch = fit_surface(points, normals, (-0.5, 0.5, 1.0, 3.5), *args, 3.5, across=1.0)
    mm = fit_surface(
        25.4 * points, normals, (-12.7, 12.7, 25.4, 88.9), *args, 88.9, across=1.0, inch=25.4
    )
    assert np.allclose(mm.coefficients / 25.4, inch.coefficients, rtol=0, atol=1e-12)
    wrong = fit_surface(25.4 * points, normals, (-12.7, 12.7, 25.4, 88.9), *args, 88.9, across=1.0)
    assert np.abs(wrong.coefficients / 25.4 - inch.coefficients).max() > 1e-4


def test_constraints_the_graph_cannot_hold_are_refused():
    points, normals = _samples(10)
    with pytest.raises(SurfaceError, match="outside the finger's outline"):
        fit_surface(points, normals, (-0.1, 0.1, 1.0, 3.5), (4, 4), 1e-6, 3.5)
    normals[3] = [1.0, 0.0, 0.0]
    with pytest.raises(SurfaceError, match="does not face the palm"):
        fit_surface(points, normals, (-0.5, 0.5, 1.0, 3.5), (4, 4), 1e-6, 3.5)


def test_mesh_is_a_consistently_wound_grid():
    points, normals = _samples()
    surf = fit_surface(points, normals, (-0.5, 0.5, 1.0, 3.5), (6, 12), 1e-6, 3.5)
    verts, faces = surf.mesh(5, 7)
    assert verts.shape == (35, 3) and faces.shape == (2 * 4 * 6, 3)
    tri = verts[faces]
    face_normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    # every triangle faces the same way (-x: the working side)
    assert np.all(np.sign(face_normals[:, 0]) == np.sign(face_normals[0, 0]))


def test_cross_sections_stay_straight_without_data_across():
    """Constraints on the centre line only (F_y = 0 there): the stiff default keeps the
    finger straight across, so a sphere on the centre line is touched on it."""
    z = np.linspace(1.0, 3.5, 60)
    f, _, fz = _known(np.zeros_like(z), z)
    n = np.stack([-np.ones_like(z), np.zeros_like(z), fz], -1)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    pts = np.stack([f, np.zeros_like(z), z], -1)
    surf = fit_surface(pts, n, (-0.5, 0.5, 1.0, 3.5), (4, 16), 1e-6, 3.5)
    Y, Z = np.meshgrid(np.linspace(-0.5, 0.5, 11), z, indexing="ij")
    x = surf.point(Y, Z)[..., 0]
    # measured 1.6e-3 in over the 1 in width (a curvature across of ~0.01 /in against a
    # sphere's 1 /in): with the thin-plate energy integrated exactly (Gauss points) the edges
    # are no longer stiffened by the old grid's points on them (1.0e-3 then)
    assert np.ptp(x, axis=0).max() <= 2e-3


def test_tapered_outline_keeps_grids_and_closest_points_inside():
    """A finger 1 wide narrowing to 0.6 between z = 2 and 3: the grid's rows span the
    outline's width at their height, clipping lands on the outline, and a constraint in the
    cut-away corner is refused."""
    points, normals = _samples()
    keep = np.abs(points[:, 1]) <= 0.3
    surf = fit_surface(
        points[keep],
        normals[keep],
        (-0.5, 0.5, 1.0, 3.5),
        (6, 12),
        1e-6,
        3.5,
        taper=(2.0, 3.0, 0.6),
    )
    assert surf.half_width([1.0, 2.0, 2.5, 3.0, 3.5]) == pytest.approx([0.5, 0.5, 0.4, 0.3, 0.3])
    verts, _ = surf.grid(9, 26)
    widths = np.ptp(verts[..., 1], axis=0)
    assert widths == pytest.approx(2 * surf.half_width(verts[0, :, 2]))
    y, z = surf.clip(np.array([0.45, -0.45, 0.1]), np.array([2.5, 3.4, 4.0]))
    assert y == pytest.approx([0.4, -0.3, 0.1]) and z == pytest.approx([2.5, 3.4, 3.5])
    corner = points[(points[:, 2] > 3.1) & (np.abs(points[:, 1]) > 0.35)][:1]
    with pytest.raises(SurfaceError, match="narrowing to 0.6 of the width from z = 2 to 3"):
        fit_surface(
            corner, normals[:1], (-0.5, 0.5, 1.0, 3.5), (4, 4), 1e-6, 3.5, taper=(2.0, 3.0, 0.6)
        )


def test_knots_follow_a_knuckle(monkeypatch):
    """A profile with a tight bend (radius 0.05 at z = 2): the knots crowd into the bend and
    the fit there is better than with uniform knots of the same count."""
    from shapecli.geometry.surface import _knots, _turning_knots

    z = np.linspace(1.0, 3.0, 801)
    phi = 0.9 * np.tanh((z - 2.0) / 0.05)  # the normal turns by 1.8 rad within ~0.1
    n = np.stack([-np.cos(phi), np.zeros_like(z), np.sin(phi)], -1)
    slope = n[:, 2] / -n[:, 0]
    x = np.concatenate([[0.0], np.cumsum(0.5 * (slope[1:] + slope[:-1]) * np.diff(z))])
    pts = np.stack([x, np.zeros_like(z), z], -1)
    k_turn = _turning_knots(1.0, 3.0, 24, z, n, np.zeros(len(z), dtype=int))
    inner = k_turn[3:-3]
    near = np.abs(0.5 * (inner[1:] + inner[:-1]) - 2.0) < 0.1
    assert np.diff(inner)[near].max() < 0.5 * np.diff(_knots(1.0, 3.0, 24)[3:-3]).min()

    def worst_deg():
        surf = fit_surface(
            pts, n, (-0.2, 0.2, 1.0, 3.0), (2, 24), 1e-9, 2.0, groups=np.zeros(len(z), dtype=int)
        )
        cos = np.sum(surf.normal(pts[:, 1], pts[:, 2]) * n, 1)
        return np.degrees(np.arccos(np.clip(cos, -1, 1))).max()

    turning = worst_deg()
    monkeypatch.setattr(
        "shapecli.geometry.surface._turning_knots",
        lambda lo, hi, m, z, n, g=None, k=3: _knots(lo, hi, m, k),
    )
    uniform = worst_deg()
    assert turning < 0.5 * uniform


def test_banded_normal_equations_give_the_dense_least_squares_solution():
    """The fit's solver (banded Cholesky of A^T A in z-major order, refined on the true
    residual) against numpy's dense QR on the same bicubic system: the same coefficients."""
    from scipy import sparse

    from shapecli.geometry.surface import _basis, _knots, banded_least_squares

    rng = np.random.default_rng(3)
    ky, kz = _knots(-0.5, 0.5, 4), _knots(1.0, 3.5, 40)
    ny, nz = len(ky) - 4, len(kz) - 4
    y, z = rng.uniform(-0.5, 0.5, 3000), rng.uniform(1.0, 3.5, 3000)
    By, Bz = _basis(ky, 3, y, 0).toarray(), _basis(kz, 3, z, 0).toarray()
    A = np.einsum("ni,nj->nij", By, Bz).reshape(len(y), -1)
    # rows of very different weights, as the fit's points, slopes and smoothing have
    A[:1000] *= 1e3
    b = _known(y, z)[0] * np.where(np.arange(len(y)) < 1000, 1e3, 1.0)
    dense, *_ = np.linalg.lstsq(A, b, rcond=None)
    banded = banded_least_squares(sparse.csr_matrix(A), b, (ny, nz))
    assert np.max(np.abs(banded - dense)) <= 1e-9 * np.max(np.abs(dense))


def test_gauss_points_integrate_the_bicubic_energy_exactly():
    """Two Gauss points per knot interval integrate a cubic's squared second derivative
    (a quadratic in each interval) exactly, however unevenly the knots crowd."""
    from shapecli.geometry.surface import _gauss_points

    knots = np.array([0.0, 0.0, 0.0, 0.0, 0.01, 0.013, 0.5, 2.0, 2.0, 2.0, 2.0])
    x, w = _gauss_points(knots)
    assert len(x) == 2 * 4 and w.sum() == pytest.approx(2.0)

    def second(t):  # of the cubic t^3 - t^2 + t, squared
        return (6.0 * t - 2.0) ** 2

    exact = (6.0 * 2.0 - 2.0) ** 3 / 18.0 - (-2.0) ** 3 / 18.0
    assert np.sum(w * second(x)) == pytest.approx(exact, rel=1e-12)


def test_a_break_lets_the_curvature_jump_where_a_strip_meets_the_fill():
    """Below z = 2 the data turn (x = (z - 2)^2 / 2: curvature 1), above they are straight:
    a curvature jump at z = 2. Without a break the spline rounds it off; with a double knot
    there (``breaks``) it keeps both sides."""

    def profile(z):
        return np.where(z < 2.0, 0.5 * (z - 2.0) ** 2, 0.0), np.where(z < 2.0, z - 2.0, 0.0)

    z = np.linspace(1.0, 3.0, 201)
    y = np.zeros_like(z)
    x, slope = profile(z)
    points = np.stack([x, y, z], -1)
    normals = np.stack([-np.ones_like(z), np.zeros_like(z), slope], -1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    errors = []
    for breaks in ((), (2.0,)):
        surf = fit_surface(
            points, normals, (-0.5, 0.5, 1.0, 3.0), (4, 12), 1e-8, 3.0, breaks=breaks
        )
        errors.append(np.max(np.abs(surf.point(y, z)[:, 0] - x)))
    rounded, kept = errors
    assert kept <= 1e-9 < 1e-5 <= rounded


def test_jet_gives_each_derivative_as_eval_does_and_matches_the_known_surface():
    """``jet`` (the first-contact Newton steps' one call) gives F and its derivatives up
    to second order bit for bit as ``_eval`` does, outside the outline too (clipped), and
    the second derivatives of a fitted known surface match its closed form."""
    points, normals = _samples()
    surf = fit_surface(points, normals, (-0.5, 0.5, 1.0, 3.5), (6, 12), 1e-8, 3.5, across=1.0)
    rng = np.random.default_rng(3)
    y, z = rng.uniform(-0.7, 0.7, 50), rng.uniform(0.8, 3.7, 50)
    orders = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2))
    for value, (dy, dz) in zip(surf.jet(y, z), orders, strict=True):
        assert np.array_equal(value, surf._eval(y, z, dy=dy, dz=dz))
    Y, Z = np.meshgrid(np.linspace(-0.4, 0.4, 5), np.linspace(1.3, 3.2, 7), indexing="ij")
    _, _, _, fyy, fyz, fzz = surf.jet(Y, Z)
    assert np.abs(fyy - 0.4).max() < 0.05
    assert np.abs(fyz + 0.1).max() < 0.05
    assert np.abs(fzz + 0.507 * np.sin(1.3 * Z)).max() < 0.05


def test_cell_polynomials_evaluate_the_b_spline_as_fitpack_does():
    """The knot cells' bicubics (HeightSurface._cells) give F and every derivative up to
    second order as FITPACK's own tensor-product evaluation (scipy's bisplev) does, on a
    fit with a double knot (a break: C1 there) and with clipping outside the outline; a
    NaN coordinate gives 0, as the basis' NaNs did."""
    from scipy.interpolate import bisplev

    points, normals = _samples()
    surf = fit_surface(
        points, normals, (-0.5, 0.5, 1.0, 3.5), (6, 12), 1e-8, 3.5, across=1.0, breaks=(2.2,)
    )
    assert np.sum(surf.knots_z == 2.2) == 2
    rng = np.random.default_rng(5)
    y, z = rng.uniform(-0.7, 0.7, 300), rng.uniform(0.8, 3.7, 300)
    z[:3] = (2.2, 1.0, 3.5)  # on the break and at the ends
    tck = (surf.knots_y, surf.knots_z, surf.coefficients.ravel(), 3, 3)
    yc, zc = np.clip(y, -0.5, 0.5), np.clip(z, 1.0, 3.5)
    orders = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2))
    for value, (dy, dz) in zip(surf.jet(y, z), orders, strict=True):
        ref = np.array([bisplev(a, b, tck, dx=dy, dy=dz) for a, b in zip(yc, zc, strict=True)])
        assert np.abs(value - ref).max() <= 1e-12 * max(1.0, np.abs(ref).max())
    nan = surf.jet(np.array([np.nan, 0.0]), np.array([2.0, np.nan]))
    assert all(np.array_equal(v, [0.0, 0.0]) for v in nan)


def test_sparse_basis_is_the_b_spline_with_identity_coefficients_bit_for_bit():
    """The fit's sparse basis rows (values and first and second derivatives, on crowded
    knots with a double one) are exactly what evaluating the B-spline with identity
    coefficients gives: the fitted surfaces do not move."""
    from scipy.interpolate import BSpline

    from shapecli.geometry.surface import _basis, _knots

    kz = np.sort(np.concatenate([_knots(1.0, 3.5, 40), [2.2, 2.2]]))
    x = np.random.default_rng(4).uniform(1.0, 3.5, 500)
    x[:3] = (1.0, 2.2, 3.5)
    n = len(kz) - 4
    for d in range(3):
        spline = BSpline(kz, np.eye(n), 3, extrapolate=False)
        dense = (spline.derivative(d) if d else spline)(x)
        assert np.array_equal(_basis(kz, 3, x, d).toarray(), dense)
