"""`shapecli new`'s starters are the shipped task files, kept once as package data."""

import tomllib
from fnmatch import fnmatch

import pytest

from shapecli.app.starters import STARTERS, starter, starter_file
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
