"""pydantic's validation errors as task-file messages: the file's path, what arrived, what
was expected."""

from __future__ import annotations

import difflib
import typing
from typing import Annotated, Any, Union

from pydantic import (
    BaseModel,
)

from shapecli.config.hand import GRASP_TYPES
from shapecli.config.lines import format_path, line_of
from shapecli.config.models import MECHANISM_TYPES, PLANNED_MECHANISMS, TaskModel
from shapecli.config.plain import NotAsWritten
from shapecli.config.targets import TARGET_TYPES
from shapecli.errors import TaskIssue

__all__ = ["issue_from_pydantic", "without_other_branches"]


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _data_path(loc: tuple, data: Any) -> tuple[tuple, bool]:
    """pydantic's error location as a path in the task file, and whether a union member's
    label was dropped from it. Unions put labels in the location that are no key of the
    file: a discriminated union its tag (mechanism.revolute.center, targets.0.disk_scale,
    hand.grasps.4.pinch.side), a plain one its member's type (offset.constrained-float,
    offset.list[constrained-float].0). Each is dropped where the file has no such key: at a
    mapping whose ``type`` it is, or inside a value that is no mapping."""
    out, node, dropped = [], data, False
    for part in loc:
        if isinstance(part, int):
            out.append(part)
            ok = isinstance(node, list) and 0 <= part < len(node)
            node = node[part] if ok else None
        elif isinstance(node, dict) and part in node:
            out.append(part)
            node = node[part]
        elif isinstance(node, dict) and node.get("type") == part:
            pass  # a discriminated union's tag
        elif node is not None and not isinstance(node, dict):
            dropped = True  # a plain union's member label, inside the value
        elif isinstance(part, str) and (part.endswith("Model") or part.startswith("list[")):
            dropped = True  # a plain union's member label at a mapping (an outline's object)
        else:
            out.append(part)  # a missing or unknown key
            node = None
    return tuple(out), dropped


# pydantic's "input is not of this member's type" errors: where a value may be one number or a
# list of them, the member that does not fit the given kind says only that
_WRONG_KIND = ("float_type", "int_type", "list_type", "string_type", "tuple_type", "dict_type")


def without_other_branches(errors: list[dict], data: Any) -> list[dict]:
    """Drop a plain union member's "not of my kind" error where another member of the same
    value says what is wrong with it (offset: [-0.4, ...] is reported as its first element
    being negative, not also as "not a number")."""
    paths = [_data_path(tuple(err["loc"]), data) for err in errors]

    def weak(err, dropped: bool) -> bool:
        # a word the value may be instead (offset: auto) is no answer to a number or list
        word = err["type"] == "literal_error" and not isinstance(err.get("input"), str)
        return word or (dropped and err["type"] in _WRONG_KIND)

    weaks = [weak(err, dropped) for err, (_, dropped) in zip(errors, paths, strict=True)]
    out = []
    for k, (err, (path, _)) in enumerate(zip(errors, paths, strict=True)):
        # told: a member that is not itself only "not of my kind" says what is wrong
        told = any(
            p[: len(path)] == path and not weaks[j] for j, (p, _) in enumerate(paths) if j != k
        )
        if not (weaks[k] and told):
            out.append(err)
    return out


def _union_types(loc: list) -> tuple[tuple[str, ...], str]:
    """The tagged union a location is in: its types and what the file calls them."""
    if loc and loc[0] == "targets":
        return TARGET_TYPES, "target"
    if loc[:2] == ["hand", "grasps"]:
        return GRASP_TYPES, "grasp"
    return MECHANISM_TYPES, "mechanism"


