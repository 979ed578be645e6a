"""Designs: a synthesised effector with its proof, and its JSON form (docs/conventions.md §4).

:func:`build_design` checks a solution (:mod:`shapecli.checks`) and assembles the design:
:class:`~shapecli.design.planar.PlanarDesign` for a planar task,
:class:`~shapecli.design.hand.HandDesign` for a hand. Both answer the same small protocol,
:class:`DesignLike`: ``to_dict()``, ``to_json()``, ``summary_rows()``, ``passed`` and
``diagnostics`` (:mod:`shapecli.diagnostics`: failures and warnings with their location).
Built in :mod:`shapecli.design.build`; this package's face names what the app uses.
"""

from __future__ import annotations

from shapecli.design.build import DesignLike, build_design, check_targets, close_on_targets
from shapecli.design.hand import HandDesign
from shapecli.design.planar import SCHEMA, PlanarDesign

__all__ = [
    "SCHEMA",
    "PlanarDesign",
    "DesignLike",
    "HandDesign",
    "build_design",
    "check_targets",
    "close_on_targets",
]
