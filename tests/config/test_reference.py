"""The generated task-file reference (config/reference.py) is current, and names every
top-level key."""

from shapecli.config.models import TaskModel
from shapecli.config.reference import task_file_reference
from tests.helpers import ROOT


def test_task_file_reference_is_current():
    text = (ROOT / "docs" / "task-file.md").read_text()
    assert text == task_file_reference(), (
        "run: python -m shapecli.config.reference > docs/task-file.md"
    )
    for key in TaskModel.model_fields:
        assert f"| `{key}` |" in text
