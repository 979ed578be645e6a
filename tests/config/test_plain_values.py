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
