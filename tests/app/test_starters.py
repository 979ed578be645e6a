"""The starters (app/starters.py) as `shapecli new` writes them: each valid as written."""

import pytest

from shapecli.cli import app
from tests.helpers import ROOT


@pytest.mark.slow
def test_every_starter_is_valid_as_written(runner, tmp_path, shipped):
    from shapecli.app.pipeline import synthesize_design
    from shapecli.app.starters import STARTERS
    from shapecli.config import load_task

    assert set(STARTERS) == {"cam", "gripper", "linkage", "mlab-hand"}
    # the hand's starter is the shipped resolved file (the search's output for its spec)
    resolved = (ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text().split("\n", 1)[1]
    assert STARTERS["mlab-hand"].replace("{name}", "mlab-hand") == resolved
    for kind in STARTERS:
        path = tmp_path / f"my {kind}.yaml"
        result = runner.invoke(app, ["new", kind, str(path)])
        assert result.exit_code == 0, result.output
        task = load_task(path)
        assert task.name == f"my-{kind}"
        # the hand's starter is the resolved file but for its name line: its design is the
        # shipped one (synthesised once for the run)
        if kind == "mlab-hand":
            written = path.read_text().replace("name: my-mlab-hand\n", "name: mlab-hand\n", 1)
            assert written == resolved
            assert shipped.design("mlab_hand.resolved").passed
        else:
            assert synthesize_design(task).passed
    again = runner.invoke(app, ["new", "cam", str(tmp_path / "my cam.yaml")])
    assert again.exit_code == 2 and "exists; use --force" in again.stderr
    unknown = runner.invoke(app, ["new", "tripod", str(tmp_path / "t.yaml")])
    assert unknown.exit_code == 2 and "tripod" in unknown.stderr
