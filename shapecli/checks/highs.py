"""One linear program solved by HiGHS, as ``scipy.optimize.linprog(method="highs")``
solves it but without the wrapper's per-column Python work (its marginals, which the
holding analysis does not read: ~20 ms of a 50 ms call on the MLab Hand's LPs).

The model and options passed are linprog's (dual simplex, its inputs' infinities as
HiGHS's), through the HiGHS build scipy ships, so the solution is linprog's to the bit
(tests compare them). Where that build's bindings are not there (another scipy), linprog
itself solves it.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

try:  # scipy >= 1.15's own HiGHS bindings (private: linprog's fallback below)
    import scipy.optimize._highspy._core as _h
except ImportError:  # pragma: no cover - depends on scipy's version
    _h = None

__all__ = ["solve_lp", "solve_stacked"]


def solve_lp(
    cost: np.ndarray,
    a_ub,
    b_ub: np.ndarray | None,
    a_eq,
    b_eq: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    tolerance: float,
    presolve: bool,
) -> np.ndarray | None:
    """min cost . x s.t. a_ub x <= b_ub, a_eq x = b_eq, lower <= x <= upper (sparse
    matrices; ``a_ub`` None for none) with HiGHS's primal and dual feasibility tolerances
    ``tolerance``: x, or None when HiGHS does not report the optimum or its x misses the
    constraints by more than linprog accepts (``_ACCEPT``). A NaN or infinite entry (a
    NaN bound) is refused with ValueError, as linprog refuses it."""
    n = len(cost)
    if a_ub is None:
        a_ub, b_ub = sp.csc_array((0, n)), np.zeros(0)
    a = sp.csc_array(sp.vstack((a_ub, a_eq)))
    return solve_stacked(cost, a, b_ub, b_eq, lower, upper, tolerance, presolve)


def solve_stacked(
    cost: np.ndarray,
    a: sp.csc_array,
    b_ub: np.ndarray,
    b_eq: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    tolerance: float,
    presolve: bool,
) -> np.ndarray | None:
    """:func:`solve_lp` with its constraints stacked, the inequalities' rows first (one CSC,
    each column's rows sorted: what :func:`solve_lp` makes of a_ub over a_eq)."""
    n_ub = len(b_ub)
    if _h is None:  # pragma: no cover - depends on scipy's version
        a_ub = a[:n_ub] if n_ub else None
        return _by_linprog(
            cost, a_ub, b_ub if n_ub else None, a[n_ub:], b_eq, lower, upper, tolerance, presolve
        )
    if not (np.all(np.isfinite(a.data)) and np.all(np.isfinite(b_eq))) or np.any(np.isnan(b_ub)):
        raise ValueError("a linear program's constraints must be finite numbers (got NaN or inf)")
    n = len(cost)
    inf = _h.kHighsInf
    lhs = np.concatenate((np.full(n_ub, -inf), b_eq))
    rhs = np.concatenate((b_ub, b_eq))
    highs = _h._Highs()
    options = _h.HighsOptions()
    options.presolve = "on" if presolve else "off"
    options.highs_debug_level = _h.HighsDebugLevel.kHighsDebugLevelNone
    options.dual_feasibility_tolerance = tolerance
    options.primal_feasibility_tolerance = tolerance
    options.log_to_console = False
    options.output_flag = False
    options.simplex_strategy = _h.simplex_constants.SimplexStrategy.kSimplexStrategyDual
    if highs.passOptions(options) == _h.HighsStatus.kError:
        return None
    model = (  # HiGHS's array form: no copy through Python lists
        n,
        len(rhs),
        a.nnz,
        1,  # column-wise
        1,  # minimise
        0.0,
        np.asarray(cost, dtype=float),
        np.clip(lower, -inf, inf),  # an infinity as HiGHS's
        np.clip(upper, -inf, inf),
        np.clip(lhs, -inf, inf),
        np.clip(rhs, -inf, inf),
        a.indptr.astype(np.int32),
        a.indices.astype(np.int32),
        a.data,
        np.zeros(n, dtype=np.int32),  # every column continuous
    )
    if highs.passModel(*model) == _h.HighsStatus.kError:
        return None
    if highs.run() == _h.HighsStatus.kError:
        return None
    if highs.getModelStatus() != _h.HighsModelStatus.kOptimal:
        return None
    x = np.array(highs.getSolution().col_value)
    return x if _accepted(x, a, b_ub, b_eq, lower, upper) else None


def _accepted(x, a, b_ub, b_eq, lower, upper) -> bool:
    """linprog's check of an optimum it is given: no NaN, every bound, inequality and
    equality met within ``_ACCEPT`` (``a``: the inequalities' rows over the equalities')."""
    if np.any(np.isnan(x)):
        return False
    ax = a @ x
    slack = b_ub - ax[: len(b_ub)]
    residual = b_eq - ax[len(b_ub) :]
    if np.any(np.isnan(slack)) or np.any(np.isnan(residual)):
        return False
    within = np.all((x >= lower - _ACCEPT) & (x <= upper + _ACCEPT))
    return bool(within and np.all(slack >= -_ACCEPT) and np.all(np.abs(residual) <= _ACCEPT))


# linprog's tolerance for a solution's constraints (scipy's _check_result: 10 sqrt(1e-9))
_ACCEPT = 10.0 * np.sqrt(1e-9)


def _by_linprog(cost, a_ub, b_ub, a_eq, b_eq, lower, upper, tolerance, presolve):
    from scipy.optimize import linprog

    result = linprog(
        cost,
        A_ub=a_ub,
        b_ub=b_ub,
        A_eq=a_eq,
        b_eq=b_eq,
        bounds=np.stack([lower, upper], axis=1),
        method="highs",
        options={
            "primal_feasibility_tolerance": tolerance,
            "dual_feasibility_tolerance": tolerance,
            "presolve": presolve,
        },
    )
    return result.x if result.status == 0 else None
