"""The task commands (cli/tasks.py): `shapecli schema`, `shapecli validate`."""

import json

from shapecli.cli import app
from tests.helpers import DATA, TASKS

BAD = sorted((DATA / "bad_tasks").glob("*.yaml"))


def test_schema_is_the_task_models_json_schema(runner):
    result = runner.invoke(app, ["schema"])
    schema = json.loads(result.stdout)
    assert schema["title"] == "TaskModel"
    assert {"name", "mechanism", "contacts"} <= set(schema["properties"])


def test_validate_reports_bad_and_good(runner):
    good = TASKS / "climbing_cam.yaml"
    result = runner.invoke(app, ["validate", str(good), str(BAD[0])])
    assert result.exit_code == 2
    assert f"{good}: ok" in result.stdout
    assert str(BAD[0]) in result.stderr
