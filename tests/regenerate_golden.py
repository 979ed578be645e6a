"""Regenerate the golden SVG exports of the shipped tasks (review the diff before committing).

.venv/bin/python -m tests.regenerate_golden
"""

from pathlib import Path

from shapecli.app.pipeline import synthesize_design
from shapecli.config import load_task
from shapecli.export import export_bytes, part_for_design

ROOT = Path(__file__).resolve().parent.parent
GOLDEN = Path(__file__).resolve().parent / "data" / "golden"
GOLDEN_TASKS = ("climbing_cam", "prismatic_jaw", "scale_invariant_finger")


def golden_svg(name: str) -> str:
    task = load_task(ROOT / "tasks" / f"{name}.yaml")
    design = synthesize_design(task).to_dict()
    part, units = part_for_design(design, task.export.part)
    return export_bytes(part, "svg", task.name, units).decode()


if __name__ == "__main__":
    GOLDEN.mkdir(parents=True, exist_ok=True)
    for name in GOLDEN_TASKS:
        (GOLDEN / f"{name}.svg").write_text(golden_svg(name))
        print(f"wrote {GOLDEN / f'{name}.svg'}")
