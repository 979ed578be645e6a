"""The holding analysis's LP layer: HiGHS called directly gives scipy linprog's solution to
the bit, the triplet-built block LP is the one scipy's sparse blocks make, and a part
solved load by load (the fallback when HiGHS stalls) gives the batch's margins."""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.optimize import linprog

from shapecli import tolerances as tol
from shapecli.checks.highs import _by_linprog, solve_lp
from shapecli.checks.hold import Contacts, Joints, gravity_loads, push_loads
from shapecli.checks.hold_lp import _one_load, load_lp, solve
from shapecli.geometry.se3 import cross


def _three_fingers(palm: bool = True) -> Contacts:
    """Three driven fingers 10 deg below a unit sphere's equator, and a palm point under
    it: the hand's kind of LP (joints, a shared motor, an unbounded contact)."""
    a, e = np.radians([0.0, 120.0, 240.0]), np.radians(10.0)
    points = np.stack([np.cos(a) * np.cos(e), np.sin(a) * np.cos(e), -np.full(3, np.sin(e))], 1)
    normals = -points
    pivots = 1.6 * np.stack([np.cos(a), np.sin(a), -np.ones(3)], 1)
    axes = np.stack([-np.sin(a), np.cos(a), np.zeros(3)], 1)
    for j in range(3):  # each joint's closing sense
        if cross(points[j] - pivots[j], normals[j]) @ axes[j] < 0:
            axes[j] = -axes[j]
    finger = [0, 1, 2]
    if palm:
        points = np.vstack([points, [0.0, 0.0, -1.0]])
        normals = np.vstack([normals, [0.0, 0.0, 1.0]])
        finger.append(-1)
    joints = Joints(np.array(finger), pivots, axes, torque=0.3)
    return Contacts(points, normals, 0.5, centre=np.zeros(3), length=1.0, joints=joints)


def _rows(contacts):
    loads = {**gravity_loads(0.05), **push_loads()}
    w = np.array(list(loads.values()))
    return np.hstack([w[:, :3], w[:, 3:] / contacts.length])


def _mu(contacts, n):
    return np.broadcast_to(contacts.friction, (n, len(contacts.points)))


def _problem(lp):
    """The single-part LP of :func:`solve` in linprog's terms."""
    n = lp.v * lp.loads
    cost, upper = np.zeros(n), np.full(n, np.inf)
    idx = lp.s_at + lp.v * np.arange(lp.loads)
    cost[idx], upper[idx] = -1.0, tol.HOLD_MARGIN_CAP
    a_eq = sp.csc_array((lp.eq[2], (lp.eq[0], lp.eq[1])), shape=(lp.n_eq, n))
    a_ub = sp.csc_array((lp.ub[2], (lp.ub[0], lp.ub[1])), shape=(lp.n_ub, n))
    return cost, a_ub, lp.b_ub, a_eq, lp.b_eq, np.zeros(n), upper


@pytest.mark.parametrize("palm", [True, False])
def test_highs_called_directly_is_linprogs_solution_to_the_bit(palm):
    contacts = _three_fingers(palm)
    rows = _rows(contacts)
    lp = load_lp(contacts, rows, _mu(contacts, len(rows)))
    problem = _problem(lp)
    for presolve in (False, True):
        direct = solve_lp(*problem, tol.HOLD_LP_TOL, presolve)
        scipy_x = _by_linprog(*problem, tol.HOLD_LP_TOL, presolve)
        assert direct is not None and np.array_equal(direct, scipy_x)
        assert np.max(direct[lp.s_at :: lp.v]) > 0  # the fingers hold some load


def test_an_infeasible_lp_is_none_as_linprog_fails():
    """x >= 0 with x <= -1: no solution, reported as None (linprog: status 2)."""
    args = (np.ones(1), sp.csc_array(np.ones((1, 1))), np.array([-1.0]))
    eq = (sp.csc_array((0, 1)), np.zeros(0), np.zeros(1), np.full(1, np.inf))
    assert solve_lp(*args, *eq, tol.HOLD_LP_TOL, False) is None
    assert linprog(np.ones(1), A_ub=[[1.0]], b_ub=[-1.0]).status == 2


