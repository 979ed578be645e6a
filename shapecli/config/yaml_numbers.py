"""Numbers in a task file as YAML 1.2 (and JSON) read them: ``1e-7`` and ``1.0e7`` are
numbers. PyYAML follows YAML 1.1, where a float needs a dot and a signed exponent, and
reads both as text; shapecli's own search writes values such as ``1e-05``."""

from __future__ import annotations

import functools
import re

__all__ = ["task_loader"]

# an exponent without YAML 1.1's dot or sign; the others are YAML 1.1's floats already
_EXPONENT = re.compile(r"^[-+]?(?:\.[0-9]+|[0-9][0-9_]*(?:\.[0-9_]*)?)[eE][-+]?[0-9]+$")


@functools.cache
def task_loader():
    """PyYAML's safe loader that also reads an exponent-only number as a float (yaml is
    imported here, not at shapecli's import: the CLI starts without it)."""
    import yaml

    class TaskLoader(yaml.SafeLoader):
        pass

    TaskLoader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT, list("-+.0123456789"))
    return TaskLoader
