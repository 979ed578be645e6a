"""The generated task-file reference is current, and names every top-level key."""

from pathlib import Path

from shapecli.config.models import TaskModel
from shapecli.config.reference import task_file_reference

ROOT = Path(__file__).resolve().parent.parent


def test_task_file_reference_is_current():
    text = (ROOT / "docs" / "task-file.md").read_text()
    assert text == task_file_reference(), (
        "run: python -m shapecli.config.reference > docs/task-file.md"
    )
    for key in TaskModel.model_fields:
        assert f"| `{key}` |" in text
