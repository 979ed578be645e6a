"""Every report table the commands print: design summaries, first-contact tables, batches."""

from __future__ import annotations

import math

from shapecli import tolerances as tol
from shapecli.checks.grasp import summarize
from shapecli.checks.hand_object import summary_rows
from shapecli.cli.curvature_lines import (
    contact_curvature_lines,
    curvature_line,
    planar_curvature_lines,
)
from shapecli.cli.hold_lines import (
    cone_lines,
    hold_lines,
    planar_hold_lines,
    touch_spread_lines,
)
from shapecli.cli.simulation_lines import failed_tests, simulation_problems, simulation_table
from shapecli.design.planar import nanmax as _nanmax
from shapecli.targets.hand_frame import strip_of

__all__ = [
    "batch_table",
    "contact_curvature_lines",
    "curvature_line",
    "failed_tests",
    "first_contact_table",
    "hold_lines",
    "touch_spread_lines",
    "fmt_t",
    "hand_contact_table",
    "hand_summary",
    "margin_line",
    "planar_curvature_lines",
    "planar_hold_lines",
    "simulation_problems",
    "simulation_table",
    "summary",
    "whole_part_line",
]


def batch_table(results, not_run, verbose: bool = False) -> str:
    rows = [
        f"  {'task':<40}{'status':<9}{'max normal err':>16}{'first contact':>15}"
        f"{'time':>8}  outputs"
    ]
    for r in results:
        err = f"{r.max_normal_error_deg:.2e} deg" if r.max_normal_error_deg is not None else "-"
        if r.first_contact_checked == 0:
            first = "no targets"
        else:
            bad = r.first_contact_failed
            first = f"{r.first_contact_checked - bad}/{r.first_contact_checked} ok"
        rows.append(
            f"  {r.task:<40}{r.status:<9}{err:>16}{first:>15}{r.time_s:>7.2f}s  {len(r.outputs)}"
        )
        if verbose:
            rows += [f"      {line}" for line in r.message.splitlines()]
            rows += [f"      -> {path}" for path in r.outputs]
    for name in not_run:
        rows.append(f"  {name:<40}{'not run':<9}")
    counts = {
        s: sum(r.status == s for r in results) for s in ("passed", "failed", "error", "skipped")
    }
    rows.append(
        "  "
        + ", ".join(f"{v} {k}" for k, v in counts.items() if v)
        + (f", {len(not_run)} not run" if not_run else "")
    )
    return "\n".join(rows)


def fmt_t(design, t: float) -> str:
    return f"{math.degrees(t):.4g} deg" if design.angular else f"{t:.4g}"


def summary(task, design) -> str:

    units = design.units
    width = max(16, *(len(f.name) + 2 for f in design.families))
    lines = [
        f"{design.name}: {design.mechanism['type']} mechanism, units {units}, "
        f"{len(design.families)} contact famil{'y' if len(design.families) == 1 else 'ies'}",
        "",
        f"  {'family':<{width}}{'samples':>8}  {'configuration range':<26}"
        f"{'max normal err':>16}{'max position err':>20}",
    ]
    for f in design.families:
        t_range = f"{fmt_t(design, f.t.min())} .. {fmt_t(design, f.t.max())}"
        ne = _nanmax(f.normal_error_deg)
        pe = _nanmax(f.position_error)
        lines.append(
            f"  {f.name:<{width}}{len(f.l):>8}  {t_range:<26}{ne:>12.2e} deg{pe:>16.2e} {units}"
        )
    tol = design.tolerances
    status = "OK" if design.local_passed else "FAIL"
    lo, hi = design.profile_points.min(axis=0), design.profile_points.max(axis=0)
    lines += [
        "",
        f"  profile at t = 0: {len(design.profile_points)} points, spans "
        f"x {lo[0]:.4g} .. {hi[0]:.4g}, y {lo[1]:.4g} .. {hi[1]:.4g} {units}",
        f"  local check: {status} (limits {tol['normal_error_deg']:.0e} deg, "
        f"{tol['position_error']:.1e} {units}); solver and verifier agree on t to "
        f"{fmt_t(design, design.max_t_disagreement)}",
    ]
    for b in design.bridges:
        how = "start chosen for it" if b.start_chosen else "start given"
        lines.append(
            f"  bridge {b.name}: G2, length {b.length:.4g} {units}, "
            f"bending int k^2 ds {b.bending:.3g} /{units} ({how})"
        )
    lines += cone_lines(design.targets)
    if design.first_contact:
        lines += ["", *first_contact_table(design.first_contact, units, angular=design.angular)]
    if design.part_clearance:
        lines.append(whole_part_line(design.part_clearance, units))
    if design.margin is not None:
        lines.append(margin_line(design.margin, units))
    if getattr(design, "holds", None):
        lines += planar_hold_lines(design.holds)
    if design.curvature is not None:
        lines += planar_curvature_lines(design.curvature, units)
    lines += contact_curvature_lines(design.contact_bends, units)
    lines.append("  warnings: " + ("none" if not design.warnings else ""))
    lines += [f"    - {w}" for w in design.warnings]
    return "\n".join(lines)


