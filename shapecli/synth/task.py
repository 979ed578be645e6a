"""The synthesis problem: what :func:`shapecli.synth.synthesize` takes (docs/conventions.md §3).

``config.resolve`` builds a :class:`Task` from a validated task file; the core never sees
the file or its pydantic models, only this: a mechanism, contact families, the planned
targets and the task's sections as frozen :class:`~shapecli.spec.Spec` objects.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from shapecli.spec import Spec

__all__ = ["Task"]


@dataclass(frozen=True)
class Task:
    """A validated task resolved into core objects.

    Attributes
    ----------
    name, units : str
    mechanism : Mechanism
        The core mechanism (radians, task units).
    mechanism_spec : Spec
        The task's ``mechanism`` section with defaults filled in (task-file units), as the
        design file records it.
    families : list of ContactFamily
        The planar contact families (explicit and generated), or the hand's strips.
    starts : list of float or None
        Start configuration of each family (rad or length); None: chosen by the solver
        for the smoothest bridge from the previous family.
    size : float, task units
        The diagonal of the bounding box of every contact point and the mechanism's fixed
        geometry. Relative tolerances scale with it.
    source : str
        Where the task came from (file path), for messages.
    lines : dict
        YAML path tuple -> 1-based line, for messages about a part of the task.
    family_paths : dict
        Family name -> the YAML path it comes from (a generated family: its section).
    targets : list of TargetPlan
        The grasp targets planned: their families (in ``families``) and the object
        instances the first-contact check closes the gripper on.
    hand : HandPlan or None
        A spatial hand task's strips, patches and check objects.
    hand_spec, gripper, stability : Spec or None
        The ``hand``, ``gripper`` and ``grasp_stability`` sections.
    notes : tuple of Diagnostic
        What deriving the task changed (a widened travel), reported with the design.
    export : Spec
        The ``export`` section (formats and the part's dimensions).
    simulation : Spec or None
        The ``simulation`` section (`shapecli simulate` reads it from design.json).
    min_radius : float or None, task units
        The smallest concave radius of curvature the design may have (a cutter's or a
        nozzle's radius; thesis §9.2); None: curvature is reported only.
    search : Spec or None
        The ``search`` section (how the design search judges a candidate).
    """

    name: str
    units: str
    mechanism: Any
    mechanism_spec: Spec
    families: list
    starts: list[float | None]
    size: float
    export: Spec
    source: str = "<task>"
    lines: dict = field(default_factory=dict, repr=False, compare=False)
    family_paths: dict = field(default_factory=dict, repr=False, compare=False)
    targets: list = field(default_factory=list, repr=False, compare=False)
    hand: Any = field(default=None, repr=False, compare=False)
    hand_spec: Spec | None = field(default=None, repr=False, compare=False)
    gripper: Spec | None = field(default=None, repr=False, compare=False)
    stability: Spec | None = field(default=None, repr=False, compare=False)
    notes: tuple = field(default=(), repr=False, compare=False)
    simulation: Spec | None = field(default=None, repr=False, compare=False)
    min_radius: float | None = field(default=None, repr=False, compare=False)
    search: Spec | None = field(default=None, repr=False, compare=False)

    @property
    def kind(self) -> str:
        """The mechanism's type as the task file names it."""
        return self.mechanism_spec.type
