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
their cones are :mod:`shapecli.checks.hold_contacts`', the load-factor LP
:mod:`shapecli.checks.hold_lp`'s, the epsilon :mod:`shapecli.checks.hold_epsilon`'s (named
here too, for the callers).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.hold_contacts import (
    Contacts,
    Joints,
    cone_edges,
    contact_frames,
    contact_wrenches,
)
from shapecli.checks.hold_epsilon import epsilon
from shapecli.checks.hold_lp import like, load_lp_run, margins, solve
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


def _held(s: np.ndarray) -> np.ndarray:
    return s >= 1.0 - tol.HOLD_LOAD_REL


def load_margin(contacts: Contacts, load) -> float:
    """The largest factor s for which s x ``load`` (a wrench: force, torque about the
    centre) is balanced by contact forces in their cones within their bounds (thesis
    §9.2); ``inf`` when no bound limits it (``HOLD_MARGIN_CAP``)."""
    rows = _load_rows(contacts, load)
    return float(margins(contacts, rows, contacts.friction[None])[0])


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
        return margins(contacts, rows, given), np.full(n, np.nan)
    ends = np.repeat([0.0, tol.HOLD_FRICTION_MAX], n)[:, None] * np.ones(k)
    s = margins(contacts, np.vstack([rows, rows, rows]), np.vstack([given, ends]))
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
        g = margins(contacts, rows[active], x[:, None] * np.ones(k)) - 1.0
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


def hold_loads_many(items, enough: float | None = None) -> list[tuple[Hold, ...]]:
    """:func:`hold_loads` without the least friction for many (contacts, named loads)
    pairs (e.g. every object of a design), their LPs solved ``HOLD_BATCH`` at a time as the
    blocks of one (a call's setting up shared). ``enough`` (the design search's screen,
    which reads a margin only up to it): the spatial cones first cut to
    ``HOLD_SCREEN_EDGES`` edges, and only the loads whose margin on them (a lower bound) is
    below ``enough`` solved on the whole cones; a margin reported at or above ``enough`` is
    then that bound, not the margin (and its force needed an upper bound)."""
    items = list(items)
    todo, names, shares = [], [], []
    directions: dict[tuple, tuple] = {}
    for contacts, loads in items:
        keys = list(loads)
        rows = _load_rows(contacts, np.array([loads[k] for k in keys]).reshape(len(keys), -1))
        key = (rows.shape, rows.tobytes())  # objects under the same loads share them
        if key not in directions:
            directions[key] = _same_directions(rows)
        unique, share = directions[key]
        todo.append((contacts, rows[unique]))
        names.append(keys)
        shares.append(share)
    solved = _margins_many(todo) if enough is None else _screened(todo, enough)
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


def _margins_many(todo, edges=None) -> list[np.ndarray]:
    """Each (contacts, load rows)'s margins (:func:`shapecli.checks.hold_lp.margins`),
    ``HOLD_BATCH`` sets a HiGHS call, each run of like sets in it built at once
    (:func:`shapecli.checks.hold_lp.load_lp_run`: the same LP as set by set); ``edges``:
    each set's cones cut to that many (None: whole)."""
    edges = edges or [None] * len(todo)
    out = []
    for first in range(0, len(todo), tol.HOLD_BATCH):
        runs = _runs(todo, edges, first, min(first + tol.HOLD_BATCH, len(todo)))
        parts = []
        for run in runs:
            sets = [todo[i] for i in run]
            rows = np.stack([r for _, r in sets])
            mu = np.stack([np.broadcast_to(c.friction, (len(r), len(c.points))) for c, r in sets])
            parts.append(load_lp_run([c for c, _ in sets], rows, mu, edges[run[0]]))
        for run, s in zip(runs, solve(parts), strict=True):
            out += np.split(s, len(run))
    return out


def _runs(todo, edges, start: int, stop: int) -> list[list[int]]:
    """The sets ``start`` to ``stop`` as runs of consecutive ones whose LPs have one shape
    (:func:`shapecli.checks.hold_lp.like` contacts, as many load rows, the same cut)."""
    runs: list[list[int]] = []
    for i in range(start, stop):
        last = runs[-1][0] if runs else None
        if (
            last is not None
            and edges[i] == edges[last]
            and todo[i][1].shape == todo[last][1].shape
            and like(todo[i][0], todo[last][0])
        ):
            runs[-1].append(i)
        else:
            runs.append([i])
    return runs


def _screened(todo, enough: float) -> list[np.ndarray]:
    """:func:`_margins_many`, a margin known only to be at least ``enough`` where it is
    (:func:`hold_loads_many`): the inscribed pyramids' margins first, the whole cones'
    where those are below it."""
    edges = [
        tol.HOLD_SCREEN_EDGES
        if not c.planar and c.edges > tol.HOLD_SCREEN_EDGES and c.edges % tol.HOLD_SCREEN_EDGES == 0
        else None  # planar cones are exact already, coarse ones left whole
        for c, _ in todo
    ]
    bound = _margins_many(todo, edges)
    again = [
        (i, low)
        for i, (b, cut) in enumerate(zip(bound, edges, strict=True))
        if cut is not None and len(low := np.flatnonzero(b < enough))
    ]
    exact = _margins_many([(todo[i][0], todo[i][1][low]) for i, low in again])
    for (i, low), s in zip(again, exact, strict=True):
        bound[i][low] = s
    return bound


def _same_directions(rows: np.ndarray) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """Load rows that are positive multiples of one another share one LP: the load factor
    is a gauge of the balanced wrenches' set, so s(k w) = s(w) / k (a push along a weight's
    direction, both at the centre). Returns the rows to solve (the largest of each
    direction: its s is the least, so a capped one caps the rest) and, per row, which of
    them and its ratio |that| / |row| (its s is that one's times it)."""
    norms = np.linalg.norm(rows, axis=1)
    unit = rows / np.where(norms > 0, norms, 1.0)[:, None]
    close = (np.max(np.abs(unit[:, None] - unit[None]), axis=2) <= _SAME_DIRECTION).tolist()
    live = (norms > 0).tolist()
    group = np.arange(len(rows))
    for j in range(len(rows)):
        for i in range(j):
            if group[i] == i and live[i] and live[j] and close[i][j]:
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
