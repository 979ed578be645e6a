"""The grasp's Ferrari-Canny quality epsilon (Ferrari & Canny 1992, the L1 version; thesis
§9.2's force question): how large a disturbance wrench, in any direction, the contacts can
resist with unit total normal force; 0 when the grasp is not force-closed. Also the least
epsilon of many grasps (:func:`least_epsilons`: the design search's, which ranks a
candidate by it) without a hull for the grasps that certainly are not the least."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from shapecli.checks.hold_contacts import Contacts, contact_wrenches

__all__ = ["epsilon", "epsilon_from", "least_epsilons"]


def epsilon(contacts: Contacts, edges: int | None = None) -> float:
    """The grasp's Ferrari-Canny quality epsilon, L1 version (Ferrari & Canny 1992; thesis
    §9.2's force question): the radius of the largest ball about the origin inside the
    convex hull of the cone edges' unit-normal-force wrenches (:func:`contact_wrenches`,
    torque over ``Contacts.length``); 0 when the origin is not strictly inside (not
    force-closed), including hulls of lower dimension (qhull refuses them). The force
    bounds play no part: the L1 space is that of unit total normal force. ``edges``: the
    cones of that many edges (:func:`contact_wrenches`)."""
    return epsilon_from(contacts, edges=edges)[0]


def epsilon_from(contacts: Contacts, first: int = 0, edges: int | None = None) -> tuple[float, int]:
    """:func:`epsilon`, trying qhull's options (``_EPSILON_QHULL``) from the ``first``-th
    on, and the index of the one that made the hull (the last when none did): a family of
    like grasps (one grasp's sampled objects) starts where its previous one succeeded, so
    a family whose hulls all need joggling does not first fail unjoggled each time."""
    return _hull_epsilon(contact_wrenches(contacts, edges), contacts.dim, first)


def _hull_epsilon(points: np.ndarray, dim: int, first: int) -> tuple[float, int]:
    """(epsilon, the option used) of wrench points, qhull's options tried from ``first``."""
    return _hull(points, dim, first)[:2]


def _hull(points: np.ndarray, dim: int, first: int):
    """:func:`_hull_epsilon` and the hull's facets (:class:`_Facets`; None: no hull, or
    one not about the origin)."""
    if len(points) <= dim:
        return 0.0, first, None
    for k in range(first, len(_EPSILON_QHULL)):
        try:
            hull = ConvexHull(points, qhull_options=_EPSILON_QHULL[k])
        except QhullError:
            continue
        radius = float(np.min(-hull.equations[:, -1]))
        if radius <= _EPSILON_FLOOR:
            return 0.0, k, None
        return radius, k, _Facets(hull.simplices, hull.equations[:, :-1], -hull.equations[:, -1])
    return 0.0, len(_EPSILON_QHULL) - 1, None


def least_epsilons(families, edges: int | None = None) -> list[list[float]]:
    """Families of grasps (each a list of :class:`Contacts` in order, as :func:`epsilon_from`
    takes them: a family's qhull option carried from one grasp to the next), each grasp's
    epsilon where it may be the least of all, NaN where it is certainly not below it: the
    least of the values is, to the bit, the least of every grasp's :func:`epsilon_from` in
    turn (the design search ranks a candidate by it).

    A grasp B is skipped when a bound puts it above the least found so far: when every
    wrench of a computed grasp A lies within d of one of B's, B's epsilon is at least A's
    less d (B's support function, its wrenches' largest product with a direction, is at
    least A's less d; the epsilon is its least over unit directions); or when A's hull's
    facets carried to B's wrenches bound it (:func:`_facet_bound`: wrenches that slide
    along the facets, as a pinched prism's do from one size to the next, blur the first
    bound, not this one). On the MLab Hand 14 hulls of 189. A skipped grasp that would have
    failed unjoggled would have started the family's next hulls joggled; where a value
    found unjoggled after such skips could be the least, those skipped are tried
    unjoggled, and on a failure the value is found again joggled, as in turn. Assumed: a
    hull qhull cannot make even joggled (taken as 0 in turn) is one of lower dimension,
    whose epsilon the bound gives as 0 too (never seen otherwise on the shipped hands)."""
    points = [[contact_wrenches(c, edges) for c in family] for family in families]
    dims = [[c.dim for c in family] for family in families]
    out = [[math.nan] * len(f) for f in families]
    state = [0] * len(families)  # the option each family's next hull starts from
    skipped: list[list[int]] = [[] for _ in families]  # skipped while starting unjoggled
    unsure: list[tuple[int, int]] = []  # found unjoggled after such a skip
    facets: list = [None] * len(families)  # each family's last hull's facets
    for f, family in enumerate(points):
        if family:
            out[f][0], state[f], facets[f] = _hull(family[0], dims[f][0], 0)
    least = min((row[0] for row in out if row), default=math.inf)
    for f in sorted((f for f in range(len(points)) if points[f]), key=lambda f: out[f][0]):
        ref = 0
        for i in range(1, len(points[f])):
            if least <= 0.0:  # no epsilon is below 0
                break
            above = least + _LEAST_TOL
            near = out[f][ref] - _hausdorff(points[f][ref], points[f][i])
            if near > above or _facet_bound(facets[f], points[f][i], above) > above:
                if state[f] == 0:
                    skipped[f].append(i)
                continue
            out[f][i], state[f], facets[f] = _hull(points[f][i], dims[f][i], state[f])
            if state[f] == 0 and skipped[f] and len(points[f][i]) > dims[f][i]:
                unsure.append((f, i))
            least, ref = min(least, out[f][i]), i
    for f, i in unsure:
        if out[f][i] > least + _LEAST_TOL:
            out[f][i] = math.nan  # not the least, and perhaps not its value in turn
        elif any(_hull_epsilon(points[f][j], dims[f][j], 0)[1] for j in skipped[f] if j < i):
            # a skipped hull that needs joggling started the family's next ones joggled
            out[f][i] = _hull_epsilon(points[f][i], dims[f][i], 1)[0]
    return out


@dataclass(frozen=True)
class _Facets:
    """A computed hull's facets: each one's vertices (indices of its wrench points), unit
    outward normal and distance from the origin (qhull's, of its own points: joggled ones
    under QJ)."""

    simplices: np.ndarray  # (F, D)
    normals: np.ndarray  # (F, D)
    offsets: np.ndarray  # (F,)


def _facet_bound(facets: _Facets | None, points: np.ndarray, above: float) -> float:
    """A lower bound on the epsilon of the wrench points ``points`` from the facets of a
    like grasp's hull (points of the same count, the same indices), or -inf: the bound
    where it is ``above`` or lower, else a value over ``above``.

    Each facet's simplex, its vertices moved in a straight line from the hull's points to
    these, stays beyond the distance beta of the origin (the least of its offset and
    these vertices' products with its normal, over its vertices: every point of the
    moving simplex has at least that product with the unit normal). When every facet's
    beta is positive, no simplex passes through the origin on the way: the moved facets
    still cover every direction from it (the degree of their map onto the sphere stays
    1), so these points' hull holds every point of those simplices' cones up to their
    simplices, and its epsilon is at least the least distance of a moved simplex from the
    origin: beta, or where that is not above ``above`` the distance of the simplex's
    hyperplane. Unlike the Hausdorff bound it is not blurred by wrenches sliding along
    their facets (a prism's palm corners, a little further out on the next size)."""
    if facets is None or len(points) <= int(facets.simplices.max()):
        return -math.inf
    beta = np.einsum("fd,fvd->fv", facets.normals, points[facets.simplices]).min(axis=1)
    beta = np.minimum(beta, facets.offsets)
    if not beta.min() > 0.0:
        return -math.inf
    low = np.flatnonzero(beta <= above)
    if len(low):
        beta[low] = np.maximum(beta[low], _plane_distances(points[facets.simplices[low]]))
    return float(beta.min())


def _plane_distances(simplices: np.ndarray) -> np.ndarray:
    """Each simplex's (S, D, D: D points) hyperplane's distance from the origin (0 where
    its points are affinely dependent or their hyperplane passes through the origin: no
    better bound)."""
    dim = simplices.shape[-1]
    size = np.prod(np.linalg.norm(simplices, axis=2), axis=1)
    ok = np.abs(np.linalg.det(simplices)) > _DEGENERATE_REL * size
    out = np.zeros(len(simplices))
    if ok.any():
        normal = np.linalg.solve(simplices[ok], np.ones((int(ok.sum()), dim, 1)))[..., 0]
        out[ok] = 1.0 / np.linalg.norm(normal, axis=1)
    return out


def _hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    """The largest distance from a point of ``a`` to its nearest in ``b`` (the directed
    Hausdorff distance: ``b``'s epsilon is at least ``a``'s less it)."""
    d2 = np.sum((a[:, None, :] - b[None, :, :]) ** 2, axis=-1)
    return float(np.sqrt(np.max(np.min(d2, axis=1))))


# qhull's options for the epsilon's hull, tried in turn: no facet merging first (measured
# on the MLab Hand's 189 grasps: 3.4x faster than qhull's default for 6-D, the same
# epsilon to 2e-16 where it succeeds), then joggled input (where unmerged facets meet a
# precision error: the fingertip grasps' symmetric cones; within 3e-10 of the default's)
_EPSILON_QHULL = ("Q0", "QJ")
# joggling moves the points by ~1e-11 of their size, opening a hull of lower dimension (a
# grasp that is not force-closed) to a sliver: an epsilon below this is that sliver
_EPSILON_FLOOR = 1e-8
# a bound must clear the least by this to skip a hull: above joggling's effect on an
# epsilon (within 1e-9 of the exact hull's, measured on the MLab Hand) and the floor
# (1e-8), below the gaps that decide which grasp is the least (1e-4 and more there)
_LEAST_TOL = 1e-6
# a simplex whose points' determinant is below this share of their norms' product is
# taken as flat (its hyperplane's distance not computed: the bound keeps its beta)
_DEGENERATE_REL = 1e-9
