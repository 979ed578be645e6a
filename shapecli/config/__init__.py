"""The task file: pydantic models, the YAML line index, messages, checks, and resolve().

Only ``app`` and ``cli`` import this package; the core sees the resolved
:class:`~shapecli.synth.task.Task` and frozen :class:`~shapecli.spec.Spec` sections.
"""

from shapecli.config.load import load_task, load_text, parse_task
from shapecli.config.models import (
    ANGULAR_MECHANISMS,
    EXPORT_FORMATS,
    MECHANISM_TYPES,
    MechanismModel,
    PartModel,
    TaskModel,
)
from shapecli.config.resolve import (
    design_mechanism,
    design_part_model,
    locate,
    resolve,
    spec_of,
    where,
)

__all__ = [
    "ANGULAR_MECHANISMS",
    "EXPORT_FORMATS",
    "MECHANISM_TYPES",
    "MechanismModel",
    "PartModel",
    "TaskModel",
    "design_mechanism",
    "design_part_model",
    "load_task",
    "load_text",
    "locate",
    "parse_task",
    "resolve",
    "spec_of",
    "where",
]
