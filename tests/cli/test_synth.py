"""`shapecli synth` end to end, planar and hand: design.json contract (docs/conventions.md
§4), summary, exit codes, the MLab Hand's bars, stages and pinch."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from shapecli.checks.local import verify_local
from shapecli.cli import app
from shapecli.config import design_mechanism, load_task
from tests.helpers import ROOT, SHIPPED, SPATIAL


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


@pytest.mark.parametrize("command", ["synth", "validate"])
def test_a_task_file_is_read_and_parsed_once(command, runner, tmp_path, monkeypatch):
    """synth and validate read the task file once and compose its YAML once (the search
    space and the task are both made from that one read)."""
    import yaml

    task = ROOT / "tasks" / "prismatic_jaw.yaml"
    reads, composes = [], []
    read_text, compose = Path.read_text, yaml.SafeLoader.get_single_node

    def counted_read(self, *args, **kwargs):
        if self == task:
            reads.append(1)
        return read_text(self, *args, **kwargs)

    def counted_compose(self):
        composes.append(1)
        return compose(self)

    monkeypatch.setattr(Path, "read_text", counted_read)
    monkeypatch.setattr(yaml.SafeLoader, "get_single_node", counted_compose)
    args = [command, str(task)]
    if command == "synth":
        args += ["--out", str(tmp_path / "o"), "--no-export", "-q"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert (len(reads), len(composes)) == (1, 1)


@pytest.mark.slow
def test_spatial_tasks_are_shipped():
    assert {p.stem for p in SPATIAL} == {
        "egg_hand.resolved",
        "mlab_hand.resolved",
        "spatial_revolute_example",
        "spatial_contacts_example",
    }


@pytest.mark.slow
def test_mlab_hand_meets_the_bars_and_prints_its_stages(mlab_synth):
    out, text = mlab_synth
    design = json.loads((out / "design.json").read_text())
    checks = design["checks"]
    assert checks["passed"] is True
    assert checks["strip_normal_error_deg"] <= 1e-6  # exact strips, before fitting
    assert checks["max_normal_error_deg"] <= 0.25 and checks["max_position_error"] <= 0.01
    # the fit's worst per strip (per grasp type), in the file and the summary
    fits = {r["family"]: r for r in checks["surface_fit"]}
    assert set(fits) == {f["name"] for f in design["families"]}
    assert all(r["max_normal_error_deg"] <= 0.25 for r in fits.values())
    assert all(r["max_position_error"] <= 0.01 for r in fits.values())
    assert "worst per strip:" in text and "lying.finger1 " in text
    assert checks["tolerances"]["position_error"] <= 0.01  # the bar: 0.01 in
    # one row per strip: the pinch has one per finger, the lying cylinders one per finger
    # (finger 0's on the enveloping strip)
    rows = checks["first_contact_summary"]
    assert sorted(r["grasp"] for r in rows) == sorted(
        ["circular_enveloping", "circular_fingertip", "prismatic_fingertip"]
        + ["pinch"] * 2
        + ["prismatic_enveloping"] * 3
    )
    count = {"pinch": 193, "prismatic_enveloping": 77}
    for row in rows:
        assert row["objects"] == count.get(row["grasp"], 157)
        assert row["failed"] == 0
        assert row["max_normal_error_deg"] <= 0.5 and row["max_through_centre_deg"] <= 0.5
    # the contact geometry asked of each object type, to the simulation's precision
    # (where the enveloping cradle osculates the smallest objects -- spheres, and the lying
    # cylinders finger 0 meets with the same strip -- the touch's position is ill-conditioned)
    worst = {}
    for r in rows:
        key = "lying.finger0" if r["family"] == "lying.finger0" else r["grasp"]
        worst[key] = max(worst.get(key, 0.0), r["max_through_centre_deg"])
    assert worst["prismatic_fingertip"] <= 1e-4 and worst["pinch"] <= 1e-4
    assert worst["prismatic_enveloping"] <= 1e-4  # fingers 1 and 2 on the flanks
    assert max(worst["circular_enveloping"], worst["lying.finger0"]) <= 1e-2
    assert worst["circular_fingertip"] <= 1e-2
    for stage in ("targets", "strips", "surface fit", "verification", "export"):
        assert stage in text
    # the thesis's sizes are among the checked spheres
    by_grasp = {}
    for t in design["targets"]:
        for o in t["objects"]:
            by_grasp.setdefault(o["grasp"], []).append(o.get("radius", o.get("side")))
    env, tip = np.sort(by_grasp["circular_enveloping"]), np.sort(by_grasp["circular_fingertip"])
    cyl = np.sort(by_grasp["prismatic_fingertip"])
    assert env[0] == pytest.approx(0.75) and env[-1] == pytest.approx(1.5)
    assert tip[0] == pytest.approx(0.375) and tip[-1] == pytest.approx(0.75)
    assert cyl[0] == pytest.approx(0.125) and cyl[-1] == pytest.approx(0.625)
    assert np.diff(env).max() <= 0.005 and np.diff(tip).max() <= 0.003  # every size between
    assert np.diff(cyl).max() <= 0.0033
    sides = np.sort(by_grasp["pinch"])
    assert sides[0] == pytest.approx(0.25) and sides[-1] == pytest.approx(1.0)
    lying = np.unique(by_grasp["prismatic_enveloping"])  # each size once per finger
    assert lying[0] == pytest.approx(0.75) and lying[-1] == pytest.approx(1.0)
    assert len(by_grasp["prismatic_enveloping"]) == 3 * len(lying) == 3 * 77
    # the thesis's sizes (Fig. 37-39) are checked sizes, not only bracketed by them
    for sizes, thesis in [
        (env, (0.75, 1.125, 1.5)),
        (cyl, (0.125, 0.25, 0.5)),
        (sides, (0.25, 0.5, 1.0)),
    ]:
        assert all(np.min(np.abs(sizes - v)) <= 1e-9 for v in thesis)


@pytest.mark.slow
def test_the_shipped_pinch_is_planned_simulated_and_reported(mlab_synth):
    """tasks/mlab_hand.yaml's pinch: two mirror strips on finger 0 (fingers 1 and 2), every
    prism of side 0.25-1 in closed on by both and touched where planned, the two normals
    opposite, and what finger 0 does (it closes on the prism's +x face afterwards), in
    design.json, the summary and a render."""
    out, text = mlab_synth
    design = json.loads((out / "design.json").read_text())
    prisms = [c for c in design["checks"]["first_contact"] if c["type"] == "prism"]
    assert len(prisms) == 2 * 193 and {c["finger"] for c in prisms} == {1, 2}
    for c in prisms:
        assert {"side", "face", "opposite_deg", "finger0"} <= set(c)
        assert c["ok"] and c["reason"] == ""
        assert c["opposite_deg"] <= 0.5 and c["normal_error_deg"] <= 0.5
    by_side = {}
    for c in prisms:
        by_side.setdefault(c["side"], []).append(c)
    for pair in by_side.values():  # fingers 1 and 2 are mirror images: same t, same errors
        a, b = pair
        assert a["t_deg"] == pytest.approx(b["t_deg"], abs=1e-6)
        # finger 0 reaches the prism only after both pinching fingers have touched it
        assert a["finger0"]["t_deg"] > a["t_deg"]
    assert "pinch, finger 0" in text
    assert (out / "mlab-hand-pinch.png").exists()


def test_quiet_prints_only_the_designs_problems(runner, tmp_path):
    """--quiet: nothing for a design without findings; the pick-up tool's holding warning
    (its lifted disk held only by its weight on the fingers) on stderr, exit 0."""
    clean = runner.invoke(
        app,
        [
            "synth",
            str(ROOT / "tasks" / "climbing_cam.yaml"),
            "-q",
            "--out",
            str(tmp_path / "a"),
            "--no-export",
        ],
    )
    assert clean.exit_code == 0 and clean.stdout == "" and clean.stderr == ""
    path = ROOT / "tasks" / "pickup_tool.yaml"
    warned = runner.invoke(
        app, ["synth", str(path), "-q", "--out", str(tmp_path / "b"), "--no-export"]
    )
    assert warned.exit_code == 0 and warned.stdout == ""
    (line,) = warned.stderr.splitlines()
    said = "warning: holding analysis: lift: disk r = 15 at (0, 15) is not held"
    assert line.startswith(f"{path}: {said}")
