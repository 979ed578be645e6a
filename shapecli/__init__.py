"""shapecli: shape for contact.

Synthesise the shape of a rigid effector (finger, gripper jaw, cam) driven by a known
1-DOF mechanism from the contacts it must make (Rodriguez, *Shape For Contact*, CMU 2013).
"""

__all__ = ["__version__"]

__version__ = "0.1.0"
