"""`shapecli batch` (cli/batch.py, app/batch.py): many tasks in parallel, atomic outputs,
summary, JUnit, sweeps, reruns, hand tasks beside planar ones, a Dask cluster."""

import json
import shutil
import xml.etree.ElementTree as ET

import pytest

from shapecli.cli import app
from tests.helpers import ROOT

FAST = ["climbing_cam.yaml", "prismatic_jaw.yaml", "poses_swing_jaw.yaml"]


def _tasks(tmp_path, bad=False):
    folder = tmp_path / "tasks"
    folder.mkdir()
    for name in FAST:
        shutil.copy(ROOT / "tasks" / name, folder / name)
    if bad:
        shutil.copy(ROOT / "tests" / "data" / "bad_tasks" / "zero_normal.yaml", folder)
    return folder


def test_batch_runs_every_task_in_parallel_and_reports(runner, tmp_path):
    folder = _tasks(tmp_path, bad=True)
    out = tmp_path / "out"
    report = tmp_path / "report.xml"
    result = runner.invoke(
        app,
        [
            "batch",
            str(folder),
            "--out",
            str(out),
            "--jobs",
            "2",
            "--junit",
            str(report),
            "--no-export",
        ],
    )
    assert result.exit_code == 2, result.output  # one task file cannot be used
    summary = json.loads((out / "summary.json").read_text())
    status = {t["task"]: t["status"] for t in summary["tasks"]}
    assert status == {
        "climbing_cam": "passed",
        "prismatic_jaw": "passed",
        "poses_swing_jaw": "passed",
        "zero_normal": "error",
    }
    bad = next(t for t in summary["tasks"] if t["task"] == "zero_normal")
    assert "contacts[0].normal: zero vector" in bad["message"]
    assert not (out / "zero_normal").exists()
    for name in ("climbing_cam", "prismatic_jaw", "poses_swing_jaw"):
        assert [p.name for p in (out / name).iterdir()] == ["design.json"]
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary folders
    suite = ET.parse(report).getroot()
    assert suite.get("tests") == "4" and suite.get("errors") == "1"
    assert "[1/4]" in result.stdout or "[1/" in result.stdout  # plain progress lines (no TTY)


def test_parallel_and_serial_give_identical_designs(runner, tmp_path):
    folder = _tasks(tmp_path)
    for jobs in ("1", "2"):
        result = runner.invoke(
            app,
            [
                "batch",
                str(folder),
                "--out",
                str(tmp_path / jobs),
                "--jobs",
                jobs,
                "--no-export",
                "-q",
            ],
        )
        assert result.exit_code == 0, result.output
    for name in ("climbing_cam", "prismatic_jaw", "poses_swing_jaw"):
        one = (tmp_path / "1" / name / "design.json").read_bytes()
        two = (tmp_path / "2" / name / "design.json").read_bytes()
        assert one == two


def test_changed_only_skips_unchanged_tasks(runner, tmp_path):
    folder = _tasks(tmp_path)
    out = tmp_path / "out"
    args = ["batch", str(folder), "--out", str(out), "--no-export", "-q", "--changed-only"]
    assert runner.invoke(app, args).exit_code == 0
    (folder / "prismatic_jaw.yaml").write_text(
        (folder / "prismatic_jaw.yaml").read_text().replace("samples: 200", "samples: 150")
    )
    result = runner.invoke(app, args)
    assert result.exit_code == 0
    status = {
        t["task"]: t["status"] for t in json.loads((out / "summary.json").read_text())["tasks"]
    }
    assert status == {
        "climbing_cam": "skipped",
        "poses_swing_jaw": "skipped",
        "prismatic_jaw": "passed",
    }


def test_sweep_expands_a_task_into_named_variants(runner, tmp_path):
    out = tmp_path / "out"
    result = runner.invoke(
        app,
        [
            "batch",
            str(ROOT / "tasks" / "climbing_cam.yaml"),
            "--out",
            str(out),
            "--no-export",
            "--sweep",
            "contacts[0].start_deg=0:8:3",
            "--rank-by",
            "max_normal_error_deg",
        ],
    )
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in out.iterdir() if p.is_dir())
    assert names == [f"climbing_cam--contacts.0.start_deg-{v}" for v in (0, 4, 8)]
    summary = json.loads((out / "summary.json").read_text())
    errors = [t["max_normal_error_deg"] for t in summary["tasks"]]
    assert errors == sorted(errors)
    design = json.loads((out / names[1] / "design.json").read_text())
    assert design["families"][0]["start_deg"] == 4.0


