"""A planar gripper's layout: one finger or two (the second the mirror image of the first
about the vertical line x = ``axis_x``, in the same plane or not) and the palm the objects
rest on (docs/conventions.md §4, the design file's ``gripper`` section).

The task's ``gripper`` section and a design file's are read into one :class:`GripperLayout`
(:func:`gripper_layout`): the palm's rectangle, the clearance, the stops and the margin
read its fields.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

__all__ = ["GripperLayout", "Palm", "gripper_layout"]

DEFAULT_PALM_THICKNESS = 5.0  # a palm section without a thickness (files before it had one)


@dataclass(frozen=True)
class Palm:
    """The palm: the height of its top face, its thickness, and its half width about the
    axis (None: unbounded, the ground)."""

    height: float
    thickness: float
    half_width: float | None


@dataclass(frozen=True)
class GripperLayout:
    """The gripper's fingers and palm; ``spec`` the section as written (for the design
    file, which keeps it)."""

    fingers: int
    axis_x: float
    coplanar: bool
    palm: Palm | None
    spec: Mapping

    @property
    def mirrored(self) -> bool:
        """Two fingers, the second the first's mirror image."""
        return self.fingers == 2

    @property
    def fingers_meet(self) -> bool:
        """Two fingers in one plane: they can meet each other."""
        return self.fingers == 2 and self.coplanar

    def with_palm_half_width(self, half_width: float) -> GripperLayout:
        return replace(self, palm=replace(self.palm, half_width=half_width))

    def scaled(self, scale: float) -> GripperLayout:
        """The layout with its lengths times ``scale`` (in other units)."""
        palm = self.palm
        if palm is not None:
            half = None if palm.half_width is None else palm.half_width * scale
            palm = Palm(palm.height * scale, palm.thickness * scale, half)
        return replace(self, axis_x=self.axis_x * scale, palm=palm)

    @property
    def has_assembly(self) -> bool:
        """More than its one part: a second finger or a palm."""
        return self.fingers == 2 or self.palm is not None


def gripper_layout(section: GripperLayout | Mapping | None) -> GripperLayout | None:
    """The layout of a ``gripper`` section (its task-file or design-file form; a layout
    as it is); None without one."""
    if section is None or isinstance(section, GripperLayout):
        return section
    if not section:
        return None
    palm = section.get("palm")
    half = None if not palm else palm.get("half_width")
    return GripperLayout(
        int(section.get("fingers", 1)),
        float(section.get("axis_x", 0.0)),
        bool(section.get("coplanar", True)),
        None
        if not palm
        else Palm(
            float(palm.get("height", 0.0)),
            float(palm.get("thickness", DEFAULT_PALM_THICKNESS)),
            None if half is None else float(half),
        ),
        dict(section),
    )
