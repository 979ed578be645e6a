"""``shapecli check``: re-run a design's first-contact check from its file alone."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from shapecli.checks.contact_curvature import (
    contact_curvature_failures,
    contact_curvature_section,
)
from shapecli.checks.grasp import summarize
from shapecli.checks.hand_hold import hold_warnings
from shapecli.checks.hand_object import summary_rows
from shapecli.cli.common import angular_design
from shapecli.cli.options import JsonOption, QuietOption, VerboseOption, emit_json, fail
from shapecli.cli.root import EXIT_CHECK_FAILED, app
from shapecli.cli.tables import (
    contact_curvature_lines,
    curvature_line,
    first_contact_table,
    hand_contact_table,
    hold_lines,
    planar_curvature_lines,
    planar_hold_lines,
    touch_spread_lines,
    whole_part_line,
)
from shapecli.config import design_mechanism, design_part_model
from shapecli.design.file import DesignFile, read_design
from shapecli.design.hand import hold_section
from shapecli.design.part import clearance_of_part
from shapecli.design.recheck import (
    check_design_file,
    check_hand_design_file,
    contact_bends_of_file,
    curvature_of_file,
    hand_holds_of_file,
    planar_holds_of_file,
)
from shapecli.errors import DesignFileError, ShapeError

__all__ = ["check"]


@app.command()
def check(
    design_file: Annotated[Path, typer.Argument(help="A design.json written by synth.")],
    quiet: QuietOption = False,
    json_out: JsonOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Re-run a design's first-contact check and its holding analysis from its file alone.

    For every object instance the design lists under `targets` (the sampled objects and
    those between them, for each finger), close the finger from t_min until it first
    touches the object and compare the contact with the planned one. `synth` runs the same
    check at its end; this command lets anyone re-check a design file. A hand design
    (spatial) is re-checked from its joint, surface spline and objects: spheres, upright
    cylinders and pinched prisms. A planar gripper's whole part (plate, web, hub, rebuilt
    from the file's profile and `export.part`) is closed on every object again: it must
    not enter the palm or the other finger, nor touch the object before its working
    profile. The holding analysis (friction cones at the first contacts, the motor's
    torque, the file's `simulation` section) and the curvature are re-run and reported
    beside it. Exit 0 when every object gets its planned first contact, the part is clear
    and the curvature within its bounds (`min_radius`, a contact's `curvature`), 1
    otherwise, 2 for a file that is not a design.
    """

    source = str(design_file)
    try:
        design = read_design(design_file)
    except DesignFileError as e:
        raise fail(str(e)) from None
    try:
        mechanism = design_mechanism(dict(design.mechanism.spec))
        if design.is_hand:
            _report_hand_check(
                mechanism,
                source,
                design,
                check_hand_design_file(design, mechanism),
                quiet,
                json_out,
                verbose,
            )
            return
        checks = check_design_file(design, mechanism)
        part = _part_rows(design, mechanism, checks)
        holds = planar_holds_of_file(design, mechanism, checks)
        curvature = curvature_of_file(design, design_part_model(design))
        bends = contact_bends_of_file(design)
    except ShapeError as e:
        raise fail(f"{source}: {e}") from None
    except (OSError, ValueError, KeyError, TypeError, IndexError) as e:
        raise fail(f"{source}: not a shapecli design file ({type(e).__name__}: {e})") from None
    failed = sum(not c.ok for c in checks)
    part_failed = sum(not r.ok for r in part)
    bent = curvature.diagnostics(design.units)
    warned = _warnings(design, holds, bent)
    if json_out:
        emit_json(
            {
                "design": source,
                "passed": failed == 0
                and part_failed == 0
                and curvature.passed
                and all(b.ok for b in bends),
                "summary": summarize(checks),
                "first_contact": [
                    c.to_dict(angular_design(design)) for c in checks if verbose or not c.ok
                ],
                "part_clearance": {
                    "checked": len(part),
                    "failed": part_failed,
                    "failures": [r.to_dict() for r in part if not r.ok],
                },
                **({"hold": hold_section(holds)} if holds else {}),
                "curvature": curvature.to_dict(),
                **({"contact_curvature": contact_curvature_section(bends)} if bends else {}),
                "warnings": [str(d) for d in warned],
            }
        )
    elif not quiet:
        if not checks:
            typer.echo(f"{source}: the design has no targets, so there is nothing to close on")
        else:
            typer.echo(f"{design.name}: first-contact check of {len(checks)} objects")
            table = first_contact_table(checks, design.units, verbose, angular_design(design))
            typer.echo("\n".join(table))
            if part:
                typer.echo(whole_part_line(part, design.units))
                for r in part if verbose else [r for r in part if not r.ok]:
                    typer.echo(f"    {r.target} finger {r.finger} {r.object}: {r.reason or 'OK'}")
            if holds:
                typer.echo("\n".join(planar_hold_lines(holds)))
        typer.echo("\n".join(planar_curvature_lines(curvature, design.units)))
        if bends:
            typer.echo("\n".join(contact_curvature_lines(bends, design.units)))
    if not json_out:
        _print_warnings(source, warned, quiet)
    if failed:
        raise fail(f"{source}: {failed} objects fail their first contact", EXIT_CHECK_FAILED)
    if part_failed:
        raise fail(
            f"{source}: the whole part does not reach {part_failed} objects cleanly",
            EXIT_CHECK_FAILED,
        )
    _fail_on_curvature(source, bent + contact_curvature_failures(bends, design.units))


