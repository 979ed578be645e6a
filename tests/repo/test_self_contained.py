"""The repository explains itself: its code, docs, task files, tests and help text cite only
what is in it (no design notes kept elsewhere, no tracker's titles), every
``docs/NAME.md`` they cite exists, and the README's and the docs' links resolve."""

import re

from tests.helpers import ROOT

FOLDERS = ("shapecli", "docs", "tasks", "tests", "bench")
TOP = ("README.md", "Makefile", "pyproject.toml")
# what a reader of the repository cannot open: a design file kept outside it, a sibling
# folder, a tracker's issue titles
OUTSIDE = re.compile(r"DESIGN\.md|\.\./shared|\bissue \"|\bthe issue'?s?\b|\bissue bar\b", re.I)
CITED_DOC = re.compile(r"docs/([a-z-]+\.md)")
LINK = re.compile(r"\]\(([^)\s]+)\)")  # a markdown link's target
FENCE = re.compile(r"^```.*?^```", re.M | re.S)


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


def _links(path):
    """The relative links of a markdown file (outside code blocks): (target, anchor)."""
    text = FENCE.sub("", path.read_text(encoding="utf-8"))
    for target in LINK.findall(text):
        if not re.match(r"[a-z]+:", target):
            file, _, anchor = target.partition("#")
            yield file, anchor


def _slugs(path):
    """GitHub's anchors of a markdown file's headings."""
    text = FENCE.sub("", path.read_text(encoding="utf-8"))
    for heading in re.findall(r"^#+ (.*)$", text, re.M):
        yield re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def test_every_doc_the_readme_links_exists_and_every_doc_is_linked():
    linked = {file for file, _ in _links(ROOT / "README.md")}
    assert linked, "README.md links no docs"
    missing = sorted(f for f in linked if not (ROOT / f).is_file())
    assert not missing, f"README.md links missing files: {missing}"
    docs = {f"docs/{p.name}" for p in (ROOT / "docs").glob("*.md")}
    assert docs <= linked, f"docs the README does not link: {sorted(docs - linked)}"


def test_every_relative_link_in_the_docs_resolves():
    broken = []
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for file, anchor in _links(path):
            target = (path.parent / file) if file else path
            if not target.exists():
                broken.append(f"{path.relative_to(ROOT)}: {file}")
            elif anchor and target.suffix == ".md" and anchor not in set(_slugs(target)):
                broken.append(f"{path.relative_to(ROOT)}: {file}#{anchor}")
    assert not broken, "\n".join(broken)
