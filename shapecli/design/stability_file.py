"""A grasp_stability design's study (thesis §7.2) from its design file alone.

design.json keeps the task's ``grasp_stability`` section (its JSON form, defaults filled
in); with it, the file's mechanism, profile and first family give what the study reads of
the task and of the :class:`~shapecli.design.planar.PlanarDesign` (the same numbers: design.json
writes every float exactly), so ``shapecli simulate DESIGN.json`` runs the study that
``shapecli simulate TASK.yaml`` runs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shapecli.design.file import DesignFile
from shapecli.design.part import design_mechanism_of
from shapecli.spec import Spec

__all__ = ["STABILITY_KEY", "StudyDesign", "StudyFamily", "StudyTask", "stability_study_inputs"]

STABILITY_KEY = "grasp_stability"  # design.json's section: the task's, as written there


@dataclass(frozen=True)
class StudyFamily:
    """What the study reads of a design's family: its samples' l and its shape."""

    l: np.ndarray
    shape: np.ndarray
    shape_normals: np.ndarray


@dataclass(frozen=True)
class StudyTask:
    """What the study reads of a task (:mod:`shapecli.checks.stability`,
    :mod:`shapecli.sim.stability`, the figure)."""

    name: str
    kind: str
    source: str
    mechanism: object
    stability: Spec
    export: Spec  # its ``part``: the part's dimensions


@dataclass(frozen=True)
class StudyDesign:
    """What the study reads of a planar design, from its file."""

    data: dict
    units: str
    families: list
    profile_points: np.ndarray
    profile_normals: np.ndarray

    def to_dict(self) -> dict:
        return self.data


def stability_study_inputs(
    design: DesignFile, source: str, part_model
) -> tuple[StudyTask, StudyDesign]:
    """(the task, the design) of a design file with a ``grasp_stability`` section, as the
    study takes them; ``part_model``: the file's part dimensions
    (``config.design_part_model``)."""
    profile = design.profile
    points, normals = profile.points, profile.normals
    # each family's shape: its segment of the joined profile (bridges have theirs)
    segments = {s.name: s for s in profile.segments if not s.bridge}
    families = []
    for fam in design.families:
        cut = slice(segments[fam.name].start, segments[fam.name].stop)
        families.append(StudyFamily(fam.l, points[cut], normals[cut]))
    task = StudyTask(
        name=design.name,
        kind=design.mechanism.type,
        source=source,
        mechanism=design_mechanism_of(design),
        stability=Spec(dict(design.stability)),
        export=Spec({"part": part_model}),
    )
    return task, StudyDesign(design.data, design.units, families, points, normals)