def _fail_on_curvature(source: str, diagnostics) -> None:
    """Exit 1 naming every curvature failure (a concave radius below the file's
    ``min_radius``, a contact's bend past its bound), as synth lists them."""
    failures = [d for d in diagnostics if d.level == "failure"]
    if len(failures) == 1:
        raise fail(f"{source}: {failures[0]}", EXIT_CHECK_FAILED)
    if failures:
        lines = "\n".join(f"  - {d}" for d in failures)
        raise fail(f"{source}: {len(failures)} curvature failures:\n{lines}", EXIT_CHECK_FAILED)


def _warnings(design: DesignFile, holds, curvature_found) -> list:
    """The re-run's warnings (its failures exit 1 with their own message): an object the
    holding analysis drops under gravity, a curvature finding short of a failure."""
    found = hold_warnings(holds, design.simulation, design.units) + list(curvature_found)
    return [d for d in found if d.level == "warning"]


def _print_warnings(source: str, found, quiet: bool) -> None:
    """The warnings after the report, or alone on stderr with ``--quiet`` (only problems)."""
    for d in found:
        typer.echo(f"{source}: warning: {d}" if quiet else f"warning: {d}", err=quiet)


def _part_rows(design: DesignFile, mechanism, checks) -> list:
    """The whole part's clearance re-run from the file (a gripper whose every object gets
    its planned first contact, as synth checks it): the part is rebuilt from the file's
    profile and `export.part` dimensions."""
    if design.gripper is None or any(not c.ok for c in checks):
        return []
    rows, _ = clearance_of_part(design, design_part_model(design), mechanism, checks)
    return rows


def _by_family(items) -> list[tuple[str, int]]:
    """(family, its index among the family's items) of each item, in order: how a re-run
    check finds the file's record of the same object."""
    seen: dict[str, int] = {}
    keys = []
    for item in items:
        keys.append((item.family, seen.get(item.family, 0)))
        seen[item.family] = keys[-1][1] + 1
    return keys


def _report_hand_check(
    mechanism, source: str, design: DesignFile, checks, quiet, json_out, verbose
) -> None:
    """`check` on a hand design: the table, how the re-run compares with the file, and the
    holding analysis of the re-run's contacts."""
    holds = hand_holds_of_file(design, mechanism, checks)
    curvature = curvature_of_file(design)
    min_radius = design.min_radius
    bends = contact_bends_of_file(design)
    bent = contact_curvature_failures(bends, design.units)
    lone = design.hand.fingers < 2  # one finger alone holds nothing: no grasp to warn of
    found = _warnings(
        design, [] if lone else holds, curvature.diagnostics(min_radius, design.units)
    )

    recorded = dict(zip(_by_family(design.contacts), design.contacts, strict=True))
    drift = 0.0
    for key, c in zip(_by_family(checks), checks, strict=True):
        before = recorded.get(key)
        if before is not None and not math.isnan(before.t_deg) and math.isfinite(c.t):
            drift = max(drift, abs(math.degrees(c.t) - before.t_deg))
    failed = sum(not c.ok for c in checks)
    if json_out:
        emit_json(
            {
                "design": source,
                "passed": failed == 0 and not curvature.too_tight(min_radius) and not bent,
                "summary": summary_rows(checks),
                "max_t_change_deg": drift,
                "hold": hold_section(holds),
                "first_contact": [c.to_dict() for c in checks if verbose or not c.ok],
                "curvature": curvature.to_dict()
                | ({} if min_radius is None else {"min_radius": min_radius}),
                **({"contact_curvature": contact_curvature_section(bends)} if bends else {}),
                "warnings": [str(d) for d in found],
            }
        )
    elif not quiet:
        u = design.units
        typer.echo(
            f"{design.name}: first-contact check of {len(checks)} objects "
            f"re-run from the file (first-touch t within {drift:.2g} deg of the file's)"
        )
        table = hand_contact_table(checks, u, verbose) + hold_lines(holds)
        typer.echo("\n".join(table + touch_spread_lines(checks)))
        typer.echo(curvature_line(curvature, u, min_radius))
        if bends:
            typer.echo("\n".join(contact_curvature_lines(bends, u)))
    if not json_out:
        _print_warnings(source, found, quiet)
    if failed:
        raise fail(f"{source}: {failed} objects fail their first contact", EXIT_CHECK_FAILED)
    _fail_on_curvature(source, curvature.diagnostics(min_radius, design.units) + bent)