def test_the_triplet_blocks_are_scipys_block_diagonal():
    """Two parts stacked (CSC, rows sorted in each column) equal scipy's block_diag of
    their own matrices, and their inequalities over their equalities scipy's vstack of
    the two (what HiGHS is given)."""
    from shapecli.checks.hold_lp import _stacked

    a, b = _three_fingers(True), _three_fingers(False)
    parts = [load_lp(c, _rows(c), _mu(c, 10)) for c in (a, b)]
    offsets = np.concatenate([[0], np.cumsum([p.v * p.loads for p in parts])])
    mine = _stacked([p.eq for p in parts], [p.n_eq for p in parts], offsets)
    theirs = sp.block_diag([_problem(p)[3] for p in parts], format="csc")
    both = _stacked(  # the inequalities' rows over the equalities', as solve() passes them
        [p.ub for p in parts] + [p.eq for p in parts],
        [p.n_ub for p in parts] + [p.n_eq for p in parts],
        np.concatenate([offsets[:-1], offsets]),
    )
    stacked = sp.csc_array(
        sp.vstack((sp.block_diag([_problem(p)[1] for p in parts], format="csc"), theirs))
    )
    for got, want in ((mine, theirs), (both, stacked)):
        assert got.has_sorted_indices and got.shape == want.shape
        assert np.array_equal(got.indptr, want.indptr)
        assert np.array_equal(got.indices, want.indices)
        assert np.array_equal(got.data, want.data)


def test_a_part_solved_load_by_load_gives_the_batchs_margins():
    """The fallback's single blocks (joint rows included, which lie apart from the
    balance rows) are the batch's LPs: the same load factors."""
    contacts = _three_fingers(True)
    rows = _rows(contacts)
    lp = load_lp(contacts, rows, _mu(contacts, len(rows)))
    together = solve([lp])[0]
    alone = np.concatenate([solve([_one_load(lp, i)])[0] for i in range(lp.loads)])
    assert np.all(together > 0) and np.sum(np.isfinite(together)) >= 8  # the palm: -z capped
    np.testing.assert_allclose(alone, together, rtol=1e-9)


def test_cross_is_numpys_to_the_bit():
    r = np.random.default_rng(0)
    a, b = r.normal(size=(4, 1, 3)), r.normal(size=(4, 24, 3))
    assert np.array_equal(cross(a, b), np.cross(a, b))


def test_a_nan_in_the_lp_is_refused_as_linprog_refuses_it():
    """A NaN contact point must not come back as a margin ("held"): ValueError, as
    linprog raises."""
    contacts = _three_fingers(True)
    rows = _rows(contacts)
    cost, a_ub, b_ub, a_eq, b_eq, lower, upper = _problem(
        load_lp(contacts, rows, _mu(contacts, len(rows)))
    )
    a_eq = a_eq.copy()
    a_eq.data[3] = np.nan
    for solver in (solve_lp, _by_linprog):
        with pytest.raises(ValueError):
            solver(cost, a_ub, b_ub, a_eq, b_eq, lower, upper, tol.HOLD_LP_TOL, False)


def test_a_block_alone_keeps_its_empty_rows():
    """Frictionless contacts through a sphere's centre leave its torque rows empty: the
    block on its own still has all six balance rows (the batch's LP, not a smaller one)."""
    a = np.radians([0.0, 120.0, 240.0])
    points = np.stack([np.cos(a), np.sin(a), np.zeros(3)], 1)
    contacts = Contacts(points, -points, 0.0, max_force=1.0, length=1.0)
    rows = np.array([[0.1, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.2, 0.0, 0.0, 0.0, 0.0]])
    lp = load_lp(contacts, rows, _mu(contacts, 2))
    alone = _one_load(lp, 1)
    assert alone.n_eq == 6 and alone.n_ub == 3
    assert solve([alone])[0][0] == pytest.approx(solve([lp])[0][1], rel=1e-12)


