"""A hand's exports (export/hand.py): the finger and the assembly are solids."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.mark.slow
def test_finger_and_hand_meshes_are_solids(mlab_synth):
    import trimesh

    out, _ = mlab_synth
    finger = trimesh.load(out / "mlab-hand.stl")
    assert finger.is_watertight and finger.is_winding_consistent and finger.volume > 0
    hand = trimesh.load(out / "mlab-hand-assembly.stl")
    bodies = hand.split(only_watertight=False)
    assert len(bodies) == 4  # three fingers and the palm
    palm = np.pi * 2.0**2 * 0.25 * 25.4**3  # a 2 in disk 0.25 in thick; meshes in mm
    assert hand.volume == pytest.approx(3 * finger.volume + palm, rel=2e-3)
    for fam in ("enveloping", "cylinders", "fingertip", "pinch", "lying"):
        assert (out / f"mlab-hand-{fam}.png").read_bytes()[:4] == b"\x89PNG"
