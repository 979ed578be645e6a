"""Bounds of a placed mesh's faces' first turn under a revolute finger (thesis §8.2; the
screen of :mod:`shapecli.checks.mesh_lockstep`), from the swept surface's table
(:mod:`shapecli.checks.mesh_sweep`) at the mesh's vertices.

A face's least turn over its part on D is bounded below (and its greatest above) two ways:
to first order, by its corners' angles less Theta's largest value within reach of them
(valid wherever the face meets D) and the angle's own sag over the face (e^2 / 6r^2: the
angle about an axis has a Hessian of norm 1/r^2); to second order where the reach stays
on D, by the table's turns at the corners less their error and the face's sag (e^2 / 6 x
the turn's second-derivative bound: a point of a triangle is a convex combination of its
corners whose squared distances to them average at most e^2 / 3). Each corner's own
bound (the second-order one where every face round it has one, else the looser of the
two) is no more than the bound of any face at it, so the faces that may reach a given turn
are found from their corners first and bounded exactly only then."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Turns", "face_bounds", "faces_between", "placement_turns", "refined"]


@dataclass(frozen=True)
class Turns:
    """One placement's corners (n,): their radius ``r``, angle ``theta``, the table's
    Theta ``value``, the first-order ``high`` and ``low`` of Theta near them, the
    second-order ``margin`` (inf where none), each corner's own lower and upper bound
    (``lower``, ``upper``, in [start, start + 2 pi)) and its turn plus margin (``close``,
    inf where none); the faces within reach of D (every corner within reach: only they may
    meet it; their corners alone bounded, NaN elsewhere); the faces' longest edges."""

    r: NDArray[np.float64]
    theta: NDArray[np.float64]
    value: NDArray[np.float64]
    high: NDArray[np.float64]
    low: NDArray[np.float64]
    margin: NDArray[np.float64]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    close: NDArray[np.float64]
    faces: NDArray[np.int64]
    edge: NDArray[np.float64]


def placement_turns(bounds, mesh, frame, edge: NDArray, vertex_edge: NDArray, start):
    """The corners' data of a placement whose vertices are at ``frame`` (their coordinates
    along the table's u, w and axis from the axis' point, (3, n)), its faces' longest
    edges ``edge`` and each vertex's longest edge round it ``vertex_edge``."""
    r, theta, value, high, low, bend, error = bounds.at_frame(*frame)
    F = mesh.faces
    reach = np.isfinite(high)
    # only the faces within reach of D (every corner) may meet it, and only their corners
    # are bounded
    faces = np.flatnonzero(reach[F[:, 0]] & reach[F[:, 1]] & reach[F[:, 2]])
    n = len(r)
    lower, upper, margin, close = (np.full(n, v) for v in (np.nan, np.nan, np.inf, np.inf))
    if faces.size:
        used = np.zeros(n, dtype=bool)
        used[F[faces]] = True
        v = np.flatnonzero(used)
        e = vertex_edge[v]
        rv, th = r[v], theta[v]
        with np.errstate(invalid="ignore", divide="ignore"):
            sag = np.where(rv > e, e**2 / (6.0 * (rv - e) ** 2), np.inf)
            lower1, upper1 = th - high[v] - sag, th - low[v] + sag
            m = error[v] + bend[v] * e**2 / 6.0
            t = th - value[v]
            capable = np.isfinite(t) & np.isfinite(m)
            bad = np.zeros(n, dtype=bool)
            bad[v[~capable]] = True
            T = F[faces]
            near = np.zeros(n, dtype=bool)
            near[T[bad[T[:, 0]] | bad[T[:, 1]] | bad[T[:, 2]]].ravel()] = True
            near = near[v]
            lower2 = np.where(capable, t - m, np.nan)
            upper2 = np.where(capable, t + m, np.nan)
            lo_v = np.where(near, np.fmin(lower1, lower2), lower2)
            up_v = np.where(near, np.fmax(upper1, upper2), upper2)
            shift = np.where(
                np.isfinite(lo_v), 2.0 * math.pi * np.floor((lo_v - start) / (2.0 * math.pi)), 0.0
            )
            m = np.where(capable, m, np.inf)
            lower[v], upper[v] = lo_v - shift, up_v - shift
            margin[v] = m
            close[v] = np.where(capable, t + m, np.inf) - shift
    return Turns(r, theta, value, high, low, margin, lower, upper, close, faces, edge)


