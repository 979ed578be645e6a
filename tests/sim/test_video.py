"""A grasp as a GIF (sim/video.py)."""

import json

import numpy as np
import pytest

pytest.importorskip("mujoco")


@pytest.mark.slow
def test_video_shows_the_grasp_or_says_why_not(shipped, tmp_path):
    """--video (a fresh process: MuJoCo picks its OpenGL platform when imported): a GIF of
    the first disk's grasp, its frames drawn (the orange disk on them) and as many as the
    simulated time gives at 20 frames a second; where no offscreen OpenGL works, the
    simulation's files are still written and the message says what is missing."""
    import os
    import subprocess
    import sys

    from PIL import Image

    design = json.loads(json.dumps(shipped.outcome("scale_invariant_gripper").design_dict))
    for target in design["targets"]:
        target["objects"] = [o for o in target["objects"] if o["sampled"]][:2]
    path = tmp_path / "design.json"
    path.write_text(json.dumps(design))
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    done = subprocess.run(
        [sys.executable, "-m", "shapecli", "simulate", str(path), "--video", "-q"],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "simulation.json").exists()
    gif = tmp_path / f"{design['name']}-grasp.gif"
    if not gif.exists():
        assert "offscreen renderer cannot start here" in done.stderr, done.stderr
        pytest.skip("no offscreen OpenGL on this machine: " + done.stderr.strip())
    rows = json.loads((tmp_path / "simulation.json").read_text())["objects"]
    image = Image.open(gif)
    # closing and settling (>= 0.6 s) and ten tests of 0.5 s each, at 20 frames a second
    # (frames that repeat the one before are merged into it: a held grasp does not move)
    shown = 0
    for k in range(image.n_frames):
        image.seek(k)
        shown += image.info["duration"]
    assert shown >= 1000 * (0.6 + 10 * 0.5) - 100, (shown, image.n_frames)
    assert rows[0]["success"]
    image.seek(image.n_frames // 2)
    pixels = np.asarray(image.convert("RGB"), dtype=float)
    orange = (pixels[..., 0] > 180) & (pixels[..., 1] > 90) & (pixels[..., 2] < 90)
    assert orange.mean() > 0.01  # the disk is in view
