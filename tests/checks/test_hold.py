"""The holding analysis (shapecli.checks.hold) against closed forms: jaws on a disk, three
fingers under a sphere, the L1 epsilon of an opposed pinch, the polyhedral cone's error."""

import math

import numpy as np
import pytest

from shapecli import tolerances as tol
from shapecli.checks.hold import (
    Contacts,
    contact_wrenches,
    epsilon,
    force_scale_needed,
    friction_needed,
    gravity_loads,
    hold_loads,
    holds,
    load_margin,
    push_loads,
)

MU, GRIP, RADIUS = 0.3, 2.0, 5.0


def _jaws(mu=MU, planar=True):
    """Two opposite jaws on a disk of radius RADIUS (or a sphere), each pushing up to GRIP."""
    points = [[-RADIUS, 0.0], [RADIUS, 0.0]] if planar else [[-RADIUS, 0, 0], [RADIUS, 0, 0]]
    normals = [[1.0, 0.0], [-1.0, 0.0]] if planar else [[1, 0, 0], [-1, 0, 0]]
    return Contacts(points, normals, friction=mu, max_force=GRIP, planar=planar)


@pytest.mark.parametrize("factor, held", [(0.99, True), (1.01, False)])
def test_jaws_hold_a_tangential_pull_up_to_twice_mu_times_the_grip(factor, held):
    """Each jaw's friction reaches mu F along the jaws' plane: a pull P is held exactly
    when P <= 2 mu F, and needs friction P / (2 F); its margin is 2 mu F / P."""
    pull = factor * 2 * MU * GRIP
    load = [0.0, pull, 0.0, 0.0, 0.0, 0.0]
    assert holds(_jaws(), load) is held
    assert load_margin(_jaws(), load) == pytest.approx(1 / factor, rel=1e-9)
    assert friction_needed(_jaws(), load) == pytest.approx(pull / (2 * GRIP), rel=1e-6)
    assert force_scale_needed(_jaws(), load) == pytest.approx(factor, rel=1e-9)


def _sphere(elevation, mu, radius=1.0):
    """Three fingers at azimuths 0, 120, 240 deg touching a sphere at ``elevation`` below
    its equator, normals through the centre (pushing in and, for elevation > 0, up)."""
    azimuth = np.deg2rad([0.0, 120.0, 240.0])
    c, s = math.cos(elevation), math.sin(elevation)
    points = radius * np.stack([c * np.cos(azimuth), c * np.sin(azimuth), -s * np.ones(3)], 1)
    return Contacts(points, -points / radius, friction=mu, max_force=GRIP)


@pytest.mark.parametrize("elevation_deg", [-20.0, 0.0, 10.0, 20.0, 35.0])
def test_three_fingers_hold_a_sphere_exactly_when_the_closed_form_friction_is_there(
    elevation_deg,
):
    """By symmetry each finger carries W/3. At elevation e below the equator the normal is
    n = (-cos e u, sin e) (u the finger's radial direction) and the meridian tangent up is
    t = (sin e u, cos e); the vertical balance per finger is f_n sin e + f_t cos e = W/3
    with |f_t| <= mu f_n, 0 <= f_n <= F (the horizontal parts cancel over the three at
    120 deg), so its largest lift is F (sin e + mu cos e): the load factor is
    3 F (sin e + mu cos e) / W and the friction needed mu* = max(0, (W/(3F) - sin e)/cos e).
    The meridian is an edge of the 24-edge cone, so these are exact."""
    e, weight = math.radians(elevation_deg), 3.0
    needed = max(0.0, (weight / (3 * GRIP) - math.sin(e)) / math.cos(e))
    load = [0.0, 0.0, -weight, 0.0, 0.0, 0.0]
    assert friction_needed(_sphere(e, 0.5), load) == pytest.approx(needed, rel=1e-6, abs=1e-9)
    for mu in (0.99 * needed, 1.01 * needed):
        margin = 3 * GRIP * (math.sin(e) + mu * math.cos(e)) / weight
        assert load_margin(_sphere(e, mu), load) == pytest.approx(margin, rel=1e-9)
        assert holds(_sphere(e, mu), load) is (mu >= needed)


