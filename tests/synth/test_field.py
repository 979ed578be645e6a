"""The thesis's vector-field method (§7.1) against the exact solver, both verified."""

import pytest

from shapecli.app.pipeline import synthesize_design
from shapecli.cli import app
from shapecli.config import load_task
from shapecli.errors import ConflictingLoci
from tests.helpers import ROOT, make_task


@pytest.mark.slow
@pytest.mark.parametrize("interp, bound", [("rbf", 1e-3), ("linear", 1e-2)])
def test_field_method_approximates_the_cam(interp, bound, shipped):
    task = shipped.task("climbing_cam")
    field = synthesize_design(task, "field", interp)
    exact = shipped.design("climbing_cam")
    # measured by the verifier, not reported by the solvers
    assert field.missed == 0
    assert 1e-7 < field.max_normal_error_deg <= bound
    assert exact.max_normal_error_deg <= 1e-6
    assert exact.max_normal_error_deg < 1e-2 * field.max_normal_error_deg
    assert field.method == "field" and any("vector-field" in w for w in field.warnings)


def test_field_method_on_a_linkage():
    task = load_task(ROOT / "tasks" / "hoekens_pusher.yaml")
    assert synthesize_design(task, "field").max_normal_error_deg <= 1e-3


def test_crossing_loci_are_reported_by_the_field_method_but_solved_exactly():
    """Trammel loci cross near the shape: the field is ambiguous, the ODE is not."""
    data = {
        "name": "c",
        "mechanism": {
            "type": "elliptic_trammel",
            "origin": [0, 0],
            "length": 60,
            "angle_deg": 45,
            "travel_deg": [-60, 60],
        },
        "contacts": [
            {
                "name": "f",
                "points": [
                    [39.585687261269214, 21.444220840518135],
                    [52.677111415603704, 28.434022665475524],
                ],
                "normal": [-0.8024365176092091, 0.5967374927111632],
                "samples": 100,
                "start_deg": 26.632755643611212,
            }
        ],
    }
    task = make_task(data)
    assert synthesize_design(task).max_normal_error_deg <= 1e-6
    with pytest.raises(
        ConflictingLoci,
        match=r"family 'f': the loci of samples \d+ and \d+ "
        r"cross near .* deg apart",
    ):
        synthesize_design(task, "field")


def test_cli_field_method_fails_its_exact_check_and_says_why(runner, tmp_path):
    result = runner.invoke(
        app,
        [
            "synth",
            str(ROOT / "tasks" / "climbing_cam.yaml"),
            "--method",
            "field",
            "--out",
            str(tmp_path),
        ],
    )
    assert result.exit_code == 1
    assert "vector-field method (rbf)" in result.stdout
    assert "local check: FAIL" in result.stdout and "exceeds 1e-06 deg" in result.stdout
