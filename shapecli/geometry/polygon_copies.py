"""Copies of one outline among polygons of one vertex count: each polygon as a similarity
(scaled, turned, moved, maybe mirrored; vertex i to vertex i) of a reference polygon among
them, found once, so that what an outline's checks need of its shape (its centroid,
circumscribed circle, run lengths, a vertex tree) is computed per reference and mapped,
not per copy (an outline target's family: the same outline at each sampled scale or pose,
on both fingers).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol

__all__ = ["Copies", "find_copies", "no_copies"]

# vertices checked before all are (a copy's map is fixed by two vertices; these refuse
# most polygons that are not copies at a few products each)
_PROBES = 8
# vertices x polygons checked at once
_CHUNK = 100_000


@dataclass(frozen=True)
class Copies:
    """k polygons (k, N, 2) as copies of references among them: polygon i is
    ``from_ref[i]`` (an affine (3, 3): scale x orthogonal, and a shift) applied to polygon
    ``ref[i]``, to within ``dev[i]`` (the largest distance of a vertex from its reference's
    image; 0 for a reference, which is its own copy at the identity)."""

    ref: NDArray[np.int64]  # (k,)
    from_ref: NDArray[np.float64]  # (k, 3, 3)
    to_ref: NDArray[np.float64]  # (k, 3, 3): the inverse map
    scale: NDArray[np.float64]  # (k,)
    mirrored: NDArray[np.bool_]  # (k,): the map reverses the orientation
    dev: NDArray[np.float64]  # (k,)

    @property
    def references(self) -> NDArray[np.int64]:
        """The reference polygons' indices (r,), ascending."""
        return np.unique(self.ref)


def _maps(a: NDArray, anchor: int, b: NDArray):
    """The two similarities (proper, mirrored) taking vertices 0 and ``anchor`` of polygon
    a (N, 2) onto each polygon's b (c, 2, 2), as complex factors z (c,): b = b0 + z (a -
    a0), or b = b0 + z conj(a - a0)."""
    da = complex(*(a[anchor] - a[0]))
    db = (b[:, 1, 0] - b[:, 0, 0]) + 1j * (b[:, 1, 1] - b[:, 0, 1])
    return db / da, db / np.conj(da)


def _images(a: NDArray, b0: NDArray, z: NDArray, mirrored: NDArray, idx: NDArray) -> NDArray:
    """The images (c, len(idx)) as complex numbers of a's vertices ``idx`` under the maps."""
    w = (a[idx, 0] - a[0, 0]) + 1j * (a[idx, 1] - a[0, 1])
    w = np.where(mirrored[:, None], np.conj(w)[None], w[None])
    return b0[:, None] + z[:, None] * w


def _deviation(a: NDArray, v: NDArray, rows: NDArray, z: NDArray, mirrored: NDArray):
    """The largest distance (c,) of polygons ``v[rows]``'s vertices from a's images
    under the maps (vertex 0 onto vertex 0), a few polygons at a time (the arrays stay
    small)."""
    w = a - a[0]
    out = np.empty(len(rows))
    step = max(1, _CHUNK // len(a))
    for lo in range(0, len(rows), step):
        sl = slice(lo, lo + step)
        b = v[rows[sl]]  # (c, N, 2)
        zr, zi = z[sl].real[:, None], z[sl].imag[:, None]
        wy = np.where(mirrored[sl, None], -w[:, 1], w[:, 1])  # (c, N)
        dx = b[:, :1, 0] + zr * w[:, 0] - zi * wy - b[..., 0]
        dy = b[:, :1, 1] + zr * wy + zi * w[:, 0] - b[..., 1]
        out[sl] = np.sqrt(np.max(dx * dx + dy * dy, axis=1))
    return out


def no_copies(k: int) -> Copies:
    """k polygons each its own reference."""
    eye = np.broadcast_to(np.eye(3), (k, 3, 3)).copy()
    return Copies(np.arange(k), eye, eye.copy(), np.ones(k), np.zeros(k, bool), np.zeros(k))


def find_copies(polygons: NDArray) -> Copies:
    """Each polygon (k, N, 2) as a copy of the first polygon it is a copy of (to
    ``OUTLINE_COPY_REL`` of its size), else its own reference."""
    v = np.asarray(polygons, dtype=float)
    k, n = v.shape[:2]
    ref = np.arange(k)
    z = np.ones(k, dtype=complex)
    mirrored = np.zeros(k, dtype=bool)
    dev = np.zeros(k)
    left = np.arange(k)
    probes = np.unique(np.linspace(0, n - 1, _PROBES).astype(np.int64))
    while left.size > 1:
        r, rest = left[0], left[1:]
        a = v[r]
        span = np.linalg.norm(a - a[0], axis=1)
        anchor = int(np.argmax(span))
        if span[anchor] == 0.0:
            left = rest
            continue
        proper, flipped = _maps(a, anchor, v[rest[:, None], [0, anchor]])
        b0 = v[rest, 0, 0] + 1j * v[rest, 0, 1]
        at = v[rest[:, None], probes]
        bp = at[..., 0] + 1j * at[..., 1]
        limit = tol.OUTLINE_COPY_REL * span[anchor] * np.abs(proper)
        off = []
        for flip, zz in ((False, proper), (True, flipped)):
            f = np.full(len(rest), flip)
            off.append(np.max(np.abs(_images(a, b0, zz, f, probes) - bp), axis=1))
        flip = off[1] < off[0]
        zz = np.where(flip, flipped, proper)
        maybe = np.flatnonzero(np.minimum(*off) <= limit)
        if maybe.size:
            d = _deviation(a, v, rest[maybe], zz[maybe], flip[maybe])
            close = d <= limit[maybe]
            ok = maybe[close]
            rows = rest[ok]
            ref[rows], z[rows], mirrored[rows], dev[rows] = r, zz[ok], flip[ok], d[close]
            taken = np.zeros(len(rest), dtype=bool)
            taken[ok] = True
            rest = rest[~taken]
        left = rest
    # the maps as affine matrices: x -> M x + t, M = [[re, -im], [im, re]] (mirrored: the
    # columns of conj: [[re, im], [im, -re]]), t = b0 - M a0
    re, im = z.real, z.imag
    m = np.empty((k, 2, 2))
    m[:, 0, 0], m[:, 1, 0] = re, im
    m[:, 0, 1] = np.where(mirrored, im, -im)
    m[:, 1, 1] = np.where(mirrored, -re, re)
    a0 = v[ref, 0]
    t = v[:, 0] - np.einsum("kij,kj->ki", m, a0)
    t[ref == np.arange(k)] = 0.0
    from_ref = np.zeros((k, 3, 3))
    from_ref[:, :2, :2], from_ref[:, :2, 2], from_ref[:, 2, 2] = m, t, 1.0
    scale = np.abs(z)
    inv = np.swapaxes(m, 1, 2) / (scale**2)[:, None, None]  # M^T / s^2: M^T M = s^2 I
    to_ref = np.zeros((k, 3, 3))
    to_ref[:, :2, :2], to_ref[:, 2, 2] = inv, 1.0
    to_ref[:, :2, 2] = -np.einsum("kij,kj->ki", inv, t)
    return Copies(ref, from_ref, to_ref, scale, mirrored, dev)
