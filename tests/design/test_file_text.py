"""design.json's text parses to the design's values, and reads as its structure."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shapecli.design.file_text import RECORD_LEAVES, design_text

scalars = (
    st.none()
    | st.booleans()
    | st.integers()
    | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(alphabet='ab], ["{}:\\\n', max_size=6)
)
values = st.recursive(
    scalars,
    lambda inner: (
        st.lists(inner, max_size=5)
        | st.dictionaries(st.text(alphabet="xyz", max_size=3), inner, max_size=5)
    ),
    max_leaves=80,
)


@settings(max_examples=300, deadline=None)
@given(values)
def test_text_parses_to_the_same_values(value):
    assert json.loads(design_text({"v": value})) == {"v": value}


def test_records_rows_and_lists_each_take_one_line():
    check = {"object": "sphere 0.75", "ok": False, "gap": [0.1, 0.2]}
    design = {
        "checks": [check, {**check, "ok": True}],
        "vertices": [[0.0, 1.0, 2.0], [3.0, 4.0, 5.5]],
        "knots": [0.0, 0.5, 1.0],
    }
    lines = design_text(design).splitlines()
    assert ' {"object": "sphere 0.75", "ok": false, "gap": [0.1, 0.2]},' in [ln[1:] for ln in lines]
    assert "  [0.0, 1.0, 2.0]," in lines and "  [3.0, 4.0, 5.5]" in lines
    assert ' "knots": [0.0, 0.5, 1.0]' in lines


def test_a_large_object_is_not_a_record():
    big = {f"k{i}": float(i) for i in range(RECORD_LEAVES + 1)}
    assert len(design_text(big).splitlines()) == RECORD_LEAVES + 3
    small = {f"k{i}": float(i) for i in range(RECORD_LEAVES)}
    assert len(design_text({"big": big, "small": small}).splitlines()) == RECORD_LEAVES + 6


def test_nan_is_refused():
    with pytest.raises(ValueError):
        design_text({"rows": [[1.0, math.nan]]})
    with pytest.raises(ValueError):
        design_text({"record": {"x": math.inf}})
