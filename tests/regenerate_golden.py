"""Regenerate the golden SVG exports of the shipped tasks (review the diff before committing).

.venv/bin/python -m tests.regenerate_golden
"""

from shapecli.app.pipeline import Options, run
from shapecli.config import load_task
from tests.helpers import GOLDEN, GOLDEN_TASKS, TASKS, svg_of

if __name__ == "__main__":
    GOLDEN.mkdir(parents=True, exist_ok=True)
    for name in GOLDEN_TASKS:
        task = load_task(TASKS / f"{name}.yaml")
        design = run(task, Options(export=False)).design_dict
        (GOLDEN / f"{name}.svg").write_text(svg_of(task, design))
        print(f"wrote {GOLDEN / f'{name}.svg'}")
