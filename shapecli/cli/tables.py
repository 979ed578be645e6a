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
from shapecli.design.planar import nanmax as _nanmax
from shapecli.sim import gravity_held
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


def simulation_table(result: dict, units: str, verbose: bool = False) -> str:
    """A simulation's report, target by target: per object its first and settled contact
    against the plan (and where on the object it settled against where the plan touches
    it), whether each gravity direction and push held, the largest offset and
    penetration, the friction needed across the plane; each target's tally; the summary.
    ``verbose``: each failed test's offset against its limit, and every verdict the
    holding analysis and MuJoCo do not share."""

    def num(x):
        return "-" if x is None else f"{x:.3g}"

    def share(x):
        return "-" if x is None else f"{100 * x:.2f} %"

    rows = [
        f"  {'object':<22}{'first err':>10}{'settled err':>12}{'on object':>10}  "
        f"{'gravity +x -x +y -y +z -z':<27}{'push +x -x +y -y':<18}"
        f"{'offset':>10}{'penetr.':>10}{'mu needed':>10}"
    ]
    for target in dict.fromkeys(r["target"] for r in result["objects"]):
        mine = [r for r in result["objects"] if r["target"] == target]
        held6 = sum(gravity_held(r) for r in mine)
        errors = [
            r["settled_contact_error"] for r in mine if r["settled_contact_error"] is not None
        ]
        size = "size" if any(r.get("mesh") for r in mine) else "radius"  # a mesh's: its size
        rows.append(
            f"  target '{target}': {sum(r['success'] for r in mine)} of {len(mine)} held in "
            f"every test, {held6} under gravity in all six directions; settled within "
            f"{share(max(errors) if errors else None)} of the {size}"
        )
        for r in mine:
            held = " ".join(f"{'ok' if g['held'] else 'NO':>2}" for g in r["gravity"].values())
            held = held or "(not closed)"
            if r.get("placed_overlap"):
                o = r["placed_overlap"]
                held = f"overlaps {o['body']} by {o['depth']:.3g} where placed: not simulated"
            pushed = " ".join(
                f"{'ok' if g['held'] else 'NO':>2}" for g in r.get("pushes", {}).values()
            )
            rows.append(
                f"  {r['object']:<22}{share(r['first_contact_error']):>10}"
                f"{share(r['settled_contact_error']):>12}"
                f"{share(r.get('settled_contact_error_object')):>10}  "
                f"{held:<27}{pushed:<18}{num(r['final_offset']):>10}{num(r['penetration']):>10}"
                f"{num(r.get('friction_needed')):>10}"
            )
            if verbose:
                rows += [f"    {line}" for line in failed_tests(r, units)]
            if r.get("lift"):
                lift = r["lift"]
                rows.append(
                    f"    lifted {lift['reached']:.4g} of the planned {lift['planned']:.4g}; "
                    f"touched within {share(lift['contact_error'])} of the radius of the "
                    "plan on the way up"
                )
    s = result["summary"]
    worst = s["max_settled_contact_error"]
    rows.append(
        f"  {s['success']} of {s['objects']} objects held under gravity and pushes "
        f"({_conditions(s)}); settled contact within "
        f"{'-' if worst is None else f'{100 * worst:.2f} %'} of the object's size from the "
        f"plan; lengths in {units or 'task units'}"
    )
    if s.get("offset"):
        rows.append(
            f"  placed {s['offset']:g} x its size off its plan along x, each object settled "
            f"within {s['max_settled_offset']:.3g} x its size of its planned centre"
        )
    rows += _agreement_lines(s, None if verbose else 3)
    for target, mu in s.get("friction_to_hold", {}).items():
        rows.append(
            f"  target '{target}': every object held under gravity in all six directions "
            + ("by no friction tried (up to 2)" if mu is None else f"from friction {mu:g}")
        )
    disks = any(r["object"].startswith("disk") for r in result["objects"])
    if disks and s.get("friction_needed_out_of_plane") is not None:
        rows.append(
            "  across the plane (gravity along z) a disk is held by friction alone (not "
            f"force-closed): it needs friction >= {s['friction_needed_out_of_plane']:.3g}"
        )
    return "\n".join(rows)


