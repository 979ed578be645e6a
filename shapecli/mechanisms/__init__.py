"""1-DOF mechanisms that drive an effector (thesis §3; DESIGN.md §1, §3).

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

from shapecli.mechanisms.base import Mechanism, from_model, inverse_pose, rotation
from shapecli.mechanisms.elliptic_trammel import EllipticTrammel
from shapecli.mechanisms.four_bar import FourBar, LinkageError
from shapecli.mechanisms.poses import PoseTable
from shapecli.mechanisms.prismatic import Prismatic
from shapecli.mechanisms.revolute import Revolute

__all__ = [
    "EllipticTrammel",
    "FourBar",
    "LinkageError",
    "Mechanism",
    "PoseTable",
    "Prismatic",
    "Revolute",
    "from_model",
    "inverse_pose",
    "rotation",
]
