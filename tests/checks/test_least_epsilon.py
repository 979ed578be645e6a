"""The least epsilon of many grasps (shapecli.checks.hold_epsilon.least_epsilons) against
every grasp's epsilon found in turn: the same least to the bit, fewer hulls, and a family
whose skipped grasp would have needed joggling found as in turn."""

import math

import numpy as np
import pytest
from scipy.spatial import QhullError

from shapecli.checks import hold_epsilon
from shapecli.checks.hold_contacts import Contacts, contact_wrenches
from shapecli.checks.hold_epsilon import epsilon_from, least_epsilons

EDGES = 8


def _grasp(mu: float, lift_deg: float = 0.0) -> Contacts:
    """Three fingertips on a unit sphere (uneven azimuths and elevations, the second lifted
    by ``lift_deg``), friction ``mu``."""
    az = np.radians([0.0, 115.0, 250.0])
    el = np.radians([-10.0, 5.0 + lift_deg, 20.0])
    inward = -np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=1)
    return Contacts(-inward, inward, mu, length=1.0)


def _in_turn(families) -> list[list[float]]:
    """Every grasp's epsilon, each family's qhull option carried along (as the analysis)."""
    out = []
    for family in families:
        first, row = 0, []
        for c in family:
            eps, first = epsilon_from(c, first, edges=EDGES)
            row.append(eps)
        out.append(row)
    return out


def _least(rows) -> float:
    return min(e for row in rows for e in row if not math.isnan(e))


def test_the_least_epsilon_is_every_grasps_least_with_fewer_hulls():
    """Families that change slowly along their grasps (friction, a finger's elevation), one
    ending far below its start: the least is the in-turn least to the bit, every value
    given is the in-turn one, every grasp left out is above the least, and most hulls are
    not made."""
    families = [
        [_grasp(mu) for mu in np.linspace(0.6, 0.4, 21)],
        [_grasp(0.7, lift) for lift in np.linspace(0.0, 10.0, 21)],
        # the least of all last, far from the family's first
        [_grasp(0.8, lift) for lift in np.linspace(-5.0, 5.0, 11)] + [_grasp(0.35)],
    ]
    expected = _in_turn(families)
    found = least_epsilons(families, edges=EDGES)
    assert _least(found) == _least(expected)
    for row, want in zip(found, expected, strict=True):
        for got, value in zip(row, want, strict=True):
            assert got == value if not math.isnan(got) else value > _least(expected)
    made = sum(not math.isnan(e) for row in found for e in row)
    assert made < 0.5 * sum(len(f) for f in families)  # 24 of 54


def test_a_skipped_grasp_that_needed_joggling_joggles_the_familys_least(monkeypatch):
    """Grasp B, skipped (within 1.4e-4 of A, far above the least), would have failed
    unjoggled (made to here) and so joggled C's hull in turn: C, the least, is found
    joggled too (its unjoggled value differs in the 11th digit)."""
    a, b, c = _grasp(0.5), _grasp(0.5001), _grasp(0.3)
    d = _grasp(0.45)
    b_points = contact_wrenches(b, EDGES)
    real = hold_epsilon.ConvexHull

    def hull(points, qhull_options=None):
        if qhull_options == "Q0" and np.array_equal(points, b_points):
            raise QhullError("made to fail unjoggled")
        return real(points, qhull_options=qhull_options)

    unjoggled = epsilon_from(c, 0, edges=EDGES)
    monkeypatch.setattr(hold_epsilon, "ConvexHull", hull)
    families = [[a, b, c], [d]]
    expected = _in_turn(families)
    assert expected[0][2] == epsilon_from(c, 1, edges=EDGES)[0] != unjoggled[0]
    found = least_epsilons(families, edges=EDGES)
    assert math.isnan(found[0][1])  # B skipped
    assert found[0][2] == expected[0][2] == _least(found)


