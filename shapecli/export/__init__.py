"""Exporters: a design file's part(s) as bytes, planar and hand alike.

:func:`export_files` is the one entry, from a design's JSON form: a planar design's part as
SVG, DXF, STL, 3MF and STEP (``EXPORTERS`` maps a format to its function on a
:class:`~shapecli.geometry.part.Part`), its gripper's assembly, and the whole as GLB; a
hand design's finger and assembly (:mod:`shapecli.export.hand`). Pure functions: the app
and the CLI write the bytes with :func:`shapecli.atomic.write_atomic`. They run from
:mod:`shapecli.export.files`; this package's face names the public ones.
"""

from __future__ import annotations

from shapecli.design.file import is_hand_design
from shapecli.design.part import part_for_design
from shapecli.export.files import (
    EXPORTERS,
    export_bytes,
    export_files,
    family_annotations,
)
from shapecli.export.units import UNIT_SCALE
from shapecli.formats import HAND_FORMATS, PLANAR_FORMATS
from shapecli.geometry.part import Part, build_part

__all__ = [
    "EXPORTERS",
    "HAND_FORMATS",
    "PLANAR_FORMATS",
    "UNIT_SCALE",
    "is_hand_design",
    "Part",
    "build_part",
    "export_bytes",
    "export_files",
    "family_annotations",
    "part_for_design",
]
