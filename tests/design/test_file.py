"""The design-file reader: one validation for every command that takes a design.json, with
the file, the key and what was expected; a file from a newer shapecli said as such."""

import json

import pytest

from shapecli.cli import app
from shapecli.design.file import FORMAT_VERSION, read_design
from shapecli.errors import DesignFileError


def _written(tmp_path, data, name="design.json"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def test_a_shipped_design_reads_with_its_kind(shipped):
    folder, _ = shipped.synth("climbing_cam")
    record = read_design(folder / "design.json")
    assert (record.name, record.units, record.kind) == ("climbing-cam", "mm", "planar")
    assert record.mechanism.type == "revolute" and not record.is_hand
    assert record.data == json.loads((folder / "design.json").read_text())


@pytest.mark.parametrize(
    ("content", "says"),
    [
        ('{"schema": "shapecli.design/1",\n "name": }', "not JSON at line 2, column 10"),
        ("[1, 2]", "expected a JSON object, got list"),
        ({"schema": "other/1"}, "schema: 'other/1'; expected 'shapecli.design/1'"),
        ({"schema": "shapecli.design/1", "name": "x", "units": "cm"}, "units: 'cm'"),
        (
            {"schema": "shapecli.design/1", "name": "x", "units": "mm", "mechanism": {}},
            "mechanism: expected a mechanism section",
        ),
        (
            {"schema": "shapecli.design/1", "name": "x", "units": "mm",
             "mechanism": {"type": "revolute"}},
            "profile: a planar design keeps its shape here",
        ),
    ],
)  # fmt: skip
def test_a_file_that_is_not_a_design_is_refused_with_the_key(tmp_path, content, says):
    path = _written(tmp_path, content)
    with pytest.raises(DesignFileError, match="not a shapecli design file") as e:
        read_design(path)
    assert str(e.value).startswith(f"{path}: ") and says in str(e.value)


@pytest.mark.parametrize("command", [["export", "--stl"], ["check"], ["simulate"]])
def test_a_newer_design_file_is_refused_by_every_command(tmp_path, runner, command):
    if command[0] == "simulate":
        pytest.importorskip("mujoco")  # without it, simulate says so first
    newer = f"shapecli.design/{FORMAT_VERSION + 1}"
    path = _written(tmp_path, {"schema": newer, "name": "x", "units": "mm"})
    out = tmp_path / "out"
    args = [command[0], str(path), *command[1:], "--out", str(out)]
    if command[0] == "check":
        args = args[:2]
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert "written by a newer shapecli" in result.stderr and "update shapecli" in result.stderr
    assert not out.exists()  # nothing written