def _conditions(summary: dict) -> str:
    """What a simulation was run at: friction, the motor (its grip or stall torque, its
    springs where given), the pushes and the object's mass (simulation.json's settings)."""
    settings = summary.get("settings") or {}
    parts = [f"friction {summary['friction']:g}"]
    if "stall_torque" in settings:  # (unset values are left out of the settings)
        parts.append(f"stall torque {settings['stall_torque']:g} N m")
    elif "grip_force" in settings:
        parts.append(f"grip {settings['grip_force']:g} N")
    if "stiffness" in settings:
        parts.append(f"springs {settings['stiffness']:g} N m/rad")
    if "push_force" in settings:
        parts.append(f"pushes {settings['push_force']:g} N")
    if "object_mass" in settings:
        parts.append(f"object {settings['object_mass']:g} kg")
    return ", ".join(parts)


def failed_tests(row: dict, units: str) -> list[str]:
    """One simulated object's failed tests: how far it moved (against half its size, the
    protocol's limit: a disk's or sphere's radius, a prism's half side, a mesh's scale) or
    that a finger let go of it."""
    limit = 0.5 * row["radius"]
    out = []
    for kind, tests in (("gravity", row.get("gravity", {})), ("push", row.get("pushes", {}))):
        for label, test in tests.items():
            if test["held"]:
                continue
            moved = test["offset"]
            why = (
                f"moved {moved:.3g} {units} (more than half its size: {limit:.3g} {units})"
                if moved >= limit
                else f"a finger let go (moved {moved:.3g} {units})"
            )
            out.append(f"{kind} {label}: {why}")
    return out


def simulation_problems(result: dict, units: str) -> list[str]:
    """What ``--quiet`` prints: the objects not held in every test, the first's tests."""
    failed = [r for r in result["objects"] if not r["success"]]
    if not failed:
        return []
    first = failed[0]
    overlap = first.get("placed_overlap")
    tests = failed_tests(first, units) or [
        f"overlaps {overlap['body']} by {overlap['depth']:.3g} {units} where placed: not simulated"
        if overlap
        else "not closed on (see simulation.json)"
    ]
    return [
        f"{len(failed)} of {len(result['objects'])} objects not held in every test; first: "
        f"{first['target']} {first['object']}: {'; '.join(tests[:3])}"
        + (f"; {len(tests) - 3} more test{'s' if len(tests) > 4 else ''}" if len(tests) > 3 else "")
    ]


def _agreement_lines(summary: dict, first: int | None = 3) -> list[str]:
    """The holding analysis against MuJoCo, per target: the gravity and push verdicts they
    share, and the ``first`` that differ (None: all)."""
    if "analysis" in summary:
        return [f"  holding analysis: {summary['analysis']}"]
    table = summary.get("analysis_agreement") or []
    if not table:
        return []
    lines = ["  holding analysis (design.json checks.hold) against MuJoCo, verdicts shared:"]
    for t in table:
        g, p = t["gravity"], t["pushes"]

        def pct(x):
            return "-" if not x["of"] else f"{100 * x['agree'] / x['of']:.1f} %"

        lines.append(
            f"    {t['target']}: gravity {g['agree']} of {g['of']} ({pct(g)}), pushes "
            f"{p['agree']} of {p['of']} ({pct(p)})"
        )
        shown = t["differences"] if first is None else t["differences"][:first]
        for d in shown:
            why = f" ({d['why']})" if d.get("why") else ""
            lines.append(
                f"      {d['object']}, {d['test']}: analysis {d['analysis']}, MuJoCo "
                f"{d['mujoco']}{why}"
            )
        if len(t["differences"]) > len(shown):
            more = len(t["differences"]) - len(shown)
            lines.append(f"      ... {more} more (--verbose, simulation.json)")
    return lines


def _deg(value: float) -> str:
    """An angle for a table column ("-": none to measure, e.g. a mesh's off geometry)."""
    return "-" if not math.isfinite(value) else f"{value:.3g} deg"
