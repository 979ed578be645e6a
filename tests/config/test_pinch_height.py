"""A pinch's ``height: auto``: the contacts at the height of the pad the prismatic_fingertip
grasp shapes (the pinch lands on that pad off its centre line), found when the task loads;
without exactly one such grasp, a clear error at the key."""

from __future__ import annotations

import pytest
import yaml

from shapecli.config.load import load_text
from shapecli.errors import TaskError
from tests.helpers import ROOT


def _data(pad_height=2.2):
    data = yaml.safe_load((ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text())
    grasps = data["hand"]["grasps"]
    next(g for g in grasps if g["type"] == "prismatic_fingertip")["height"] = pad_height
    next(g for g in grasps if g["type"] == "pinch")["height"] = "auto"
    return data


def test_an_auto_pinch_height_is_the_pads():
    task = load_text(yaml.safe_dump(_data(2.2), sort_keys=False), "pinch.yaml")
    pinch = next(g for g in task.hand_spec.grasps if g.type == "pinch")
    assert pinch.height == 2.2  # the core sees a number (its prisms planned there)


def test_an_auto_pinch_height_needs_one_pad():
    data = _data()
    data["hand"]["grasps"] = [
        g for g in data["hand"]["grasps"] if g["type"] != "prismatic_fingertip"
    ]
    with pytest.raises(TaskError) as err:
        load_text(yaml.safe_dump(data, sort_keys=False), "pinch.yaml")
    text = str(err.value)
    assert "hand.grasps[2].height: auto takes the prismatic_fingertip grasp's height" in text
    assert "expected one prismatic_fingertip grasp with a height" in text
