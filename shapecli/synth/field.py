"""The thesis's own solver: loci -> vector field -> integral curve (thesis §6, §7.1).

Kept beside the exact ODE solver (:mod:`shapecli.synth.planar`) so that both can be
compared on the same task (``shapecli synth --method field``, ``make bench``):

1. each of up to ``FIELD_CONSTRAINTS`` constraints of a family is propagated to t = 0 at
   ``FIELD_CONFIGS`` configurations over the travel: the discretised loci, scattered points
   of orbit space each carrying a propagated normal, its constraint's l and its t (§4.2);
2. the normals (and l, t) are interpolated between the scattered points -- a thin-plate
   RBF on the nearest ``FIELD_NEIGHBORS`` points, or piecewise-linear on a Delaunay
   triangulation -- giving the vector field F of tangents J^T n (§6, Fig. 16b). Normals are
   oriented (the effector's outward side), so a tangent has no sign ambiguity; the curve's
   direction is the one along which the interpolated l grows;
3. the integral curve of F from the first contact's point at the start configuration is
   traced until l reaches 1 (§6, Theorem 1) and sampled where l takes each sample's value.

Where loci of different constraints cross near the curve with directions that disagree,
the field is not defined (§7.1): the solver says so, with the constraints and the point.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.diagnostics import warning
from shapecli.errors import ConflictingLoci, InfeasibleFamily
from shapecli.geometry.polyline import angle_between, segment_parameters
from shapecli.geometry.se2 import J, apply, inverse_pose
from shapecli.mechanisms.base import Mechanism
from shapecli.synth.ode import FamilySolution
from shapecli.targets.family import ContactFamily, locus

__all__ = ["INTERPOLATIONS", "solve_family"]

INTERPOLATIONS = ("rbf", "linear")


def _field(mechanism: Mechanism, family: ContactFamily, interpolation: str):
    """Scattered loci samples and an interpolant of (n_x, n_y, l, t) over orbit space."""
    k = min(tol.FIELD_CONSTRAINTS, family.l.size)
    # The loci are sampled slightly beyond the family's ends (its splines extend smoothly),
    # so that the curve meets the first and last loci inside the field, not on its edge.
    margin = tol.FIELD_END_MARGIN
    l = np.linspace(-margin, 1.0 + margin, k)
    ts = np.linspace(*mechanism.travel, tol.FIELD_CONFIGS)
    q, n0 = locus(mechanism, family.point(l), family.normal(l), ts)
    X = q.reshape(-1, 2)
    values = np.column_stack(
        [
            n0.reshape(-1, 2),
            np.repeat(l, ts.size),
            np.tile(ts, l.size),
        ]
    )
    # which constraint (nearest sample of the family) each scattered point belongs to
    owner = np.repeat(np.clip(np.rint(l * (family.l.size - 1)), 0, family.l.size - 1), ts.size)
    owner = owner.astype(int)
    if interpolation == "rbf":
        from scipy.interpolate import RBFInterpolator

        interp = RBFInterpolator(
            X, values, kernel="thin_plate_spline", neighbors=tol.FIELD_NEIGHBORS
        )
    else:
        from scipy.interpolate import LinearNDInterpolator

        interp = LinearNDInterpolator(X, values)
    return X, values, owner, interp


def solve_family(
    mechanism: Mechanism,
    family: ContactFamily,
    t_start: float,
    size: float,
    interpolation: str = "rbf",
) -> FamilySolution:
    """Trace the integral curve of the loci's vector field for one family (thesis §7.1).

    Raises
    ------
    InfeasibleFamily
        The curve leaves the sampled loci (the field is undefined there) before meeting the
        last constraint's locus, or l does not grow along it.
    ConflictingLoci
        Loci of different constraints cross near the curve with different directions.
    """
    from scipy.integrate import solve_ivp
    from scipy.spatial import cKDTree

    X, values, owner, interp = _field(mechanism, family, interpolation)
    tree = cKDTree(X)
    spacing = float(np.median(tree.query(X, k=2)[0][:, 1]))
    reach = tol.FIELD_REACH * spacing
    name = family.name

    def sample(points: NDArray) -> NDArray:
        out = np.atleast_2d(interp(np.atleast_2d(points)))
        if not np.all(np.isfinite(out)):
            raise _OutsideField(np.atleast_2d(points)[0])
        return out

    alpha0 = apply(inverse_pose(mechanism.pose(t_start)), family.points[0])
    n_start = sample(alpha0)[0, :2]
    tangent0 = n_start @ J  # J^T n: the tangent with the normal on its right... either way
    h = tol.FIELD_DIFF_STEP_REL * spacing
    sign = (
        1.0 if sample(alpha0 + h * tangent0)[0, 2] >= sample(alpha0 - h * tangent0)[0, 2] else -1.0
    )

    def rhs(s, a):
        v = sample(a)[0]
        tangent = sign * (v[:2] @ J)
        return tangent / np.linalg.norm(tangent)

    # Trace a little past the last contact's locus so that its crossing lies on the curve.
    l_end = 1.0 + 0.5 * tol.FIELD_END_MARGIN

    def reached_end(s, a):
        return sample(a)[0, 2] - l_end

    def left_field(s, a):
        return reach - tree.query(a)[0]

    reached_end.terminal, reached_end.direction = True, 1
    left_field.terminal, left_field.direction = True, -1
    length_bound = 10.0 * float(np.max(np.ptp(X, axis=0)))
    try:
        sol = solve_ivp(
            rhs,
            (0.0, length_bound),
            alpha0,
            method="RK45",
            dense_output=True,
            events=(reached_end, left_field),
            rtol=tol.FIELD_RTOL,
            atol=tol.FIELD_RTOL * size,
            max_step=spacing,
        )
        where = sol.y[:, -1]
        failed = sol.status != 1 or sol.t_events[0].size == 0
    except _OutsideField as e:
        where, failed = e.point, True
    if failed:
        raise InfeasibleFamily(
            name,
            int(
                tree.query(where)[1]
                // tol.FIELD_CONFIGS
                * (family.l.size - 1)
                // max(tol.FIELD_CONSTRAINTS - 1, 1)
            ),
            f"the integral curve leaves the sampled loci near ({where[0]:.4g}, {where[1]:.4g}) "
            "before meeting the last contact's locus: the vector field is not defined there",
            "use --method exact, which needs no field",
        )
    s_end = float(sol.t_events[0][0])
    s_fine = np.linspace(0.0, s_end, max(8 * family.l.size, 400))
    curve = sol.sol(s_fine).T
    fields = sample(curve)
    l_curve = fields[:, 2]
    if np.any(np.diff(l_curve) <= 0):
        bad = int(np.flatnonzero(np.diff(l_curve) <= 0)[0])
        raise InfeasibleFamily(
            name,
            int(np.searchsorted(family.l, np.clip(l_curve[bad], 0, 1))),
            "the family parameter l does not grow along the integral curve: it runs along a "
            "locus instead of across the loci",
            "use --method exact",
        )
    _check_conflicts(name, tree, X, values, owner, curve, reach)
    # the samples: where the curve crosses each constraint's locus (l = l_k)
    s_k = np.interp(family.l, l_curve, s_fine)
    shape = sol.sol(s_k).T
    at_samples = sample(shape)
    shape_normals = at_samples[:, :2] / np.linalg.norm(at_samples[:, :2], axis=1, keepdims=True)
    profile_normals = fields[:, :2] / np.linalg.norm(fields[:, :2], axis=1, keepdims=True)
    return FamilySolution(
        name=name,
        l=family.l,
        t=at_samples[:, 3],
        points=family.points,
        normals=family.normals,
        shape=shape,
        shape_normals=shape_normals,
        profile_l=l_curve,
        profile=curve,
        profile_normals=profile_normals,
        diagnostics=[
            warning(
                "family",
                name,
                f"solved by the thesis's vector-field method ({interpolation}); "
                "the exact method is more accurate",
            )
        ],
    )


class _OutsideField(Exception):
    """The interpolant is undefined at a point (outside the loci's triangulation)."""

    def __init__(self, point):
        super().__init__("outside the field")
        self.point = point


def _check_conflicts(name, tree, X, values, owner, curve, reach) -> None:
    """Loci of different constraints that cross near the curve with directions that
    disagree (thesis §7.1): there the loci do not define one vector field."""
    from scipy.spatial import cKDTree

    limit = math.radians(tol.FIELD_CONFLICT_DEG)
    # locus segments (consecutive configurations of one constraint) near the curve
    near = cKDTree(curve).query(X)[0] <= reach
    same_locus = owner[:-1] == owner[1:]
    seg = np.flatnonzero(same_locus & near[:-1] & near[1:])
    if seg.size < 2:
        return
    a0, a1 = X[seg], X[seg + 1]
    mid_tree = cKDTree(0.5 * (a0 + a1))
    radius = float(np.linalg.norm(a1 - a0, axis=1).max())
    pairs = mid_tree.query_pairs(r=radius, output_type="ndarray")
    if pairs.size == 0:
        return
    i, j = pairs[:, 0], pairs[:, 1]
    keep = owner[seg[i]] != owner[seg[j]]
    i, j = i[keep], j[keep]
    p, r = a0[i], a1[i] - a0[i]
    u, w, rxd = segment_parameters(p, r, a0[j], a1[j] - a0[j])
    cross = (rxd != 0) & (u >= 0) & (u <= 1) & (w >= 0) & (w <= 1)
    angles = angle_between(values[seg[i], :2], values[seg[j], :2])
    bad = np.flatnonzero(cross & (angles > limit))
    if bad.size:
        k = int(bad[np.argmax(angles[bad])])
        point = p[k] + u[k] * r[k]
        raise ConflictingLoci(
            name,
            int(owner[seg[i[k]]]),
            int(owner[seg[j[k]]]),
            (float(point[0]), float(point[1])),
            math.degrees(float(angles[k])),
        )
