"""The loads a grasp is held against (the physics check's protocol, thesis §9.2): the
object's weight in each of the six axis directions and the pushes in the palm's plane, as
wrenches (force, torque about the centre) named as `shapecli simulate` names its tests."""

from __future__ import annotations

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.hold_contacts import as_3d

__all__ = ["gravity_loads", "push_loads"]


def gravity_loads(mass: float, g: float = tol.HOLD_GRAVITY) -> dict[str, np.ndarray]:
    """The six gravity loads on an object of ``mass`` (kg; N with g in m/s^2), named
    ``gravity +x`` ... ``gravity -z`` after gravity's direction: a force m g through the
    centroid (no torque about it), as the physics check turns gravity."""
    return _axis_loads("gravity", mass * g, np.eye(3))


def push_loads(
    force: float = tol.HOLD_PUSH_N, plane_normal=(0.0, 0.0, 1.0), at=None, centre=None
) -> dict[str, np.ndarray]:
    """Four pushes of ``force`` (N) in the plane normal to ``plane_normal`` (the palm's,
    default z: along +-x and +-y), named ``push +x`` ... ``push -y`` after the plane's axes
    (u = the first of x, y, z not along the normal, projected into the plane; v = normal x
    u; named u and v unless they are coordinate axes): applied at ``at`` (default the
    centroid), their torque taken about ``centre`` (default the origin)."""
    n = np.asarray(plane_normal, float)
    n = n / np.linalg.norm(n)
    axis = next(e for e in np.eye(3) if abs(e @ n) < 0.9)
    u = axis - (axis @ n) * n
    u /= np.linalg.norm(u)
    axes = np.stack([u, np.cross(n, u)])
    names = tuple(_axis_name(a, default) for a, default in zip(axes, ("u", "v"), strict=True))
    loads = _axis_loads("push", force, axes, names)
    if at is None:
        return loads
    arm = as_3d(np.asarray(at, float)[None])[0] - (
        np.zeros(3) if centre is None else as_3d(np.asarray(centre, float)[None])[0]
    )
    return {name: np.concatenate([w[:3], np.cross(arm, w[:3])]) for name, w in loads.items()}


def _axis_name(axis: np.ndarray, default: str) -> str:
    """An axis's name: x, y or z (a leading - for the negative one) when it is one."""
    for i, name in enumerate("xyz"):
        if abs(abs(axis[i]) - 1.0) < 1e-12:
            return name if axis[i] > 0 else f"-{name}"
    return default


def _axis_loads(
    kind: str, size: float, axes: np.ndarray, names=("x", "y", "z")
) -> dict[str, np.ndarray]:
    """Forces of ``size`` along +- each axis, no torque, named ``KIND +NAME``/``KIND -NAME``."""
    return {
        f"{kind} {sign}{name}": np.concatenate([sgn * size * axis, np.zeros(3)])
        for axis, name in zip(axes, names, strict=False)
        for sign, sgn in (("+", 1.0), ("-", -1.0))
    }
