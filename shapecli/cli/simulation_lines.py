"""`shapecli simulate`'s report: per object its first and settled contact against the plan
and each gravity direction's and push's verdict, each target's tally, what the simulation
was run at, the holding analysis against MuJoCo; --verbose's failed tests and --quiet's
summary of what failed."""

from __future__ import annotations

from shapecli.sim import gravity_held

__all__ = ["failed_tests", "simulation_problems", "simulation_table"]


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


def _not_closed(row: dict, units: str) -> str:
    """Why an object was not tested: the fingers that do not touch it once it settles, or
    a lifted disk's lift not reached."""
    missing = [k for k, c in enumerate(row.get("settled_contacts") or []) if c is None]
    lift = row.get("lift")
    if not missing and lift:
        return (
            f"lifted {lift['reached']:.3g} {units} of the planned {lift['planned']:.3g} "
            f"{units} (no test run)"
        )
    who = " and ".join(f"finger {k}" for k in missing) or "a finger"
    verb = "do" if len(missing) > 1 else "does"
    return f"not closed on: {who} {verb} not touch it once it settles (no test run)"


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
        else _not_closed(first, units)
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
