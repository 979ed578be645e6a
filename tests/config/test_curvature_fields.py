"""The curvature fields of a task (config/models.py min_radius, a sphere grasp's and a disk
target's curvature bound): bad values are errors located at their key and line."""

import pytest
import yaml

from shapecli.config import parse_task
from shapecli.errors import TaskError
from tests.app.test_search import HAND, JAWS
from tests.design.test_planar_curvature import _jaw


def _hand(curvature, kind="circular_enveloping") -> str:
    task = yaml.safe_load(HAND)
    task["hand"]["outline"]["z"][0] = 0.3
    grasp = task["hand"]["grasps"][0]
    grasp.update(elevation_deg=40.0, type=kind, curvature=curvature)
    if kind == "prismatic_fingertip":
        grasp.update(height=1.0, elevation_deg=None)
    return yaml.safe_dump(task, sort_keys=False)


def _line_of(text: str, key: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if line.strip().startswith(key))


@pytest.mark.parametrize(
    ("curvature", "kind", "key", "message"),
    [
        ({"max_rel": -1}, "circular_enveloping", "max_rel:", "greater than or equal to 0"),
        ({"max_rel": 0.5, "min_rel": 1}, "circular_enveloping", "min_rel:", "unknown key"),
        ({}, "circular_enveloping", "curvature:", "needs max_rel (a bound relative to the"),
        ("flat", "circular_enveloping", "curvature:", "expected a number (the finger's exact"),
        (
            {"max_rel": 0.5},
            "prismatic_fingertip",
            "curvature:",
            "a curvature bound is for spheres",
        ),
    ],
)
def test_a_bad_curvature_bound_is_located(curvature, kind, key, message):
    text = _hand(curvature, kind)
    with pytest.raises(TaskError) as e:
        parse_task(text, "h.yaml")
    assert f"h.yaml:{_line_of(text, key)}: hand.grasps[0].curvature" in str(e.value)
    assert message in str(e.value)


def test_a_good_bound_and_min_radius_are_kept():
    model, _ = parse_task(_hand({"max_rel": 0.8}), "h.yaml")
    assert model.hand.grasps[0].curvature.max_rel == 0.8
    model, _ = parse_task(yaml.safe_dump(_jaw(False, 2.5)), "j.yaml")
    assert model.min_radius == 2.5
    model, _ = parse_task(yaml.safe_dump(_jaw(False)), "j.yaml")
    assert model.min_radius is None


@pytest.mark.parametrize(
    "value, said",
    [(0, "input should be greater"), (-1, "input should be greater"), ("a", "expected a number")],
)
def test_a_bad_min_radius_is_located(value, said):
    text = yaml.safe_dump(_jaw(False, value), sort_keys=False)
    with pytest.raises(TaskError) as e:
        parse_task(text, "j.yaml")
    assert f"j.yaml:{_line_of(text, 'min_radius:')}: min_radius: {said}" in str(e.value)


def test_a_disk_target_takes_a_bound_located_when_bad():
    data = yaml.safe_load(JAWS.replace("{search: [10, 40]}", "25"))
    data["targets"][0]["curvature"] = {"max_rel": 0.5}
    model, _ = parse_task(yaml.safe_dump(data), "j.yaml")
    assert model.targets[0].curvature.max_rel == 0.5
    data["targets"][0]["curvature"] = {"max_rel": "x"}
    text = yaml.safe_dump(data, sort_keys=False)
    with pytest.raises(TaskError) as e:
        parse_task(text, "j.yaml")
    assert f"j.yaml:{_line_of(text, 'max_rel:')}: targets[0].curvature.max_rel" in str(e.value)


def test_a_bare_number_is_an_exact_curvature():
    """``curvature: K`` is ``{equals: K}``; both keys together are both constraints."""
    model, _ = parse_task(_hand(0, "circular_enveloping"), "h.yaml")
    bound = model.hand.grasps[0].curvature
    assert bound.equals == 0.0 and bound.max_rel is None
    model, _ = parse_task(_hand({"equals": -2.5, "max_rel": 0.9}), "h.yaml")
    bound = model.hand.grasps[0].curvature
    assert (bound.equals, bound.max_rel) == (-2.5, 0.9)
