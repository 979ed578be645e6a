"""Diagnostics as data: every failed check is a failure with its location, and a design
passes exactly when it has none; design.json and the reports carry their text."""

import pytest

from shapecli.app.pipeline import Options, run
from shapecli.config import load_text
from shapecli.design import DesignLike
from shapecli.diagnostics import Diagnostic
from tests.helpers import TASKS


def _failures(outcome):
    return [d for d in outcome.diagnostics if d.level == "failure"]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["climbing_cam", "pickup_tool", "mlab_hand.resolved"])
def test_a_passing_design_has_no_failures(shipped, name):
    outcome = shipped.outcome(name)
    assert isinstance(outcome.design, DesignLike)
    assert outcome.design.passed and not _failures(outcome)
    rows = outcome.design.summary_rows()
    assert rows == outcome.design_dict["checks"]["first_contact_summary"]
    assert sum(r["objects"] for r in rows) == len(outcome.design.first_contact)
    assert outcome.design_dict["checks"]["warnings"] == [str(d) for d in outcome.diagnostics]


def test_a_target_the_finger_cannot_hold_fails_at_that_target():
    text = (TASKS / "pickup_tool.yaml").read_text().replace("lift: 15 ", "lift: 25 ")
    outcome = run(load_text(text, "p.yaml"), Options(export=False))
    (fail,) = _failures(outcome)
    assert not outcome.design.passed
    assert (fail.kind, fail.name) == ("target", outcome.design.targets[0].name)
    assert fail.location == f"target '{fail.name}'"
    assert "cross each other" in fail.message
    assert str(fail) in outcome.design_dict["checks"]["warnings"]


def test_the_field_method_warns_at_each_family_and_fails_the_exact_limit(shipped):
    task = shipped.task("climbing_cam")
    outcome = run(task, Options(method="field", export=False))
    warnings = [d for d in outcome.diagnostics if d.level == "warning"]
    assert [(d.kind, d.name) for d in warnings] == [("family", f.name) for f in task.families]
    assert all("vector-field method" in d.message for d in warnings)
    fails = {d.message.split(" error")[0] for d in _failures(outcome)}
    assert fails == {"max normal", "max position"}  # the field method's approximation
    assert all(d.kind == "checks" for d in _failures(outcome))
    assert not outcome.design.passed


def test_text_is_the_location_then_the_message():
    d = Diagnostic("warning", "family", "tip", "passed twice")
    assert str(d) == "family 'tip': passed twice"
    assert Diagnostic("failure", "checks", "", "too far").location == "checks"
    assert str(Diagnostic("failure", "checks", "", "too far")) == "too far"
    assert d.to_dict() == {"level": "warning", "location": "family 'tip'", "message": str(d)}