def issue_from_pydantic(err: dict, data: Any, lines: dict) -> TaskIssue:
    """Turn one pydantic error into a TaskIssue that says what arrived and what was expected."""
    loc = list(_data_path(tuple(err["loc"]), data)[0])
    kind = err["type"]
    types, what = _union_types(loc)
    loc_t = tuple(loc)
    line = line_of(loc_t, lines)
    value = err.get("input")
    if kind == "union_tag_invalid":
        tag = err.get("ctx", {}).get("tag")
        if tag in PLANNED_MECHANISMS:
            msg = (
                f"mechanism type {tag!r} is not available in this version of shapecli; "
                f"expected one of {', '.join(types)}"
            )
        else:
            close = difflib.get_close_matches(str(tag), types, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            msg = f"unknown {what} type {tag!r}{hint}; expected one of {', '.join(types)}"
        return TaskIssue(format_path(loc_t + ("type",)), msg, line_of(loc_t + ("type",), lines))
    if kind == "union_tag_not_found":
        return TaskIssue(
            format_path(loc_t + ("type",)),
            f"missing; expected one of {', '.join(types)}",
            line,
        )
    if kind == "missing":
        return TaskIssue(format_path(loc_t), "missing required key", line)
    if kind == "extra_forbidden":
        allowed = _allowed_keys(loc_t[:-1], data)
        msg = "unknown key"
        if allowed:
            close = difflib.get_close_matches(str(loc_t[-1]), allowed, n=1)
            msg += f" (did you mean {close[0]!r}?)" if close else ""
            msg += f"; expected one of: {', '.join(allowed)}"
        return TaskIssue(format_path(loc_t), msg, line)
    if kind in ("too_short", "too_long") and isinstance(value, (list, tuple)):
        if isinstance(loc_t[-1], str) and loc_t[-1] == "points":
            return TaskIssue(format_path(loc_t), f"need at least 2 points, got {len(value)}", line)
        return TaskIssue(format_path(loc_t), f"{err['msg']}; got {_show(value)}", line)
    if kind == "string_pattern_mismatch" and loc_t == ("name",):
        return TaskIssue(
            "name",
            f"{_show(value)} cannot name output files; expected letters, digits, '.', '_' or "
            "'-', starting with a letter or digit",
            line,
        )
    if isinstance(value, NotAsWritten):  # a number or switch not as written (config.plain)
        return TaskIssue(format_path(loc_t), value.message, line)
    if kind == "zero_vector":
        return TaskIssue(format_path(loc_t), err["msg"], line)
    if kind in ("finite_number",):
        return TaskIssue(format_path(loc_t), f"expected a finite number; got {_show(value)}", line)
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    return TaskIssue(format_path(loc_t), f"{msg[0].lower()}{msg[1:]}; got {_show(value)}", line)


def _allowed_keys(loc: tuple, data: Any) -> list[str]:
    """The keys the model at ``loc`` accepts (resolving list items and the union's tag)."""
    model: Any = TaskModel
    obj = data
    item = None  # a list field's item annotation, resolved once the index says which item
    for part in loc:
        try:
            obj = obj[part]
        except (KeyError, IndexError, TypeError):
            return []
        if isinstance(part, int):
            if item is not None:
                model, item = _inner_model(item, obj), None
            continue
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return []
        field = model.model_fields.get(part)
        if field is None:
            return []
        item = _list_item(field.annotation)
        model = _inner_model(field.annotation, obj)
    if isinstance(model, type) and issubclass(model, BaseModel):
        return list(model.model_fields)
    return []


def _list_item(annotation: Any) -> Any:
    """The item annotation of a list-valued field (through Annotated), else None."""
    origin = typing.get_origin(annotation)
    if origin is Annotated:
        return _list_item(typing.get_args(annotation)[0])
    return typing.get_args(annotation)[0] if origin is list else None


def _inner_model(annotation: Any, obj: Any) -> Any:
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is Annotated:
        return _inner_model(args[0], obj)
    if origin is list:
        return _inner_model(args[0], obj[0] if isinstance(obj, list) and obj else None)
    if origin is Union or (origin is not None and type(annotation).__name__ == "UnionType"):
        for member in args:
            if isinstance(member, type) and issubclass(member, BaseModel):
                tag = member.model_fields.get("type")
                if tag is None or not isinstance(obj, dict):
                    return member
                if obj.get("type") in typing.get_args(tag.annotation):
                    return member
        return None
    return annotation
