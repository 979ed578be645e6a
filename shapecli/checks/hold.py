"""Holding analysis: whether contact forces inside their friction cones, each no larger
than its finger can push, balance a load on the object (thesis §9.2: "being able to
produce a given contact normal does not mean the effector will be able to exert enough
force"; friction cones in place of imposed normals).

Pure functions on a set of :class:`Contacts` (points, inward unit normals, friction, each
contact's largest normal force; the caller computes that from the finger's joint torque
and Jacobian, and leaves it infinite for a palm) and load wrenches (the external force
on the object and its torque about the object's reference point, its centroid):

- :func:`load_margin`: the largest factor s for which s x the load is balanced (one LP),
  and :func:`holds`: s >= 1;
- :func:`force_scale_needed`: the least factor on every finger's force bound that holds
  the load, 1/s exactly (the problem is homogeneous in the forces);
- :func:`friction_needed`: the least friction coefficient (given to every contact) that
  holds the load: a safeguarded false position on the load factor, one LP a step (the
  least mu is not an LP: the cone's bound mu f_n is bilinear);
- :func:`hold_loads`: all three for many loads at once (their LPs share one HiGHS call a
  step), and :func:`gravity_loads`, :func:`push_loads`: the physics check's six gravity
  directions and four pushes;
- :func:`epsilon`: the grasp's Ferrari-Canny quality (Ferrari & Canny 1992, the L1
  version): the radius of the largest ball about the origin inside the convex hull of the
  contacts' unit-normal-force cone-edge wrenches, 0 when the grasp is not force-closed.

A spatial contact's circular cone |f_t| <= mu f_n is the pyramid of ``HOLD_CONE_EDGES``
edges inscribed in it (within 0.86 % of the circle's reach, exact along its frame's axes:
:func:`contact_frames`); a planar one's (``planar=True``: wrenches (fx, fy, mz), contacts
in z = 0) is exact with its two edges. Torques are measured about ``Contacts.centre`` and
scaled by ``Contacts.length`` (the contacts' largest distance from it unless given: a
disk's or sphere's radius) wherever forces and torques are compared. The contacts and
their cones are :mod:`shapecli.checks.hold_contacts`', the epsilon
:mod:`shapecli.checks.hold_epsilon`'s (named here too, for the callers).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.optimize import linprog

from shapecli import tolerances as tol
from shapecli.checks.hold_contacts import (
    Contacts,
    Joints,
    as_3d,
    cone_edges,
    contact_frames,
    contact_wrenches,
)
from shapecli.checks.hold_epsilon import epsilon
from shapecli.checks.loads import gravity_loads, push_loads

__all__ = [
    "Contacts",
    "Hold",
    "Joints",
    "cone_edges",
    "contact_frames",
    "contact_wrenches",
    "epsilon",
    "force_scale_needed",
    "friction_needed",
    "gravity_loads",
    "hold_loads",
    "holds",
    "load_margin",
    "push_loads",
    "hold_loads_many",
]


@dataclass(frozen=True)
class Hold:
    """One load's holding analysis (thesis §9.2): ``held`` (``margin`` >= 1 within
    ``HOLD_LOAD_REL``), ``margin`` (the largest factor the load can be scaled by and still
    be balanced: how much it could grow; ``inf`` past ``HOLD_MARGIN_CAP``),
    ``force_needed`` (the least factor on every finger's force bound that holds it,
    1/margin), ``friction_needed`` (the least mu, given to every contact, that holds it;
    ``inf`` when even ``HOLD_FRICTION_MAX`` does not)."""

    load: str
    held: bool
    margin: float
    force_needed: float
    friction_needed: float

    def to_dict(self) -> dict:
        def f(x):
            return float(x) if math.isfinite(x) else None

        return {
            "load": self.load,
            "held": self.held,
            "margin": f(self.margin),
            "force_needed": f(self.force_needed),
            "friction_needed": f(self.friction_needed),
        }


def _load_rows(contacts: Contacts, loads) -> np.ndarray:
    """Load wrenches (L, 6) (force, torque about the centre) as the LPs' rows (L, D):
    torque over the length; planar: (fx, fy, mz), which must be the whole load (a planar
    load may also be given as (fx, fy, mz))."""
    loads = np.atleast_2d(np.asarray(loads, dtype=float))
    if contacts.planar and loads.shape[1] == 3:
        loads = np.hstack([loads[:, :2], np.zeros((len(loads), 3)), loads[:, 2:]])
    if loads.shape[1] != 6:
        raise ValueError(f"a load is a wrench (fx, fy, fz, mx, my, mz), got shape {loads.shape}")
    rows = np.hstack([loads[:, :3], loads[:, 3:] / contacts.length])
    if not contacts.planar:
        return rows
    if np.any(np.abs(rows[:, [2, 3, 4]]) > 0):
        raise ValueError("a planar analysis takes loads in its plane (fz = mx = my = 0)")
    return rows[:, [0, 1, 5]]


def _margins(contacts: Contacts, rows: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """The largest load factor s_b for each load row b (B, D) with friction mu (B, k): the
    LP max s s.t. sum_ij a_ij w_ij(mu) + s load = 0, a >= 0, sum_j a_ij <= F_i,
    0 <= s <= HOLD_MARGIN_CAP (:func:`_part`, :func:`_solve`). ``inf`` where s reaches the
    cap."""
    return _solve([_part(contacts, rows, mu)])[0]


def _part(contacts: Contacts, rows: np.ndarray, mu: np.ndarray) -> _Part:
    """The LP of :func:`_margins`, the B loads as its blocks."""
    normal, tangential = contacts._basis
    k, m, d = tangential.shape
    b = len(rows)
    columns = normal[None, :, None] + mu[:, :, None, None] * tangential[None]  # (B, k, m, D)
    block = np.concatenate([columns.reshape(b, k * m, d), rows[:, None]], axis=1)  # (B, V, D)
    v = k * m + 1
    row = np.arange(b)[:, None, None] * d + np.arange(d)[None, None, :]
    col = np.arange(b)[:, None, None] * v + np.arange(v)[None, :, None]
    row, col = np.broadcast_to(row, block.shape), np.broadcast_to(col, block.shape)
    keep = block != 0
    a_eq = sp.csc_array((block[keep], (row[keep], col[keep])), shape=(b * d, b * v))
    bounded = np.flatnonzero(np.isfinite(contacts.max_force))
    a_ub = b_ub = None
    if len(bounded):
        nb = len(bounded)
        ub_row = np.arange(b * nb).repeat(m)
        ub_col = (
            np.arange(b)[:, None, None] * v + bounded[None, :, None] * m + np.arange(m)[None, None]
        ).ravel()
        a_ub = sp.csc_array((np.ones(len(ub_row)), (ub_row, ub_col)), shape=(b * nb, b * v))
        b_ub = np.tile(contacts.max_force[bounded], b)
    b_eq = np.zeros(b * d)
    if contacts.joints is not None:
        a_eq, b_eq, a_ub, b_ub, v = _with_joints(contacts, columns, a_eq, b_eq, a_ub, b_ub, v)
    return _Part(a_eq, b_eq, a_ub, b_ub, v, k * m, b)


@dataclass(frozen=True)
class _Part:
    """One set of contacts' load-factor LP, ``loads`` blocks of ``v`` variables each (s the
    ``s_at``-th of a block): its equalities and inequalities, stacked block-diagonally with
    other parts' to be solved in one HiGHS call (:func:`_solve`)."""

    a_eq: object
    b_eq: np.ndarray
    a_ub: object
    b_ub: np.ndarray | None
    v: int
    s_at: int
    loads: int


