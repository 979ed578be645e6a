"""1-DOF mechanisms that drive an effector (thesis §3; docs/conventions.md §1, §3).

A mechanism is a smooth map A: T -> SE(2), T = ``travel`` = [t_min, t_max], normalised so
that A(0) = identity: the effector's shape is given in the workspace frame W at t = 0 (the
thesis's orbit space, §3.3). t grows in the closing direction.

Frame names read right to left and cancel the inner frame: ``T_world_effector`` maps
effector coordinates to world coordinates, ``p_world`` is a point in W. Because A(0) = I,
effector coordinates *are* world coordinates at t = 0, so A(t) = ``T_world_effector(t)``.

Every mechanism implements the :class:`Mechanism` protocol:

``pose(t)``
    (..., 3, 3) homogeneous SE(2) stack for an array of t of shape (...).
``velocity(p, t)``
    the motion field v(p, t) = dA/dt A(t)^-1 p (§3.1, Def. 2) for points p (..., 2).
``travel``
    (t_min, t_max) in internal units (radians for angular mechanisms, task length units
    otherwise).
"""

from __future__ import annotations

from shapecli.geometry.se2 import inverse_pose, rotation
from shapecli.mechanisms.base import Mechanism
from shapecli.mechanisms.double_revolute import DoubleRevolute
from shapecli.mechanisms.elliptic_trammel import EllipticTrammel
from shapecli.mechanisms.four_bar import FourBar
from shapecli.mechanisms.poses import PoseTable
from shapecli.mechanisms.poses3d import PoseTable3D
from shapecli.mechanisms.prismatic import Prismatic
from shapecli.mechanisms.revolute import Revolute
from shapecli.mechanisms.revolute3d import Revolute3D

__all__ = [
    "KINDS",
    "DoubleRevolute",
    "EllipticTrammel",
    "FourBar",
    "Mechanism",
    "PoseTable",
    "PoseTable3D",
    "Prismatic",
    "Revolute",
    "Revolute3D",
    "from_spec",
    "inverse_pose",
    "rotation",
]

# the task file's mechanism type -> the class that builds it from its section
KINDS = {
    "revolute": Revolute,
    "prismatic": Prismatic,
    "four_bar": FourBar,
    "hoekens": FourBar,
    "elliptic_trammel": EllipticTrammel,
    "poses": PoseTable,
    "revolute3d": Revolute3D,
    "double_revolute": DoubleRevolute,
    "poses3d": PoseTable3D,
}


def from_spec(spec) -> Mechanism:
    """The core mechanism of a resolved ``mechanism`` section (a Spec with ``type``)."""
    return KINDS[spec.type].from_spec(spec)
