"""The task-file reference (docs/task-file.md), generated from the models' field descriptions.

``python -m shapecli.config.reference > docs/task-file.md``; a test keeps the file current.
"""

from __future__ import annotations

import types
import typing

from pydantic import BaseModel

from shapecli.config.models import TaskModel

__all__ = ["task_file_reference"]


def _models(annotation, seen: list) -> None:
    """Every pydantic model reachable from an annotation, depth first, each once."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        if annotation in seen:
            return
        seen.append(annotation)
        for f in annotation.model_fields.values():
            _models(f.annotation, seen)
        return
    for arg in typing.get_args(annotation):
        _models(arg, seen)


def _type(annotation) -> str:
    """A key's type as a reader writes it: constraints dropped (the description and the
    validation say them), unions with "or"."""
    origin, args = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is typing.Annotated:
        return _type(args[0])
    if origin in (typing.Union, types.UnionType):
        return " or ".join(_type(a) for a in args)
    if origin is typing.Literal:
        return "Literal[" + ", ".join(repr(a) for a in args) + "]"
    if origin is not None and args:
        name = getattr(origin, "__name__", None) or repr(origin).replace("typing.", "")
        inner = ", ".join("..." if a is Ellipsis else _type(a) for a in args)
        return f"{name}[{inner}]"
    if annotation is type(None):
        return "None"
    text = repr(annotation) if not isinstance(annotation, type) else annotation.__name__
    return text.replace("typing.", "").replace("|", "or").replace("`", "'")


def task_file_reference() -> str:
    """Markdown: one table per section model (key, type, default, description)."""
    seen: list = []
    _models(TaskModel, seen)
    out = [
        "# Task-file reference",
        "",
        "Generated from the task file's pydantic models (`python -m shapecli.config.reference`);",
        "every key below is checked, and an unknown key is an error, as is a value of the wrong",
        'kind: a quoted number (`"0.5"` is text in YAML), `yes` for a number, `1` for a',
        "switch (`1e-7` is a number, as in YAML 1.2). Lengths are in the task's `units`, angles",
        "in degrees (keys ending in `_deg`).",
    ]
    for model in seen:
        out += ["", f"## {model.__name__}", ""]
        doc = (model.__doc__ or "").strip().splitlines()
        if doc:
            out += [doc[0], ""]
        out += ["| key | type | default | description |", "|---|---|---|---|"]
        for name, f in model.model_fields.items():
            default = (
                "required" if f.is_required() else repr(f.get_default(call_default_factory=True))
            )
            if len(default) > 40:
                default = default[:37] + "..."
            desc = (f.description or "").replace("|", "/")
            out.append(f"| `{name}` | {_type(f.annotation)[:60]} | {default} | {desc} |")
        notes = getattr(model, "reference_notes", "")  # a section's prose, where it has one
        if notes:
            out += ["", notes.strip()]
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    print(task_file_reference(), end="")
