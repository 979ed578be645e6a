"""The hand specifications `make bench-search` derives from the MLab task are the changes
they claim: here the task in mm (every length x 25.4, angles and their ranges kept)."""

from __future__ import annotations

import importlib.util

import pytest
import yaml

from tests.helpers import ROOT


def _bench_search():
    spec = importlib.util.spec_from_file_location("bench_search", ROOT / "bench" / "search.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_the_mm_specification_scales_lengths_only():
    specs = _bench_search().hand_specifications()
    inch = yaml.safe_load((ROOT / "tasks" / "mlab_hand.yaml").read_text())
    mm = specs["hand_mm"]
    assert mm["units"] == "mm"
    assert mm["hand"]["palm_radius"] == inch["hand"]["palm_radius"] * 25.4
    assert mm["mechanism"]["point"] == [25.4 * v for v in inch["mechanism"]["point"]]
    assert mm["mechanism"]["travel_deg"] == inch["mechanism"]["travel_deg"]
    for a, b in zip(inch["hand"]["grasps"], mm["hand"]["grasps"], strict=True):
        # a start's search range is in degrees: kept (scaling it made the mm search fail)
        assert b.get("start_deg") == a.get("start_deg")
        key = "side" if a["type"] == "pinch" else "radius"
        assert b[key] == [25.4 * v for v in a[key]]
    assert specs["hand_spec"]["hand"] == inch["hand"]