def _solve(parts: list[_Part]) -> list[np.ndarray]:
    """Each part's load factors (its ``loads``,), all parts' LPs as the blocks of one HiGHS
    LP (they share no variable: maximising the sum maximises each s); ``inf`` where s
    reaches HOLD_MARGIN_CAP. Where HiGHS stalls (a badly scaled block), it is asked again
    with presolve, then part by part, then load by load (a lone load it still cannot solve
    is reported not held, margin 0: never a crash)."""
    n = [p.v * p.loads for p in parts]
    offsets = np.concatenate([[0], np.cumsum(n)])
    cost = np.zeros(offsets[-1])
    upper = np.full(offsets[-1], np.inf)
    at = []
    for p, o in zip(parts, offsets, strict=False):
        idx = o + p.s_at + p.v * np.arange(p.loads)
        cost[idx], upper[idx] = -1.0, tol.HOLD_MARGIN_CAP
        at.append(idx)
    empty = [sp.csc_array((0, p.v * p.loads)) for p in parts]
    a_ub = sp.block_diag(
        [p.a_ub if p.a_ub is not None else e for p, e in zip(parts, empty, strict=True)],
        format="csc",
    )
    b_ub = np.concatenate([p.b_ub if p.b_ub is not None else [] for p in parts])
    problem = {
        "A_ub": a_ub if a_ub.shape[0] else None,
        "b_ub": b_ub if a_ub.shape[0] else None,
        "A_eq": sp.block_diag([p.a_eq for p in parts], format="csc"),
        "b_eq": np.concatenate([p.b_eq for p in parts]),
        "bounds": np.stack([np.zeros(offsets[-1]), upper], axis=1),
        "method": "highs",
    }
    options = {
        "primal_feasibility_tolerance": tol.HOLD_LP_TOL,
        "dual_feasibility_tolerance": tol.HOLD_LP_TOL,
        "presolve": False,  # measured: 4.5 -> 3.2 ms for 10 loads on 3 fingers
    }
    result = linprog(cost, options=options, **problem)
    if result.status != 0:  # HiGHS without presolve can stall on a badly scaled block
        result = linprog(cost, options={**options, "presolve": True}, **problem)
    if result.status != 0:  # a = 0, s = 0 is feasible and s is capped: only HiGHS can fail
        if len(parts) > 1:
            return [_solve([p])[0] for p in parts]
        (p,) = parts
        if p.loads > 1:
            return [np.concatenate([_solve([_one_load(p, i)])[0] for i in range(p.loads)])]
        return [np.array([0.0])]
    cap = tol.HOLD_MARGIN_CAP * (1.0 - tol.HOLD_LOAD_REL)
    return [np.where(result.x[i] >= cap, np.inf, result.x[i]) for i in at]


