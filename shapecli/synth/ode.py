"""The configuration ODE of a contact family (docs/conventions.md §2; thesis §4-§6).

For a family (p(l), n(l)) let t(l) be the configuration at which constraint l is met. The
shape point is alpha(l) = A(t(l))^-1 p(l) and

    d alpha / dl = R(t)^T ( p'(l) - t'(l) v(p(l), t) ).

Requiring d alpha/dl to be perpendicular to the propagated normal R(t)^T n(l) gives the
scalar ODE

    t'(l) = ( n . p'(l) ) / ( n . v(p(l), t) ),    t(0) = t_start,

integrated with ``scipy.integrate.solve_ivp`` (DOP853, rtol = ``ODE_RTOL``): exact, with no
vector-field approximation of the loci (contrast the thesis's §7.1 method). The solver never
integrates through a failure: a singular or wrong-way normal, a configuration leaving the
travel and a self-intersecting or cusped profile are reported as errors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.diagnostics import Diagnostic
from shapecli.errors import InfeasibleFamily, LeavesTravel, SelfIntersection
from shapecli.geometry.polyline import angle_between, segment_crossings
from shapecli.geometry.profile import ProfileCurve
from shapecli.geometry.se2 import apply, inverse_pose
from shapecli.mechanisms.base import Mechanism
from shapecli.targets.family import ContactFamily

__all__ = [
    "FamilySolution",
    "format_t",
    "integrate_configuration",
    "solve_family",
    "to_orbit_space",
]


@dataclass(frozen=True)
class FamilySolution:
    """One family's synthesised profile.

    Attributes
    ----------
    name : str
    l : (n,) float
        Family parameter of each sample.
    t : (n,) float
        Configuration at which each constraint is met (rad or length).
    points, normals : (n, 2) float
        The requested contact points and unit normals (workspace).
    shape, shape_normals : (n, 2) float
        The profile at t = 0 at the samples: alpha = A(t)^-1 p and R(t)^T n.
    profile_l : (m,) float
        Family parameter of the profile points: the samples plus the points inserted where
        the profile turns by more than ``PROFILE_MAX_TURN_DEG`` between samples.
    profile, profile_normals : (m, 2) float
        The profile at t = 0 at ``profile_l`` (from the ODE's dense output, so as exact as
        the samples): the polyline exported and checked.
    diagnostics : list of Diagnostic
        What the solver noted (the field method says it was used).
    """

    name: str
    l: NDArray[np.float64]
    t: NDArray[np.float64]
    points: NDArray[np.float64]
    normals: NDArray[np.float64]
    shape: NDArray[np.float64]
    shape_normals: NDArray[np.float64]
    profile_l: NDArray[np.float64]
    profile: NDArray[np.float64]
    profile_normals: NDArray[np.float64]
    diagnostics: list[Diagnostic] = field(default_factory=list)


# mechanisms whose travel may widen (``widen_travel``, :mod:`shapecli.design.travel`), and
# the hint a family that leaves the travel gets without it and with it
_WIDENING_MECHANISMS = ("revolute", "prismatic")
_WIDEN_HINT = {
    False: "widen the mechanism's travel or start the family elsewhere",
    True: "widen the mechanism's travel (or let it widen: widen_travel: true) or start the "
    "family elsewhere",
}


def format_t(mechanism: Mechanism, t: float) -> str:
    return f"{math.degrees(t):.6g} deg" if mechanism.angular else f"{t:.6g}"


def solve_family(
    mechanism: Mechanism, family: ContactFamily, t_start: float, size: float
) -> FamilySolution:
    """Integrate t(l) for one contact family and map it back to the t = 0 profile.

    Parameters
    ----------
    mechanism : Mechanism
    family : ContactFamily
    t_start : float
        Configuration at which the family's first sample is contacted (rad or length).
    size : float, task units
        The task's size (scales the velocity floor of the singularity test).

    Returns
    -------
    FamilySolution

    Raises
    ------
    InfeasibleFamily
        Normal perpendicular to the motion field (singular), normal on the wrong side
        (n . v < 0), or t leaving the travel; the sample and the reason are given.
    SelfIntersection
        The synthesised profile crosses itself.

    Notes
    -----
    docs/conventions.md §2; thesis §4.1 (propagation along orbits), §6.1 for the closed forms this
    reproduces.
    """
    sol = integrate_configuration(mechanism, family, t_start, size)
    name = family.name
    t = sol.y[0]
    shape, shape_normals = to_orbit_space(mechanism, family.points, family.normals, t)
    _check_no_cusp(mechanism, family, sol.sol)
    profile_l, profile, profile_normals = _dense_profile(mechanism, family, sol.sol)
    crossings = segment_crossings(profile, tol=tol.INTERSECT_TOL_REL * size)
    if crossings:
        i, j, point = crossings[0]
        sample_i, sample_j = np.searchsorted(family.l, profile_l[[i, j + 1]])
        raise SelfIntersection(
            name, int(sample_i), int(sample_j), (float(point[0]), float(point[1]))
        )
    return FamilySolution(
        name=name,
        l=family.l,
        t=t,
        points=family.points,
        normals=family.normals,
        shape=shape,
        shape_normals=shape_normals,
        profile_l=profile_l,
        profile=profile,
        profile_normals=profile_normals,
    )


def integrate_configuration(
    mechanism: Mechanism, family: ContactFamily, t_start: float, size: float
):
    """The ODE t'(l) = (n . p') / (n . v(p, t)), t(0) = t_start, solved over l in [0, 1]
    with every failure mode reported (docs/conventions.md §2): the scipy solution, with dense
    output.

    Planar and spatial families alike (points and normals of 2 or 3 components): the
    configuration at which each constraint is met does not depend on the dimension.

    Raises
    ------
    InfeasibleFamily
        Wrong-side or singular normal, a start on the travel's end moving out, the normal
        turning perpendicular to the motion field, or t leaving the travel.
    """
    from scipy.integrate import solve_ivp

    t_min, t_max = mechanism.travel
    span = t_max - t_min
    v_floor = tol.VELOCITY_FLOOR_REL * size / span
    name = family.name

    @lru_cache(maxsize=4)
    def field_at(l: float, t: float):
        """(n(l), v(p(l), t)): each step's rate and the singularity event ask at the same
        point."""
        return family.normal(l), mechanism.velocity(family.point(l), t)

    def normal_cos(l: float, t: float) -> float:
        n, v = field_at(l, t)
        return float(n @ v) / (math.hypot(*v) + v_floor)  # 2 or 3 components

    # The start must already be a proper contact: wrong side and singular are told apart.
    cos0 = normal_cos(0.0, t_start)
    speed0 = max(float(np.linalg.norm(mechanism.velocity(family.point(0.0), t_start))), v_floor)
    if cos0 < -tol.SINGULAR_COS:
        raise InfeasibleFamily(
            name,
            0,
            f"n . v < 0 at t = {format_t(mechanism, t_start)}: as t grows the effector "
            "moves away from the object there (the contact normal points against the motion)",
            "flip the normal (it is the effector's outward normal, pointing from the effector "
            "into the object) or reverse the mechanism's direction of travel",
        )
    if cos0 <= tol.SINGULAR_COS:
        raise InfeasibleFamily(
            name,
            0,
            "the contact normal is perpendicular to the motion field "
            f"(cos = {cos0:.2g} at t = {format_t(mechanism, t_start)}): the mechanism moves "
            "the effector along the requested tangent, so no shape can make this contact",
            "tilt the normal or move the contact away from the mechanism's centre",
        )

    def rate(l: float, t: float) -> float:
        n, v = field_at(l, t)
        return float(n @ family.tangent(l)) / float(n @ v)

    # Starting on a bound of the travel and moving out of it: stop before integrating
    # (solve_ivp cannot take a zero-length first step to the event).
    edge = tol.TRAVEL_EDGE_REL * span
    rate0 = rate(0.0, t_start)
    if (t_start - t_min <= edge and rate0 < 0) or (t_max - t_start <= edge and rate0 > 0):
        bound = t_min if rate0 < 0 else t_max
        raise LeavesTravel(
            name,
            0,
            f"the family starts on the end of the travel ({format_t(mechanism, bound)}) "
            "and its next contacts need configurations beyond it",
            _WIDEN_HINT[mechanism.kind in _WIDENING_MECHANISMS],
        )

    def rhs(l, y):
        return [rate(l, y[0])]

    def singular(l, y):
        return normal_cos(l, y[0]) - tol.SINGULAR_COS

    def below(l, y):
        return y[0] - t_min

    def above(l, y):
        return t_max - y[0]

    for event in (singular, below, above):
        event.terminal = True
        event.direction = -1

    options = dict(
        method="DOP853",
        t_eval=family.l,
        events=(singular, below, above),
        rtol=tol.ODE_RTOL,
        atol=tol.ODE_ATOL_REL * size / speed0,
    )
    try:
        sol = solve_ivp(rhs, (0.0, 1.0), [t_start], dense_output=True, **options)
    except ValueError:
        # scipy cannot build the dense output when a terminal event ends the very first
        # step (it repeats the event's l); that run is a failure we report below anyway.
        sol = solve_ivp(rhs, (0.0, 1.0), [t_start], dense_output=False, **options)
        if sol.status != 1:
            raise
    if sol.status == 1:  # a terminal event fired before l = 1
        which = next(k for k, ev in enumerate(sol.t_events) if ev.size)
        l_stop = float(sol.t_events[which][0])
        t_stop = float(sol.y_events[which][0][0])
        sample = int(np.searchsorted(family.l, l_stop))
        where = f"at l = {l_stop:.4g} (t = {format_t(mechanism, t_stop)})"
        if which == 0:
            raise InfeasibleFamily(
                name,
                sample,
                f"the contact normal turns perpendicular to the motion field {where}: the "
                "mechanism would have to slide along the requested tangent (t' grows without "
                "bound), so the family cannot be completed",
                "shorten the family before this sample or change its normals",
            )
        bound = t_min if which == 1 else t_max
        raise LeavesTravel(
            name,
            sample,
            f"the configuration leaves the travel {where}; the travel ends at "
            f"{format_t(mechanism, bound)}",
            _WIDEN_HINT[mechanism.kind in _WIDENING_MECHANISMS],
        )
    if sol.status != 0 or sol.y.shape[1] != family.l.size:
        raise InfeasibleFamily(name, int(sol.y.shape[1]), f"integration failed: {sol.message}")

    return sol


def _dense_profile(mechanism: Mechanism, family: ContactFamily, t_of_l):
    """The profile at the samples, densified until it represents the exact shape.

    The points are the samples, then every interval halved (t from the ODE's dense output,
    so the new points are as exact as the samples), round after round, until

    1. the normal turns by at most ``PROFILE_MAX_TURN_DEG`` between consecutive points, and
    2. the profile curve through the points (:class:`~shapecli.geometry.profile.ProfileCurve`, the
       representation every consumer of the design uses) has, at every point, the exact
       normal to within ``PROFILE_FIT_DEG``.

    Refinement is uniform: halving only the flagged intervals grades the spacing, and the
    spline's error at the grading then stalls the refinement (measured: a 10-sample family
    stuck at 1.1e-6 deg adaptively, 8e-9 deg uniformly at 640 points). It stops early after
    ``PROFILE_MAX_ROUNDS`` rounds, at ``PROFILE_MAX_POINTS`` points, or when two rounds in a
    row bring no improvement (round-off in the points, ~1e-15 of their coordinates, then
    dominates the curve's tangent); it returns the best round. Whatever error remains is
    measured and reported by the verifier, not hidden.
    """
    l = family.l
    max_turn = math.radians(tol.PROFILE_MAX_TURN_DEG)
    max_fit = math.radians(tol.PROFILE_FIT_DEG)
    best, best_misfit, stalled = None, math.inf, 0
    for _ in range(tol.PROFILE_MAX_ROUNDS):
        t = t_of_l(l)[0]
        profile, normals = to_orbit_space(mechanism, family.point(l), family.normal(l), t)
        turn = float(angle_between(normals[:-1], normals[1:]).max())
        misfit = float(ProfileCurve(profile, normals).knot_normal_error(normals).max())
        if turn <= max_turn and misfit <= max_fit:
            return l, profile, normals
        if turn <= max_turn:
            if misfit < best_misfit:
                best, best_misfit, stalled = (l, profile, normals), misfit, 0
            else:
                stalled += 1
            if stalled >= 2:
                break
        if 2 * l.size - 1 > tol.PROFILE_MAX_POINTS:
            break
        l = np.sort(np.concatenate([l, 0.5 * (l[:-1] + l[1:])]))
    return best if best is not None else (l, profile, normals)


def to_orbit_space(
    mechanism: Mechanism, points: NDArray, normals: NDArray, t: NDArray
) -> tuple[NDArray, NDArray]:
    """Propagate each (p_k, n_k) to t = 0 along its own orbit at its own t_k (Def. 7);
    planar (k, 2) or spatial (k, 3)."""
    T_effector_world = inverse_pose(mechanism.pose(t))
    d = points.shape[-1]
    shape = apply(T_effector_world, points)
    shape_normals = np.einsum("kij,kj->ki", T_effector_world[:, :d, :d], normals)
    return shape, shape_normals


def _check_no_cusp(mechanism: Mechanism, family: ContactFamily, t_of_l) -> None:
    """Report a profile that stops or turns back: a cusp, no smooth shape (docs/conventions.md §2).

    In the workspace the profile moves at w = p' - t' v, which is perpendicular to n by the
    ODE, so w = sigma J^T n with a signed speed sigma. Where the contact points move along
    the mechanism's motion (p' parallel to v) sigma passes through zero: one effector
    point would make a run of contacts and the profile folds back on itself at a cusp. We
    require sigma to keep its sign and |sigma| >= ``CUSP_SPEED_REL`` |p'|, checked on
    ``CUSP_CHECK_DENSITY`` points per sample interval.
    """
    n_check = tol.CUSP_CHECK_DENSITY * (family.l.size - 1) + 1
    l = np.linspace(0.0, 1.0, n_check)
    t = t_of_l(l)[0]
    p, dp, n = family.point(l), family.tangent(l), family.normal(l)
    v = mechanism.velocity(p, t)
    rate = np.sum(n * dp, axis=1) / np.sum(n * v, axis=1)
    w = dp - rate[:, None] * v
    sigma = (w[:, 0] * n[:, 1] - w[:, 1] * n[:, 0]) / np.linalg.norm(dp, axis=1)
    flips = np.flatnonzero(np.sign(sigma[1:]) != np.sign(sigma[:-1]))
    slow = np.flatnonzero(np.abs(sigma) < tol.CUSP_SPEED_REL)
    bad = np.concatenate([flips, slow])
    if bad.size:
        k = int(bad.min())
        raise InfeasibleFamily(
            family.name,
            int(np.searchsorted(family.l, l[k])),
            "the contact points move along the mechanism's motion orbit there (the profile's "
            f"speed drops to {abs(sigma[k]):.2g} of theirs"
            + (" and turns back" if k in set(flips.tolist()) else "")
            + "), so one effector point would make these contacts and the profile has a cusp "
            "instead of a smooth curve",
            "let the contact line cross the motion more steeply, or start the family elsewhere",
        )
