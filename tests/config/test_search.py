"""Free parameters in a task file (config/search.py): found with their lines and ranges, a
wrong one a located error."""

import pytest

from shapecli.cli import app
from shapecli.config import load_text
from shapecli.config.search import parse_search_space
from tests.helpers import SEARCHED_GRIPPER, write_task


def test_free_parameters_are_found_with_their_lines_and_ranges():
    space = parse_search_space(SEARCHED_GRIPPER.replace("PALM", "0"), "g.yaml")
    names = [(p.name, p.lo, p.hi, p.line) for p in space.parameters]
    # auto: a start ranges over the travel
    assert names == [("mechanism.center[0]", 25, 60, 5), ("targets[0].start_deg", -20, 90, 14)]
    text = space.text_at([40.0, 20.0])
    assert "center: [40.0, -15]   # the joint's x" in text  # comments and lines kept
    assert text.count("\n") == SEARCHED_GRIPPER.count("\n")
    task = load_text(text, "g.yaml")
    assert task.mechanism.center == (40.0, -15.0)


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        ("{search: [60, 25]}", "expected min < max, got [60, 25]"),
        ("{search: [1, two]}", "expected search: [min, max] with two numbers"),
        ("{search: auto}", "`search: auto` knows the range of a start"),
        ("{search: [25, 60], step: 1}", "a free parameter takes only `search`, got also step"),
    ],
)
def test_a_free_parameter_written_wrongly_is_a_located_error(value, expected, runner, tmp_path):
    text = SEARCHED_GRIPPER.replace("PALM", "0").replace("{search: [25, 60]}", value)
    path = write_task(tmp_path, text)
    result = runner.invoke(app, ["synth", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert f"{path}:5: mechanism.center[0]: {expected}" in result.stderr
    assert not (tmp_path / "o").exists()
