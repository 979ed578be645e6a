"""`shapecli new`'s starters are the shipped task files, kept once as package data."""

import tomllib
from fnmatch import fnmatch

import pytest

from shapecli.app.starters import STARTER_PARTS, STARTERS, starter, starter_file, starter_parts
from shapecli.cli import app
from tests.helpers import ROOT, TASKS


@pytest.mark.parametrize("kind", sorted(STARTERS))
def test_a_starter_is_its_shipped_task_with_the_name_set(kind):
    shipped = (TASKS / STARTERS[kind]).read_text(encoding="utf-8")
    assert starter_file(kind) == shipped, f"copy shapecli/starters/{STARTERS[kind]} to tasks/"
    text = starter(kind, "my-task")
    if STARTERS[kind].endswith(".resolved.yaml"):  # without the search's header line
        shipped = shipped.split("\n", 1)[1]
    name = next(line for line in shipped.splitlines() if line.startswith("name: "))
    assert text == shipped.replace(name, "name: my-task", 1)


def test_the_starters_are_declared_package_data():
    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "package-data"
    ]["shapecli"]
    parts = [p for files in STARTER_PARTS.values() for p in files]
    for file in [*STARTERS.values(), *parts]:
        assert any(fnmatch(f"starters/{file}", p) for p in patterns), file
    packaged = ROOT / "shapecli" / "starters"
    assert sorted(p.name for p in packaged.glob("*.yaml")) == sorted(STARTERS.values())
    assert sorted(str(p.relative_to(packaged)) for p in packaged.glob("parts/*")) == sorted(parts)


def test_a_starters_parts_are_the_shipped_ones():
    for kind, rels in STARTER_PARTS.items():
        for rel, data in starter_parts(kind).items():
            assert rel in rels and data == (TASKS / rel).read_bytes(), rel


def test_new_writes_the_object_file_its_task_reads(runner, tmp_path):
    path = tmp_path / "jobs" / "nuts.yaml"
    result = runner.invoke(app, ["new", "outline-gripper", str(path)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "jobs" / "parts" / "hex-nut.dxf").read_bytes() == (
        TASKS / "parts" / "hex-nut.dxf"
    ).read_bytes()
    assert "wrote " + str(tmp_path / "jobs" / "parts" / "hex-nut.dxf") in result.output
    valid = runner.invoke(app, ["validate", str(path)])
    assert valid.exit_code == 0, valid.output
    # a second starter beside it shares the same part; a different file there is kept
    again = runner.invoke(app, ["new", "outline-gripper", str(tmp_path / "jobs" / "b.yaml")])
    assert again.exit_code == 0, again.output
    (tmp_path / "jobs" / "parts" / "hex-nut.dxf").write_text("mine")
    refused = runner.invoke(app, ["new", "outline-gripper", str(tmp_path / "jobs" / "c.yaml")])
    assert refused.exit_code == 2 and "hex-nut.dxf: exists; use --force" in refused.stderr
    assert not (tmp_path / "jobs" / "c.yaml").exists()


@pytest.mark.slow
def test_every_starter_is_valid_as_written(runner, tmp_path, shipped):
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task

    assert set(STARTERS) == {"cam", "gripper", "linkage", "mlab-hand", "outline-gripper"}
    # the hand's starter is the shipped resolved file (the search's output for its spec)
    resolved = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text().split("\n", 1)[1]
    for kind in STARTERS:
        path = tmp_path / f"my {kind}.yaml"
        result = runner.invoke(app, ["new", kind, str(path)])
        assert result.exit_code == 0, result.output
        task = load_task(path)
        assert task.name == f"my-{kind}"
        # the hand's starter is the resolved file but for its name line: its design is the
        # shipped one (synthesised once for the run)
        if kind == "mlab-hand":
            written = path.read_text().replace("name: my-mlab-hand\n", "name: mlab-hand\n", 1)
            assert written == resolved
            assert shipped.design("mlab_hand.resolved").passed
        else:
            assert synthesize_design(task).passed
    again = runner.invoke(app, ["new", "cam", str(tmp_path / "my cam.yaml")])
    assert again.exit_code == 2 and "exists; use --force" in again.stderr
    unknown = runner.invoke(app, ["new", "tripod", str(tmp_path / "t.yaml")])
    assert unknown.exit_code == 2 and "tripod" in unknown.stderr
