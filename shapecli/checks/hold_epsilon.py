"""The grasp's Ferrari-Canny quality epsilon (Ferrari & Canny 1992, the L1 version; thesis
§9.2's force question): how large a disturbance wrench, in any direction, the contacts can
resist with unit total normal force; 0 when the grasp is not force-closed."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from shapecli.checks.hold_contacts import Contacts, contact_wrenches

__all__ = ["epsilon", "epsilon_from"]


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
    points = contact_wrenches(contacts, edges)
    if len(points) <= contacts.dim:
        return 0.0, first
    for k in range(first, len(_EPSILON_QHULL)):
        try:
            hull = ConvexHull(points, qhull_options=_EPSILON_QHULL[k])
        except QhullError:
            continue
        radius = float(np.min(-hull.equations[:, -1]))
        return (radius if radius > _EPSILON_FLOOR else 0.0), k
    return 0.0, len(_EPSILON_QHULL) - 1


# qhull's options for the epsilon's hull, tried in turn: no facet merging first (measured
# on the MLab Hand's 189 grasps: 3.4x faster than qhull's default for 6-D, the same
# epsilon to 2e-16 where it succeeds), then joggled input (where unmerged facets meet a
# precision error: the fingertip grasps' symmetric cones; within 3e-10 of the default's)
_EPSILON_QHULL = ("Q0", "QJ")
# joggling moves the points by ~1e-11 of their size, opening a hull of lower dimension (a
# grasp that is not force-closed) to a sliver: an epsilon below this is that sliver
_EPSILON_FLOOR = 1e-8
