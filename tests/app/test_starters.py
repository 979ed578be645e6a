"""`shapecli new`'s starters are the shipped task files, kept once as package data."""

import tomllib
from fnmatch import fnmatch

import pytest

from shapecli.app.starters import STARTERS, starter, starter_file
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
    for file in STARTERS.values():
        assert any(fnmatch(f"starters/{file}", p) for p in patterns), file
    assert sorted(p.name for p in (ROOT / "shapecli" / "starters").iterdir()) == sorted(
        STARTERS.values()
    )


@pytest.mark.slow
def test_every_starter_is_valid_as_written(runner, tmp_path, shipped):
    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task

    assert set(STARTERS) == {"cam", "gripper", "linkage", "mlab-hand"}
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
