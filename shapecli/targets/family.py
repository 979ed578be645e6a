"""Contact families and their loci (thesis §4, docs/conventions.md §1-§2).

A contact constraint is a workspace point p with the effector's outward unit normal n
there. A contact family is an ordered 1-parameter set (p(l), n(l)), l in [0, 1], given by a
polyline of samples and made smooth by cubic splines in the polyline's chord length.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from shapecli.geometry.interp import smooth_interpolant
from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.mechanisms.base import Mechanism

__all__ = ["ContactFamily", "along_family", "locus"]


def along_family(value, at: ArrayLike, first: float, last: float) -> NDArray[np.float64]:
    """A target's parameter given as one number or as a list from the family's ``first``
    value of its varying quantity (a radius, a place) to its ``last`` (evenly spaced,
    linear between), at the quantity's values ``at``."""
    x = np.asarray(at, dtype=float)
    if np.ndim(value) == 0:
        return np.full(x.shape, float(value))
    return np.interp(x, np.linspace(first, last, len(value)), np.asarray(value, dtype=float))


@dataclass(frozen=True)
class ContactFamily:
    """A planar contact family resampled at ``samples`` values of l in [0, 1].

    Attributes
    ----------
    name : str
    l : (n,) float
        Family parameter of each sample, uniform in [0, 1].
    points : (n, 2) float, task units
        Contact points p(l).
    normals : (n, 2) float
        Unit effector-outward contact normals n(l).
    """

    name: str
    l: NDArray[np.float64]
    points: NDArray[np.float64]
    normals: NDArray[np.float64]
    _p: object = field(repr=False, compare=False)
    _n: object = field(repr=False, compare=False)

    @classmethod
    def from_polyline(
        cls,
        name: str,
        points: ArrayLike,
        normals: ArrayLike,
        samples: int,
        along: ArrayLike | None = None,
    ) -> ContactFamily:
        """Build a family from polyline vertices and one normal per vertex.

        The vertices are parametrised by cumulative chord length scaled to [0, 1]; points
        and normals are interpolated by splines in that parameter
        (:func:`~shapecli.geometry.interp.smooth_interpolant`: degree 5 from 6 vertices on, a line
        for 2, so a straight polyline stays exactly straight) and normals are renormalised.

        Parameters
        ----------
        points : (m, 2) float, task units
            Distinct consecutive vertices, m >= 2.
        normals : (m, 2) float
            Nonzero normals, one per vertex.
        samples : int
            Number of resampled constraints.
        along : (m,) float, optional
            Each vertex's family parameter, increasing from 0 to 1, in place of the chord
            length's share: the objects' own parameter (a target whose contacts vary along
            the family), so that sample k is the contact on the object at k / (samples - 1).
        """
        points = np.asarray(points, dtype=float)
        normals = np.asarray(normals, dtype=float)
        normals = normals / np.linalg.norm(normals, axis=1, keepdims=True)
        if along is None:
            steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
            chord = np.concatenate([[0.0], np.cumsum(steps)])
            u = chord / chord[-1]
        else:
            u = np.asarray(along, dtype=float)
        p_spline = smooth_interpolant(u, points)
        n_spline = smooth_interpolant(u, normals)
        fam = cls(
            name=name,
            l=np.empty(0),
            points=np.empty((0, 2)),
            normals=np.empty((0, 2)),
            _p=p_spline,
            _n=n_spline,
        )
        l = np.linspace(0.0, 1.0, samples)
        object.__setattr__(fam, "l", l)
        object.__setattr__(fam, "points", fam.point(l))
        object.__setattr__(fam, "normals", fam.normal(l))
        return fam

    def point(self, l: ArrayLike) -> NDArray[np.float64]:
        """p(l), shape l.shape + (2,)."""
        return self._p(np.asarray(l, dtype=float))

    def tangent(self, l: ArrayLike) -> NDArray[np.float64]:
        """dp/dl, shape l.shape + (2,) (not normalised)."""
        return self._p(np.asarray(l, dtype=float), 1)

    def normal(self, l: ArrayLike) -> NDArray[np.float64]:
        """n(l), unit, shape l.shape + (2,)."""
        n = self._n(np.asarray(l, dtype=float))
        return n / np.linalg.norm(n, axis=-1, keepdims=True)


def locus(
    mechanism: Mechanism, p: ArrayLike, n: ArrayLike, t: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Constraint loci in orbit space (thesis §4.2, Def. 7; docs/conventions.md §2).

    Parameters
    ----------
    mechanism : Mechanism
    p : (k, 2) float, task units
        Contact points.
    n : (k, 2) float
        Unit contact normals.
    t : (m,) float
        Configurations.

    Returns
    -------
    q : (k, m, 2) float
        A(t)^-1 p: the effector point at t = 0 that reaches p at configuration t.
    n0 : (k, m, 2) float
        R(t)^T n: the normal that point must have at t = 0.

    Notes
    -----
    By Prop. 1 the locus is the orbit of the inverted mechanism.
    """
    p = np.atleast_2d(np.asarray(p, dtype=float))
    n = np.atleast_2d(np.asarray(n, dtype=float))
    T_effector_world = inverse_pose(mechanism.pose(np.asarray(t, dtype=float)))  # (m, 3, 3)
    q = apply(T_effector_world[None], p[:, None, :])
    n0 = np.einsum("mij,kj->kmi", T_effector_world[:, :2, :2], n)
    return q, n0
