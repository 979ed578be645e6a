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