def test_frictionless_grasps_are_not_force_closed():
    """Two frictionless opposed contacts span only their line's forces; three frictionless
    contacts on a disk, normals through its centre, give no torque: epsilon 0 both."""
    assert epsilon(_jaws(mu=0.0)) == 0.0
    assert epsilon(_jaws(mu=0.0, planar=False)) == 0.0
    azimuth = np.deg2rad([90.0, 210.0, 330.0])
    points = RADIUS * np.stack([np.cos(azimuth), np.sin(azimuth)], 1)
    assert epsilon(Contacts(points, -points / RADIUS, planar=True)) == 0.0
    # with friction the same three are force-closed
    assert epsilon(Contacts(points, -points / RADIUS, friction=0.3, planar=True)) > 0.1


@pytest.mark.parametrize("mu", [0.1, 0.3, 1.0])
def test_an_opposed_pinch_has_the_closed_form_l1_epsilon(mu):
    """A disk of radius r (or a square of half side r) pinched at (-r, 0) and (r, 0),
    torque over r: the edge wrenches (fx, fy, mz/r) are (1, mu, -mu), (1, -mu, mu),
    (-1, mu, mu), (-1, -mu, -mu), a tetrahedron whose faces are all at mu/sqrt(2 + mu^2)
    from the origin (the face through the first three has normal (mu, 1, 1))."""
    expected = mu / math.sqrt(2 + mu * mu)
    assert epsilon(_jaws(mu=mu)) == pytest.approx(expected, abs=1e-9)
    half = 2.0  # the square: the same contacts, the length its half side
    square = Contacts([[-half, 0], [half, 0]], [[1, 0], [-1, 0]], friction=mu, planar=True)
    assert square.length == half
    assert epsilon(square) == pytest.approx(expected, abs=1e-9)
    # a spatial pinch by two points cannot resist a twist about their line
    assert epsilon(_jaws(mu=mu, planar=False)) == 0.0


def test_the_polyhedral_cone_is_within_one_percent_of_the_circular_cone():
    """Jaws on a sphere pulled across their line at angle theta in the tangent plane: the
    circular cones need mu = P/(2F) at every theta; the 24-edge cone needs P/(2F cos(pi/24))
    midway between two edges (0.86 % more) and P/(2F) along one."""
    pull = 1.0
    circular = pull / (2 * GRIP)
    for theta, ratio in ((0.0, 1.0), (math.pi / 24, 1 / math.cos(math.pi / 24))):
        load = [0.0, pull * math.cos(theta), pull * math.sin(theta), 0.0, 0.0, 0.0]
        needed = friction_needed(_jaws(planar=False), load)
        assert needed == pytest.approx(ratio * circular, rel=1e-6)
    assert 1.008 < ratio < 1.01  # it matters, and stays within 1 %
    thetas = np.linspace(0.0, 2 * math.pi, 37)
    found = [
        friction_needed(_jaws(planar=False), [0.0, math.cos(t), math.sin(t), 0.0, 0.0, 0.0])
        for t in thetas
    ]
    assert np.all(np.array(found) / circular <= 1 / math.cos(math.pi / tol.HOLD_CONE_EDGES) + 1e-6)
    assert np.all(np.array(found) / circular >= 1 - 1e-6)


def test_a_palm_without_a_force_bound_holds_what_pushes_into_it():
    """A sphere on a palm without a force bound: gravity into the palm is held with an
    infinite margin, no friction and no force; the palm cannot pull, so gravity +z is not
    held at any friction."""
    palm = Contacts([[0, 0, -1.0]], [[0, 0, 1.0]], friction=0.5, max_force=math.inf)
    results = {h.load: h for h in hold_loads(palm, gravity_loads(0.05))}
    assert results["gravity -z"].held and math.isinf(results["gravity -z"].margin)
    assert results["gravity -z"].friction_needed == 0.0
    assert results["gravity -z"].force_needed == 0.0
    assert not results["gravity +z"].held and results["gravity +z"].margin == 0.0
    assert math.isinf(results["gravity +z"].friction_needed)
    # sideways its friction would need a normal force that nothing balances
    assert not results["gravity +x"].held


