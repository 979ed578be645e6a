"""A hand task's mesh grasp with a bad object file or family: one message naming the task
file, its line, the YAML path of the element, the mesh file and the reason; exit 2; nothing
written."""

import pytest
import trimesh
import yaml

from shapecli.cli import app
from tests.helpers import ENVELOPING_HAND


def _task(tmp_path, **grasp):
    g = {"type": "mesh", "name": "part", "object": {"mesh": "part.stl", "units": "mm"}}
    g.update({"scale": [0.75, 1.5], "samples": 10, "start_deg": 0}, **grasp)
    hand = {**ENVELOPING_HAND["hand"], "grasps": [g]}
    data = {"name": "m", **ENVELOPING_HAND, "hand": hand}
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _refused(runner, path, tmp_path) -> str:
    out = tmp_path / "out"
    result = runner.invoke(app, ["synth", str(path), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert not out.exists()
    assert str(path) in result.stderr
    return result.stderr


def test_a_missing_mesh_file(runner, tmp_path):
    message = _refused(runner, _task(tmp_path), tmp_path)
    line = next(
        i
        for i, t in enumerate(_task(tmp_path).read_text().splitlines(), 1)
        if "mesh: part.stl" in t
    )
    assert f":{line}: hand.grasps[0].object.mesh: mesh file 'part.stl': no such file" in message


def test_an_open_mesh_that_cannot_be_closed(runner, tmp_path):
    sheet = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], process=False)
    sheet.export(tmp_path / "part.stl")
    message = _refused(runner, _task(tmp_path), tmp_path)
    assert "hand.grasps[0].object.mesh: mesh file 'part.stl': not a closed surface" in message


def test_a_repaired_mesh_is_used_and_its_repair_kept(tmp_path):
    from shapecli.config import load_task

    box = trimesh.creation.box((30.0, 30.0, 30.0))
    box.invert()  # inward faces: turned outward, and said
    box.export(tmp_path / "part.stl")
    task = load_task(str(_task(tmp_path)))
    (obj, *_) = task.hand.objects
    assert any("outward" in r for r in obj.mesh.repairs)


@pytest.mark.parametrize(
    ("grasp", "expected"),
    [
        ({"object": {"mesh": "part.stl", "units": "cm"}}, "hand.grasps[0].object.units"),
        ({"scale": 1.0}, "one object is no family of contacts"),
        ({"scale": [0.0, 1.0]}, "hand.grasps[0].scale: [0, 1]: expected scales above 0"),
        ({"scale": [1.0, 1.0]}, "hand.grasps[0].scale: [1, 1]: expected first != last"),
    ],
)
def test_bad_mesh_grasp_values(runner, tmp_path, grasp, expected):
    trimesh.creation.box((30.0, 30.0, 30.0)).export(tmp_path / "part.stl")
    assert expected in _refused(runner, _task(tmp_path, **grasp), tmp_path)


def test_a_mesh_read_in_the_wrong_units_is_refused_with_its_size(runner, tmp_path):
    """A 30 mm box written in micrometres (1000 times too big) read as millimetres: it is
    far larger than the palm, so it is refused at once with its size against the palm's,
    not later as contacts off the finger's outline; in its own units it loads."""
    from shapecli.config import load_task

    trimesh.creation.box((30000.0, 30000.0, 30000.0)).export(tmp_path / "part.stl")
    message = _refused(runner, _task(tmp_path), tmp_path)
    said = "hand.grasps[0].object.mesh: mesh file 'part.stl': 1772 in across the palm's plane"
    assert said in message and "at scale 1.5 (its lengths read in mm)" in message
    assert "against a palm 4 in across" in message and "are its units right?" in message
    trimesh.creation.box((30.0, 30.0, 30.0)).export(tmp_path / "part.stl")
    assert load_task(str(_task(tmp_path))).hand.objects