def test_an_unbounded_contact_without_joints_has_no_inequalities():
    """A palm alone (no force bound, no finger): a load it pushes against is held without
    limit (inf), one pulling the object off it not at all (0)."""
    palm = Contacts([[0.0, 0.0, -1.0]], [[0.0, 0.0, 1.0]], 0.5, centre=np.zeros(3))
    lp = load_lp(palm, np.array([[0, 0, -1.0, 0, 0, 0], [0, 0, 1.0, 0, 0, 0]]), _mu(palm, 2))
    assert lp.n_ub == 0
    s = solve([lp])[0]
    assert s[0] == np.inf and s[1] == pytest.approx(0.0, abs=1e-12)


def test_objects_whose_load_rows_share_their_bytes_keep_their_own_directions():
    """A planar object's two 3-D load rows and a spatial object's one 6-D row can be the
    same bytes: each keeps its own loads' directions (their margins as alone)."""
    from shapecli.checks.hold import hold_loads_many

    jaws = Contacts([[-1.0, 0.0], [1.0, 0.0]], [[1.0, 0.0], [-1.0, 0.0]], 0.3, max_force=2.0,
                    planar=True, length=1.0)  # fmt: skip
    flat = {"a": np.array([0.1, 0.2, 0.0]), "b": np.array([0.0, 0.1, 0.0])}
    spatial_loads = {"c": np.array([0.1, 0.2, 0.0, 0.0, 0.1, 0.0])}
    sphere = _three_fingers(True)
    together = hold_loads_many([(jaws, flat), (sphere, spatial_loads)])
    alone = [hold_loads_many([(jaws, flat)])[0], hold_loads_many([(sphere, spatial_loads)])[0]]
    for mine, theirs in zip(together, alone, strict=True):
        assert [h.load for h in mine] == [h.load for h in theirs]
        np.testing.assert_allclose([h.margin for h in mine], [h.margin for h in theirs])


def test_a_run_of_like_contacts_is_their_own_lps_one_after_the_other():
    """load_lp_run builds N like sets of contacts' LPs at once: the same matrix, bounds and
    blocks as each set's own load_lp stacked by solve (to the bit: HiGHS then solves the
    same LP), and the same margins; a set of another shape is not like them."""
    from shapecli.checks.hold_lp import _stacked, like, load_lp_run

    rng = np.random.default_rng(3)
    base = _three_fingers()
    run = []
    for _ in range(4):  # the fingers' contacts moved a little, the torque changed
        j = base.joints
        moved = base.points + 0.02 * rng.normal(size=base.points.shape)
        joints = Joints(
            j.finger, j.points + 0.01 * rng.normal(size=(3, 3)), j.axes, rng.uniform(0.2, 0.4)
        )
        run.append(
            Contacts(moved, base.normals, 0.5, centre=np.zeros(3), length=1.0, joints=joints)
        )
    assert all(like(run[0], c) for c in run) and not like(run[0], _three_fingers(palm=False))
    for edges in (None, 8):
        rows = np.stack([_rows(c) for c in run])
        mu = np.stack([_mu(c, rows.shape[1]) for c in run])
        one = load_lp_run(run, rows, mu, edges)
        own = [load_lp(c, r, m, edges) for c, r, m in zip(run, rows, mu, strict=True)]

        def matrix(parts):
            widths = np.array([p.v * p.loads for p in parts])
            at = np.concatenate([[0], np.cumsum(widths)])
            heights = [p.n_ub for p in parts] + [p.n_eq for p in parts]
            triplets = [p.ub for p in parts] + [p.eq for p in parts]
            return _stacked(triplets, heights, np.concatenate([at[:-1], at])).toarray()

        assert np.array_equal(matrix([one]), matrix(own))
        assert np.array_equal(one.b_ub, np.concatenate([p.b_ub for p in own]))
        shift = [p.eq_block + i * p.loads for i, p in enumerate(own)]
        assert np.array_equal(one.eq_block, np.concatenate(shift))
        margins = np.concatenate(solve(own))
        assert np.allclose(solve([one])[0], margins, rtol=1e-9)
        assert np.all(np.isfinite(margins)) and margins.min() > 0
