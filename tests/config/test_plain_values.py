"""Numbers and switches taken only as the task file writes them: a quoted number, a switch
for a number and a number for a switch are reported where they are (pydantic's lax mode
would coerce each), while every form a field really takes still passes."""

from __future__ import annotations

from typing import Annotated, Literal

import pytest
from pydantic import Field

from shapecli.config.plain import plain_problem

Coordinate = Annotated[float, Field(ge=-1e9, le=1e9)]


@pytest.mark.parametrize(
    "annotation, value",
    [
        (float, 0.5),
        (float, 2),  # a whole number is a number
        (float | None, None),
        (int, 40),
        (bool, True),
        (str, "0.5"),  # text where text is taken
        (float | Literal["auto"], "auto"),
        (tuple[Coordinate, Coordinate], [1, 2]),
        (tuple[Coordinate, Coordinate] | tuple[Coordinate, Literal["auto"]], [0.3, "auto"]),
        (list[float], [1.0, 2.0, 3]),
        (Literal[1, 2], 2),
        (dict, {"a": "1"}),  # a mapping's own validation decides
    ],
)
def test_what_a_field_takes_passes(annotation, value):
    assert plain_problem(annotation, value) is None


@pytest.mark.parametrize(
    "annotation, value, where, said",
    [
        (float, "0.5", (), "expected a number, got the text '0.5' (quoted in YAML"),
        (int, "40", (), "expected a whole number, got the text '40'"),
        (float | None, True, (), "expected a number, got true"),
        (bool, 1, (), "expected true or false, got 1"),
        (bool, "yes", (), "expected true or false, got the text 'yes'"),
        (Literal[1, 2], True, (), "expected 1 or 2, got true"),
        (float | Literal["auto"], "aut", (), "expected a number or 'auto', got the text 'aut'"),
        (tuple[Coordinate, Coordinate], [1, "2"], (1,), "got the text '2'"),
        (list[tuple[float, float]], [[0, 1], [2, "x"]], (1, 1), "got the text 'x'"),
        (
            tuple[Coordinate, Coordinate] | tuple[Coordinate, Literal["auto"]],
            ["0.3", "auto"],
            (0,),
            "got the text '0.3'",
        ),
        (  # the form that takes a word does not take this text, nor does the other
            tuple[Coordinate, Coordinate] | tuple[Coordinate, Literal["auto"]],
            [0.3, "1.0"],
            (1,),
            "expected a number, got the text '1.0' (quoted",
        ),
        (Literal[1, 2, 3], "3", (), "expected 1, 2 or 3, got the text '3' (quoted"),
        (Literal[1, 2, 3], 3.0, (), "expected 1, 2 or 3, got 3.0"),
    ],
)
def test_a_value_not_as_written_is_located_and_said(annotation, value, where, said):
    found = plain_problem(annotation, value)
    assert found is not None
    assert found[0] == where
    assert said in found[1]


def test_a_text_that_is_no_number_gets_no_quoting_hint():
    _, said = plain_problem(float, "left")
    assert said == "expected a number, got the text 'left'"


CAM = """name: cam
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
"""


def test_every_value_not_as_written_is_reported_at_its_own_line_with_the_others():
    """Three values not as written and an unknown key in one file: each reported at its
    line (one wrong value does not hide the rest of its mapping), exit 2's TaskError."""
    from shapecli.config.load import parse_task
    from shapecli.errors import TaskError

    text = (
        CAM.replace("center: [0, 0]", 'center: ["0", 0]')
        .replace("[0, 26]", '[0, "26"]')
        .replace("normal: [-0.23, 0.97]", "normal: [-0.23, 0.97]\n    bogus: 1")
        + "search:\n  hold: 1\n"
    )
    with pytest.raises(TaskError) as e:
        parse_task(text, "t.yaml")
    said = str(e.value)
    assert "t.yaml:4: mechanism.center[0]: expected a number, got the text '0'" in said
    assert "t.yaml:8: contacts[0].points[1][1]: expected a number, got the text '26'" in said
    assert "t.yaml:10: contacts[0].bogus: unknown key" in said
    assert "t.yaml:12: search.hold: expected true or false, got 1" in said


@pytest.mark.parametrize("written, value", [("1e-7", 1e-7), ("1.0e7", 1e7), ("-2E+1", -20.0)])
def test_an_exponent_without_yaml_1_1s_dot_or_sign_is_a_number(written, value):
    """YAML 1.2 and JSON read these as numbers (PyYAML's YAML 1.1 as text); the design
    search writes values such as 1e-05 into the tasks it screens."""
    from shapecli.config.load import parse_task

    text = CAM.replace("travel_deg: [-30, 120]", f"travel_deg: [{written}, 120]")
    model, _ = parse_task(text, "t.yaml")
    assert model.mechanism.travel_deg[0] == value
    quoted = CAM.replace("travel_deg: [-30, 120]", f'travel_deg: ["{written}", 120]')
    from shapecli.errors import TaskError

    with pytest.raises(TaskError, match="quoted in YAML"):
        parse_task(quoted, "t.yaml")
