"""Every module states its face: an ``__all__`` that lists each public function and class
it defines, and nothing it does not bind (a name it re-exports is bound by its import)."""

from __future__ import annotations

import ast

from tests.helpers import ROOT

PACKAGE = ROOT / "shapecli"


def _faces():
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name in ("__init__.py", "__main__.py"):
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        listed, bound, public = None, set(), set()
        for node in tree.body:
            if isinstance(node, ast.Assign):
                for target in node.targets:
                    if isinstance(target, ast.Name) and target.id == "__all__":
                        listed = [e.value for e in node.value.elts]
                    elif isinstance(target, ast.Name):
                        bound.add(target.id)
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                bound.add(node.target.id)
            elif isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                bound.add(node.name)
                if not node.name.startswith("_"):
                    public.add(node.name)
            elif isinstance(node, (ast.Import, ast.ImportFrom)):
                bound.update((a.asname or a.name).split(".")[0] for a in node.names)
        yield path.relative_to(ROOT), listed, bound, public


def test_every_module_lists_its_public_functions_and_classes():
    wrong = []
    for path, listed, bound, public in _faces():
        if listed is None:
            wrong.append(f"{path}: no __all__")
            continue
        if missing := sorted(public - set(listed)):
            wrong.append(f"{path}: public but not in __all__: {missing}")
        if unbound := sorted(set(listed) - bound):
            wrong.append(f"{path}: in __all__ but not defined or imported: {unbound}")
    assert not wrong, "\n".join(wrong)