def test_the_loads_are_the_physics_checks():
    gravity = gravity_loads(0.05)
    assert list(gravity) == [f"gravity {s}{a}" for a in "xyz" for s in "+-"]
    assert np.allclose(gravity["gravity -z"], [0, 0, -0.05 * 9.81, 0, 0, 0])
    push = push_loads()
    assert list(push) == [f"push {s}{a}" for a in "xy" for s in "+-"]
    assert np.allclose(push["push +y"], [0, 1.5, 0, 0, 0, 0])
    # a push off the centroid brings its torque
    assert np.allclose(push_loads(at=[0, 0, 1.0])["push +x"], [1.5, 0, 0, 0, 1.5, 0])


def test_hold_loads_agrees_with_the_single_load_functions():
    contacts = _sphere(math.radians(15), 0.5)
    loads = {**gravity_loads(0.3), **push_loads()}
    for h in hold_loads(contacts, loads):
        assert h.held is holds(contacts, loads[h.load])
        assert h.margin == pytest.approx(load_margin(contacts, loads[h.load]), rel=1e-9)
        assert h.friction_needed == pytest.approx(
            friction_needed(contacts, loads[h.load]), rel=1e-6, abs=1e-9
        )
        assert h.held is (h.friction_needed <= 0.5 + 1e-7)


def test_a_planar_analysis_refuses_a_load_out_of_its_plane():
    with pytest.raises(ValueError, match="plane"):
        holds(_jaws(), [0.0, 0.0, 1.0, 0.0, 0.0, 0.0])


def _driven_jaws(arm_along: str, torque: float, arm: float = 4.0, planar: bool = True):
    """The jaws of :func:`_jaws` on revolute fingers sharing one motor's ``torque``: each
    finger's pivot ``arm`` from its contact along the tangent y (the normal force has the
    moment f_n arm, a tangential force none) or along the normal (the normal force has
    no moment: the finger cannot squeeze)."""
    from shapecli.checks.hold import Joints

    points = np.array([[-RADIUS, 0.0, 0.0], [RADIUS, 0.0, 0.0]])
    normals = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    if arm_along == "tangent":
        pivots = points + [[0.0, -arm, 0.0], [0.0, arm, 0.0]]
    else:
        pivots = points - normals * arm
    axes = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    # each finger's closing sense: the axis whose moment of its push is positive
    for j in range(2):
        if np.cross(points[j] - pivots[j], normals[j]) @ axes[j] < 0:
            axes[j] = -axes[j]
    joints = Joints(np.array([0, 1]), pivots, axes, torque)
    pts = points[:, :2] if planar else points
    nrm = normals[:, :2] if planar else normals
    return Contacts(pts, nrm, friction=MU, planar=planar, joints=joints)


@pytest.mark.parametrize("planar", [True, False])
@pytest.mark.parametrize("factor, held", [(0.99, True), (1.01, False)])
def test_one_motor_through_two_fingers_holds_mu_torque_over_the_arm(planar, factor, held):
    """Two fingers on one motor of torque T, each pushing at the end of an arm L square to
    its contact's normal: the squeeze f_n = T / (2 L) a finger (their torques share T), so
    a pull along the jaws' plane is held up to 2 mu f_n = mu T / L (a tangential force
    along the arm has no moment: friction costs no torque)."""
    torque, arm = 8.0, 4.0
    pull = factor * MU * torque / arm
    load = [0.0, pull, 0.0, 0.0, 0.0, 0.0]
    contacts = _driven_jaws("tangent", torque, arm, planar)
    assert holds(contacts, load) is held
    assert load_margin(contacts, load) == pytest.approx(1 / factor, rel=1e-7)


