"""The holding analysis's load-factor LP (thesis §9.2; :mod:`shapecli.checks.hold`): for
each load row b, max s s.t. sum_ij a_ij w_ij(mu) + s load_b = 0, a >= 0, sum_j a_ij <= F_i,
0 <= s <= HOLD_MARGIN_CAP, and, with the fingers' joints, their moment balances and the
motor's shared torque. Many sets of contacts' LPs (parts) are the blocks of one HiGHS LP:
a call's setting up is shared. The matrices are built as triplets (row, column, value)
with numpy and made sparse once a call (scipy's sparse constructors cost ~1 ms an object).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from shapecli import tolerances as tol
from shapecli.checks.highs import solve_stacked
from shapecli.checks.hold_contacts import Contacts, as_3d
from shapecli.geometry.se3 import cross

__all__ = ["LoadLP", "load_lp", "margins", "solve"]


@dataclass(frozen=True)
class LoadLP:
    """One set of contacts' load-factor LP, ``loads`` blocks of ``v`` variables each (s the
    ``s_at``-th of a block): its equalities (``eq``: rows, columns, values; ``eq_block``:
    each row's block; every right-hand side 0, they are balances) and inequalities (``ub``,
    ``ub_block``, their bounds ``b_ub``)."""

    eq: tuple[np.ndarray, np.ndarray, np.ndarray]
    eq_block: np.ndarray
    ub: tuple[np.ndarray, np.ndarray, np.ndarray]
    ub_block: np.ndarray
    b_ub: np.ndarray
    v: int
    s_at: int
    loads: int

    @property
    def n_eq(self) -> int:
        return len(self.eq_block)

    @property
    def n_ub(self) -> int:
        return len(self.ub_block)

    @property
    def b_eq(self) -> np.ndarray:
        return np.zeros(self.n_eq)


def margins(contacts: Contacts, rows: np.ndarray, mu: np.ndarray) -> np.ndarray:
    """The largest load factor s_b for each load row b (B, D) with friction mu (B, k);
    ``inf`` where s reaches the cap."""
    return solve([load_lp(contacts, rows, mu)])[0]


def load_lp(contacts: Contacts, rows: np.ndarray, mu: np.ndarray, every: int = 1) -> LoadLP:
    """The LP of :func:`margins`, the B load rows as its blocks; ``every``: the spatial
    cones cut to every ``every``-th edge (the pyramid inscribed in the whole one: its
    margins are lower bounds of the whole cones')."""
    normal, tangential = contacts._basis
    if every > 1 and not contacts.planar:
        tangential = tangential[:, ::every]
    k, m, d = tangential.shape
    b = len(rows)
    columns = normal[None, :, None] + mu[:, :, None, None] * tangential[None]  # (B, k, m, D)
    block = np.concatenate([columns.reshape(b, k * m, d), rows[:, None]], axis=1)  # (B, V, D)
    v = k * m + 1
    blk, var, dim = np.nonzero(block)
    eq = (blk * d + dim, blk * v + var, block[blk, var, dim])
    bounded = np.flatnonzero(np.isfinite(contacts.max_force))
    nb = len(bounded)
    ub = (
        np.arange(b * nb).repeat(m),
        (np.arange(b)[:, None, None] * v + bounded[None, :, None] * m + np.arange(m)).ravel(),
        np.ones(b * nb * m),
    )
    bounds = np.tile(contacts.max_force[bounded], b)
    blocks = np.arange(b)
    lp = LoadLP(eq, blocks.repeat(d), ub, blocks.repeat(nb), bounds, v, k * m, b)
    return lp if contacts.joints is None else _with_joints(contacts, columns, lp)


def _with_joints(contacts: Contacts, columns: np.ndarray, lp: LoadLP) -> LoadLP:
    """:func:`load_lp` with each block's joint torques tau_j (J more variables after s,
    >= 0): the fingers' moment balances sum_ie a_ie (their edge's generalised force) -
    tau_j = 0 (J more equalities a block) and the motor's sum_j tau_j <= torque (one more
    inequality a block). ``columns`` (B, k, m, D): the edges' wrenches, whose first entries
    are the edges' forces."""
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
        moment[:, j, mine] = cross(arm, force[:, mine]) @ joints.axes[j]
    v, v2 = lp.v, lp.v + n_j

    def widened(col):  # a block's columns moved to the grown layout
        return (col // v) * v2 + col % v

    moment = moment.reshape(b, n_j, k * m)
    blk, j, cell = np.nonzero(moment)
    taus = np.arange(b * n_j)
    tau_cols = (taus // n_j) * v2 + v + taus % n_j
    (r0, c0, d0), (u0, uc0, ud0) = lp.eq, lp.ub
    eq = (
        np.concatenate([r0, lp.n_eq + blk * n_j + j, lp.n_eq + taus]),
        np.concatenate([widened(c0), blk * v2 + cell, tau_cols]),
        np.concatenate([d0, moment[blk, j, cell], -np.ones(b * n_j)]),
    )
    ub = (
        np.concatenate([u0, lp.n_ub + taus // n_j]),
        np.concatenate([widened(uc0), tau_cols]),
        np.concatenate([ud0, np.ones(b * n_j)]),
    )
    return LoadLP(
        eq,
        np.concatenate([lp.eq_block, np.arange(b).repeat(n_j)]),
        ub,
        np.concatenate([lp.ub_block, np.arange(b)]),
        np.concatenate([lp.b_ub, np.full(b, joints.torque)]),
        v2,
        lp.s_at,
        b,
    )


def solve(parts: list[LoadLP]) -> list[np.ndarray]:
    """Each part's load factors (its ``loads``,), all parts' LPs as the blocks of one HiGHS
    LP (they share no variable: maximising the sum maximises each s); ``inf`` where s
    reaches HOLD_MARGIN_CAP. Where HiGHS stalls (a badly scaled block), it is asked again
    with presolve, then part by part, then load by load (a lone load it still cannot solve
    is reported not held, margin 0: never a crash)."""
    n = np.array([p.v * p.loads for p in parts])
    offsets = np.concatenate([[0], np.cumsum(n)])
    cost = np.zeros(offsets[-1])
    upper = np.full(offsets[-1], np.inf)
    at = []
    for p, o in zip(parts, offsets, strict=False):
        idx = o + p.s_at + p.v * np.arange(p.loads)
        cost[idx], upper[idx] = -1.0, tol.HOLD_MARGIN_CAP
        at.append(idx)
    n_ub = sum(p.n_ub for p in parts)
    problem = (  # the inequalities' rows over the equalities', as one matrix
        cost,
        _stacked(
            [p.ub for p in parts] + [p.eq for p in parts],
            [p.n_ub for p in parts] + [p.n_eq for p in parts],
            np.concatenate([offsets[:-1], offsets]),
        ),
        np.concatenate([p.b_ub for p in parts]) if n_ub else np.zeros(0),
        np.concatenate([p.b_eq for p in parts]),
        np.zeros(offsets[-1]),
        upper,
        tol.HOLD_LP_TOL,
    )
    # presolve off: measured 4.5 -> 3.2 ms for 10 loads on 3 fingers
    x = solve_stacked(*problem, presolve=False)
    if x is None:  # HiGHS without presolve can stall on a badly scaled block
        x = solve_stacked(*problem, presolve=True)
    if x is None:  # a = 0, s = 0 is feasible and s is capped: only HiGHS can fail
        if len(parts) > 1:
            return [solve([p])[0] for p in parts]
        (p,) = parts
        if p.loads > 1:
            return [np.concatenate([solve([_one_load(p, i)])[0] for i in range(p.loads)])]
        return [np.array([0.0])]
    cap = tol.HOLD_MARGIN_CAP * (1.0 - tol.HOLD_LOAD_REL)
    return [np.where(x[i] >= cap, np.inf, x[i]) for i in at]


def _stacked(triplets, heights, offsets) -> sp.csc_array:
    """The parts' matrices as one (CSC, each column's rows sorted): part i's rows after the
    earlier parts', its columns from ``offsets[i]``, ``offsets[-1]`` columns in all (the
    diagonal blocks of the LPs' equalities, or their inequalities over their equalities)."""
    row_at = np.concatenate([[0], np.cumsum(heights)])
    rows = np.concatenate([t[0] + r for t, r in zip(triplets, row_at, strict=False)])
    cols = np.concatenate([t[1] + o for t, o in zip(triplets, offsets, strict=False)])
    values = np.concatenate([t[2] for t in triplets])
    order = np.lexsort((rows, cols))
    width = int(offsets[-1])
    indptr = np.concatenate([[0], np.cumsum(np.bincount(cols, minlength=width))])
    return sp.csc_array((values[order], rows[order], indptr), shape=(int(row_at[-1]), width))


def _one_load(p: LoadLP, i: int) -> LoadLP:
    """Block i of a part on its own: its rows (an empty one too) renumbered in order, its
    columns from 0."""

    def block(triplet, of_row):
        r, c, x = triplet
        rows = np.flatnonzero(of_row == i)
        number = np.full(len(of_row), -1)
        number[rows] = np.arange(len(rows))
        mine = of_row[r] == i
        return (number[r[mine]], c[mine] - i * p.v, x[mine]), np.zeros(len(rows), int), rows

    eq, eq_block, _ = block(p.eq, p.eq_block)
    ub, ub_block, ub_rows = block(p.ub, p.ub_block)
    return LoadLP(eq, eq_block, ub, ub_block, p.b_ub[ub_rows], p.v, p.s_at, 1)
