"""Bad task files: each gives one clear line naming file, line and YAML path; exit 2; no output.

Every file in tests/data/bad_tasks starts with ``# expect: REGEX``, the message it must give.
"""

import re
from pathlib import Path

import pytest

from shapecli.cli import app
from tests.helpers import DATA

BAD = sorted((DATA / "bad_tasks").glob("*.yaml"))


def _expected(path: Path) -> str:
    first = path.read_text().splitlines()[0]
    assert first.startswith("# expect: "), f"{path.name} lacks its '# expect:' line"
    return first[len("# expect: ") :]


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_bad_task_message_and_exit_code(path, runner, tmp_path):
    out = tmp_path / "out"
    result = runner.invoke(app, ["synth", str(path), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert re.search(_expected(path), result.stderr), result.stderr
    assert "Traceback" not in result.output
    assert not out.exists(), "a failed synth must not create its output folder"


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_every_message_names_the_file(path, runner):
    result = runner.invoke(app, ["synth", str(path), "--out", "/nonexistent/never"])
    assert str(path) in result.stderr


def test_missing_file(runner, tmp_path):
    result = runner.invoke(app, ["synth", str(tmp_path / "nope.yaml")])
    assert result.exit_code == 2
    assert "nope.yaml: no such file" in result.stderr


def test_several_problems_are_all_reported(runner, tmp_path):
    task = tmp_path / "multi.yaml"
    task.write_text(
        "name: cam\nmechanism:\n  type: revolute\n  travel_deg: [-30, 120]\n"
        "contacts:\n  - name: wall\n    points: [[0, 20]]\n    normal: [0, 0]\n"
    )
    result = runner.invoke(app, ["synth", str(task), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert any("multi.yaml:7: contacts[0].points: need at least 2 points" in x for x in lines)
    assert any("multi.yaml:8: contacts[0].normal: zero vector" in x for x in lines)
