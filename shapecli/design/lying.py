"""Where cylinders lying on the palm meet the hand's fingers (thesis Fig. 34, prismatic
enveloping), found on the finger made without the grasp's strips (``auto``).

Fingers 1 and 2 meet a lying cylinder across their bases: where on the crowned flank it
lands follows from the rest of the finger, so their elevation, offset and start are their
first touches (``oblique_elevation_deg: auto``). One motor closes all three fingers
through springs (thesis §7.2, §8.2), so a finger that touches first pushes the cylinder
until the others arrive: with ``axis_x: auto`` each cylinder is laid where finger 0 and
fingers 1, 2 first touch it at the same configuration (a cylinder along y is a circle r
wide in finger 0's plane but an ellipse 2 r wide in the others': on the palm's axis they
reach it tens of degrees first), and with ``finger0: auto`` finger 0's contact is where it
first meets it.
"""

from __future__ import annotations

import math

import numpy as np

from shapecli.checks.first_contact3d import first_touch_spheres
from shapecli.errors import InfeasibleFamily
from shapecli.geometry.se3 import rz
from shapecli.targets.hand_frame import FINGER_AZIMUTHS, strip_name, to_finger0
from shapecli.targets.hand_grasps import along_radius

__all__ = ["axis_from_first_touch", "finger0_from_first_touch", "oblique_from_first_touch"]

FINGER = 1  # fingers 1 and 2 are mirror images: finger 1's touches give both
TOGETHER_DEG = 0.01  # fingers 0 and 1 first touch a cylinder within this of each other:
# far below the few degrees that let one push the object before the other arrives, and
# well above the first-touch configuration's own precision (~1e-6 rad on a smooth surface)
TOGETHER_ROUNDS = 40  # false-position rounds at most (a handful on the MLab finger)
AXIS_RADII = 5  # radii the axis is found at, linear between (on the MLab finger the axis
# is within 2e-3 in of a line over the radii; each first touch costs ~30 ms whatever the count)
FAR_STEPS = 6  # the bracket's far end moved at most so often (nearer or further)


def _radii(grasp):
    lo, hi = grasp.radius
    return np.linspace(lo, hi, grasp.samples)


def _cylinders(x0, r):
    centres = np.stack([np.broadcast_to(x0, r.shape), np.zeros_like(r), r], -1)
    return centres, np.broadcast_to([0.0, 1.0, 0.0], centres.shape)


def _touch(mechanism, surface, x0, r, finger: int):
    """First touch of ``finger`` with the cylinders of radii ``r`` lying along y through
    x = ``x0`` (finger 0's frame)."""
    centres, axes = _cylinders(x0, r)
    c0, a0 = to_finger0(finger, centres, axes)
    return first_touch_spheres(mechanism, surface, c0, r, axes=a0)


def _name(grasp, index: int, finger: int) -> str:
    return strip_name(grasp.name or f"prismatic_enveloping-{index}", finger)


def axis_from_first_touch(mechanism, surface, grasp, index: int, palm_radius: float):
    """The grasp with ``axis_x`` (a list at ``AXIS_RADII`` evenly spaced radii) where finger 0
    and finger 1 first touch each cylinder at the same configuration, and finger 0's
    elevation there (:func:`finger0_from_first_touch`). Finger 0 touches sooner the further
    the axis lies towards it and finger 1 later, so the difference of their touches falls
    monotonically along x: bracketed from the palm's axis towards finger 0 (:func:`_bracket`)
    and solved by false position (Illinois) to ``TOGETHER_DEG``."""
    lo_r, hi_r = grasp.radius
    r = np.linspace(lo_r, hi_r, min(AXIS_RADII, grasp.samples))

    def gap(x):  # deg; NaN where a finger never touches within its travel
        t0 = _touch(mechanism, surface, x, r, 0).t
        t1 = _touch(mechanism, surface, x, r, FINGER).t
        return np.degrees(t0 - t1)

    def fail(i: int, x: float, why: str):
        missing = [
            k for k in (0, FINGER) if not np.isfinite(_touch(mechanism, surface, x, r, k).t[i])
        ]
        if missing:  # say which finger, not a NaN
            why = (
                f"finger {missing[0]} never touches it within its travel with its axis at x {x:.3g}"
            )
        raise InfeasibleFamily(
            _name(grasp, index, 0),
            round(i * (grasp.samples - 1) / max(len(r) - 1, 1)),  # the nearest sample
            f"lying cylinder r = {r[i]:.6g}: {why}, so no axis where the fingers touch it "
            "together can be derived (auto)",
            "give axis_x",
        )

    lo, f_lo, hi, f_hi = _bracket(gap, r, palm_radius, fail)
    x, f = _false_position(gap, lo, f_lo, hi, f_hi)
    if not np.all(np.abs(f) <= TOGETHER_DEG):
        i = int(np.argmax(np.where(np.isfinite(f), np.abs(f), np.inf)))
        fail(i, x[i], f"fingers 0 and {FINGER} first touch it {abs(f[i]):.3g} deg apart at best")
    found = grasp.replace(axis_x=tuple(float(v) for v in x))
    return finger0_from_first_touch(mechanism, surface, found, index)