def hand_summary(design) -> str:

    u = design.units
    lines = [
        f"{design.name}: hand finger on a revolute3d joint, units {u}, "
        f"{len(design.strips)} strip{'' if len(design.strips) == 1 else 's'}"
        + (f", {len(design.patches)} patch(es)" if design.patches else ""),
        "",
        f"  strips (exact, before fitting): max normal error {design.strip_normal_error_deg:.2e} "
        f"deg (limit {tol.STRIP_NORMAL_DEG:g})",
        f"  surface x = F(y, z) on y {design.surface.outline[0]:g}..{design.surface.outline[1]:g}"
        f", z {design.surface.outline[2]:g}..{design.surface.outline[3]:g} {u}: every strip "
        f"sample within {design.max_normal_error_deg:.3g} deg and {design.max_position_error:.2e}"
        f" {u} (limits {tol.SURFACE_NORMAL_DEG:g} deg, "
        f"{tol.SURFACE_POSITION_REL * design.size:.3g} {u}); worst per strip:",
    ]
    rows = design.surface_fit_rows()
    for k in range(0, len(rows), 3):  # three strips a line
        lines.append(
            "    "
            + "; ".join(
                f"{r['family']} {r['max_normal_error_deg']:.3g} deg, "
                f"{r['max_position_error']:.1e} {u}"
                for r in rows[k : k + 3]
            )
        )
    if design.surface.taper is not None:
        za, zb, scale = design.surface.taper
        width = design.surface.outline[1] - design.surface.outline[0]
        lines.append(
            f"  outline narrows from {width:g} to {scale * width:g} {u} between z {za:g} and "
            f"{zb:g} {u}"
        )
    for m in getattr(design, "meshes", []):
        mesh = m.mesh
        lines.append(
            f"  object {m.label} ({m.family}): {len(mesh.faces)} triangles, "
            + (
                f"as finger {m.finger} sees it, "
                if strip_of(m.family, m.finger) != m.family
                else ""
            )
            + f"volume {mesh.volume:.4g} {u}^3 at scale 1, facets up to "
            f"{float(m.facets.max()):.3g} {u} and {m.facet_deg:.3g} deg round the contacts; "
            + ("repaired: " + "; ".join(mesh.repairs) if mesh.repairs else "no repairs needed")
        )
    for b in design.bridges:
        lines.append(
            f"  bridge {b.name}: G2 in the centre plane, length {b.length:.4g} {u}, bending "
            f"int k^2 ds {b.bending:.3g} /{u}"
            + (" (start chosen for it)" if b.start_chosen else "")
        )
    for p in design.patches:
        sol = p.patch
        lines.append(
            f"  patch {sol.name}: t {math.degrees(sol.t.min()):.4g}.."
            f"{math.degrees(sol.t.max()):.4g} deg, incompatibility residual "
            f"{sol.gradient_residual:.2g}, mapped surface "
            f"{sol.normal_error_deg.max():.2g} deg off the normals; fitted within "
            f"{p.normal_error_deg:.3g} deg and {p.point_error:.2e} {u}"
        )
    if design.first_contact:
        lines += [""] + hand_contact_table(design.first_contact, u)
        if design.margin is not None and math.isfinite(design.margin.value):
            m = design.margin
            lines.append(
                f"  margin: {m.value:.3g} (the first contact nearest to failing uses "
                f"{1 - m.value:.0%} of its limits: {m.limiting}; the contact nearest the "
                f"surface's side or tip edge: {m.edge:.3g} {u} inside it, {m.edge_limiting})"
            )
        if getattr(design, "holds", None):
            lines += hold_lines(design.holds)
        lines += touch_spread_lines(design.first_contact)
        lines.append(curvature_line(design.curvature, u, design.min_radius))
        lines += contact_curvature_lines(design.contact_bends, u)
    else:
        lines += ["", "  first contact: no grasps, so no objects to close the finger on"]
    times = ", ".join(f"{k} {v:.2f} s" for k, v in design.stage_times.items())
    lines += ["", f"  times: {times}", "  warnings: " + ("none" if not design.warnings else "")]
    lines += [f"    - {w}" for w in design.warnings]
    return "\n".join(lines)