@pytest.mark.parametrize("first_eps_zero", [True, False])
def test_a_grasp_that_is_not_force_closed_is_the_least(first_eps_zero):
    """A frictionless pair of contacts is not force-closed (epsilon 0): it is the least,
    wherever it lies in its family."""
    pair = Contacts([[1.0, 0, 0], [-1.0, 0, 0]], [[-1.0, 0, 0], [1.0, 0, 0]], 0.0, length=1.0)
    family = [pair, _grasp(0.5)] if first_eps_zero else [_grasp(0.5), pair]
    found = least_epsilons([family, [_grasp(0.6)]], edges=EDGES)
    assert _least(found) == 0.0 == _least(_in_turn([family, [_grasp(0.6)]]))


def _turned(contacts: Contacts, deg: float) -> Contacts:
    """The grasp turned about z: its epsilon the same, its wrenches moved along its hull."""
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return Contacts(contacts.points @ rot.T, contacts.normals @ rot.T, 0.5, length=1.0)


def test_the_facet_bound_never_exceeds_the_epsilon_and_meets_it_when_facets_persist():
    """Wrenches moved from a computed hull's (at random, from 1e-8 to 1 of their size, some
    swapped): the bound carried by the hull's facets is never above the moved grasp's
    epsilon, and for moves too small to change which points make the facets it is the
    epsilon. The hull's points are made general first: a facet of coplanar points (a
    symmetric grasp's) splits differently once they move, and the bound is then lower."""
    rng = np.random.default_rng(0)
    base = contact_wrenches(_grasp(0.5), EDGES) + 1e-3 * rng.normal(size=(24, 6))
    _, _, facets = hold_epsilon._hull(base, 6, 0)
    bounded, tight = 0, 0
    for trial in range(300):
        scale = 10.0 ** rng.uniform(-8, 0)
        moved = base + scale * rng.normal(size=base.shape)
        if trial % 3 == 0:  # two points swapped: the facets' vertices land elsewhere
            k = rng.choice(len(base), 2, replace=False)
            moved[k] = moved[k[::-1]]
        eps = hold_epsilon._hull_epsilon(moved, 6, 0)[0]
        bound = hold_epsilon._facet_bound(facets, moved, math.inf)
        assert bound <= eps + 1e-12
        bounded += bound > -math.inf
        if scale < 1e-6 and trial % 3:
            tight += 1
            assert bound == pytest.approx(eps, abs=1e-12)
    assert bounded > 100 and tight > 30
    assert hold_epsilon._facet_bound(facets, base[:10], math.inf) == -math.inf  # too few
    # moved clear of the origin (not force-closed): its simplices' planes are still off
    # the origin, but the facets no longer cover every direction from it: no bound
    off = base + 2.0 * np.abs(base).max() * np.eye(6)[0]
    assert hold_epsilon._hull_epsilon(off, 6, 0)[0] == 0.0
    assert hold_epsilon._facet_bound(facets, off, math.inf) == -math.inf


def test_a_family_turning_along_its_hull_is_skipped_by_its_facets(monkeypatch):
    """A grasp turned 3 degrees at a time about z (its epsilon unchanged, each wrench
    moved ~0.05 along the hull) above a least 4 % below it: the Hausdorff bound alone
    skips none of it, the facets carried along skip most; the least is the in-turn one."""
    family = [_turned(_grasp(0.5), 3.0 * k) for k in range(12)]
    families = [family, [_grasp(0.48)]]
    expected = _in_turn(families)
    found = least_epsilons(families, edges=EDGES)
    assert _least(found) == _least(expected)
    made = sum(not math.isnan(e) for e in found[0])
    monkeypatch.setattr(hold_epsilon, "_facet_bound", lambda *a: -math.inf)
    alone = least_epsilons(families, edges=EDGES)
    assert _least(alone) == _least(expected)
    assert sum(not math.isnan(e) for e in alone[0]) == 12 and made <= 3
