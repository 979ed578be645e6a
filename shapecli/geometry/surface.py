"""The spatial effector's working surface: one smooth surface through every strip and patch
(docs/conventions.md §2 "Spatial families"; thesis §8.2.3, Fig. 35-36).

At t = 0 the working surface faces -x (docs/conventions.md §6: finger 0 stands upright at the palm's
rim and faces the palm's centre) and is the graph x = F(y, z) over its outline, a
rectangle [y0, y1] x [z0, z1] given in the task file. F is a bicubic tensor-product
B-spline fitted by least squares to

- the constraint points (x_i = F(y_i, z_i)),
- their normals, as slopes (an outward normal n = (-1, F_y, F_z) / |.| gives
  F_y = n_y / -n_x, F_z = n_z / -n_x), and
- a thin-plate smoothing term, int s F_yy^2 + 2 F_yz^2 + F_zz^2, which fills the surface
  smoothly between the regions the grasps use; s = ``SURFACE_ACROSS_STIFFNESS`` keeps the
  finger's cross-sections straight where no constraint says otherwise (with the plain
  thin-plate term, strips along the finger's centre line let the fill wrap round a sphere
  and touch it off the centre line first).

The fit is linear; its residuals at the constraints are what the check reports.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.errors import SurfaceError

__all__ = ["HeightSurface", "banded_least_squares", "fit_surface"]


def _basis(knots: NDArray, k: int, x: NDArray, derivative: int):
    """Values (or derivatives) of every B-spline basis function at x, (len(x), n), as a
    sparse CSR matrix (k + 1 nonzeros a row): the design matrix of the derivative's own
    knots times the derivative's coefficients over the basis, the same sums in the same
    order as evaluating the B-spline with identity coefficients (and its zeros never
    stored: the fit's z basis has hundreds of functions)."""
    from scipy import sparse
    from scipy.interpolate import BSpline

    spline = _derivative_basis(knots, k, derivative)
    x = np.clip(x, knots[k], knots[-k - 1])
    design = BSpline.design_matrix(x, spline.t, spline.k).tocsr()
    if not derivative:
        return design
    out = design @ sparse.csr_matrix(spline.c[: design.shape[1]])
    out.eliminate_zeros()
    return out


def _derivative_basis(knots: NDArray, k: int, derivative: int):
    """The B-spline with identity coefficients over ``knots`` (degree k), differentiated."""
    from scipy.interpolate import BSpline

    n = len(knots) - k - 1
    spline = BSpline(knots, np.eye(n), k, extrapolate=False)
    return spline.derivative(derivative) if derivative else spline


def _gauss_points(knots: NDArray) -> tuple[NDArray, NDArray]:
    """Two Gauss-Legendre points in every nonempty knot interval and their weights."""
    edges = np.unique(knots)
    a, b = edges[:-1], edges[1:]
    half, mid = 0.5 * (b - a), 0.5 * (a + b)
    u = 1.0 / np.sqrt(3.0)
    points = np.stack([mid - half * u, mid + half * u], -1).ravel()
    return points, np.repeat(half, 2)


def _knots(lo: float, hi: float, intervals: int, k: int = 3) -> NDArray[np.float64]:
    inner = np.linspace(lo, hi, intervals + 1)
    return np.concatenate([[lo] * k, inner, [hi] * k])


def _turning_knots(
    lo: float,
    hi: float,
    intervals: int,
    z: NDArray,
    normals: NDArray,
    groups: NDArray | None = None,
    k: int = 3,
) -> NDArray[np.float64]:
    """Knots along the finger spaced by length and turning alike: equal steps of
    (z - lo) / (hi - lo) + T(z) / T_total, T the cumulative turning (in the x-z plane) of
    the constraints' normals along z, summed over the constraint ``groups`` (each strip or
    bridge on its own: strips side by side need not turn alike; uniform knots without
    groups) and binned in 4 x ``intervals`` bins of z. A tight knuckle between two grasps'
    regions gets knots as dense as its bend needs; straight stretches keep half the uniform
    spacing's share."""
    if groups is None:  # scattered constraints: no curve to follow
        return _knots(lo, hi, intervals, k)
    edges = np.linspace(lo, hi, 4 * intervals + 1)
    groups = np.asarray(groups)
    phi = np.arctan2(normals[:, 2], -normals[:, 0])
    density = np.zeros(len(edges) - 1)
    for g in np.unique(groups):
        mine = np.flatnonzero(groups == g)
        order = mine[np.argsort(z[mine])]
        if order.size < 2:
            continue
        mid = 0.5 * (z[order][1:] + z[order][:-1])
        which = np.clip(np.searchsorted(edges, mid, side="right") - 1, 0, len(edges) - 2)
        np.add.at(density, which, np.abs(np.diff(phi[order])))
    if density.sum() <= 0.0:
        return _knots(lo, hi, intervals, k)
    turn = np.concatenate([[0.0], np.cumsum(density)])
    measure = (edges - lo) / (hi - lo) + turn / turn[-1]
    inner = np.interp(np.linspace(0.0, measure[-1], intervals + 1), measure, edges)
    inner[0], inner[-1] = lo, hi
    return np.concatenate([[lo] * k, inner, [hi] * k])


@dataclass(frozen=True)
class HeightSurface:
    """x = F(y, z), F a bicubic B-spline (coefficients (ny, nz)) on [y0, y1] x [z0, z1].

    The finger's outline is that rectangle, or with ``taper`` = (za, zb, scale) a tapered
    one: the width about the centre line is full up to za, shrinks linearly to ``scale``
    times it at zb and stays so up to z1 (a narrower fingertip). Grids and closest points
    stay in the outline."""

    knots_y: NDArray[np.float64]
    knots_z: NDArray[np.float64]
    coefficients: NDArray[np.float64]
    outline: tuple[float, float, float, float]
    taper: tuple[float, float, float] | None = None

    @classmethod
    def from_dict(cls, data: dict) -> HeightSurface:
        """The surface from a hand design file's ``surface`` section (its own knots and
        coefficients, so the spline is the fitted one exactly)."""
        taper = data.get("taper")
        return cls(
            np.asarray(data["knots_y"], dtype=float),
            np.asarray(data["knots_z"], dtype=float),
            np.asarray(data["coefficients"], dtype=float),
            tuple(float(v) for v in data["outline"]),
            None if taper is None else tuple(float(v) for v in taper),
        )

    def half_width(self, z) -> NDArray[np.float64]:
        """Half the outline's width at height(s) z."""
        y0, y1, _, _ = self.outline
        z = np.asarray(z, dtype=float)
        if self.taper is None:
            return np.full(z.shape, 0.5 * (y1 - y0))
        za, zb, scale = self.taper
        u = np.clip((z - za) / (zb - za), 0.0, 1.0)
        return 0.5 * (y1 - y0) * (1.0 + (scale - 1.0) * u)

    def edge_distance(self, y, z) -> NDArray[np.float64]:
        """Distance in (y, z) from points inside the outline to its sides and tip (not its
        base, where the finger's web joins): the outline is straight between its corners
        at z0, the taper's ends and z1."""
        y0, y1, z0, z1 = self.outline
        c = 0.5 * (y0 + y1)
        kinks = [] if self.taper is None else [v for v in self.taper[:2] if z0 < v < z1]
        zs = np.array([z0, *kinks, z1])
        hw = self.half_width(zs)
        side = [np.stack([c + s * hw, zs], -1) for s in (1.0, -1.0)]
        segments = [(a[k], a[k + 1]) for a in side for k in range(len(zs) - 1)]
        segments.append((side[0][-1], side[1][-1]))  # the tip
        p = np.stack(np.broadcast_arrays(np.asarray(y, float), np.asarray(z, float)), -1)
        out = np.full(p.shape[:-1], np.inf)
        for a, b in segments:
            d = b - a
            u = np.clip(((p - a) @ d) / float(d @ d), 0.0, 1.0)
            out = np.minimum(out, np.linalg.norm(p - a - u[..., None] * d, axis=-1))
        return out

    def clip(self, y, z) -> tuple[NDArray, NDArray]:
        """(y, z) moved to the nearest point of the outline along y after clipping z."""
        y0, y1, z0, z1 = self.outline
        z = np.clip(z, z0, z1)
        c, h = 0.5 * (y0 + y1), self.half_width(z)
        return np.clip(y, c - h, c + h), z

    def inside(self, y, z, slack: float = 0.0) -> NDArray[np.bool_]:
        """Whether (y, z) lies in the outline (to ``slack``)."""
        y0, y1, z0, z1 = self.outline
        c = 0.5 * (y0 + y1)
        y, z = np.asarray(y, dtype=float), np.asarray(z, dtype=float)
        return (np.abs(y - c) <= self.half_width(z) + slack) & (z >= z0 - slack) & (z <= z1 + slack)

    def _eval(self, y, z, dy: int = 0, dz: int = 0) -> NDArray[np.float64]:
        """The derivative d^(dy+dz) F / dy^dy dz^dz at (y, z), clipped to the knots' span
        (0 where a coordinate is NaN)."""
        return self._derivatives(y, z, ((dy, dz),))[0]

    def jet(self, y, z) -> tuple[NDArray, ...]:
        """F and its derivatives up to second order at (y, z): (F, F_y, F_z, F_yy, F_yz,
        F_zz), as :meth:`_eval` gives each (the first-contact Newton steps need all six)."""
        return self._derivatives(y, z, ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)))

    def _derivatives(self, y, z, pairs) -> tuple[NDArray, ...]:
        """F's derivatives (dy, dz) for each of ``pairs`` at (y, z), from the knot cell's
        bicubic in local coordinates (:meth:`_cells`): one gather and a few products per
        point instead of a B-spline call per basis and derivative, which the Newton steps
        of the first-contact checks make tens of thousands of times on a few points."""
        y, z = np.broadcast_arrays(np.asarray(y, dtype=float), np.asarray(z, dtype=float))
        edges_y, edges_z, cells = self._cells()
        i, u = _local(edges_y, y.ravel())
        j, v = _local(edges_z, z.ravel())
        A = cells[i, j]  # (k, 4, 4): the coefficient of u^m v^l
        # Horner in v, then in u: W[b] (k, 4) = d^b/dz^b of F's coefficients of u^m
        W = {b: _horner(A, v[:, None], b) for b in {b for _, b in pairs}}
        out = [_horner(W[b], u, a).reshape(y.shape) for a, b in pairs]
        nan = np.isnan(y) | np.isnan(z)
        if nan.any():
            out = [np.where(nan, 0.0, o) for o in out]
        return tuple(out)

    def curvature_bounds(self) -> tuple[NDArray, NDArray, NDArray]:
        """The knots' distinct values across and along, and on each cell between them
        bounds of |F_yy|, |F_yz| and |F_zz| (cells across, cells along, 3), each from the
        cell's bicubic coefficients' magnitudes over the cell: exact bounds, not
        samples."""
        edges_y, edges_z, cells = self._cells()
        hu = np.diff(edges_y)[:, None, None]
        hv = np.diff(edges_z)[None, :, None]
        m = np.arange(4)
        c = np.abs(cells)
        um = hu[..., None] ** np.maximum(m[:, None] - 2, 0) * hv[..., None] ** m[None, :]
        fyy = np.sum(c * (m * (m - 1))[:, None] * um, axis=(-2, -1))
        vm = hu[..., None] ** m[:, None] * hv[..., None] ** np.maximum(m[None, :] - 2, 0)
        fzz = np.sum(c * (m * (m - 1))[None, :] * vm, axis=(-2, -1))
        wm = hu[..., None] ** np.maximum(m[:, None] - 1, 0) * hv[..., None] ** np.maximum(
            m[None, :] - 1, 0
        )
        fyz = np.sum(c * (m[:, None] * m[None, :]) * wm, axis=(-2, -1))
        return edges_y, edges_z, np.stack([fyy, fyz, fzz], -1)

    def _cells(self) -> tuple[NDArray, NDArray, NDArray]:
        """Cached: the knots' distinct values across and along, and F on each cell between
        them as a bicubic in the cell's local coordinates (u, v) = (y - y_i, z - z_j):
        coefficients (cells across, cells along, 4, 4) of u^m v^l, from the B-spline's
        derivatives at each cell's lower corner (:func:`_taylor`)."""
        cache = self.__dict__.setdefault("_spline_cache", {})
        if "cells" not in cache:
            edges_y, edges_z = np.unique(self.knots_y), np.unique(self.knots_z)
            across = _taylor(lambda d: self._spline("across", d), edges_y)
            along = _taylor(lambda d: self._spline("along", d), edges_z)
            cells = np.einsum("miq,ljq->ijml", across, along)
            cache["cells"] = (edges_y, edges_z, np.ascontiguousarray(cells))
        return cache["cells"]

    def _spline(self, which: str, derivative: int):
        """Cached splines: "across", the basis functions in y (identity coefficients);
        "along", the z-spline whose coefficients are the rows of ``coefficients``."""
        from scipy.interpolate import BSpline

        cache = self.__dict__.setdefault("_spline_cache", {})
        key = (which, derivative)
        if key not in cache:
            if which == "across":
                cache[key] = _derivative_basis(self.knots_y, 3, derivative)
            else:
                spline = BSpline(self.knots_z, self.coefficients.T, 3, extrapolate=False)
                cache[key] = spline.derivative(derivative) if derivative else spline
        return cache[key]

    def point(self, y, z) -> NDArray[np.float64]:
        """Surface points (..., 3)."""
        y, z = np.broadcast_arrays(np.asarray(y, dtype=float), np.asarray(z, dtype=float))
        return np.stack([self._eval(y, z), y, z], -1)

    def normal(self, y, z) -> NDArray[np.float64]:
        """Outward unit normals (..., 3), facing -x."""
        fy, fz = self._derivatives(y, z, ((1, 0), (0, 1)))
        n = np.stack([-np.ones_like(fy), fy, fz], -1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    def grid(self, ny: int, nz: int) -> tuple[NDArray, NDArray]:
        """Vertices (ny, nz, 3) and normals on a grid over the outline, uniform along z and
        across it at each z."""
        y0, y1, z0, z1 = self.outline
        S, Z = np.meshgrid(np.linspace(-1.0, 1.0, ny), np.linspace(z0, z1, nz), indexing="ij")
        Y = 0.5 * (y0 + y1) + S * self.half_width(Z)
        return self.point(Y, Z), self.normal(Y, Z)

    def mesh(self, ny: int, nz: int) -> tuple[NDArray, NDArray]:
        """The working surface as a triangle mesh: vertices (ny nz, 3), faces (m, 3)."""
        verts, _ = self.grid(ny, nz)
        idx = np.arange(ny * nz).reshape(ny, nz)
        a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
        c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
        faces = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
        return verts.reshape(-1, 3), faces


def _local(edges: NDArray, x: NDArray) -> tuple[NDArray, NDArray]:
    """The cell of each coordinate among ``edges`` (clipped to them; the last edge belongs
    to the last cell) and the coordinate's offset from the cell's lower edge."""
    x = np.minimum(np.maximum(x, edges[0]), edges[-1])
    i = np.minimum(edges.searchsorted(x, side="right") - 1, len(edges) - 2)
    return i, x - edges[i]


def _horner(c: NDArray, u: NDArray, derivative: int) -> NDArray[np.float64]:
    """The ``derivative``-th derivative (0, 1 or 2) of sum_m c[..., m] u^m, a cubic in u."""
    if derivative == 0:
        return ((c[..., 3] * u + c[..., 2]) * u + c[..., 1]) * u + c[..., 0]
    if derivative == 1:
        return (3.0 * c[..., 3] * u + 2.0 * c[..., 2]) * u + c[..., 1]
    return 6.0 * c[..., 3] * u + 2.0 * c[..., 2]


def _taylor(spline, edges: NDArray) -> NDArray[np.float64]:
    """(4, cells, ...): a cubic B-spline's Taylor coefficients at each cell's lower edge
    (``spline(d)`` its d-th derivative). The third comes from the second's change over
    half the cell (the spline's third derivative is not defined at clamped ends)."""
    a, half = edges[:-1], 0.5 * np.diff(edges)
    second = spline(2)(a)
    rate = (spline(2)(a + half) - second) / half.reshape(half.shape + (1,) * (second.ndim - 1))
    return np.stack([spline(0)(a), spline(1)(a), 0.5 * second, rate / 6.0])


def fit_surface(
    points: NDArray,
    normals: NDArray,
    outline: tuple[float, float, float, float],
    intervals: tuple[int, int],
    smoothing: float,
    size: float,
    across: float = tol.SURFACE_ACROSS_STIFFNESS,
    taper: tuple[float, float, float] | None = None,
    groups: NDArray | None = None,
    crown: tuple[NDArray, NDArray, NDArray] | None = None,
    crown_curvature: float = 0.0,
    breaks: tuple[float, ...] = (),
    inch: float = 1.0,
) -> HeightSurface:
    """Least-squares bicubic x = F(y, z) through constraint points with their normals.

    Parameters
    ----------
    points, normals : (n, 3) float
        Constraints on the effector at t = 0 (the strips' and patches' shape points and
        propagated normals).
    outline : (y0, y1, z0, z1)
    taper : (za, zb, scale) or None
        The outline narrowing to ``scale`` of its width between za and zb
        (:class:`HeightSurface`).
    groups : (n,) int or None
        Which strip or bridge each constraint belongs to: knots along z are then spaced by
        the strips' turning (None: uniform).
    crown : (points (m, 3), curvature (m,), slope F_y (m,)) or None
        A prescribed curvature of the cross-section (x = F(y) at fixed z) at the points:
        F_yy = curvature (1 + F_y^2)^(3/2), weighted like the slopes. A face-on contact with
        a flat face (a pinch) needs the finger convex across there, or its edge touches
        first.
    intervals : (iy, iz)
        Knot intervals across (y) and along (z) the finger.
    smoothing : float
        Weight of the thin-plate term (int F_yy^2 + 2 F_yz^2 + F_zz^2 dA, dimensionless)
        relative to the constraints, times (size / 1 in)^2: the weight grows with the
        part's size measured in inches, whatever the task's units.
    size : float
        The task's size: the point rows are divided by it so that points and slopes
        weigh alike.
    across : float
        Weight of bending across the finger in the smoothing term: (F_yy - crown_curvature)^2.
    crown_curvature : float
        The cross-sections' preferred curvature F_yy (0: straight; k: the parabola
        x = k y^2 / 2, convex towards the palm).
    breaks : heights z
        Where the surface's curvature along z may jump (two extra knots each: C1 there
        instead of C2), e.g. where a strip that must end with a given curvature meets the
        fill beyond it (:func:`shapecli.synth.centre_line.lead_in`).
    inch : float
        One inch in the task's units (1 for a task in inches, 25.4 in mm).

    Raises
    ------
    SurfaceError
        A constraint outside the outline or with a normal that does not face -x.
    """
    from scipy import sparse  # heavy: imported when a surface is fitted

    P = np.asarray(points, dtype=float)
    N = np.asarray(normals, dtype=float)
    y0, y1, z0, z1 = outline
    frame = HeightSurface(np.zeros(0), np.zeros(0), np.zeros((0, 0)), outline, taper)
    outside = ~frame.inside(P[:, 1], P[:, 2], tol.SURFACE_OUTLINE_SLACK_REL * size)
    if outside.any():
        i = int(np.flatnonzero(outside)[0])
        narrow = (
            ""
            if taper is None
            else f", narrowing to {taper[2]:g} of the width from z = {taper[0]:g} to {taper[1]:g}"
        )
        raise SurfaceError(
            f"constraint {i} at {P[i].round(6).tolist()} lies outside the finger's outline "
            f"y in [{y0:g}, {y1:g}], z in [{z0:g}, {z1:g}]{narrow}",
            i,
        )
    away = N[:, 0] > -tol.SURFACE_MIN_FACING
    if away.any():
        i = int(np.flatnonzero(away)[0])
        raise SurfaceError(
            f"constraint {i} has the normal {N[i].round(6).tolist()}, which does not face the "
            "palm (-x at t = 0): the working surface x = F(y, z) cannot hold it",
            i,
        )
    ky = _knots(y0, y1, intervals[0])
    kz = _turning_knots(z0, z1, intervals[1], P[:, 2], N, groups)
    for b in (float(b) for b in breaks if z0 < b < z1):
        # a double knot: the surface stays C1 there and its curvature may jump (a knot
        # already there counts; a triple one would leave it only C0)
        near = np.abs(kz - b) <= tol.VERIFY_POSITION_REL * (z1 - z0)
        kz = np.sort(np.concatenate([kz[~near], [b, b]]))
    By, Bz = (_basis(ky, 3, P[:, 1], 0), _basis(kz, 3, P[:, 2], 0))
    dBy, dBz = (_basis(ky, 3, P[:, 1], 1), _basis(kz, 3, P[:, 2], 1))

    def rows(a, b):  # row-wise Kronecker products: F = sum c_ij By_i Bz_j (column i nz + j)
        a, b = a.toarray(), sparse.csr_matrix(b)
        return sparse.hstack([b.multiply(a[:, [i]]) for i in range(a.shape[1])], format="csr")

    slope_y, slope_z = N[:, 1] / -N[:, 0], N[:, 2] / -N[:, 0]
    w = tol.SURFACE_POINT_WEIGHT / size
    blocks = [w * rows(By, Bz), rows(dBy, Bz), rows(By, dBz)]
    rhs = [w * P[:, 0], slope_y, slope_z]
    # thin-plate energy, scaled to be dimensionless, by 2 x 2 Gauss points in every knot
    # cell: exact for the bicubic (its second derivatives are linear in each cell), and no
    # basis function escapes it however the knots crowd at a knuckle
    (gy, wy), (gz, wz) = _gauss_points(ky), _gauss_points(kz)
    Y, Z = (a.ravel() for a in np.meshgrid(gy, gz, indexing="ij"))
    scale = np.sqrt(smoothing * np.outer(wy, wz).ravel())[:, None] * (size / inch)
    b0y, b0z = _basis(ky, 3, Y, 0), _basis(kz, 3, Z, 0)
    b1y, b1z = _basis(ky, 3, Y, 1), _basis(kz, 3, Z, 1)
    b2y, b2z = _basis(ky, 3, Y, 2), _basis(kz, 3, Z, 2)
    blocks += [
        rows(b2y, b0z).multiply(scale * np.sqrt(across)),
        rows(b1y, b1z).multiply(scale * np.sqrt(2.0)),
        rows(b0y, b2z).multiply(scale),
    ]
    # the cross-sections' bending is measured from the crown's curvature (0: straight)
    rhs += [scale[:, 0] * np.sqrt(across) * crown_curvature] + [np.zeros(len(Y))] * 2
    if crown is not None:  # prescribed curvature across at given points
        cp, kappa = np.asarray(crown[0], dtype=float), np.asarray(crown[1], dtype=float)
        cy, cz = _basis(ky, 3, cp[:, 1], 2), _basis(kz, 3, cp[:, 2], 0)
        slope = np.asarray(crown[2], dtype=float)
        blocks.append(size * rows(cy, cz))
        rhs.append(size * kappa * (1.0 + slope**2) ** 1.5)
    shape = (len(ky) - 4, len(kz) - 4)
    c = banded_least_squares(sparse.vstack(blocks, format="csr"), np.concatenate(rhs), shape)
    return HeightSurface(ky, kz, c.reshape(shape), (y0, y1, z0, z1), taper)


def banded_least_squares(A, b: NDArray, shape: tuple[int, int]) -> NDArray[np.float64]:
    """min |A c - b| for a tensor-product spline's coefficients c (ny x nz, y-major).

    Ordered z-major, the normal matrix A^T A of a bicubic fit is banded (half-bandwidth
    4 ny - 1: a basis function overlaps those of its 4 neighbours along z, each with all
    ny across), so a banded Cholesky solves it in O(n ny^2) instead of a dense QR's
    O(m n^2) (the MLab finger's 1.6k coefficients: 2.0 s -> 0.1 s). The normal equations
    square the condition number; ``SURFACE_LSTSQ_REFINE`` steps of refinement on the true
    residual (c += (A^T A)^-1 A^T (b - A c)) bring c back to the dense solution's (measured:
    coefficients within 2e-11, the same residual). Falls back to the dense solution where
    A^T A is not positive definite (a rank-deficient fit)."""
    from scipy import sparse  # heavy: imported when a surface is fitted
    from scipy.linalg import LinAlgError, cho_solve_banded, cholesky_banded

    ny, nz = shape
    n = ny * nz
    perm = (np.arange(ny)[None, :] * nz + np.arange(nz)[:, None]).ravel()  # z-major order
    Ap = sparse.csr_matrix(A)[:, perm]
    N = (Ap.T @ Ap).todia()
    width = 4 * ny
    banded = np.zeros((width + 1, n))
    for offset, diagonal in zip(N.offsets, N.data, strict=True):
        if 0 <= offset <= width:  # upper diagonals; dia data are aligned by column
            banded[width - offset, offset:] = diagonal[offset:]
    try:
        factor = cholesky_banded(banded)
    except LinAlgError:
        c, *_ = np.linalg.lstsq(sparse.csr_matrix(A).toarray(), b, rcond=None)
        return c
    x = cho_solve_banded((factor, False), Ap.T @ b)
    for _ in range(tol.SURFACE_LSTSQ_REFINE):
        x = x + cho_solve_banded((factor, False), Ap.T @ (b - Ap @ x))
    c = np.empty(n)
    c[perm] = x
    return c
