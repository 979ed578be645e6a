"""The repository explains itself: its code, docs, task files, tests and help text cite only
what is in it (no design notes kept elsewhere, no tracker's titles), and every
``docs/NAME.md`` they cite exists."""

import re

from tests.helpers import ROOT

FOLDERS = ("shapecli", "docs", "tasks", "tests", "bench")
TOP = ("README.md", "Makefile", "pyproject.toml")
# what a reader of the repository cannot open: a design file kept outside it, a sibling
# folder, a tracker's issue titles
OUTSIDE = re.compile(r"DESIGN\.md|\.\./shared|\bissue \"|\bthe issue'?s?\b|\bissue bar\b", re.I)
CITED_DOC = re.compile(r"docs/([a-z-]+\.md)")


def _texts():
    for folder in FOLDERS:
        for path in sorted((ROOT / folder).rglob("*")):
            if path.suffix in (".py", ".md", ".yaml", ".yml", ".toml", ".txt") and path.is_file():
                if path.name == "test_self_contained.py":
                    continue
                yield path, path.read_text(encoding="utf-8")
    for name in TOP:
        yield ROOT / name, (ROOT / name).read_text(encoding="utf-8")


def test_nothing_points_outside_the_repository():
    found = [
        f"{path.relative_to(ROOT)}:{text.count(chr(10), 0, m.start()) + 1}: {m.group(0)}"
        for path, text in _texts()
        for m in OUTSIDE.finditer(text)
    ]
    assert not found, "\n".join(found)


def test_every_cited_doc_exists():
    missing = {
        f"{path.relative_to(ROOT)}: docs/{m.group(1)}"
        for path, text in _texts()
        for m in CITED_DOC.finditer(text)
        if not (ROOT / "docs" / m.group(1)).is_file()
    }
    assert not missing, "\n".join(sorted(missing))


def test_every_task_file_opens_with_at_most_ten_lines_of_comment():
    """A task file says what it is in a short header; its design reasoning lives in docs/."""
    for path in sorted((ROOT / "tasks").glob("*.yaml")):
        lines = path.read_text(encoding="utf-8").splitlines()
        header = next(i for i, line in enumerate(lines) if not line.startswith("#"))
        assert header <= 10, f"{path.name}: {header} lines of comment"