def _bracket(gap, r, palm_radius: float, fail):
    """(lo, gap there, hi, gap there) per radius with the gap positive at lo and negative at
    hi (or within ``TOGETHER_DEG`` at an end). From the palm's axis towards the finger that
    comes second: a far end 2 r / 3 away (identical fingers meet a circle r wide and an
    ellipse 2 r wide alike with the axis r / 3 towards finger 0), moved out by its own step
    while the gap keeps its sign (that point the new near end, up to the palm's rim) and
    halved back towards the near end where a finger cannot touch (``FAR_STEPS`` moves)."""
    near = np.zeros_like(r)
    f_near = gap(near)
    if not np.all(np.isfinite(f_near)):
        i = int(np.flatnonzero(~np.isfinite(f_near))[0])
        fail(i, 0.0, "")
    f_axis = f_near
    way = np.where(f_near < 0, -1.0, 1.0)  # towards finger 0 where finger 1 comes first
    rim = np.maximum(palm_radius - r, 0.0)
    far = way * np.minimum(2.0 * r / 3.0, rim)
    f_far = gap(far)
    for _ in range(FAR_STEPS):
        lost = ~np.isfinite(f_far)
        short = ~lost & (f_far * f_near > TOGETHER_DEG**2) & (np.abs(far) < rim)
        if not (lost.any() or short.any()):
            break
        step = far - near
        near, f_near = np.where(short, far, near), np.where(short, f_far, f_near)
        out = np.clip(far + step, -rim, rim)
        far = np.where(lost, 0.5 * (near + far), np.where(short, out, far))
        f_far = gap(far)
    lo, f_lo = np.where(f_near >= f_far, near, far), np.fmax(f_near, f_far)
    hi, f_hi = np.where(f_near >= f_far, far, near), np.fmin(f_near, f_far)
    ok = ((f_lo > 0) & (f_hi < 0)) | (np.abs(f_lo) <= TOGETHER_DEG) | (np.abs(f_hi) <= TOGETHER_DEG)
    if not np.all(ok):
        i = int(np.flatnonzero(~ok)[0])
        fail(
            i,
            float(far[i]),
            f"fingers 0 and {FINGER} do not first touch it at one configuration with its axis "
            f"anywhere from x 0 to {far[i]:.3g} (their touches {f_axis[i]:.3g} and "
            f"{f_far[i]:.3g} deg apart at the ends)",
        )
    return lo, f_lo, hi, f_hi


