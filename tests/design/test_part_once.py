"""A gripper's whole part is built once per synth: the part the clearance check measured is
the part the exporter writes (and the exporter alone builds the same one)."""

from __future__ import annotations

import pytest

import shapecli.design.part as design_part
from shapecli.app.pipeline import Options, run
from shapecli.config import load_task
from shapecli.export import export_files
from tests.helpers import TASKS


@pytest.mark.slow  # a gripper synthesised, checked and exported: ~4 s
def test_a_grippers_part_is_built_once_and_exported_as_checked(monkeypatch):
    task = load_task(TASKS / "pickup_tool.yaml")  # a gripper with a palm: a routed web
    assert task.gripper is not None and task.export.formats
    builds = []
    build = design_part.build_part

    def counted(*args, **kwargs):
        builds.append(1)
        return build(*args, **kwargs)

    monkeypatch.setattr(design_part, "build_part", counted)
    outcome = run(task, Options())
    assert len(builds) == 1
    assert outcome.design.part is not None
    # the exporter called alone builds the part again, and writes the same bytes
    spec = task.export
    alone = export_files(outcome.design_dict, spec.part, spec.formats, None, spec.annotate)
    assert len(builds) == 2
    assert alone == {k: v for k, v in outcome.files.items() if k != "design.json"}
