"""A task's object files followed to another folder (the search's resolved file in its
output folder): relative paths rewritten, absolute ones and the rest of the text kept."""

import shutil
from pathlib import Path

from shapecli.config import load_task
from shapecli.config.relocate import relocated
from tests.helpers import TASKS


def test_a_resolved_task_written_elsewhere_still_finds_its_outline(tmp_path):
    text = (TASKS / "outline_gripper.resolved.yaml").read_text()
    moved = relocated(text, TASKS, tmp_path / "out" / "nuts")
    assert "{dxf: parts/hex-nut.dxf" in text and "{dxf: parts/hex-nut.dxf" not in moved
    assert moved.count("\n") == text.count("\n")  # the comments and lines kept
    target = tmp_path / "out" / "nuts" / "nuts.resolved.yaml"
    target.parent.mkdir(parents=True)
    target.write_text(moved)
    task = load_task(target)  # reads ../../.../tasks/parts/hex-nut.dxf
    assert task.targets and task.name == "outline-gripper"
    assert relocated(text, TASKS, TASKS) == text


def test_every_source_of_a_list_is_moved_and_an_absolute_path_kept(tmp_path):
    nut = (TASKS / "parts" / "hex-nut.dxf").resolve()
    text = (
        "targets:\n"
        "  - type: outline\n"
        "    object:\n"
        "      - {dxf: parts/a.dxf, layer: OUTLINE}\n"
        f"      - {{dxf: {nut}, layer: OUTLINE}}\n"
        "      - {svg: 'my parts/b.svg', id: nut}\n"
        "name: x  # a comment\n"
    )
    moved = relocated(text, Path("jobs"), Path("jobs/out"))
    assert '{dxf: "../parts/a.dxf", layer: OUTLINE}' in moved
    assert f"{{dxf: {nut}, layer: OUTLINE}}" in moved
    assert '{svg: "../my parts/b.svg", id: nut}' in moved
    assert moved.endswith("name: x  # a comment\n")
    shutil.rmtree(tmp_path, ignore_errors=True)


def test_a_resolved_hand_task_written_elsewhere_still_finds_its_mesh(tmp_path):
    text = (TASKS / "egg_hand.resolved.yaml").read_text()
    moved = relocated(text, TASKS, tmp_path / "out" / "eggs")
    assert "{mesh: parts/egg.stl" in text and "{mesh: parts/egg.stl" not in moved
    target = tmp_path / "out" / "eggs" / "egg-hand.resolved.yaml"
    target.parent.mkdir(parents=True)
    target.write_text(moved)
    task = load_task(target)
    assert task.hand is not None and len(task.hand.meshes) == 1
