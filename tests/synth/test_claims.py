"""Two grasps that claim one part of the finger (synth/claims.py): the MLab finger's
strips at its found values claim nothing; moved where no finger can make both, the fit's
refusal says so, with the strip, the grasp and how deep."""

from pathlib import Path

import pytest

from shapecli.config import load_task
from shapecli.errors import SurfaceError
from shapecli.synth import synthesize
from shapecli.synth.claims import claimed_twice
from tests.helpers import TASKS

FOUND = "start_deg: -12.472422614693642"  # the cylinder pad's start the search found


def _moved(tmp_path: Path, start: float):
    text = (TASKS / "mlab_hand.resolved.yaml").read_text()
    assert FOUND in text
    path = tmp_path / "moved.yaml"
    path.write_text(text.replace(FOUND, f"start_deg: {start}"))
    return load_task(path)


@pytest.mark.slow
def test_the_shipped_finger_strips_claim_nothing(shipped):
    task = shipped.task("mlab_hand.resolved")
    strips = shipped.solution("mlab_hand.resolved").strips  # synthesize(task)
    assert claimed_twice(task.mechanism, strips, task.hand.objects, task.size) is None


def test_a_pad_started_early_lies_inside_the_enveloped_spheres(tmp_path):
    """Started 3 deg early (past the window of -13.75..-10.5 deg in which the strips claim
    nothing) the cylinder pad lies in front of the cradle: the surface cannot join them,
    and the refusal says why no finger could."""
    task = _moved(tmp_path, -15.5)
    with pytest.raises(SurfaceError) as e:
        synthesize(task)
    text = str(e.value)
    assert "no finger can make both: the 'cylinders' strip lies inside" in text
    assert "'enveloping' objects where the finger touches them" in text


def test_a_pad_started_late_is_cut_by_the_cradle(tmp_path):
    """Started 6.5 deg late the surface can be made, but the cradle lies inside every
    upright cylinder where the pad touches it."""
    task = _moved(tmp_path, -6.0)
    strips = synthesize(task).strips
    claim = claimed_twice(task.mechanism, strips, task.hand.objects, task.size)
    assert claim is not None and "the 'enveloping' strip lies inside 157 of the 157" in claim
    assert "'cylinders' objects" in claim