def _one_load(p: _Part, i: int) -> _Part:
    """Block i of a part on its own."""
    rows_eq = p.a_eq.shape[0] // p.loads
    cols = slice(i * p.v, (i + 1) * p.v)
    a_eq = p.a_eq[i * rows_eq : (i + 1) * rows_eq][:, cols]
    a_ub = b_ub = None
    if p.a_ub is not None:
        rows_ub = p.a_ub.shape[0] // p.loads
        a_ub = p.a_ub[i * rows_ub : (i + 1) * rows_ub][:, cols]
        b_ub = p.b_ub[i * rows_ub : (i + 1) * rows_ub]
    return _Part(a_eq, p.b_eq[i * rows_eq : (i + 1) * rows_eq], a_ub, b_ub, p.v, p.s_at, 1)


def _with_joints(contacts: Contacts, columns, a_eq, b_eq, a_ub, b_ub, v: int):
    """The LP of :func:`_margins` with each block's joint torques tau_j (J more variables
    after s, >= 0): the fingers' moment balances sum_ie a_ie ((p_i - o_j) x e_ie) . a_j -
    tau_j = 0 (J more equalities a block) and the motor's sum_j tau_j <= torque (one more
    inequality a block). ``columns`` (B, k, m, D): the edges' wrenches, whose first entries
    are the edges' forces. Returns the grown (a_eq, b_eq, a_ub, b_ub, v)."""
    joints = contacts.joints
    b, k, m, _ = columns.shape
    n_j = len(joints.points)
    force = columns[..., :3]
    if contacts.planar:  # (fx, fy, mz / L): the force in the plane
        force = np.concatenate([columns[..., :2], np.zeros(columns.shape[:-1] + (1,))], -1)
    moment = np.zeros((b, n_j, k, m))
    jac = None if joints.jacobians is None else as_3d(joints.jacobians)
    for j in range(n_j):
        mine = np.flatnonzero(joints.finger == j)
        if jac is not None:
            moment[:, j, mine] = np.einsum("bkmd,kd->bkm", force[:, mine], jac[mine])
            continue
        arm = (contacts.points[mine] - joints.points[j])[None, :, None, :]
        moment[:, j, mine] = np.cross(arm, force[:, mine]) @ joints.axes[j]
    v2 = v + n_j

    def widened(matrix):  # a block's columns moved to the grown layout
        coo = matrix.tocoo()
        return coo.row, (coo.col // v) * v2 + coo.col % v, coo.data

    base = a_eq.shape[0]
    blk, j, cell = np.nonzero(moment.reshape(b, n_j, k * m))
    rows = base + blk * n_j + j
    cols = blk * v2 + cell
    taus = np.arange(b * n_j)
    r0, c0, d0 = widened(a_eq)
    a_eq = sp.csc_array(
        (
            np.concatenate([d0, moment.reshape(b, n_j, k * m)[blk, j, cell], -np.ones(b * n_j)]),
            (
                np.concatenate([r0, rows, base + taus]),
                np.concatenate([c0, cols, (taus // n_j) * v2 + v + taus % n_j]),
            ),
        ),
        shape=(base + b * n_j, b * v2),
    )
    b_eq = np.concatenate([b_eq, np.zeros(b * n_j)])
    motor_rows = taus // n_j
    motor_cols = (taus // n_j) * v2 + v + taus % n_j
    ub_base = 0 if a_ub is None else a_ub.shape[0]
    parts = ([], [], []) if a_ub is None else widened(a_ub)
    a_ub = sp.csc_array(
        (
            np.concatenate([parts[2], np.ones(b * n_j)]),
            (
                np.concatenate([parts[0], ub_base + motor_rows]).astype(np.int64),
                np.concatenate([parts[1], motor_cols]).astype(np.int64),
            ),
        ),
        shape=(ub_base + b, b * v2),
    )
    b_ub = np.concatenate([[] if b_ub is None else b_ub, np.full(b, joints.torque)])
    return a_eq, b_eq, a_ub, b_ub, v2


def _held(s: np.ndarray) -> np.ndarray:
    return s >= 1.0 - tol.HOLD_LOAD_REL


def load_margin(contacts: Contacts, load) -> float:
    """The largest factor s for which s x ``load`` (a wrench: force, torque about the
    centre) is balanced by contact forces in their cones within their bounds (thesis
    §9.2); ``inf`` when no bound limits it (``HOLD_MARGIN_CAP``)."""
    rows = _load_rows(contacts, load)
    return float(_margins(contacts, rows, contacts.friction[None])[0])


def holds(contacts: Contacts, load) -> bool:
    """Whether forces in the contacts' friction cones, each within its bound, balance
    ``load`` (thesis §9.2): the LP's load factor is at least 1."""
    return bool(_held(np.array([load_margin(contacts, load)]))[0])


def force_scale_needed(contacts: Contacts, load) -> float:
    """The least factor on every contact's force bound for which ``load`` is held at the
    contacts' friction: 1 / :func:`load_margin` (scaling the bounds scales the feasible
    forces); 0 when the unbounded contacts alone hold it, ``inf`` when nothing does."""
    s = load_margin(contacts, load)
    return 0.0 if math.isinf(s) else (math.inf if s == 0 else 1.0 / s)


def _searched(contacts: Contacts, rows: np.ndarray, friction: bool):
    """The load factors at the contacts' friction (L,) and, with ``friction``, each load's
    least friction (L,) (else ``nan``): the load factors at mu = 0 and HOLD_FRICTION_MAX
    come from the same LP as the first, and so does a third bracket point, the contacts'
    own mu, when they share one."""
    n, k = len(rows), len(contacts.points)
    given = np.broadcast_to(contacts.friction, (n, k))
    if not friction:
        return _margins(contacts, rows, given), np.full(n, np.nan)
    ends = np.repeat([0.0, tol.HOLD_FRICTION_MAX], n)[:, None] * np.ones(k)
    s = _margins(contacts, np.vstack([rows, rows, rows]), np.vstack([given, ends]))
    s_given, s_lo, s_hi = s[:n], s[n : 2 * n], s[2 * n :]
    mu = float(contacts.friction[0])
    shared = bool(np.all(contacts.friction == mu)) and 0.0 < mu < tol.HOLD_FRICTION_MAX
    return s_given, _friction_needed(contacts, rows, s_lo, s_hi, (mu, s_given) if shared else None)


def _friction_needed(contacts, rows, s_lo, s_hi, middle=None) -> np.ndarray:
    """The least mu (every contact's) holding each load row (L, D), to HOLD_FRICTION_TOL,
    from the load factors s_lo at mu = 0 and s_hi at HOLD_FRICTION_MAX (and ``middle``: a
    mu and the load factors there, narrowing the bracket first): false position on the
    load factor s(mu) - 1 (monotone in mu: the cones grow; linear in mu where one set of
    contacts and edges binds, so the secant is exact there), Illinois-weighted, bisecting
    while the held end's factor is unbounded or over 1000 (its secant would crawl); every
    load's step in one LP."""
    n, k = len(rows), len(contacts.points)
    out = np.where(_held(s_lo), 0.0, np.where(_held(s_hi), np.nan, np.inf))
    lo, hi = np.zeros(n), np.full(n, tol.HOLD_FRICTION_MAX)
    g_lo, g_hi = s_lo - 1.0, s_hi - 1.0
    if middle is not None:
        mu, s_mu = middle
        up = _held(s_mu)
        hi, g_hi = np.where(up, mu, hi), np.where(up, s_mu - 1.0, g_hi)
        lo, g_lo = np.where(up, lo, mu), np.where(up, g_lo, s_mu - 1.0)
    side = np.zeros(n, dtype=int)  # the end the last step moved: -1 low, +1 high
    for _ in range(tol.HOLD_FRICTION_ITER):
        active = np.flatnonzero(np.isnan(out))
        if len(active) == 0:
            break
        a_lo, a_hi, ga, gb = lo[active], hi[active], g_lo[active], g_hi[active]
        secant = np.isfinite(gb) & (gb <= 1e3)
        with np.errstate(invalid="ignore", divide="ignore"):
            x = np.where(secant, a_lo - ga * (a_hi - a_lo) / (gb - ga), 0.5 * (a_lo + a_hi))
        x = np.where((x > a_lo) & (x < a_hi), x, 0.5 * (a_lo + a_hi))
        g = _margins(contacts, rows[active], x[:, None] * np.ones(k)) - 1.0
        up = _held(g + 1.0)
        hi[active] = np.where(up, x, a_hi)
        lo[active] = np.where(up, a_lo, x)
        g_hi[active] = np.where(up, g, np.where(side[active] == -1, 0.5 * gb, gb))
        g_lo[active] = np.where(up, np.where(side[active] == 1, 0.5 * ga, ga), g)
        side[active] = np.where(up, 1, -1)
        done = (hi[active] - lo[active] <= tol.HOLD_FRICTION_TOL) | (up & (g <= tol.HOLD_LOAD_REL))
        out[active[done]] = hi[active[done]]
    return np.where(np.isnan(out), hi, out)


def friction_needed(contacts: Contacts, load) -> float:
    """The least friction coefficient which, given to every contact, holds ``load`` within
    the contacts' force bounds (thesis §9.2): 0 when the normal forces alone hold it,
    ``inf`` when ``HOLD_FRICTION_MAX`` does not. Not an LP (the cone's bound mu f_n is
    bilinear): a false position on the LP's load factor (see :func:`_friction_needed`)."""
    return float(_searched(contacts, _load_rows(contacts, load), True)[1][0])


def hold_loads_many(items) -> list[tuple[Hold, ...]]:
    """:func:`hold_loads` without the least friction for many (contacts, named loads)
    pairs (e.g. every object of a design), their LPs solved ``HOLD_BATCH`` at a time as the
    blocks of one: each HiGHS call costs ~1 ms of setting up whatever its size."""
    items = list(items)
    parts, names, shares = [], [], []
    for contacts, loads in items:
        keys = list(loads)
        rows = _load_rows(contacts, np.array([loads[k] for k in keys]).reshape(len(keys), -1))
        unique, share = _same_directions(rows)
        parts.append(
            _part(
                contacts,
                rows[unique],
                np.broadcast_to(contacts.friction, (len(unique), len(contacts.points))),
            )
        )
        names.append(keys)
        shares.append(share)
    chunk = tol.HOLD_BATCH
    solved = [s for i in range(0, len(parts), chunk) for s in _solve(parts[i : i + chunk])]
    cap = tol.HOLD_MARGIN_CAP * (1.0 - tol.HOLD_LOAD_REL)
    out = []
    for keys, s_unique, (index, ratio) in zip(names, solved, shares, strict=True):
        s = s_unique[index] * ratio
        s = np.where(s >= cap, np.inf, s)
        with np.errstate(divide="ignore"):
            scale = np.where(np.isinf(s), 0.0, 1.0 / s)
        out.append(
            tuple(
                Hold(k, bool(h), float(m), float(f), math.nan)
                for k, h, m, f in zip(keys, _held(s), s, scale, strict=True)
            )
        )
    return out


def _same_directions(rows: np.ndarray) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """Load rows that are positive multiples of one another share one LP: the load factor
    is a gauge of the balanced wrenches' set, so s(k w) = s(w) / k (a push along a weight's
    direction, both at the centre). Returns the rows to solve (the largest of each
    direction: its s is the least, so a capped one caps the rest) and, per row, which of
    them and its ratio |that| / |row| (its s is that one's times it)."""
    norms = np.linalg.norm(rows, axis=1)
    unit = rows / np.where(norms > 0, norms, 1.0)[:, None]
    group = np.arange(len(rows))
    for j in range(len(rows)):
        for i in range(j):
            if group[i] == i and norms[i] > 0 and norms[j] > 0:
                if np.max(np.abs(unit[i] - unit[j])) <= _SAME_DIRECTION:
                    group[j] = i
                    break
    heads = np.unique(group)
    largest = {h: max(np.flatnonzero(group == h), key=lambda k: norms[k]) for h in heads}
    unique = np.array([largest[h] for h in heads])
    index = np.searchsorted(heads, group)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(norms > 0, norms[unique][index] / norms, 1.0)
    return unique, (index, ratio)


# two unit load directions this close are one (round-off of the same axis)
_SAME_DIRECTION = 1e-12


def hold_loads(
    contacts: Contacts, loads: Mapping[str, np.ndarray], friction: bool = True
) -> tuple[Hold, ...]:
    """:class:`Hold` for each named load wrench (thesis §9.2), the loads' LPs solved
    together; ``friction=False`` skips the least friction (left ``nan``), the costly part."""
    names = list(loads)
    rows = _load_rows(contacts, np.array([loads[name] for name in names]).reshape(len(names), -1))
    s, mu = _searched(contacts, rows, friction)
    with np.errstate(divide="ignore"):
        scale = np.where(np.isinf(s), 0.0, 1.0 / s)
    return tuple(
        Hold(name, bool(h), float(m), float(f), float(u))
        for name, h, m, f, u in zip(names, _held(s), s, scale, mu, strict=True)
    )