def test_a_finger_whose_push_has_no_moment_cannot_squeeze():
    """Pivots on the contacts' normal lines: a normal force has no moment about the joint,
    so no finger torque makes one (and friction along the arm has no moment either, but it
    needs a normal force to exist): no pull is held."""
    contacts = _driven_jaws("normal", torque=8.0)
    assert load_margin(contacts, [0.0, 0.01, 0.0, 0.0, 0.0, 0.0]) == pytest.approx(0.0, abs=1e-9)


def test_loads_along_one_direction_share_one_lp_and_scale_by_their_size():
    """A load k times another along the same direction is held to 1/k of its margin (the
    load factor is a gauge): solved once for both, the margins are the separate LPs'."""
    from shapecli.checks.hold import hold_loads_many

    jaws = _jaws(mu=0.4)
    w = np.array([0.0, 0.3, 0.0, 0.0, 0.0, 0.0])
    loads = {"weight": w, "push": 3.0 * w, "other": np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0])}
    together = hold_loads_many([(jaws, loads)])[0]
    alone = [hold_loads_many([(jaws, {k: v})])[0][0] for k, v in loads.items()]
    for a, b in zip(together, alone, strict=True):
        assert a.load == b.load and a.held == b.held
        assert a.margin == pytest.approx(b.margin, rel=1e-9)
    assert together[1].margin == pytest.approx(together[0].margin / 3.0, rel=1e-12)


@pytest.mark.parametrize("factor", [0.5, 0.97, 1.03])
def test_the_screen_reads_a_margin_to_one_on_the_inscribed_pyramid_and_below_it_exactly(factor):
    """The driven jaws pulled in their tangent plane 15 deg off y (an edge of the 24-edge
    cone, between two of the screen's square pyramid's, along the frame's axes), where
    friction costs no torque: held up to mu T / L on the whole cones, to cos(45)/cos(30) =
    0.816 of it on the pyramid. The screen (``enough=1``) gives the whole cones' margin
    below 1 (factor 0.97 is held on them and not on the pyramid: it must be solved again)
    and a bound of at least 1 above it (0.5: the pyramid's 1.63 of the exact 2)."""
    from shapecli.checks.hold import hold_loads_many

    torque, arm = 8.0, 4.0
    a = math.radians(15.0)
    pull = factor * MU * torque / arm
    load = {"pull": np.array([0.0, math.cos(a), math.sin(a), 0.0, 0.0, 0.0]) * pull}
    jaws = _driven_jaws("tangent", torque, arm, planar=False)
    full = hold_loads_many([(jaws, load)])[0][0]
    screened = hold_loads_many([(jaws, load)], 1.0)[0][0]
    assert full.margin == pytest.approx(1 / factor, rel=1e-7)
    assert screened.held is full.held is (factor < 1)
    half = math.pi / tol.HOLD_SCREEN_EDGES  # the pyramid's half angle between its edges
    assert a <= 2 * half  # the pull lies between its first two edges
    pyramid = math.cos(half) / math.cos(half - a) / factor
    if pyramid >= 1.0:
        assert screened.margin == pytest.approx(pyramid, rel=1e-7)
    else:
        assert screened.margin == pytest.approx(full.margin, rel=1e-9)


def test_a_coarser_cone_is_every_kth_edge_of_the_contacts_own():
    """The epsilon's 8-edge pyramid taken from 24-edge contacts is the 8-edge contacts' own
    (the same wrenches to round-off, the same epsilon); an edge count that does not divide
    the contacts' is refused."""
    a, e = np.radians([0.0, 120.0, 240.0]), np.radians(-10.0)  # a fingertip grasp
    points = np.stack([np.cos(a) * np.cos(e), np.sin(a) * np.cos(e), np.full(3, np.sin(e))], 1)
    normals = -points
    fine = Contacts(points, normals, 0.5, edges=24)
    coarse = Contacts(points, normals, 0.5, edges=8)
    assert np.allclose(contact_wrenches(fine, 8), contact_wrenches(coarse), atol=1e-15)
    assert epsilon(fine, 8) == pytest.approx(epsilon(coarse), abs=1e-14)
    assert epsilon(coarse) > 0
    with pytest.raises(ValueError, match="not every k-th"):
        contact_wrenches(fine, 7)
