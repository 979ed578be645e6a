"""A design's objects simulated (sim/run.py): the objects chosen, on a Dask cluster."""

import json

import pytest
from typer.testing import CliRunner

pytest.importorskip("mujoco")

from shapecli.cli import app  # noqa: E402
from shapecli.sim.world import SimSettings  # noqa: E402


@pytest.mark.slow
def test_simulate_on_a_dask_cluster_gives_the_same_rows(shipped, tmp_path):
    """--scheduler: the objects simulated on a Dask cluster's workers give the rows one
    process gives, in order; an unreachable scheduler is an error naming it (exit 2)."""
    distributed = pytest.importorskip("distributed")
    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
    for target in design["targets"]:
        target["objects"] = [o for o in target["objects"] if o["sampled"]][:4]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    local = CliRunner().invoke(app, ["simulate", str(path), "--json"])
    assert local.exit_code == 0, local.output
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        remote = CliRunner().invoke(
            app, ["simulate", str(path), "--json", "--scheduler", cluster.scheduler_address]
        )
    assert remote.exit_code == 0, remote.output
    assert json.loads(remote.stdout)["objects"] == json.loads(local.stdout)["objects"]
    lost = CliRunner().invoke(app, ["simulate", str(path), "--scheduler", "tcp://127.0.0.1:9"])
    assert lost.exit_code == 2 and "tcp://127.0.0.1:9: cannot connect" in lost.output


@pytest.mark.slow
def test_the_thesis_objects_are_each_ranges_ends_and_middle(shipped):
    """--objects thesis: of each grasp's sampled objects the smallest, the largest (the
    ends of the range the thesis gives, e.g. enveloped spheres 0.75 and 1.5 in) and the
    middle one; three per grasp type."""
    from shapecli.sim import simulation_plan

    design = shipped.outcome("mlab_hand.resolved").design_dict
    _, _, sampled = simulation_plan(design, None, SimSettings(), "sampled")
    _, _, thesis = simulation_plan(design, None, SimSettings(), "thesis")
    targets = list(dict.fromkeys(o["target"] for o in sampled))
    assert len(thesis) == 3 * len(targets) == 15
    for target in targets:
        sizes = [o["radius"] for o in sampled if o["target"] == target]
        mine = [o["radius"] for o in thesis if o["target"] == target]
        assert {min(mine), max(mine)} == {min(sizes), max(sizes)}
    enveloping = [o["radius"] for o in thesis if o["target"] == "circular_enveloping"]
    assert enveloping[0] == pytest.approx(0.75) and enveloping[-1] == pytest.approx(1.5)
