"""Numbers and switches as the task file writes them (docs/conventions.md §3).

pydantic's lax mode would turn the text ``"0.5"`` into 0.5, ``yes``/``1`` into true and
``true`` into 1.0; in a task file each of those is a typo (a quoted number is text in YAML)
that should be reported, not guessed. Strict mode would also refuse YAML's lists for tuples,
so the rule is this one check of a field's raw value against its annotation.
"""

from __future__ import annotations

import types
import typing
from typing import Annotated, Any, Literal, Union

__all__ = ["NotAsWritten", "plain_problem", "written"]

_NUMBERS = (int, float)
_CACHE: dict[int, tuple] = {}


class NotAsWritten:
    """A value the task file did not write as its field takes it (``given``), put in its
    place so that its field's validation fails there; ``message`` says why."""

    __slots__ = ("given", "message")

    def __init__(self, given, message: str):
        self.given, self.message = given, message

    def __repr__(self) -> str:
        return repr(self.given)

    @classmethod
    def put(cls, value, where: tuple, message: str):
        """``value`` with the item at ``where`` (list indices; () the value itself) swapped
        for a NotAsWritten (lists copied, not changed)."""
        if not where:
            return cls(value, message)
        out = list(value)
        out[where[0]] = cls.put(value[where[0]], where[1:], message)
        return out


def _strip(annotation):
    while typing.get_origin(annotation) is Annotated:
        annotation = typing.get_args(annotation)[0]
    return annotation


def _members(annotation) -> tuple:
    """The annotation's union members (None left out), Annotated stripped."""
    annotation = _strip(annotation)
    if typing.get_origin(annotation) in (Union, types.UnionType):
        out = []
        for m in typing.get_args(annotation):
            out.extend(_members(m))
        return tuple(out)
    return () if annotation is type(None) else (annotation,)


def _kinds(annotation) -> tuple[set, tuple, list]:
    """What a field takes: its kinds ('number', 'switch', 'text', 'sequence', 'other'), the
    Literal values it takes, and its sequence members (cached by the annotation's id: the
    annotations live as long as their models)."""
    key = id(annotation)
    if key not in _CACHE:
        kinds, literals, sequences = set(), [], []
        for m in _members(annotation):
            origin = typing.get_origin(m)
            if m is bool:
                kinds.add("switch")
            elif m is int:
                kinds |= {"number", "whole"}
            elif m is float:
                kinds |= {"number", "real"}
            elif m is str:
                kinds.add("text")
            elif origin is Literal:
                literals.extend(typing.get_args(m))
            elif origin in (tuple, list):
                kinds.add("sequence")
                sequences.append(m)
            else:
                kinds.add("other")  # a model, a mapping, Any: its own validation decides
        _CACHE[key] = (annotation, kinds, tuple(literals), sequences)
    return _CACHE[key][1:]


def _item(sequence, index: int):
    """The annotation of a sequence's ``index``-th item (None: beyond a fixed tuple)."""
    args = typing.get_args(sequence)
    if typing.get_origin(sequence) is list or (len(args) == 2 and args[1] is Ellipsis):
        return args[0] if args else None
    return args[index] if index < len(args) else None


def written(value) -> str:
    """A value as the task file wrote it, for a message: text quoted (with the hint when it
    reads as a number), a switch as true or false."""
    if isinstance(value, bool):
        return str(value).lower()
    if not isinstance(value, str):
        return repr(value)
    try:
        float(value)
    except ValueError:
        return f"the text {value!r}"
    return f"the text {value!r} (quoted in YAML a number is text: leave out the quotes)"


def _expected(kinds: set, literals: tuple) -> str:
    number = "a whole number" if "real" not in kinds else "a number"
    named = [
        n
        for k, n in (("number", number), ("switch", "true or false"), ("sequence", "a list"))
        if k in kinds
    ]
    named += [repr(v) for v in literals]
    return named[0] if len(named) == 1 else f"{', '.join(named[:-1])} or {named[-1]}"


def plain_problem(annotation, value: Any, item: bool = False) -> tuple[tuple, str] | None:
    """Where in ``value`` (a list's item index, or ()) and why it does not fit
    ``annotation`` as the YAML file wrote it, or None: text where only numbers or switches
    are taken, a switch for a number, a number for a switch (a whole one for 1, 2 or 3);
    inside lists item by item (``item``: a list's item, where a word it does not take is
    reported too, so that a list one of whose forms takes a word, [0.3, auto], is not
    coerced by the other)."""
    kinds, literals, sequences = _kinds(annotation)
    if "other" in kinds or "text" in kinds or not (kinds or literals):
        return None
    counts = tuple(v for v in literals if type(v) is int)  # Literal[1, 2, 3]
    numeric = "number" in kinds or bool(counts)
    scalar = numeric or "switch" in kinds
    expected = f"expected {_expected(kinds, literals)}"
    if isinstance(value, str):
        if value in literals or not (scalar or item):
            return None
        # the quoting hint where a number is taken (a switch's text is no number)
        return (), f"{expected}, got {written(value) if numeric else f'the text {value!r}'}"
    if isinstance(value, bool):
        if numeric and "switch" not in kinds:
            return (), f"{expected}, got {written(value)}"
        return None
    if isinstance(value, _NUMBERS):
        switch_only = "switch" in kinds and "number" not in kinds
        fraction = counts and "number" not in kinds and type(value) is not int  # 3.0: 1, 2, 3
        return ((), f"{expected}, got {value!r}") if switch_only or fraction else None
    if isinstance(value, list | tuple) and sequences:
        problems = [_item_problem(m, value) for m in sequences]
        return None if None in problems else problems[0]  # some form of list takes it
    return None


def _item_problem(sequence, value) -> tuple[tuple, str] | None:
    for i, v in enumerate(value):
        item = _item(sequence, i)
        problem = None if item is None else plain_problem(item, v, item=True)
        if problem:
            return (i, *problem[0]), problem[1]
    return None
