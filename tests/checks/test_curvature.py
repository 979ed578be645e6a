"""The working surface's principal curvatures against closed forms: a spherical cap x = R -
sqrt(R^2 - y^2 - z^2) bulges towards the object with both curvatures 1/R; a trough x = -(R -
sqrt(R^2 - z^2)) is concave along z (-1/R) and straight across; a saddle's are +-1/R at
its centre."""

import numpy as np
import pytest

from shapecli.checks.curvature import principal_curvatures, surface_curvature


class _Graph:
    """A surface x = F(y, z) given by F's closed-form jet, over y, z in [-0.5, 0.5]."""

    outline = (-0.5, 0.5, -0.5, 0.5)

    def __init__(self, jet):
        self._jet = jet

    def jet(self, y, z):
        return self._jet(np.asarray(y, float), np.asarray(z, float))

    def half_width(self, z):
        return np.full(np.shape(z), 0.5)


R = 2.0


def _cap(y, z):
    q = np.sqrt(R * R - y * y - z * z)
    f = R - q
    fy, fz = y / q, z / q
    fyy = (R * R - z * z) / q**3
    fzz = (R * R - y * y) / q**3
    fyz = y * z / q**3
    return f, fy, fz, fyy, fyz, fzz


def _trough(y, z):
    q = np.sqrt(R * R - z * z)
    zero = np.zeros_like(y * z)
    return -(R - q) + zero, zero, -z / q + zero, zero, zero, -(R * R) / q**3 + zero


@pytest.mark.parametrize("y, z", [(0.0, 0.0), (0.3, -0.2), (-0.4, 0.45)])
def test_a_spherical_cap_bulges_with_one_over_r(y, z):
    k = principal_curvatures(_Graph(_cap), np.array([y]), np.array([z]))
    assert np.allclose(k, 1.0 / R, rtol=1e-12)


def test_a_trough_is_concave_along_and_straight_across():
    k = principal_curvatures(_Graph(_trough), np.array([0.1, -0.3]), np.array([0.0, 0.4]))
    assert np.allclose(k[:, 0], -1.0 / R, rtol=1e-12) and np.allclose(k[:, 1], 0.0, atol=1e-15)
    c = surface_curvature(_Graph(_trough), (5, 21))
    assert c.concave_radius == pytest.approx(R, rel=1e-12) and c.convex_radius == np.inf
    assert c.convex_at is None


def test_a_saddle_has_both_signs():
    def saddle(y, z):
        return (
            (y * y - z * z) / (2 * R),
            y / R,
            -z / R,
            np.full_like(y, 1 / R),
            0 * y,
            -1 / R + 0 * y,
        )

    c = surface_curvature(_Graph(saddle), (5, 5))
    assert c.convex_radius == pytest.approx(R) and c.concave_radius == pytest.approx(R)
    assert c.convex_at == (0.0, 0.0)


@pytest.mark.slow
def test_the_mlab_cradle_osculates_its_smallest_sphere(mlab_synth):
    """The MLab finger's enveloping strip cradles spheres of radius 0.75 to 1.5 in, each
    touched along the centre plane: the surface's tightest concave bend is near the
    smallest sphere's radius, in the centre plane (y = 0): how near follows from the
    searched elevation (4.1 % above it at 27.06 deg; 0.4 % below at 26.16 deg, 1.6 % above
    on an earlier finger)."""
    import json

    out, _ = mlab_synth
    c = json.loads((out / "design.json").read_text())["checks"]["curvature"]
    assert abs(c["concave_radius"] / 0.75 - 1.0) <= 0.05 and c["concave_at"][0] == 0.0