def hand_contact_table(checks, u: str, verbose: bool = False) -> list[str]:
    """The hand's first-contact table: per strip, and what finger 0 does in a pinch."""

    lines = [
        "  first contact (every object closed on by finger 0, fingers 1 and 2 by symmetry, "
        "where a strip is a finger's (NAME.fingerK) by that finger; 'off geometry': a "
        "sphere's normal from its centre, a cylinder's from square to its axis, a pinch's "
        "from opposite the other finger's; a mesh's limits widened by its facets):",
        f"  {'grasp (strip)':<36}{'objects':>8}{'failed':>8}{'max normal err':>18}"
        f"{'off geometry':>16}{'max point err':>16}",
    ]
    for row in summary_rows(checks):
        label = f"{row['grasp']} ({row['family']})"
        lines.append(
            f"  {label:<36}{row['objects']:>8}{row['failed']:>8}"
            f"{row['max_normal_error_deg']:>14.3g} deg{_deg(row['max_through_centre_deg']):>16}"
            f"{row['max_point_error']:>13.2e} {u}"
        )
    pinch = [c for c in checks if c.kind == "prism" and c.extra["finger"] == 1]
    if pinch:
        by0 = [c.extra["finger0"] for c in pinch if c.extra["finger0"] is not None]
        faces = ", ".join(sorted({f["face"] for f in by0}))
        lines.append(
            f"  pinch, finger 0 (closing on its own): touches {len(by0)} of {len(pinch)} prisms"
            + (
                f" on their {faces} face at t {min(f['t_deg'] for f in by0):.3g}.."
                f"{max(f['t_deg'] for f in by0):.3g} deg"
                if by0
                else ", misses every prism within its travel"
            )
        )
    shown = [c for c in checks if verbose or not c.ok]
    for c in shown[: None if verbose else 5]:
        what = c.size_label
        lines.append(
            f"    {'OK  ' if c.ok else 'FAIL'} {c.family}, {what} = {c.size:.6g}"
            + ("" if c.kind == "mesh" else f" {u}")
            + ": "
            + (c.reason or "as planned")
        )
    if not verbose and len(shown) > 5:
        lines.append(f"    ... {len(shown) - 5} more (--verbose lists them)")
    return lines


def first_contact_table(
    checks, units: str, verbose: bool = False, angular: bool = True
) -> list[str]:
    """The first-contact check per target: objects, failures, worst errors."""

    lines = [
        "  first contact: each finger closed from t_min on every object, sampled and "
        f"between (limits {tol.FIRST_CONTACT_NORMAL_DEG:g} deg, "
        f"{tol.FIRST_CONTACT_POINT_REL:.0e} x object size)",
        f"  {'target':<16}{'objects':>8}{'failed':>8}{'max normal err':>18}"
        f"{'max point err / size':>22}  result",
    ]
    for row in summarize(checks):
        ne, pe = row["max_normal_error_deg"], row["max_point_error_rel"]
        lines.append(
            f"  {row['target']:<16}{row['objects']:>8}{row['failed']:>8}"
            f"{(f'{ne:.2e} deg' if ne is not None else '-'):>18}"
            f"{(f'{pe:.2e}' if pe is not None else '-'):>22}  "
            + ("OK" if row["failed"] == 0 else "FAIL")
        )
    if verbose:
        lines.append(
            f"    {'finger':>6}  {'object':<34}{'t':>12}  {'contact point':<26}"
            f"{'normal':<22}{'planned point':<26}{'planned normal':<22}result"
        )
        for c in checks:
            if not math.isfinite(c.t):
                t = "never"
            else:
                t = f"{math.degrees(c.t):.5g} deg" if angular else f"{c.t:.5g}"

            def vec(v):
                return "(" + ", ".join(f"{x:.5g}" for x in v) + ")"

            lines.append(
                f"    {c.instance.finger:>6}  {c.instance.shape.describe():<34}{t:>12}  "
                f"{vec(c.point):<26}{vec(c.normal):<22}{vec(c.instance.planned_point):<26}"
                f"{vec(c.instance.planned_normal):<22}{'OK' if c.ok else 'FAIL'}"
            )
    failed = [c for c in checks if not c.ok]
    for c in failed if verbose else failed[:3]:
        lines.append(
            f"    FAIL {c.instance.target} / {c.instance.family}, finger {c.instance.finger}, "
            f"{c.instance.shape.describe()}: {c.reason}"
        )
    if len(failed) > 3 and not verbose:
        lines.append(f"    ... {len(failed) - 3} more (--verbose lists them)")
    return lines


def whole_part_line(rows: list, units: str) -> str:
    """One line for the whole part's clearance (:class:`shapecli.checks.part.PartClearance`
    rows)."""
    failed = sum(not r.ok for r in rows)
    worst = max(max(r.palm, r.other_finger, r.object_overlap) for r in rows)
    return (
        f"  whole part: {'OK' if failed == 0 else 'FAIL'}, "
        f"{len(rows) - failed} of {len(rows)} objects reached with "
        f"no overlap of the palm, the other finger or the object (largest {worst:.3g} "
        f"{units}^2)"
    )


def margin_line(margin, units: str) -> str:
    """The margin (:class:`shapecli.checks.margin.Margin`): how near the nearest unplanned
    touch comes at the planned first contacts."""

    def g(x, unit=""):
        return f"{x:.4g}{unit}" if math.isfinite(x) else "-"

    if not math.isfinite(margin.value):
        return "  margin: - (no palm and no second finger to keep clear of)"
    return (
        f"  margin: {margin.value:.3g} (smallest at the planned contacts: palm gap "
        f"{g(margin.palm_gap, ' ' + units)}, finger gap {g(margin.finger_gap, ' ' + units)}, "
        f"palm travel {g(margin.palm_travel)} of the travel; set by {margin.limiting})"
    )


def _deg(value: float) -> str:
    """An angle for a table column ("-": none to measure, e.g. a mesh's off geometry)."""
    return "-" if not math.isfinite(value) else f"{value:.3g} deg"