def faces_between(turns: Turns, mesh, lo: float, below: float) -> NDArray[np.int64]:
    """The faces within reach of D that may have a turn of at most ``below`` and also one
    of at least ``lo``: some corner's lower bound at most ``below``, some corner's upper
    at least ``lo`` (a superset, for :func:`face_bounds`)."""
    T = mesh.faces[turns.faces]
    with np.errstate(invalid="ignore"):
        a = turns.lower <= below
        b = turns.upper >= lo
    return turns.faces[
        (a[T[:, 0]] | a[T[:, 1]] | a[T[:, 2]]) & (b[T[:, 0]] | b[T[:, 1]] | b[T[:, 2]])
    ]


def face_bounds(turns: Turns, mesh, faces: NDArray, start: float):
    """The given faces (within reach of D: :func:`faces_between`'s), and bounds of their
    first turn over their part on D (lower, upper), in [start, start + 2 pi); and
    ``close``: where a face lies on D (second order), a bound of its least turn from above
    (its least corner's turn and margin; inf elsewhere)."""
    F = mesh.faces
    T = F[faces]
    th = turns.theta[T]
    th = th[:, :1] + np.mod(th - th[:, :1] + math.pi, 2.0 * math.pi) - math.pi  # unwrapped
    e = turns.edge[faces]
    r = turns.r[T]
    r_min = np.minimum(np.minimum(r[:, 0], r[:, 1]), r[:, 2]) - e
    with np.errstate(invalid="ignore", divide="ignore"):
        sag = np.where(r_min > 0, e**2 / (6.0 * r_min**2), np.inf)
        lo1 = th - turns.high[T]
        up1 = th - turns.low[T]
        lower = np.minimum(np.minimum(lo1[:, 0], lo1[:, 1]), lo1[:, 2]) - sag
        upper = np.maximum(np.maximum(up1[:, 0], up1[:, 1]), up1[:, 2]) + sag
        t = th - turns.value[T]
        m = turns.margin[T]
        margin = np.minimum(np.minimum(m[:, 0], m[:, 1]), m[:, 2])
        t_min = np.minimum(np.minimum(t[:, 0], t[:, 1]), t[:, 2])
        t_max = np.maximum(np.maximum(t[:, 0], t[:, 1]), t[:, 2])
        second = np.isfinite(t_min) & np.isfinite(t_max) & np.isfinite(margin)
        lower = np.where(second, np.maximum(lower, t_min - margin), lower)
        upper = np.where(second, np.minimum(upper, t_max + margin), upper)
        close = np.where(second, t_min + margin, np.inf)
        shift = np.where(
            np.isfinite(lower), 2.0 * math.pi * np.floor((lower - start) / (2.0 * math.pi)), 0.0
        )
        return faces, lower - shift, upper - shift, close - shift


def refined(fine, mesh, V: NDArray, faces: NDArray, edge: NDArray, lower, close, level: int):
    """The faces' lower bounds and closing guesses sharpened on their lattices of 2^level
    parts a side, each part bounded as a face is (first order; second order where the
    whole lattice has the table's turns) from the bounds gathered over a part's edge
    (``fine``: :func:`mesh_sweep.corner_bounds` over e / 2^level), the face's bound the
    least of its parts'; its least turn at most a point's turn plus its error."""
    n = 2**level
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    keep = i + j <= n
    w = np.stack([i[keep], j[keep], n - i[keep] - j[keep]], -1) / n  # (m, 3)
    corners = V[mesh.faces[faces]]  # (f, 3, 3)
    X = (w @ corners).reshape(-1, 3)
    r, theta, value, high, low, bend, error = (x.reshape(len(faces), -1) for x in fine.at(X))
    theta = theta[:, :1] + np.mod(theta - theta[:, :1] + math.pi, 2.0 * math.pi) - math.pi
    e = (edge[faces] / n)[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        r_min = r.min(axis=1, keepdims=True) - e
        sag = np.where(r_min > 0, e**2 / (6.0 * r_min**2), np.inf)
        first = np.min(theta - high, axis=1) - sag[:, 0]
        t = theta - value
        margin = np.max(error + bend * e**2 / 6.0, axis=1)  # a point covers its parts only
        ok = np.isfinite(t).all(axis=1) & np.isfinite(margin)
        second = np.where(ok, t.min(axis=1) - margin, -np.inf)
        up = np.where(ok, np.min(t + error, axis=1), np.inf)
        low_new = np.fmax(first, second)
        shift = np.where(
            np.isfinite(low_new), 2.0 * math.pi * np.round((lower - low_new) / (2.0 * math.pi)), 0.0
        )
        new_lower = np.where(np.isfinite(low_new), np.maximum(lower, low_new + shift), lower)
        new_close = np.minimum(close, up + shift)
    return new_lower, new_close