def _false_position(gap, lo, f_lo, hi, f_hi):
    """(x, gap there) per radius: false position with Illinois's halving (an end kept twice
    running has its value halved, so one end cannot stall it) from the bracket, each
    radius left where its gap is within ``TOGETHER_DEG`` (an end already so, or a round);
    stops at ``TOGETHER_ROUNDS`` or where a finger cannot touch."""
    at_lo, at_hi = np.abs(f_lo) <= TOGETHER_DEG, np.abs(f_hi) <= TOGETHER_DEG
    x = np.where(at_lo, lo, hi)
    f = np.where(at_lo, f_lo, f_hi)
    active = ~(at_lo | at_hi)
    last = np.zeros(lo.shape, dtype=bool)  # the low end moved last round
    for n in range(TOGETHER_ROUNDS):
        if not active.any():
            break
        denominator = np.where(active, f_hi - f_lo, -1.0)
        x = np.where(active, (lo * f_hi - hi * f_lo) / denominator, x)
        f = np.where(active, gap(x), f)
        if not np.all(np.isfinite(f)):
            break
        up = f > 0  # finger 1 still first: the root lies further towards finger 0
        again = (up == last) & (n > 0)
        moved = active & (np.abs(f) > TOGETHER_DEG)
        f_hi = np.where(moved, np.where(up, np.where(again, 0.5 * f_hi, f_hi), f), f_hi)
        f_lo = np.where(moved, np.where(up, f, np.where(again, 0.5 * f_lo, f_lo)), f_lo)
        hi = np.where(moved & ~up, x, hi)
        lo = np.where(moved & up, x, lo)
        last, active = np.where(moved, up, last), moved
    return x, f


def finger0_from_first_touch(mechanism, surface, grasp, index: int):
    """The grasp with finger 0's ``elevation_deg`` (a list at its sample radii) where it
    first touches the cylinders on ``surface`` (in its centre plane: a crowned finger meets
    a cylinder along y on its centre line, the normal through the axis)."""
    r = _radii(grasp)
    x0 = along_radius(grasp, grasp.axis_x, r)
    touch = _touch(mechanism, surface, x0, r, 0)
    missed = np.flatnonzero(~np.isfinite(touch.t))
    if missed.size:
        i = int(missed[0])
        raise InfeasibleFamily(
            _name(grasp, index, 0),
            i,
            f"finger 0 never touches the lying cylinder r = {r[i]:.6g} within its travel on "
            "the finger made without its strips, so no contact can be derived (finger0: auto)",
            "give axis_x, or name the circular_enveloping grasp whose strip finger 0 shares",
        )
    p = touch.point
    psi = np.degrees(np.arctan2(p[:, 2] - r, p[:, 0] - x0))
    return grasp.replace(elevation_deg=tuple(float(v) for v in psi))


def oblique_from_first_touch(mechanism, surface, grasp, index: int):
    """A prismatic enveloping grasp with fingers 1 and 2's elevation, offset (lists at its
    sample radii) and start where finger 1 first touches its cylinders on ``surface``."""
    r = _radii(grasp)
    x0 = along_radius(grasp, grasp.axis_x, r)
    touch = _touch(mechanism, surface, x0, r, FINGER)
    name = _name(grasp, index, FINGER)
    missed = np.flatnonzero(~np.isfinite(touch.t))
    if missed.size:
        i = int(missed[0])
        raise InfeasibleFamily(
            name,
            i,
            f"finger {FINGER} never touches the lying cylinder r = {r[i]:.6g} within its travel "
            "on the finger made without its strips, so no contact can be derived (auto)",
            "give oblique_elevation_deg, offset and oblique_start_deg",
        )
    phi = FINGER_AZIMUTHS[FINGER]
    p = touch.point @ rz(phi).T  # finger 1's contact in W
    beta = np.degrees(np.arctan2(p[:, 2] - r, x0 - p[:, 0]))
    side = -1.0  # finger 1's bevel leans to -y (targets.hand_grasps.lying_cylinders)
    offset = side * (p[:, 1] * math.cos(-phi) + math.sin(-phi) * p[:, 0])
    if not (offset > 0).all():
        i = int(np.flatnonzero(offset <= 0)[0])
        raise InfeasibleFamily(
            name,
            i,
            f"finger {FINGER} first touches the lying cylinder r = {r[i]:.6g} on the wrong side "
            f"of its centre line (offset {offset[i]:.3g}), so no flank contact can be derived",
            "give oblique_elevation_deg, offset and oblique_start_deg",
        )
    return grasp.replace(
        oblique_elevation_deg=tuple(float(b) for b in beta),
        offset=tuple(float(o) for o in offset),
        oblique_start_deg=math.degrees(float(touch.t[0])),
    )
