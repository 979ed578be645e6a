"""Outline targets in the task file: the checks of their keys, and their outlines read
(:mod:`shapecli.config.outline_files`, :mod:`shapecli.config.outline_svg`) into the
target's Spec for the planner (:mod:`shapecli.targets.outline`). Paths are relative to the
task file."""

from __future__ import annotations

import functools
from pathlib import Path

import numpy as np

from shapecli.config.lines import format_path, line_of
from shapecli.config.outline_files import OutlineFileError, clean_polygon, read_dxf
from shapecli.config.outline_svg import read_svg
from shapecli.errors import TaskIssue
from shapecli.spec import Spec

__all__ = ["outline_problems", "outline_spec"]


def _sources(target) -> list[tuple[tuple, object]]:
    """(YAML path inside the target, source model) of each outline."""
    if isinstance(target.object, list):
        return [(("object", k), src) for k, src in enumerate(target.object)]
    return [(("object",), target.object)]


def outline_problems(target, where: tuple) -> list[tuple[tuple, str]]:
    """The key rules of one outline target (at YAML path ``where``)."""
    problems: list[tuple[tuple, str]] = []
    listed = isinstance(target.object, list)
    sliding = isinstance(target.position, tuple)
    given = [
        name
        for name, on in (
            ("scale", target.scale is not None),
            ("position: [min, max]", sliding),
            ("lift", target.lift is not None),
            ("angle_deg", target.angle_deg is not None),
            ("a list of objects", listed),
        )
        if on
    ]
    if len(given) != 1:
        problems.append(
            (
                where,
                "expected exactly one family: scale, position: [min, max], lift, angle_deg or "
                f"a list of objects; got {' and '.join(given) if given else 'none'}",
            )
        )
    if target.scale is not None and not 0 < target.scale[0] < target.scale[1]:
        lo, hi = target.scale
        problems.append((where + ("scale",), f"[{lo:g}, {hi:g}]: expected 0 < min < max"))
    if sliding and not target.position[0] < target.position[1]:
        lo, hi = target.position
        problems.append((where + ("position",), f"[{lo:g}, {hi:g}]: expected min < max"))
    if target.angle_deg is not None and not target.angle_deg[0] < target.angle_deg[1]:
        lo, hi = target.angle_deg
        problems.append((where + ("angle_deg",), f"[{lo:g}, {hi:g}]: expected min < max"))
    if listed and len(target.object) < 2:
        problems.append((where + ("object",), "a list of one outline; expected two or more"))
    contact = target.contact
    if (contact.support_deg is None) == (contact.point is None):
        problems.append((where + ("contact",), "expected exactly one of support_deg and point"))
    if contact.normal is not None and contact.point is None:
        problems.append((where + ("contact", "normal"), "given without a point"))
    if listed and contact.point is not None:
        problems.append(
            (
                where + ("contact", "point"),
                "a point is on one reference outline; a list of outlines takes support_deg",
            )
        )
    for key, src in _sources(target):
        kinds = [k for k in ("polygon", "dxf", "svg") if getattr(src, k) is not None]
        if len(kinds) != 1:
            problems.append(
                (
                    where + key,
                    "expected exactly one of polygon, dxf and svg; got "
                    + (", ".join(kinds) or "none"),
                )
            )
        for extra, owner in (("layer", "dxf"), ("units", "dxf"), ("id", "svg")):
            if getattr(src, extra) is not None and getattr(src, owner) is None:
                problems.append((where + key + (extra,), f"given without {owner}"))
        if src.svg is not None and src.id is None:
            problems.append((where + key + ("id",), "missing: the id of the outline's element"))
    return problems


@functools.lru_cache(maxsize=64)
def _read_file(path: str, stamp: int, shown: str, kind: str, name, units, task_units):
    """A file's outline, read once per process and file version (a search re-reads its
    task for every candidate)."""
    if kind == "dxf":
        return read_dxf(Path(path), shown, name, units, task_units)
    return read_svg(Path(path), shown, name, task_units)


def _read(src, base: Path, task_units: str, fallback: str):
    """(vertices, label) of one outline source."""
    if src.polygon is not None:
        v = clean_polygon(np.asarray(src.polygon, dtype=float), "", "polygon", task_units)
        return v, fallback
    shown = src.dxf if src.dxf is not None else src.svg
    path = (base / shown).resolve()
    try:
        stamp = path.stat().st_mtime_ns
    except OSError:
        # (a search's OUT/NAME.resolved.yaml keeps the paths of the task it came from)
        raise OutlineFileError(
            shown, "file", f"no such file (paths are relative to the task file: {path})"
        ) from None
    if src.dxf is not None:
        v = _read_file(str(path), stamp, shown, "dxf", src.layer, src.units, task_units)
        return v, Path(shown).name
    v = _read_file(str(path), stamp, shown, "svg", src.id, None, task_units)
    return v, f"{Path(shown).name}#{src.id}"


def outline_spec(target, index: int, source: str, lines: dict, units: str):
    """The target's Spec with its outlines read (``outlines``: vertex lists, task units;
    ``labels``), or the TaskIssues of the files that cannot be read."""
    base = Path(source).parent if not source.startswith("<") else Path.cwd()
    outlines, labels, issues = [], [], []
    for key, src in _sources(target):
        try:
            v, label = _read(src, base, units, target.name)
        except OutlineFileError as e:
            loc = ("targets", index) + key
            issues.append(TaskIssue(format_path(loc), str(e), line_of(loc, lines)))
            continue
        outlines.append(v.tolist())
        labels.append(label)
    if issues:
        return None, issues
    data = target.model_dump(mode="json")
    data.update(outlines=outlines, labels=labels)
    return Spec(data, frozenset(target.model_fields_set)), []
