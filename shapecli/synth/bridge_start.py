"""A later family's start configuration when the task gives none: the start whose G2 bridge
from the previous family bends least (thesis §8.2.2, the proximal and distal regions of one
finger; the bridge itself is :mod:`shapecli.synth.bridge`).

The candidates are evaluated in batches: every candidate start's jet comes from the exact
ODE t'(l) = n.p'/n.v near l = 0, integrated for all candidates at once (classical RK4 at
the jet's fit step), and every candidate's least bending measure from one damped Newton
iteration on the log end speeds, run for all candidates together.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.errors import InfeasibleFamily
from shapecli.mechanisms.base import Mechanism
from shapecli.synth.bridge import _GAUSS_H1, _GAUSS_H2, _GAUSS_W, EndJet
from shapecli.targets.family import ContactFamily

__all__ = ["choose_start", "least_measures", "start_jet", "start_jets"]

# d/dl and d^2/dl^2 at l = 0 of the quartic through l = 0, h, ..., 4h (times h, h^2)
_D1 = np.array([-25.0, 48.0, -36.0, 16.0, -3.0]) / 12.0
_D2 = np.array([35.0, -104.0, 114.0, -56.0, 11.0]) / 12.0


def start_jets(mechanism: Mechanism, family: ContactFamily, starts: NDArray) -> list[EndJet | None]:
    """The jet at l = 0 of the profile ``family`` would get from each start configuration.

    t(l) from the exact ODE over l in [0, 4h] (h = ``BRIDGE_JET_STEP``, four RK4 steps of h:
    local error O(h^5), far below the fit's), alpha(l) = A(t(l))^-1 p(l) and the quartic
    through its five samples gives the first two derivatives at 0 (errors O(h^3)). None
    where the start is not a proper contact (n . v <= 0) or t(l) is not finite.
    """
    t0 = np.asarray(starts, dtype=float)
    h = tol.BRIDGE_JET_STEP
    l = 0.5 * h * np.arange(9)  # the RK4 stages' l: 0, h/2, h, ..., 4h
    p, dp, n = family.point(l), family.tangent(l), family.normal(l)
    rate = np.einsum("ij,ij->i", n, dp)  # n . p'

    def rhs(k: int, t: NDArray) -> NDArray:
        v = mechanism.velocity(np.broadcast_to(p[k], t.shape + (2,)), t)
        return rate[k] / (v @ n[k])

    v0 = mechanism.velocity(np.broadcast_to(p[0], t0.shape + (2,)), t0)
    proper = v0 @ n[0] > tol.SINGULAR_COS * np.hypot(v0[:, 0], v0[:, 1])
    t = [t0]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for step in range(4):
            y, k = t[-1], 2 * step
            k1 = rhs(k, y)
            k2 = rhs(k + 1, y + 0.5 * h * k1)
            k3 = rhs(k + 1, y + 0.5 * h * k2)
            k4 = rhs(k + 2, y + h * k3)
            t.append(y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4))
    t = np.stack(t, 1)  # (m, 5) at l = 0, h, ..., 4h
    ok = proper & np.all(np.isfinite(t), axis=1)
    T = mechanism.pose(np.where(ok[:, None], t, 0.0))  # (m, 5, 3, 3)
    R, x = T[..., :2, :2], T[..., :2, 2]
    alpha = np.einsum("mkji,mkj->mki", R, p[0::2] - x)  # A(t)^-1 p(l)
    d1 = np.einsum("k,mki->mi", _D1, alpha) / h
    d2 = np.einsum("k,mki->mi", _D2, alpha) / h**2
    speed = np.hypot(d1[:, 0], d1[:, 1])
    normal0 = np.einsum("mji,j->mi", R[:, 0], n[0])
    out: list[EndJet | None] = []
    for i in range(t0.size):
        if not (ok[i] and speed[i] > 0.0):
            out.append(None)
            continue
        tangent = d1[i] / speed[i]
        kappa = float(d1[i, 0] * d2[i, 1] - d1[i, 1] * d2[i, 0]) / speed[i] ** 3
        side = 1.0 if float(normal0[i] @ np.array([-tangent[1], tangent[0]])) >= 0 else -1.0
        out.append(EndJet(alpha[i, 0], tangent, kappa, side))
    return out


def start_jet(mechanism: Mechanism, family: ContactFamily, t_start: float) -> EndJet | None:
    """The jet at l = 0 that ``family`` would get from ``t_start`` (:func:`start_jets`)."""
    return start_jets(mechanism, family, np.array([float(t_start)]))[0]


def _bridge_basis(j0: EndJet, jets: list[EndJet]) -> NDArray:
    """Each bridge's quintic derivatives at the Gauss nodes as a linear map of the speed
    monomials (1, a, a^2, b, b^2): shape (K, 5, 2 derivatives x 2 coordinates x nodes)."""
    n0 = np.array([-j0.tangent[1], j0.tangent[0]])
    P1 = np.array([j.point for j in jets]).reshape(-1, 2)
    T1 = np.array([j.tangent for j in jets]).reshape(-1, 2)
    N1 = np.stack([-T1[:, 1], T1[:, 0]], 1) * np.array([j.curvature for j in jets])[:, None]
    H = np.stack([_GAUSS_H1, _GAUSS_H2])  # (2, G, 6)
    K = P1.shape[0]

    def term(column: int, vector: NDArray) -> NDArray:  # (K, 2, 2, G)
        vector = np.broadcast_to(vector, (K, 2))
        return np.einsum("dg,kc->kdcg", H[:, :, column], vector)

    rows = [
        term(0, j0.point) + term(3, P1),
        term(1, j0.tangent),
        term(2, j0.curvature * n0),
        term(4, T1),
        term(5, N1),
    ]
    return np.stack(rows, 1).reshape(K, 5, -1)


def _measures(basis: NDArray, chord: NDArray, scale: float, x: NDArray) -> NDArray:
    """The bending measure (:func:`shapecli.synth.bridge._measure`) of K bridges at M log
    end-speed pairs each: x (K, M, 2) -> (K, M); inf at a cusp or outside the speed range."""
    a = chord[:, None] * np.exp(x[..., 0])
    b = chord[:, None] * np.exp(x[..., 1])
    monomials = np.stack([np.ones_like(a), a, a * a, b, b * b], -1)  # (K, M, 5)
    d = np.matmul(monomials, basis).reshape(a.shape + (2, 2, -1))
    d1x, d1y, d2x, d2y = d[..., 0, 0, :], d[..., 0, 1, :], d[..., 1, 0, :], d[..., 1, 1, :]
    speed = np.hypot(d1x, d1y)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        kappa = (d1x * d2y - d1y * d2x) / speed**3
        energy = (kappa**2 * speed) @ _GAUSS_W
        value = (energy + (speed @ _GAUSS_W) / scale**2) * scale
    bad = (
        (np.max(np.abs(x), axis=-1) > tol.BRIDGE_SPEED_LOG_RANGE)
        | ~(speed.min(axis=-1) > 1e-12 * (a + b))
        | ~np.isfinite(value)
    )
    return np.where(bad, math.inf, value)


_STENCIL = np.array([[0, 0], [1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]])


def least_measures(
    j0: EndJet, jets: list[EndJet], scale: float, x0: NDArray | None = None
) -> tuple[NDArray, NDArray]:
    """Each bridge's least bending measure over its end speeds, and the log speeds (K, 2)
    where it is reached, from ``x0`` (default 0: both speeds the chord).

    Damped Newton on the log speeds, all bridges at once: central-difference gradient and
    Hessian (``BRIDGE_NEWTON_STEP``), the Hessian shifted to positive definite where it is
    not (Levenberg), a step at most one log unit long, halved until the measure falls;
    a bridge is done when its step is below ``BRIDGE_NEWTON_XTOL`` or the measure no longer
    falls.
    """
    K = len(jets)
    basis = _bridge_basis(j0, jets)
    chord = np.hypot(*(np.array([j.point for j in jets]).reshape(K, 2) - j0.point).T)
    x = np.zeros((K, 2)) if x0 is None else np.array(x0, dtype=float).reshape(K, 2)
    e = tol.BRIDGE_NEWTON_STEP
    shrink = 0.5 ** np.arange(tol.BRIDGE_NEWTON_HALVINGS)
    f = _measures(basis, chord, scale, x[:, None])[:, 0]
    active = np.isfinite(f)
    for _ in range(tol.BRIDGE_NEWTON_ITER):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        F = _measures(basis[idx], chord[idx], scale, x[idx, None] + e * _STENCIL)
        g = np.stack([F[:, 1] - F[:, 2], F[:, 3] - F[:, 4]], 1) / (2 * e)
        hxx = (F[:, 1] - 2 * F[:, 0] + F[:, 2]) / e**2
        hyy = (F[:, 3] - 2 * F[:, 0] + F[:, 4]) / e**2
        hxy = (F[:, 5] - F[:, 6] - F[:, 7] + F[:, 8]) / (4 * e**2)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            lowest = 0.5 * (hxx + hyy) - np.hypot(0.5 * (hxx - hyy), hxy)
            shift = np.where(lowest > 0, 0.0, np.abs(lowest) + np.hypot(g[:, 0], g[:, 1]))
            hxx, hyy = hxx + shift, hyy + shift
            det = hxx * hyy - hxy**2
            step = -np.stack([hyy * g[:, 0] - hxy * g[:, 1], hxx * g[:, 1] - hxy * g[:, 0]], 1)
            step /= det[:, None]
        step = np.where(np.isfinite(step), step, 0.0)
        norm = np.hypot(step[:, 0], step[:, 1])
        step *= np.minimum(1.0, 1.0 / np.maximum(norm, 1e-300))[:, None]
        trial = x[idx, None] + shrink[:, None] * step[:, None]
        Ft = _measures(basis[idx], chord[idx], scale, trial)
        best = np.argmin(Ft, axis=1)
        fbest = Ft[np.arange(idx.size), best]
        better = fbest < f[idx] - tol.BRIDGE_NEWTON_FTOL * np.abs(f[idx])
        moved = np.where(better[:, None], shrink[best][:, None] * step, 0.0)
        x[idx] += moved
        f[idx] = np.where(better, fbest, f[idx])
        done = ~better | (np.hypot(moved[:, 0], moved[:, 1]) <= tol.BRIDGE_NEWTON_XTOL)
        active[idx[done]] = False
    return f, x


def choose_start(
    mechanism: Mechanism, j0: EndJet, family: ContactFamily, previous: str
) -> tuple[Iterator[float], float]:
    """Start configurations for ``family`` that bridge to it from ``j0`` with least bending,
    best first (the caller solves the family at each until one is feasible), and the
    bending measure's length scale (the shortest chord over the candidates).

    ``BRIDGE_START_CANDIDATES`` configurations across the travel are ranked by their least
    measures (all at once); the best ``BRIDGE_START_REFINE`` are each refined between their
    neighbours (:func:`_newton_start`) only when the caller asks for the next candidate.

    Raises
    ------
    InfeasibleFamily
        No configuration of the travel starts the family as a proper contact on the same
        side of the effector as ``previous``.
    """
    lo, hi = mechanism.travel
    grid = np.linspace(lo, hi, tol.BRIDGE_START_CANDIDATES + 2)[1:-1]
    step = grid[1] - grid[0]
    jets = start_jets(mechanism, family, grid)
    usable = _usable(jets, j0)
    scale = min((float(np.hypot(*(jets[k].point - j0.point))) for k in usable), default=1.0)
    scale = scale or 1.0
    values = np.full(grid.size, math.inf)
    speeds = np.zeros((grid.size, 2))
    if usable:
        values[usable], speeds[usable] = least_measures(j0, [jets[k] for k in usable], scale)
    finite = np.flatnonzero(np.isfinite(values))
    if finite.size == 0:
        raise InfeasibleFamily(
            family.name,
            0,
            f"no start configuration in the travel makes its first contact on the same side "
            f"of the effector as family '{previous}' with the effector moving into the object",
            "give this family a start (start_deg) or reverse its points",
        )
    order = finite[np.argsort(values[finite], kind="stable")]
    return _refined(mechanism, j0, family, grid, step, order, values, speeds, scale), scale


def _usable(jets: list[EndJet | None], j0: EndJet) -> list[int]:
    """Which jets start a proper contact on the previous family's side of the effector."""
    return [k for k, j in enumerate(jets) if j is not None and j.side == j0.side]


def _refined(mechanism, j0, family, grid, step, order, values, speeds, scale):
    """The ranked candidates, the best ``BRIDGE_START_REFINE`` refined one at a time."""
    lo, hi = mechanism.travel
    for rank, k in enumerate(order):
        t = float(grid[k])
        if rank < tol.BRIDGE_START_REFINE:
            bounds = (max(lo, t - step), min(hi, t + step))
            t2, e2 = _newton_start(mechanism, j0, family, t, bounds, speeds[k], scale)
            t = t2 if e2 <= values[k] else t
        yield t


def _newton_start(mechanism, j0, family, t, bounds, speeds, scale) -> tuple[float, float]:
    """The start in ``bounds`` near ``t`` with the least bending measure, and that measure.

    Safeguarded Newton on the measure E(t): its slope from the five-point central
    difference ``BRIDGE_START_STEP`` x the travel apart (the three-point one would move the
    root by E''' delta^2 / 6 E'', more than the tolerance), a step kept inside ``bounds``
    and halved until E falls, steepest descent by a quarter of the bracket where E is not
    convex; done below ``BRIDGE_START_XTOL`` x the travel. Each evaluation starts the
    speeds' Newton from the last start's speeds.
    """
    lo, hi = mechanism.travel
    delta = tol.BRIDGE_START_STEP * (hi - lo)
    xtol = tol.BRIDGE_START_XTOL * (hi - lo)

    def energies(ts: list[float], warm: NDArray) -> tuple[NDArray, NDArray]:
        jets = start_jets(mechanism, family, np.array(ts))
        keep = _usable(jets, j0)
        e, x = np.full(len(ts), math.inf), np.broadcast_to(warm, (len(ts), 2)).copy()
        if keep:
            e[keep], x[keep] = least_measures(j0, [jets[i] for i in keep], scale, x[keep])
        return e, x

    (e,), (x,) = energies([t], speeds)
    for _ in range(tol.BRIDGE_NEWTON_ITER):
        (em2, em, ep, ep2), _ = energies([t + k * delta for k in (-2, -1, 1, 2)], x)
        slope = (8 * (ep - em) - (ep2 - em2)) / (12 * delta)  # error O(delta^4)
        curve = (ep - 2 * e + em) / delta**2
        if not math.isfinite(slope):
            break
        if curve > 0:
            move = -slope / curve
        else:
            move = -math.copysign(0.25 * (bounds[1] - bounds[0]), slope)
        for _ in range(tol.BRIDGE_NEWTON_HALVINGS):
            t_new = min(max(t + move, bounds[0]), bounds[1])
            (e_new,), (x_new,) = energies([t_new], x)
            if e_new < e:
                break
            move *= 0.5
        else:
            break
        moved, t, e, x = abs(t_new - t), float(t_new), float(e_new), x_new
        if moved <= xtol:
            break
    return t, e
