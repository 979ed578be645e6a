"""The hand finger's working surface as its joint sweeps it (thesis §8.2, the MLab Hand's
revolute fingers): in cylindrical coordinates about the joint's axis (radius r, axial a,
angle theta) the surface x = F(y, z) over its outline is the graph theta = Theta(r, a)
over its footprint D (each circle about the axis meets it once), so a point of an object
at (r, a, theta) with (r, a) in D first meets the closing surface after the turn
theta - Theta(r, a). Theta is tabulated once per finger on a square (r, a) grid, with local
bounds of the bilinear table's error, of Theta's slope and of the turn's second
derivatives in space, so that the least turn over a triangle is bounded below from its
corners' (:func:`corner_bounds`; the first-contact screen on a mesh,
:mod:`shapecli.checks.mesh_lockstep`).

The bounds are the table's differences' largest values nearby times ``MESH_SWEEP_SAFETY``
(the surface's curvature sampled, as the screening's grid margins are). None where the
joint is not a revolute or the surface is no such graph: the caller falls back."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol

__all__ = ["CornerBounds", "SweptSurface", "corner_bounds", "swept_surface"]

_NEWTON = 8  # at most, the table's inversion from the nearest sample (quadratic)


@dataclass(frozen=True)
class SweptSurface:
    """Theta(r, a) - ``mid`` on the nodes (r0 + i h, a0 + j h) (NaN off D), about the axis
    ``axis`` through ``centre`` (angles from ``u`` towards ``w`` = axis x u), and each
    node's local bounds over the cells round it: ``error`` (the bilinear table's),
    ``slope`` (|grad Theta|) and ``bend`` (the turn's second derivative in space, per unit
    length squared), NaN where unknown (off D)."""

    centre: NDArray[np.float64]
    axis: NDArray[np.float64]
    u: NDArray[np.float64]
    w: NDArray[np.float64]
    mid: float
    r0: float
    a0: float
    h: float
    theta: NDArray[np.float64]
    error: NDArray[np.float64]
    slope: NDArray[np.float64]
    bend: NDArray[np.float64]


@dataclass(frozen=True)
class CornerBounds:
    """The bounds a batch of meshes needs on the table grown by ``reach`` nodes (their
    longest edge and three cells) each way, each node's over the nodes within ``reach``
    of it: ``high`` and ``low``, bounds of Theta over D there (a node's value moved by its
    cell's slope and error; NaN where none is near); ``bend`` and ``error``, the largest
    there (inf where the reach leaves D: no second-order bound); ``theta``: the grown
    table, from (``r0``, ``a0``)."""

    sweep: SweptSurface
    r0: float
    a0: float
    theta: NDArray[np.float64]
    high: NDArray[np.float64]
    low: NDArray[np.float64]
    bend: NDArray[np.float64]
    error: NDArray[np.float64]

    def at(self, X: NDArray):
        """For points (n, 3): r, theta - mid (wrapped to (-pi, pi]), the table's Theta
        there (NaN where its cell leaves D), and the nearest node's ``high``, ``low``,
        ``bend`` and ``error`` (NaN/inf off the table)."""
        s = self.sweep
        d = X - s.centre
        return self.at_frame(d @ s.u, d @ s.w, d @ s.axis)

    def at_frame(self, pu: NDArray, pw: NDArray, a: NDArray):
        """:meth:`at` of points given by their coordinates along u, w and the axis from
        the axis' point."""
        s = self.sweep
        n = len(a)
        r = np.sqrt(pu * pu + pw * pw)
        fi, fj = (r - self.r0) / s.h, (a - self.a0) / s.h
        T = self.theta
        nr, na = T.shape
        on = np.flatnonzero((fi >= 0) & (fi <= nr - 1) & (fj >= 0) & (fj <= na - 1))
        out = [np.full(n, np.nan) for _ in range(5)] + [np.full(n, np.inf) for _ in range(2)]
        out[0] = r
        fi, fj = fi[on], fj[on]
        out[1][on] = np.mod(np.arctan2(pw[on], pu[on]) - s.mid + math.pi, 2.0 * math.pi) - math.pi
        i = np.minimum(fi.astype(np.int64), nr - 2)
        j = np.minimum(fj.astype(np.int64), na - 2)
        p, q = fi - i, fj - j
        flat = T.ravel()
        k = i * na + j
        out[2][on] = (1 - p) * ((1 - q) * flat[k] + q * flat[k + 1]) + p * (
            (1 - q) * flat[k + na] + q * flat[k + na + 1]
        )
        near = np.rint(fi).astype(np.int64) * na + np.rint(fj).astype(np.int64)
        for m, table in enumerate((self.high, self.low, self.bend, self.error)):
            out[3 + m][on] = table.ravel()[near]
        return tuple(out)


def corner_bounds(sweep: SweptSurface, edge: float) -> CornerBounds:
    """The table's bounds gathered over ``edge`` (the meshes' longest) and three cells."""
    from scipy.ndimage import maximum_filter, minimum_filter

    reach = int(math.ceil(edge / sweep.h)) + 3
    size = 2 * reach + 1

    def grown(x):
        return np.pad(x, reach, constant_values=np.nan)

    T = grown(sweep.theta)
    known = np.isfinite(T)
    move = 2.0 * sweep.h * grown(sweep.slope) + grown(sweep.error)  # a point of D off the nodes
    high = maximum_filter(np.where(known, T + move, -np.inf), size, mode="constant", cval=-np.inf)
    low = minimum_filter(np.where(known, T - move, np.inf), size, mode="constant", cval=np.inf)
    bend, error = (
        maximum_filter(np.where(known, grown(x), np.inf), size, mode="constant", cval=np.inf)
        for x in (sweep.bend, sweep.error)
    )
    high = np.where(np.isfinite(high), high, np.nan)
    low = np.where(np.isfinite(low), low, np.nan)
    r0, a0 = sweep.r0 - reach * sweep.h, sweep.a0 - reach * sweep.h
    return CornerBounds(sweep, r0, a0, T, high, low, bend, error)


def _frame(axis: NDArray) -> tuple[NDArray, NDArray]:
    """Two unit vectors completing ``axis`` to a right-handed frame (u, w, axis)."""
    other = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(axis, other)
    u /= np.linalg.norm(u)
    return u, np.cross(axis, u)


def _sheet(surface, y, z, centre, axis, u, w):
    """The surface's points at (y, z) in cylindrical terms: r, a, theta, and the Jacobian
    of (r, a) in (y, z) (..., 2, 2)."""
    f, fy, fz, *_ = surface.jet(y, z)
    p = np.stack([f, y, z], -1)
    d = p - centre
    a = d @ axis
    rho = d - a[..., None] * axis
    r = np.linalg.norm(rho, axis=-1)
    e = rho / r[..., None]
    py = np.stack([fy, np.ones_like(fy), np.zeros_like(fy)], -1)
    pz = np.stack([fz, np.zeros_like(fz), np.ones_like(fz)], -1)
    J = np.stack(
        [
            np.stack([np.sum(e * py, -1), np.sum(e * pz, -1)], -1),
            np.stack([py @ axis, pz @ axis], -1),
        ],
        -2,
    )
    return r, a, np.arctan2(d @ w, d @ u), J


def _local_max(x: NDArray) -> NDArray:
    """Each node's largest finite value over its 3 x 3 neighbours (NaN where none)."""
    from scipy.ndimage import maximum_filter

    m = maximum_filter(np.where(np.isfinite(x), x, -np.inf), 3, cval=-np.inf)
    return np.where(np.isfinite(m), m, np.nan)


def swept_surface(mechanism, surface) -> SweptSurface | None:
    """The table of a revolute finger's surface over its footprint; None where the joint
    is not a revolute, the surface is not a graph over (r, a) (the Jacobian of (y, z) ->
    (r, a) vanishes or changes sign on the outline) or it spans too wide an angle with the
    travel (more than 1.5 pi: the turns' window needs room). Built once per surface and
    joint (kept with the surface)."""
    if getattr(mechanism, "kind", "") != "revolute3d":
        return None
    cache = surface.__dict__.setdefault("_sweep_cache", {})  # once per finger and joint
    if mechanism not in cache:
        cache[mechanism] = _swept(mechanism, surface)
    return cache[mechanism]


def _swept(mechanism, surface) -> SweptSurface | None:
    """:func:`swept_surface`, built."""
    from scipy.spatial import cKDTree

    centre = np.asarray(mechanism.point, dtype=float)
    axis = np.asarray(mechanism.axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    u, w = _frame(axis)
    y0, y1, z0, z1 = surface.outline
    size = max(y1 - y0, z1 - z0)
    h = size / tol.MESH_SWEEP_CELLS
    ys, zs = np.meshgrid(
        np.linspace(y0, y1, int(math.ceil((y1 - y0) / h)) + 1),
        np.linspace(z0, z1, int(math.ceil((z1 - z0) / h)) + 1),
        indexing="ij",
    )
    on = surface.inside(ys, zs)
    ys, zs = ys[on], zs[on]
    r, a, th, J = _sheet(surface, ys, zs, centre, axis, u, w)
    det = np.linalg.det(J)
    if not (np.all(det > 0) or np.all(det < 0)):
        return None
    mid = float(np.median(th))
    th = np.mod(th - mid + math.pi, 2 * math.pi) - math.pi
    lo, hi = mechanism.travel
    if float(np.ptp(th)) + (hi - lo) > 1.5 * math.pi:
        return None
    # the nodes, each from the nearest sample by Newton on (y, z)
    r0, a0 = float(r.min()) - h, float(a.min()) - h
    nr = int(math.ceil((float(r.max()) - r0) / h)) + 2
    na = int(math.ceil((float(a.max()) - a0) / h)) + 2
    R, A = np.meshgrid(r0 + h * np.arange(nr), a0 + h * np.arange(na), indexing="ij")
    nodes = np.stack([R.ravel(), A.ravel()], -1)
    dist, k = cKDTree(np.stack([r, a], -1)).query(nodes)
    near = np.flatnonzero(dist <= 2.0 * h)
    yz = np.stack([ys[k[near]], zs[k[near]]], -1)
    target = nodes[near]
    for _ in range(_NEWTON):
        rr, aa, _, Jn = _sheet(surface, yz[:, 0], yz[:, 1], centre, axis, u, w)
        dr, da = rr - target[:, 0], aa - target[:, 1]
        det = Jn[:, 0, 0] * Jn[:, 1, 1] - Jn[:, 0, 1] * Jn[:, 1, 0]
        step = np.stack(
            [Jn[:, 1, 1] * dr - Jn[:, 0, 1] * da, Jn[:, 0, 0] * da - Jn[:, 1, 0] * dr], -1
        )
        yz = yz - step / det[:, None]
        if float(np.max(np.abs(step / det[:, None]), initial=0.0)) <= 1e-14 * size:
            break
    rr, aa, tt, _ = _sheet(surface, yz[:, 0], yz[:, 1], centre, axis, u, w)
    res = np.hypot(rr - target[:, 0], aa - target[:, 1])
    ok = (res <= 1e-12 * size) & surface.inside(yz[:, 0], yz[:, 1])
    theta = np.full(nr * na, np.nan)
    theta[near[ok]] = np.mod(tt[ok] - mid + math.pi, 2 * math.pi) - math.pi
    theta = theta.reshape(nr, na)
    # differences at the nodes (NaN next to a node off D), their largest nearby
    t_rr, t_aa, t_ra, t_r, t_a = (np.full_like(theta, np.nan) for _ in range(5))
    c = theta[1:-1, 1:-1]
    t_rr[1:-1, 1:-1] = (theta[2:, 1:-1] - 2 * c + theta[:-2, 1:-1]) / h**2
    t_aa[1:-1, 1:-1] = (theta[1:-1, 2:] - 2 * c + theta[1:-1, :-2]) / h**2
    t_ra[1:-1, 1:-1] = (theta[2:, 2:] - theta[2:, :-2] - theta[:-2, 2:] + theta[:-2, :-2]) / (
        4 * h**2
    )
    t_r[1:-1, :] = (theta[2:] - theta[:-2]) / (2 * h)
    t_a[:, 1:-1] = (theta[:, 2:] - theta[:, :-2]) / (2 * h)
    s = tol.MESH_SWEEP_SAFETY
    rr_, aa_, ra_ = (_local_max(np.abs(x)) for x in (t_rr, t_aa, t_ra))
    slope_r = _local_max(np.abs(t_r))
    slope = s * np.hypot(slope_r, _local_max(np.abs(t_a)))
    # the turn theta(x) - Theta(r(x), a(x)): theta's Hessian has norm 1/r^2, r's 1/r, and
    # Theta's (Gershgorin) at most max(|T_rr|, |T_aa|) + |T_ra| through the unit rows of
    # d(r, a)/dx
    rad = np.maximum(R - h, 1e-300)
    bend = 1.0 / rad**2 + s * (slope_r / rad + np.maximum(rr_, aa_) + ra_)
    error = s * h**2 * (rr_ + aa_) / 8.0
    invalid = ~np.isfinite(theta)
    for x in (slope, bend, error):  # a node of D without a difference nearby: the largest
        x[invalid] = np.nan
        x[~invalid & ~np.isfinite(x)] = np.nanmax(x)
    if float(R[~invalid].min()) - h <= 0.0:
        return None
    return SweptSurface(centre, axis, u, w, mid, r0, a0, h, theta, error, slope, bend)
