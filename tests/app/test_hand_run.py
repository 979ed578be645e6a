"""A hand's run on two processes (app/hand_run.py): the files the one-process run writes."""

from __future__ import annotations

import json

import pytest


def _step_data(step: bytes) -> bytes:
    return step.split(b"DATA;", 1)[1]  # the header holds the time it was written


@pytest.mark.slow
def test_two_processes_write_the_files_one_writes(mlab_synth, shipped):
    """synth --jobs 2 makes the STEP and some renders in a worker process
    (:mod:`shapecli.app.hand_run`): every file is the one-process run's (design.json but
    its stage times, the STEP but its header's time stamp)."""
    out, _ = mlab_synth
    serial = shipped.outcome("mlab_hand.resolved").files
    assert sorted(serial) == sorted(p.name for p in out.iterdir() if p.suffix != ".yaml")
    for name, data in serial.items():
        written = (out / name).read_bytes()
        if name == "design.json":
            a, b = json.loads(written), json.loads(data)
            a["checks"].pop("stage_times_s"), b["checks"].pop("stage_times_s")
            assert a == b
        elif name.endswith(".step"):
            assert _step_data(written) == _step_data(data)
        else:
            assert written == data, name


@pytest.mark.slow
def test_a_run_without_exports_times_writing_not_exporting():
    """Without the part's files (synth --no-export) the last stage writes design.json
    alone, and the report's times call it that."""
    from shapecli.app.pipeline import Options, run
    from shapecli.config import load_text

    task = load_text(
        "name: h\nunits: in\nmechanism: {type: revolute3d, point: [2, 0, -0.5], axis: [0, -1, 0],"
        " travel_deg: [-60, 90]}\nhand:\n  palm_radius: 2\n  fingers: 3\n"
        "  outline: {width: 0.8, z: [0.3, 2.1]}\n  grasps:\n"
        "    - {type: circular_enveloping, name: e, radius: [0.75, 1.5], samples: 10,"
        " elevation_deg: 30}\n",
        "h.yaml",
    )
    for export, stage in ((False, "write"), (True, "export")):
        times = run(task, Options(export=export)).stage_times
        assert list(times)[-1] == stage and times[stage] > 0
