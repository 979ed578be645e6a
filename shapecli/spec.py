"""Resolved specs: a task-file section as the core sees it, frozen and free of pydantic.

``config`` validates the task file with pydantic models and hands the core each section as
a :class:`Spec` (defaults filled in, lists as tuples, nested sections as Specs). The core
reads fields by attribute (``spec.travel_deg``) and never imports ``config``; the models in
:mod:`shapecli.config.models` document every field.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

__all__ = ["Spec"]


def _frozen(value: Any) -> Any:
    if isinstance(value, Mapping):
        return Spec(value)
    if isinstance(value, (list, tuple)):
        return tuple(_frozen(v) for v in value)
    return value


def _plain(value: Any) -> Any:
    if isinstance(value, Spec):
        return value.to_dict()
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    return value


class Spec(Mapping):
    """An immutable mapping of a section's fields, read as attributes or keys.

    ``given`` names the fields the task file set (pydantic's ``model_fields_set``), for
    rules that depend on whether a value was written or defaulted.
    """

    __slots__ = ("_fields", "given")

    def __init__(self, fields: Mapping[str, Any], given: frozenset[str] | None = None) -> None:
        object.__setattr__(self, "_fields", {k: _frozen(v) for k, v in fields.items()})
        object.__setattr__(self, "given", frozenset(fields) if given is None else given)

    def __getattr__(self, name: str) -> Any:
        try:
            return self._fields[name]
        except KeyError:
            raise AttributeError(name) from None

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"a Spec is frozen; use replace({name}=...)")

    def __reduce__(self):
        # pickled (a task sent to a worker process) as its constructor's arguments
        return (Spec, (self._fields, self.given))

    def __getitem__(self, key: str) -> Any:
        return self._fields[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._fields)

    def __len__(self) -> int:
        return len(self._fields)

    def __repr__(self) -> str:
        return f"Spec({self._fields!r})"

    def replace(self, **changes: Any) -> Spec:
        """A copy with some fields changed (the changed fields count as given)."""
        return Spec({**self._fields, **changes}, self.given | frozenset(changes))

    def to_dict(self) -> dict:
        """Plain JSON-ready data (tuples as lists), as the design file stores a section."""
        return {k: _plain(v) for k, v in self._fields.items()}
