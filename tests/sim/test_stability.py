"""Thesis §7.2 in MuJoCo (sim/stability.py): the disk displaced by 0.1 between spring-driven
fingers, designed against straight, checked against eq. 16's energy curve."""

import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from shapecli.cli import app  # noqa: E402
from shapecli.sim.stability import displaced_disk  # noqa: E402
from tests.helpers import TASKS  # noqa: E402


@pytest.mark.slow
def test_designed_fingers_push_a_displaced_disk_back_harder_than_straight_ones(shipped):
    """The lateral force on the held disk, measured from the simulated contacts, is eq.
    16's -dU/dx to 5 % for both pairs of fingers (an independent check of the energy
    study), the designed fingers' at least 1.5 x the straight ones'; let go, the designed
    fingers remove more of the displacement."""
    task = shipped.task("stability_revolute")
    result = displaced_disk(task, shipped.design("stability_revolute"))
    for label in ("designed", "straight"):
        row = result[label]
        assert row["restoring_force"] == pytest.approx(row["predicted_force"], rel=0.05)
    designed, straight = result["designed"], result["straight"]
    assert designed["restoring_force"] >= 1.5 * straight["restoring_force"]
    assert designed["recentring"] > straight["recentring"] > 0.5


def test_a_linkage_finger_is_refused_with_its_reason(tmp_path):
    """The Hoekens linkage's finger is not simulated: exit 2, saying why."""
    task = TASKS / "stability_hoekens.yaml"
    result = CliRunner().invoke(app, ["stability", str(task), "--simulate", "-o", str(tmp_path)])
    assert result.exit_code == 2
    assert "a hoekens finger (a linkage) is not simulated" in result.output
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_stability_simulate_sweeps_the_displacement_and_draws_it(tmp_path):
    """`stability --simulate`: the disk displaced by 0.05 to 0.2; at every displacement the
    designed fingers push it back harder than the straight ones and remove more of it;
    the straight fingers' force is eq. 16's to 2 % (a flat finger's contact barely moves),
    the designed ones' to 10 %; the figure gets the force and recentring panels."""
    import json

    task = TASKS / "stability_revolute.yaml"
    args = ["stability", str(task), "--simulate", "-o", str(tmp_path), "--json"]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    sweep = json.loads(result.stdout)["simulation"]["sweep"]
    assert [run["x0"] for run in sweep] == [0.05, 0.1, 0.15, 0.2]
    for run in sweep:
        designed, straight = run["designed"], run["straight"]
        assert designed["restoring_force"] > 1.5 * straight["restoring_force"]
        assert designed["recentring"] > straight["recentring"]
        assert straight["restoring_force"] == pytest.approx(straight["predicted_force"], rel=0.02)
        assert designed["restoring_force"] == pytest.approx(designed["predicted_force"], rel=0.1)
    png = tmp_path / "stability-revolute-stability.png"
    assert png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_simulate_a_stability_task_reports_recentring_designed_and_straight(tmp_path):
    """`shapecli simulate TASK.yaml --json` on a grasp_stability task: a row per finger set
    and displacement in simulate's row format, summary.recentring at x = 0.1 for the
    designed and the straight fingers (the designed remove more), the same in
    OUT/simulation.json, the curves in simulation.png; a task file without the section
    is refused (exit 2)."""
    import json

    task = TASKS / "stability_revolute.yaml"
    result = CliRunner().invoke(app, ["simulate", str(task), "-o", str(tmp_path), "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out == json.loads((tmp_path / "simulation.json").read_text())
    assert (tmp_path / "simulation.png").read_bytes()[:4] == b"\x89PNG"
    rows = out["objects"]
    assert len(rows) == 8 and {r["finger"] for r in rows} == {"designed", "straight"}
    for key in ("target", "object", "success", "settled_contact_error", "final_offset"):
        assert all(key in r for r in rows)
    recentring = out["summary"]["recentring"]
    assert out["summary"]["x0"] == 0.1
    assert recentring["designed"] > recentring["straight"] > 0.5
    at = {(r["x0"], r["finger"]): r for r in rows}
    assert at[(0.1, "designed")]["recentring"] == recentring["designed"]
    other = CliRunner().invoke(app, ["simulate", str(TASKS / "scale_invariant_gripper.yaml")])
    assert other.exit_code == 2 and "grasp_stability study only" in other.output


@pytest.mark.slow
def test_simulate_a_stability_design_file_runs_its_tasks_study(tmp_path):
    """design.json of a grasp_stability task keeps the section (added last: nothing else
    moves), and `shapecli simulate DESIGN.json` runs the study `simulate TASK.yaml` runs:
    the same rows and summary, number for number, and the same figure."""
    import json

    runner = CliRunner()
    task = TASKS / "stability_revolute.yaml"
    synth = runner.invoke(app, ["synth", str(task), "-o", str(tmp_path / "d"), "--no-export"])
    assert synth.exit_code == 0, synth.output
    design_file = tmp_path / "d" / "design.json"
    design = json.loads(design_file.read_text())
    assert list(design)[-1] == "grasp_stability"
    assert design["grasp_stability"]["disk_radius"] == 0.5
    outs = {}
    for name, path in (("task", task), ("design", design_file)):
        result = runner.invoke(app, ["simulate", str(path), "-o", str(tmp_path / name), "--json"])
        assert result.exit_code == 0, result.output
        outs[name] = json.loads(result.stdout)
        assert outs[name] == json.loads((tmp_path / name / "simulation.json").read_text())
        assert outs[name].pop(name) == str(path)
    assert outs["design"] == outs["task"]
    figures = [(tmp_path / n / "simulation.png").read_bytes() for n in ("task", "design")]
    assert figures[0] == figures[1]
