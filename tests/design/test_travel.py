"""A travel that widens to what the families need (mechanism ``widen_travel: true``)."""

from __future__ import annotations

import math

import pytest

from shapecli.app.pipeline import synthesize_design
from shapecli.design.travel import widened_travel
from shapecli.errors import LeavesTravel
from shapecli.synth import synthesize
from tests.helpers import make_task

# the log-spiral cam of tests/synth/test_ode.py: t(l) = ln(1 + 0.3 l) / tan(13.5 deg),
# so the family needs t up to ln(1.3) / tan(13.5 deg) = 62.6 deg
CAM_NORMAL = [-math.sin(math.radians(13.5)), math.cos(math.radians(13.5))]
T_MAX = math.log(1.3) / math.tan(math.radians(13.5))


def cam(travel_deg, widen=True, kind="revolute"):
    mechanism = {"type": "revolute", "travel_deg": list(travel_deg)}
    if widen:
        mechanism["widen_travel"] = True
    return make_task(
        {
            "name": "cam",
            "mechanism": mechanism,
            "contacts": [
                {"name": "f", "points": [[0, 20], [0, 26]], "normal": CAM_NORMAL, "start_deg": 0}
            ],
        }
    )


def test_travel_widens_to_the_family_and_its_margin():
    """[-30, 40] deg cannot hold the family; widened, its end is the family's last
    configuration plus 2 % of the given 70 deg, its start stays, and the design says so."""
    task = cam((-30, 40))
    with pytest.raises(LeavesTravel):
        synthesize(task)
    widened = widened_travel(task)
    lo, hi = widened.mechanism.travel
    assert lo == pytest.approx(math.radians(-30), abs=1e-15)
    assert hi == pytest.approx(T_MAX + 0.02 * math.radians(70), rel=1e-9)
    assert widened.mechanism_spec.travel_deg == pytest.approx((-30, math.degrees(hi)))
    design = synthesize_design(task)
    assert design.passed
    assert design.to_dict()["mechanism"]["travel_deg"] == pytest.approx([-30, math.degrees(hi)])
    (note,) = [d for d in design.diagnostics if "widened" in d.message]
    assert note.level == "warning" and "[-30, 40] deg to [-30, 64" in note.message


def test_a_feasible_task_is_left_as_it_is():
    task = cam((-30, 120))
    assert widened_travel(task) is task


def test_without_widen_travel_the_family_still_fails():
    with pytest.raises(LeavesTravel, match="leaves the travel.*ends at 40 deg") as e:
        synthesize_design(cam((-30, 40), widen=False))
    assert "widen_travel: true" in e.value.hint  # a revolute joint may widen


def test_a_family_beyond_the_joints_half_turn_is_still_reported():
    """A spiral that needs more than 180 deg: no travel the joint can make holds it."""
    task = make_task(
        {
            "name": "spiral",
            "mechanism": {"type": "revolute", "travel_deg": [-30, 40], "widen_travel": True},
            "contacts": [
                {"name": "f", "points": [[0, 20], [0, 60]], "normal": CAM_NORMAL, "start_deg": 0}
            ],
        }
    )
    with pytest.raises(LeavesTravel, match="ends at 40 deg"):
        widened_travel(task)


def _counted_solves(monkeypatch) -> list:
    """Every planar solve from here on (``synthesize`` calls ``solve_families`` once per
    solve), as a list that grows."""
    import shapecli.synth.planar as planar

    calls = []
    solve = planar.solve_families

    def counted(*args, **kwargs):
        calls.append(1)
        return solve(*args, **kwargs)

    monkeypatch.setattr(planar, "solve_families", counted)
    return calls


@pytest.mark.parametrize(
    ("travel", "solves"),
    [
        ((-30, 40), 3),  # as written (fails), at the joint's limit, widened: the design's
        ((-30, 120), 1),  # feasible as written: that solve is the design's
    ],
)
def test_a_run_solves_the_final_task_once(monkeypatch, travel, solves):
    from shapecli.app.pipeline import Options, run
    from shapecli.design import build_design

    task = cam(travel)
    calls = _counted_solves(monkeypatch)
    outcome = run(task, Options(export=False))
    assert len(calls) == solves
    del calls[:]
    assert synthesize_design(task).to_dict() == outcome.design_dict
    assert len(calls) == solves
    # the same design as the final task solved afresh
    widened = widened_travel(task)
    fresh = build_design(widened, synthesize(widened), "exact", True)
    assert fresh.to_json() == outcome.design.to_json()
