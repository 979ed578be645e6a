"""How sharply the working surface curves (thesis §9.2: curvature constraints "in a very
similar fashion to tangential constraints"; a part is made by a cutter or a nozzle of some
radius, which cannot make a concave radius smaller than its own): the principal curvatures
of the finger's working surface x = F(y, z) over its outline, and the smallest radius of
curvature where it is convex towards the object (a crown, a knuckle) and where it is
concave (a cradle).

For a graph x = F(y, z), the principal curvatures are the eigenvalues of I^-1 II with
I = [[1 + F_y^2, F_y F_z], [F_y F_z, 1 + F_z^2]] and II = Hess F / sqrt(1 + F_y^2 + F_z^2):
positive where the surface bulges towards the object (its outward normal faces -x and its
edges recede to +x: a crown, a knuckle), negative where it bends away (a cradle, concave
seen from the object).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.checks.shortfall import excess_shortfall
from shapecli.diagnostics import Diagnostic, failure

__all__ = ["SurfaceCurvature", "principal_curvatures", "surface_curvature"]


def principal_curvatures(surface, y: NDArray, z: NDArray) -> NDArray[np.float64]:
    """The two principal curvatures (..., 2) of the working surface at (y, z), the
    smaller first (sign: module docstring)."""
    _, fy, fz, fyy, fyz, fzz = surface.jet(y, z)
    w = np.sqrt(1.0 + fy * fy + fz * fz)
    first = np.stack(
        [np.stack([1 + fy * fy, fy * fz], -1), np.stack([fy * fz, 1 + fz * fz], -1)], -2
    )
    second = np.stack([np.stack([fyy, fyz], -1), np.stack([fyz, fzz], -1)], -2) / w[..., None, None]
    shape = np.linalg.solve(first, second)
    # I^-1 II is similar to a symmetric matrix: its eigenvalues are real
    return np.sort(np.linalg.eigvals(shape).real, axis=-1)


@dataclass(frozen=True)
class SurfaceCurvature:
    """The working surface's smallest radii of curvature, convex (towards the object) and
    concave, each with where it is ((y, z); inf and None where the surface never bends
    that way)."""

    convex_radius: float
    convex_at: tuple[float, float] | None
    concave_radius: float
    concave_at: tuple[float, float] | None

    def too_tight(self, min_radius: float | None) -> bool:
        """Whether the concave radius is below ``min_radius`` (never without one)."""
        return min_radius is not None and self.concave_radius < min_radius

    def shortfall(self, min_radius: float | None) -> float:
        """0 when the concave radius reaches ``min_radius``, else the graded shortfall
        (:func:`shapecli.checks.shortfall.excess_shortfall` of min_radius over it)."""
        if not self.too_tight(min_radius):
            return 0.0
        return excess_shortfall(min_radius, self.concave_radius)

    def diagnostics(self, min_radius: float | None, units: str) -> list[Diagnostic]:
        """The failure of a concave radius below ``min_radius``, located (none else)."""
        if not self.too_tight(min_radius):
            return []
        y, z = self.concave_at
        return [
            failure(
                "checks",
                "",
                f"the working surface's concave radius {self.concave_radius:.4g} {units} at "
                f"y {y:.4g}, z {z:.4g} {units} is below min_radius {min_radius:.4g} {units} "
                f"by {min_radius - self.concave_radius:.3g} {units}",
            )
        ]

    def to_dict(self) -> dict:
        def f(x):
            return float(x) if math.isfinite(x) else None

        return {
            "convex_radius": f(self.convex_radius),
            "convex_at": None if self.convex_at is None else list(self.convex_at),
            "concave_radius": f(self.concave_radius),
            "concave_at": None if self.concave_at is None else list(self.concave_at),
            "grid": list(tol.CURVATURE_GRID),
        }


def surface_curvature(surface, grid: tuple[int, int] = tol.CURVATURE_GRID) -> SurfaceCurvature:
    """The smallest convex and concave radii of curvature of the working surface over its
    outline, on a ``grid`` (across, along) of points (module docstring)."""
    y0, y1, z0, z1 = surface.outline
    s, zz = np.meshgrid(
        np.linspace(-1.0, 1.0, grid[0]), np.linspace(z0, z1, grid[1]), indexing="ij"
    )
    yy = 0.5 * (y0 + y1) + s * surface.half_width(zz)
    k = principal_curvatures(surface, yy.ravel(), zz.ravel())
    convex, concave = k[:, 1], -k[:, 0]  # the most positive and the most negative

    def least(bend):
        i = int(np.argmax(bend))
        if not bend[i] > 0:
            return math.inf, None
        return 1.0 / float(bend[i]), (float(yy.ravel()[i]), float(zz.ravel()[i]))

    (rc, at_c), (rk, at_k) = least(convex), least(concave)
    return SurfaceCurvature(rc, at_c, rk, at_k)
