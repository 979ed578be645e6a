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
from shapecli.checks.hold_contacts import Contacts, as_3d, wrench_basis
from shapecli.geometry.se3 import cross

__all__ = ["LoadLP", "like", "load_lp", "load_lp_run", "margins", "solve"]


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


def load_lp(
    contacts: Contacts, rows: np.ndarray, mu: np.ndarray, edges: int | None = None
) -> LoadLP:
    """The LP of :func:`margins`, the B load rows as its blocks; ``edges``: the spatial
    cones cut to that many (:func:`shapecli.checks.hold_contacts.wrench_basis`: the
    pyramid inscribed in the whole one, whose margins are lower bounds of the whole
    cones')."""
    return load_lp_run([contacts], rows[None], mu[None], edges)


def like(a: Contacts, b: Contacts) -> bool:
    """Whether two sets of contacts make LPs of one shape (:func:`load_lp_run`): as many
    contacts and cone edges, the same bounded contacts, the same fingers and joint kind."""
    ja, jb = a.joints, b.joints
    return (
        len(a.points) == len(b.points)
        and a.planar == b.planar
        and a.edges == b.edges
        and np.array_equal(np.isfinite(a.max_force), np.isfinite(b.max_force))
        and (ja is None) == (jb is None)
        and (
            ja is None
            or (
                np.array_equal(ja.finger, jb.finger)
                and len(ja.points) == len(jb.points)
                and (ja.jacobians is None) == (jb.jacobians is None)
            )
        )
    )


def load_lp_run(
    run: list[Contacts], rows: np.ndarray, mu: np.ndarray, edges: int | None = None
) -> LoadLP:
    """The LPs of N :func:`like` sets of contacts (``rows`` (N, B, D), ``mu`` (N, B, k)) as
    one part, laid out as their own :func:`load_lp` parts one after the other (the same
    matrix once :func:`solve` stacks them: its values the same products), made with one
    set of array operations: each part's rows and columns from its offsets. Each block's
    joint torques tau_j (J more variables after s, >= 0) where the contacts have joints:
    the fingers' moment balances sum_ie a_ie (their edge's generalised force) - tau_j = 0
    (J more equalities a block) and the motor's sum_j tau_j <= torque (one more
    inequality a block)."""
    c0 = run[0]
    bases = [wrench_basis(c, edges) for c in run]
    normal = np.stack([nrm for nrm, _ in bases])  # (N, k, D)
    tangential = np.stack([t for _, t in bases])  # (N, k, m, D)
    n, k, m, d = tangential.shape
    b = rows.shape[1]
    columns = normal[:, None, :, None] + mu[..., None, None] * tangential[:, None]  # N,B,k,m,D
    block = np.concatenate([columns.reshape(n, b, k * m, d), rows[:, :, None]], axis=2)
    v = k * m + 1  # a block's edge forces and s, then its joint torques
    n_j = 0 if c0.joints is None else len(c0.joints.points)
    v2 = v + n_j
    g, blk, var, dim = np.nonzero(block)
    # each part's triplets (part, row, column, value) in its own numbering
    eq = [(g, blk * d + dim, blk * v2 + var, block[g, blk, var, dim])]
    bounded = np.flatnonzero(np.isfinite(c0.max_force))
    nb = len(bounded)
    ub_cols = (np.arange(b)[:, None, None] * v2 + bounded[None, :, None] * m + np.arange(m)).ravel()
    ub = [(np.arange(n).repeat(len(ub_cols)), np.tile(np.arange(b * nb).repeat(m), n),
           np.tile(ub_cols, n), np.ones(n * len(ub_cols)))]  # fmt: skip
    b_ub = [np.stack([np.tile(c.max_force[bounded], b) for c in run])]  # (N, B nb)
    eq_block, ub_block = [np.arange(b).repeat(d)], [np.arange(b).repeat(nb)]
    if n_j:
        moment = _moments(run, columns).reshape(n, b, n_j, k * m)
        g, blk, j, cell = np.nonzero(moment)
        taus = np.tile(np.arange(b * n_j), n)
        tau_part = np.arange(n).repeat(b * n_j)
        tau_cols = (taus // n_j) * v2 + v + taus % n_j
        eq += [
            (g, b * d + blk * n_j + j, blk * v2 + cell, moment[g, blk, j, cell]),
            (tau_part, b * d + taus, tau_cols, -np.ones(len(taus))),
        ]
        ub.append((tau_part, b * nb + taus // n_j, tau_cols, np.ones(len(taus))))
        b_ub.append(np.array([[c.joints.torque] * b for c in run]))
        eq_block.append(np.arange(b).repeat(n_j))
        ub_block.append(np.arange(b))
    n_eq, n_ub = sum(len(x) for x in eq_block), sum(len(x) for x in ub_block)

    def numbered(triplets, height):  # every part's rows and columns from its offsets
        part = np.concatenate([t[0] for t in triplets])
        return (
            part * height + np.concatenate([t[1] for t in triplets]),
            part * (b * v2) + np.concatenate([t[2] for t in triplets]),
            np.concatenate([t[3] for t in triplets]),
        )

    def blocks(local):  # each row's block, the parts' blocks numbered on
        return (np.arange(n)[:, None] * b + np.concatenate(local)[None]).ravel()

    return LoadLP(
        numbered(eq, n_eq),
        blocks(eq_block),
        numbered(ub, n_ub),
        blocks(ub_block),
        np.concatenate(b_ub, axis=1).ravel(),
        v2,
        k * m,
        n * b,
    )


def _moments(run: list[Contacts], columns: np.ndarray) -> np.ndarray:
    """(N, B, J, k, m): each edge's generalised force on each finger's joint (0 on the
    others), ``columns`` (N, B, k, m, D) the edges' wrenches, whose first entries are the
    edges' forces: a revolute joint's moment ((p - o_j) x f) . a_j, a Jacobian's f . J_i."""
    c0 = run[0]
    n, b, k, m, _ = columns.shape
    n_j = len(c0.joints.points)
    force = columns[..., :3]
    if c0.planar:  # (fx, fy, mz / L): the force in the plane
        force = np.concatenate([columns[..., :2], np.zeros(columns.shape[:-1] + (1,))], -1)
    moment = np.zeros((n, b, n_j, k, m))
    finger = c0.joints.finger
    if c0.joints.jacobians is not None:
        jac = np.stack([as_3d(c.joints.jacobians) for c in run])  # (N, k, 3)
        for j in range(n_j):
            mine = np.flatnonzero(finger == j)
            for i in range(n):  # each part's products as its own LP's (the same bits)
                moment[i][:, j, mine] = np.einsum("bkmd,kd->bkm", force[i][:, mine], jac[i, mine])
        return moment
    points = np.stack([c.points for c in run])  # (N, k, 3)
    pivots = np.stack([c.joints.points for c in run])  # (N, J, 3)
    axes = np.stack([c.joints.axes for c in run])  # (N, J, 3)
    for j in range(n_j):
        mine = np.flatnonzero(finger == j)
        arm = (points[:, mine] - pivots[:, j, None])[:, None, :, None, :]
        turning = cross(arm, force[:, :, mine])  # (N, B, k_j, m, 3)
        for i in range(n):  # its own LP's product with its axis (a matrix-vector one)
            moment[i][:, j, mine] = turning[i] @ axes[i, j]
    return moment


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