def test_bad_sweep_is_a_usage_error(runner, tmp_path):
    result = runner.invoke(
        app,
        [
            "batch",
            str(ROOT / "tasks" / "climbing_cam.yaml"),
            "--out",
            str(tmp_path),
            "--sweep",
            "nope",
        ],
    )
    assert result.exit_code == 2
    assert "expected key=start:stop:count" in result.stderr
    result = runner.invoke(
        app,
        [
            "batch",
            str(ROOT / "tasks" / "climbing_cam.yaml"),
            "--out",
            str(tmp_path),
            "--sweep",
            "mechanism.radius=1:2:2",
        ],
    )
    assert result.exit_code == 2 and "mechanism.radius is not in the task" in result.stderr


def _heavy_sweep_task(tmp_path):
    task = tmp_path / "cam.yaml"
    task.write_text(
        (ROOT / "tasks" / "climbing_cam.yaml").read_text().replace("samples: 200", "samples: 1500")
    )
    return task


@pytest.mark.slow
def test_interrupted_batch_keeps_complete_outputs_and_reruns_the_rest(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    task = _heavy_sweep_task(tmp_path)
    out = tmp_path / "out"
    args = [
        sys.executable,
        "-m",
        "shapecli",
        "batch",
        str(task),
        "--out",
        str(out),
        "--no-export",
        "--changed-only",
        "--sweep",
        "contacts[0].start_deg=0:8:64",  # ~12 s of tasks: far from done at the signal
    ]
    proc = subprocess.Popen(
        args,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
        # Ctrl-C as a user's shell delivers it: a disposition of SIG_IGN is inherited across
        # exec, and a library run earlier in this test process (a cluster's nanny) may have
        # left SIGINT ignored here
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.time() + 60
    while time.time() < deadline:
        done = (
            [p for p in out.glob("cam--*") if (p / "design.json").exists()] if out.exists() else []
        )
        if done:  # (signalled at the first: on a busy machine a batch can finish fast)
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, (len(done), stdout[-2000:], stderr[-2000:])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] and summary["not_run"]
    assert not [p for p in out.iterdir() if p.name.startswith(".")]
    for folder in out.glob("cam--*"):
        json.loads((folder / "design.json").read_text())  # complete, parseable
    finished = {t["task"] for t in summary["tasks"]}
    assert finished.isdisjoint(summary["not_run"])
    rerun = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    again = json.loads((out / "summary.json").read_text())
    assert not again["not_run"] and len(again["tasks"]) == 64
    assert {t["task"] for t in again["tasks"] if t["status"] == "skipped"} >= finished


@pytest.mark.slow
def test_dask_cluster_gives_byte_identical_designs(runner, tmp_path):
    distributed = __import__("pytest").importorskip("distributed")
    folder = _tasks(tmp_path)
    local = runner.invoke(
        app, ["batch", str(folder), "--out", str(tmp_path / "local"), "--no-export", "-q"]
    )
    assert local.exit_code == 0
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        result = runner.invoke(
            app,
            [
                "batch",
                str(folder),
                "--out",
                str(tmp_path / "dask"),
                "--no-export",
                "-q",
                "--scheduler",
                cluster.scheduler_address,
            ],
        )
    assert result.exit_code == 0, result.output
    for name in ("climbing_cam", "prismatic_jaw", "poses_swing_jaw"):
        assert (tmp_path / "dask" / name / "design.json").read_bytes() == (
            tmp_path / "local" / name / "design.json"
        ).read_bytes()


@pytest.mark.slow
def test_unreachable_scheduler_is_a_clear_error(runner, tmp_path):
    __import__("pytest").importorskip("distributed")
    result = runner.invoke(
        app,
        [
            "batch",
            str(ROOT / "tasks" / "prismatic_jaw.yaml"),
            "--out",
            str(tmp_path),
            "--scheduler",
            "tcp://127.0.0.1:9",
        ],
    )
    assert result.exit_code == 2
    assert "--scheduler tcp://127.0.0.1:9: cannot connect" in result.stderr


@pytest.mark.slow
def test_batch_runs_hand_tasks_beside_planar_ones(runner, tmp_path):
    import shutil

    folder = tmp_path / "tasks"
    folder.mkdir()
    for name in ("spatial_revolute_example.yaml", "prismatic_jaw.yaml"):
        shutil.copy(ROOT / "tasks" / name, folder / name)
    out = tmp_path / "out"
    result = runner.invoke(app, ["batch", str(folder), "--out", str(out), "--jobs", "1"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert {t["task"]: t["status"] for t in summary["tasks"]} == {
        "spatial_revolute_example": "passed",
        "prismatic_jaw": "passed",
    }
    assert (out / "spatial_revolute_example" / "spatial-revolute-example.stl").exists()
