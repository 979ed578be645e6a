"""`shapecli synth` end to end: design.json contract (docs/conventions.md §4), summary, exit
codes."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from shapecli.checks.local import verify_local
from shapecli.cli import app
from shapecli.config import design_mechanism, load_task
from tests.helpers import ROOT, SHIPPED


@pytest.mark.slow
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_synth_writes_a_design_that_checks_independently(path, runner, tmp_path):
    out = tmp_path / "o"
    result = runner.invoke(app, ["synth", str(path), "--out", str(out)])
    assert result.exit_code == 0, result.output
    design = json.loads((out / "design.json").read_text())
    assert design["schema"] == "shapecli.design/1"
    task = load_task(path)
    assert design["name"] == task.name and design["units"] == task.units
    assert design["mechanism"]["type"] == task.kind
    assert design["checks"]["passed"] is True
    assert design["checks"]["max_normal_error_deg"] <= 1e-6
    segments = design["profile"]["segments"]
    assert [s["family"] for s in segments if "family" in s] == [f.name for f in task.families]
    # families alternate with the bridges that join them, end to end
    assert all(("family" in s) == (k % 2 == 0) for k, s in enumerate(segments))
    assert all(b["start"] == a["stop"] - 1 for a, b in zip(segments, segments[1:], strict=False))
    assert all(c["ok"] for c in design["checks"]["first_contact"])
    assert len(design["checks"]["first_contact"]) == sum(
        len(t["objects"]) for t in design["targets"]
    )
    for fam in design["families"]:
        for s in fam["samples"]:
            assert set(s) >= {"l", "point", "normal", "t", "normal_error_deg", "position_error"}
    # Re-check the written profile from the file alone, as a user of design.json would.
    pts = np.array(design["profile"]["points"])
    nrm = np.array(design["profile"]["normals"])
    segs = [
        (pts[s["start"] : s["stop"]], nrm[s["start"] : s["stop"]])
        for s in design["profile"]["segments"]
    ]
    mech = design_mechanism(design["mechanism"])
    for fam in design["families"]:
        p = np.array([s["point"] for s in fam["samples"]])
        n = np.array([s["normal"] for s in fam["samples"]])
        check = verify_local(mech, segs, p, n, task.size)
        assert np.nanmax(check.normal_error_deg) <= 1e-6
        t_plan = np.array([s["t"] for s in fam["samples"]])
        assert np.allclose(check.t, t_plan, atol=1e-9)


def test_summary_lists_families_range_errors_and_warnings(runner, tmp_path):
    result = runner.invoke(
        app, ["synth", str(ROOT / "tasks" / "climbing_cam.yaml"), "--out", str(tmp_path)]
    )
    text = result.stdout
    assert "climbing-cam: revolute mechanism, units mm, 1 contact family" in text
    assert "wall" in text and "200" in text
    t_max = math.degrees(math.log(26 / 15) / math.tan(math.radians(13.5)))
    assert f"0 deg .. {t_max:.4g} deg" in text
    assert "local check: OK" in text and "warnings: none" in text
    assert f"wrote {tmp_path / 'design.json'}" in text


def test_check_failure_exits_1_but_keeps_the_design(runner, tmp_path, monkeypatch):
    # The exact solver meets the shipped limits with margin, so hold the design to a limit
    # below float64 resolution: the check must then fail, say why, and exit 1.
    monkeypatch.setattr("shapecli.tolerances.VERIFY_NORMAL_DEG", 1e-14)
    result = runner.invoke(
        app, ["synth", str(ROOT / "tasks" / "climbing_cam.yaml"), "--out", str(tmp_path / "o")]
    )
    assert result.exit_code == 1, result.output
    assert "local check: FAIL" in result.stdout
    assert "max normal error" in result.stdout and "exceeds 1e-14 deg" in result.stdout
    assert "fails its checks" in result.stderr
    assert json.loads((tmp_path / "o" / "design.json").read_text())["checks"]["passed"] is False


def test_coarse_family_still_gives_an_exact_profile(runner, tmp_path):
    """10 samples of a spiral turning 250 deg: the profile gets the points it needs."""
    task = tmp_path / "coarse.yaml"
    task.write_text(
        "name: coarse\nmechanism:\n  type: revolute\n  travel_deg: [-10, 350]\n"
        "contacts:\n  - name: wall\n    points: [[0, 5], [0, 60]]\n"
        "    normal: [-0.5, 0.8660254037844386]\n    samples: 10\n"
    )
    result = runner.invoke(app, ["synth", str(task), "--out", str(tmp_path / "o")])
    assert result.exit_code == 0, result.output
    design = json.loads((tmp_path / "o" / "design.json").read_text())
    assert len(design["profile"]["points"]) > 500  # 250 deg at <= 0.5 deg per segment
    assert design["checks"]["max_normal_error_deg"] <= 1e-6


def test_default_output_folder_is_out_name(runner, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["synth", str(ROOT / "tasks" / "prismatic_jaw.yaml"), "-q"])
    assert result.exit_code == 0
    assert result.stdout == ""
    assert (tmp_path / "out" / "prismatic-jaw" / "design.json").exists()
    assert not list((tmp_path / "out" / "prismatic-jaw").glob(".*tmp"))


def test_version_and_help(runner):
    assert runner.invoke(app, ["--version"]).stdout.startswith("shapecli ")
    help_text = runner.invoke(app, ["synth", "--help"]).stdout
    assert "--out" in help_text and "design.json" in help_text


@pytest.mark.slow
def test_console_script_runs(tmp_path):
    """The installed entry point, as a user runs it (python -m shapecli)."""
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "shapecli",
            "synth",
            str(ROOT / "tasks" / "climbing_cam.yaml"),
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "design.json").exists()


def test_unwritable_output_is_a_clear_error(runner, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = runner.invoke(
        app, ["synth", str(ROOT / "tasks" / "climbing_cam.yaml"), "--out", str(blocker / "sub")]
    )
    assert result.exit_code == 2
    assert "cannot write there" in result.stderr
    assert "Traceback" not in result.output


def test_no_export_writes_only_the_design(runner, tmp_path):
    result = runner.invoke(
        app,
        [
            "synth",
            str(ROOT / "tasks" / "climbing_cam.yaml"),
            "--out",
            str(tmp_path),
            "--no-export",
            "-q",
        ],
    )
    assert result.exit_code == 0
    assert [p.name for p in tmp_path.iterdir()] == ["design.json"]


@pytest.mark.parametrize(
    "args",
    [
        ["synth", "tasks/prismatic_jaw.yaml", "--no-export"],
        ["validate", "tasks/climbing_cam.yaml"],
        ["batch", "tasks/prismatic_jaw.yaml", "--no-export"],
        ["stability", "tasks/stability_revolute.yaml"],
        ["plot", "tasks/prismatic_jaw.yaml", "--formats", "png"],
        ["new", "cam", "NEW"],
    ],
    ids=lambda a: a[0],
)
def test_json_output_is_machine_readable(args, runner, tmp_path):
    args = [str(ROOT / a) if a.startswith("tasks/") else a for a in args]
    args = [str(tmp_path / "new.yaml") if a == "NEW" else a for a in args]
    if args[0] not in ("validate", "new"):
        args += ["--out", str(tmp_path / "o")]
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    json.loads(result.stdout)


@pytest.mark.slow
@pytest.mark.parametrize(
    "args, extra",
    [
        (["synth", "tasks/prismatic_jaw.yaml", "--no-export"], "times: load"),
        (["validate", "tasks/climbing_cam.yaml"], "families: wall (200 samples)"),
        (["batch", "tasks/prismatic_jaw.yaml", "--no-export"], "-> "),
        (["stability", "tasks/stability_revolute.yaml"], "U designed"),
        (["plot", "tasks/prismatic_jaw.yaml", "--formats", "png"], "local check: OK"),
        (["new", "cam", "NEW", "--force"], "Rock-climbing cam lobe"),
    ],
    ids=lambda a: a[0] if isinstance(a, list) else "",
)
def test_verbose_adds_detail(args, extra, runner, tmp_path):
    args = [str(ROOT / a) if a.startswith("tasks/") else a for a in args]
    args = [str(tmp_path / "new.yaml") if a == "NEW" else a for a in args]
    if args[0] not in ("validate", "new"):
        args += ["--out", str(tmp_path / "o")]
    plain = runner.invoke(app, args)
    verbose = runner.invoke(app, [*args, "--verbose"])
    assert plain.exit_code == verbose.exit_code == 0, verbose.output
    assert extra in verbose.stdout and extra not in plain.stdout
