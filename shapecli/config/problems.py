"""Checks of the task file that involve several fields; each problem is (YAML path, message)."""

from __future__ import annotations

import math

from shapecli import tolerances as tol
from shapecli.config.cone_rules import CONE_KEYS, CONE_TARGETS, cone_problems
from shapecli.config.hand import SPATIAL_MECHANISMS, pinch_height
from shapecli.config.models import ANGULAR_MECHANISMS, TaskModel
from shapecli.config.outline import outline_problems

__all__ = ["points_size", "semantic_problems", "spatial_problems", "target_problems"]


def spatial_problems(model: TaskModel) -> list[tuple[tuple, str]]:
    """A spatial task: a spatial mechanism with a ``hand`` section, nothing planar."""
    problems: list[tuple[tuple, str]] = []
    spatial = model.mechanism.type in SPATIAL_MECHANISMS
    if not spatial:
        return [
            (
                ("hand",),
                f"the hand is spatial; expected a revolute3d mechanism for finger 0, got "
                f"{model.mechanism.type}",
            )
        ]
    if model.hand is None:
        return [
            (
                ("hand",),
                "missing; a spatial mechanism's task needs a hand section in this version "
                "(explicit spatial contacts are not available yet)",
            )
        ]
    if model.mechanism.type != "revolute3d":
        problems.append(
            (
                ("mechanism", "type"),
                f"the hand's fingers turn on revolute3d joints; got {model.mechanism.type}",
            )
        )
    for key in ("contacts", "targets", "grasp_stability", "gripper"):
        if getattr(model, key):
            problems.append(((key,), "planar section; a spatial task takes a hand section"))
    lo, hi = model.hand.outline.z or (0.0, 1.0)
    if hi != "auto" and not lo < hi:
        problems.append((("hand", "outline", "z"), f"[{lo:g}, {hi:g}]: expected min < max"))
    outline = model.hand.outline
    if outline.taper_z is not None:
        za, zb = outline.taper_z
        if not za < zb:
            problems.append(
                (("hand", "outline", "taper_z"), f"[{za:g}, {zb:g}]: expected start < end")
            )
        if outline.tip_width is None:
            problems.append((("hand", "outline", "taper_z"), "given without a tip_width"))
    if outline.tip_width is not None and outline.tip_width > outline.width:
        problems.append(
            (
                ("hand", "outline", "tip_width"),
                f"{outline.tip_width:g}: expected at most the width ({outline.width:g}); "
                "the fingertip narrows",
            )
        )
    if not model.hand.grasps and not model.hand.contacts:
        problems.append((("hand",), "no grasps and no contacts: nothing to shape the finger"))
    problems += _hand_contact_problems(model.hand.contacts)
    for i, grasp in enumerate(model.hand.grasps):
        where = ("hand", "grasps", i)
        if grasp.type == "pinch":
            a0, a1 = grasp.side
            if not 0 < a0 < a1:
                problems.append((where + ("side",), f"[{a0:g}, {a1:g}]: expected 0 < min < max"))
            height = pinch_height(model.hand, grasp)
            if height is None:
                problems.append(
                    (
                        where + ("height",),
                        "auto takes the prismatic_fingertip grasp's height; expected one "
                        "prismatic_fingertip grasp with a height",
                    )
                )
            length = grasp.length or 2 * (height or 0.0)
            if height is not None and length <= height:
                problems.append(
                    (
                        where + ("length",),
                        f"{length:g}: expected more than the contact height ({height:g})",
                    )
                )
            if model.hand.fingers < 3:
                problems.append((where, "a pinch is made by fingers 1 and 2; expected fingers: 3"))
            continue
        if grasp.type == "mesh":
            problems += _mesh_grasp_problems(grasp, where)
            continue
        r0, r1 = grasp.radius
        if not 0 < r0 < r1:
            problems.append((where + ("radius",), f"[{r0:g}, {r1:g}]: expected 0 < min < max"))
        if grasp.type == "prismatic_enveloping":
            if model.hand.fingers < 3:
                problems.append(
                    (where, "fingers 1 and 2 make half of this grasp; expected fingers: 3")
                )
            if grasp.finger0 not in (None, "auto"):
                problems += _shared_strip_problems(model, grasp, where)
            continue
        if grasp.type == "circular_fingertip" and grasp.height is None:
            problems.append((where, "missing height: the held spheres' centre above the palm"))
        if grasp.type == "prismatic_fingertip" and grasp.height is None:
            problems.append((where, "missing height: where the fingertips touch the cylinders"))
        if grasp.type.startswith("circular") and grasp.elevation_deg is None:
            problems.append((where, "missing elevation_deg: where each finger touches the sphere"))
        if grasp.type == "prismatic_fingertip" and grasp.elevation_deg is not None:
            problems.append(
                (where + ("elevation_deg",), "cylinders are touched square on; expected none")
            )
        if grasp.type == "prismatic_fingertip":
            cone = [k for k in CONE_KEYS if k in grasp.model_fields_set]
            if cone:
                problems.append(
                    (where + (cone[0],), "cylinders are touched square on; expected no cone")
                )
        else:
            problems += cone_problems(grasp, where)
        if grasp.type == "circular_enveloping" and grasp.height is not None:
            problems.append((where + ("height",), "enveloped spheres rest on the palm"))
    return problems


def _mesh_grasp_problems(grasp, where: tuple) -> list[tuple[tuple, str]]:
    """A mesh grasp's family: a scale or a lift range (or both), scales above 0."""
    problems: list[tuple[tuple, str]] = []
    spans = {
        k: getattr(grasp, k) for k in ("scale", "lift") if isinstance(getattr(grasp, k), tuple)
    }
    if not spans:
        problems.append(
            (
                where,
                "one object is no family of contacts; expected scale: [first, last] or "
                "lift: [first, last]",
            )
        )
    for key, (lo, hi) in spans.items():
        if lo == hi:
            problems.append((where + (key,), f"[{lo:g}, {hi:g}]: expected first != last"))
    if grasp.points is not None and "elevation_deg" in grasp.model_fields_set:
        problems.append((where + ("points",), "given with elevation_deg; expected one of the two"))
    if "scale" in spans and not min(spans["scale"]) > 0:
        lo, hi = spans["scale"]
        problems.append((where + ("scale",), f"[{lo:g}, {hi:g}]: expected scales above 0"))
    return problems


def _hand_contact_problems(contacts) -> list[tuple[tuple, str]]:
    """Explicit spatial strips and patches: one kind each, matching shapes, real normals."""
    import numpy as np

    problems: list[tuple[tuple, str]] = []
    names: dict[str, int] = {}
    for i, c in enumerate(contacts):
        where = ("hand", "contacts", i)
        if c.name in names:
            problems.append((where + ("name",), f"{c.name!r} is used by contacts[{names[c.name]}]"))
        names.setdefault(c.name, i)
        strip, patch = c.points is not None or c.normals is not None, c.grid is not None
        if strip == patch:
            problems.append(
                (where, "expected a strip (points and normals) or a patch (grid), not both/none")
            )
            continue
        if strip:
            if c.points is None or c.normals is None:
                problems.append((where, "a strip needs both points and normals"))
                continue
            if len(c.points) != len(c.normals):
                problems.append(
                    (
                        where + ("normals",),
                        f"{len(c.normals)} normals for {len(c.points)} points: expected one each",
                    )
                )
            pts = np.asarray(c.points, dtype=float)
            if np.any(np.linalg.norm(np.diff(pts, axis=0), axis=1) == 0.0):
                problems.append((where + ("points",), "two consecutive points coincide"))
            normals = c.normals
        else:
            rows = [len(r) for r in c.grid.points]
            if len(set(rows)) != 1 or rows[0] < 3:
                problems.append(
                    (
                        where + ("grid", "points"),
                        f"rows of {rows} points: expected equal rows of >= 3",
                    )
                )
                continue
            if [len(r) for r in c.grid.normals] != rows:
                problems.append(
                    (where + ("grid", "normals"), "expected one normal per grid point, row by row")
                )
                continue
            if c.start_deg is None:
                problems.append((where, "a patch needs start_deg (t at its first grid point)"))
            normals = [n for r in c.grid.normals for n in r]
        for k, n in enumerate(normals):
            if np.linalg.norm(n) == 0.0:
                problems.append((where, f"normal {k} is zero; expected a direction"))
                break
    return problems


def target_problems(model: TaskModel) -> list[tuple[tuple, str]]:
    """Checks of the targets and gripper sections that involve several fields."""
    problems: list[tuple[tuple, str]] = []
    mech = model.mechanism
    angular = mech.type in ANGULAR_MECHANISMS
    start_key, other_key = ("start_deg", "start") if angular else ("start", "start_deg")
    seen: dict[str, int] = {}

    def span(loc: tuple, value, what: str, positive: bool) -> None:
        lo, hi = value
        if not lo < hi:
            problems.append((loc, f"[{lo:g}, {hi:g}]: expected [min, max] {what} with min < max"))
        elif positive and not lo > 0:
            problems.append((loc, f"[{lo:g}, {hi:g}]: expected positive {what}"))

    for i, target in enumerate(model.targets):
        where = ("targets", i)
        if target.name in seen:
            problems.append(
                (
                    where + ("name",),
                    f"{target.name!r} is already the name of targets[{seen[target.name]}]; "
                    "expected a unique target name",
                )
            )
        seen.setdefault(target.name, i)
        starts = (
            [(where + (kind,), getattr(target, kind)) for kind in ("enveloping", "fingertip")]
            if target.type == "spheres_planar"
            else [(where, target)]
        )
        for loc, section in starts:
            if getattr(section, other_key, None) is not None:
                what = "an angle" if angular else "not an angle"
                problems.append(
                    (
                        loc + (other_key,),
                        f"a {mech.type} mechanism's configuration is {what}; use {start_key}",
                    )
                )
        if target.type in CONE_TARGETS:
            problems += cone_problems(target, where)
        if target.type == "disk_scale":
            span(where + ("radius",), target.radius, "radii", True)
        elif target.type == "disk_pose":
            span(where + ("position",), target.position, "positions", False)
        elif target.type == "crack":
            span(where + ("width",), target.width, "widths", True)
            if mech.type != "revolute":
                problems.append(
                    (
                        where + ("type",),
                        f"a crack target needs a revolute mechanism (the cam's axle); the "
                        f"mechanism is {mech.type}",
                    )
                )
        elif target.type == "outline":
            problems += outline_problems(target, where)
        elif target.type == "spheres_planar":
            if not angular:
                problems.append(
                    (
                        where + ("type",),
                        f"spheres_planar gives its starts in degrees and needs an angular "
                        f"mechanism; the mechanism is {mech.type}",
                    )
                )
            for kind in ("enveloping", "fingertip"):
                grasp = getattr(target, kind)
                span(where + (kind, "radius"), grasp.radius, "radii", True)
            if target.enveloping.height is not None:
                problems.append(
                    (
                        where + ("enveloping", "height"),
                        "enveloped spheres rest on the palm; expected no height here",
                    )
                )
            if target.fingertip.height is None:
                problems.append(
                    (
                        where + ("fingertip",),
                        "missing height: the height of the held spheres' centres above the palm",
                    )
                )
    return problems


def _shared_strip_problems(model: TaskModel, grasp, where: tuple) -> list[tuple[tuple, str]]:
    """A prismatic enveloping whose finger 0 shares a circular_enveloping grasp's strip: that
    grasp exists, and its circles are the cylinders' (axis on the palm's axis, its
    elevation, radii within its range)."""
    names = {g.name: g for g in model.hand.grasps if g.type == "circular_enveloping"}
    shared = names.get(grasp.finger0)
    if shared is None:
        listed = ", ".join(repr(n) for n in names if n) or "none named"
        return [
            (
                where + ("finger0",),
                f"{grasp.finger0!r}: expected the name of a circular_enveloping grasp ({listed})",
            )
        ]
    problems = []
    axis = grasp.axis_x if isinstance(grasp.axis_x, list) else [grasp.axis_x]
    if any(x != 0.0 for x in axis):  # "auto" too: a shared strip's circles are on the axis
        shown = grasp.axis_x if len(axis) == 1 else "[" + ", ".join(f"{x:g}" for x in axis) + "]"
        problems.append(
            (
                where + ("axis_x",),
                f"{shown}: finger 0 shares the strip of {grasp.finger0!r}, whose spheres "
                "are on the palm's axis; expected 0",
            )
        )
    for key in ("elevation_deg", "start_deg"):
        if key in grasp.model_fields_set:
            problems.append(
                (
                    where + (key,),
                    f"finger 0 shares the strip of {grasp.finger0!r} (its elevation and start); "
                    "expected none",
                )
            )
    (r0, r1), (s0, s1) = grasp.radius, shared.radius
    if not (s0 <= r0 and r1 <= s1):
        problems.append(
            (
                where + ("radius",),
                f"[{r0:g}, {r1:g}]: finger 0 shares the strip of {grasp.finger0!r}; expected "
                f"radii within its [{s0:g}, {s1:g}]",
            )
        )
    return problems


def semantic_problems(model: TaskModel, contacts=None) -> list[tuple[tuple, str]]:
    """Checks that involve several fields; each problem is (YAML path, message).

    ``contacts``: the families to check (default the file's own; resolve adds the ones
    the targets generate, in the same terms)."""
    contacts = model.contacts if contacts is None else contacts
    problems: list[tuple[tuple, str]] = []
    mech = model.mechanism
    angular = mech.type in ANGULAR_MECHANISMS
    if angular:
        travel, travel_key, unit = mech.travel_deg, "travel_deg", "deg"
    elif mech.type == "prismatic":
        travel, travel_key, unit = mech.travel, "travel", model.units
    else:
        rows = mech.table
        ts = [row[0] for row in rows]
        for i in range(1, len(ts)):
            if ts[i] <= ts[i - 1]:
                problems.append(
                    (
                        ("mechanism", "table", i, 0),
                        f"t = {ts[i]:g} does not increase (previous row has t = {ts[i - 1]:g}); "
                        "expected rows sorted by strictly increasing t",
                    )
                )
                return problems
        travel_key, unit = "travel", ""
        travel = mech.travel if mech.travel is not None else (ts[0], ts[-1])
        if not ts[0] <= 0.0 <= ts[-1]:
            problems.append(
                (
                    ("mechanism", "table"),
                    f"the table covers t in [{ts[0]:g}, {ts[-1]:g}], which does not contain 0; "
                    "expected a row range containing t = 0, the reference configuration",
                )
            )
        elif mech.travel is not None and not (ts[0] <= travel[0] and travel[1] <= ts[-1]):
            problems.append(
                (
                    ("mechanism", "travel"),
                    f"[{travel[0]:g}, {travel[1]:g}] reaches beyond the table's t range "
                    f"[{ts[0]:g}, {ts[-1]:g}]; expected a travel inside the table",
                )
            )
        if problems:
            return problems
    lo, hi = travel
    span_min = tol.TRAVEL_MIN_SPAN * (1.0 if angular else max(1.0, points_size(model, contacts)))
    u = f" {unit}" if unit else ""
    if not hi - lo > span_min:
        problems.append(
            (
                ("mechanism", travel_key),
                f"degenerate travel [{lo:g}, {hi:g}]{u}; expected [min, max] with min < max",
            )
        )
    elif not lo <= 0.0 <= hi:
        problems.append(
            (
                ("mechanism", travel_key),
                f"[{lo:g}, {hi:g}]{u} does not contain 0; expected a travel containing the "
                "reference configuration t = 0, where the shape is defined",
            )
        )
    start_key, other_key = ("start_deg", "start") if angular else ("start", "start_deg")
    seen_names: dict[str, int] = {}
    for i, c in enumerate(contacts):
        where = ("contacts", i)
        if c.name in seen_names:
            problems.append(
                (
                    where + ("name",),
                    f"{c.name!r} is already the name of contacts[{seen_names[c.name]}]; expected "
                    "a unique family name",
                )
            )
        seen_names.setdefault(c.name, i)
        if getattr(c, other_key) is not None:
            what = "an angle" if angular else "not an angle"
            problems.append(
                (
                    where + (other_key,),
                    f"a {mech.type} mechanism's configuration is {what}; use {start_key}",
                )
            )
        start = getattr(c, start_key)
        if start is not None and not lo <= start <= hi:
            problems.append(
                (
                    where + (start_key,),
                    f"{start:g}{u} is outside the travel [{lo:g}, {hi:g}]{u}; expected a start "
                    "inside the travel",
                )
            )
        xs, ys = [p[0] for p in c.points], [p[1] for p in c.points]
        extent = math.hypot(max(xs) - min(xs), max(ys) - min(ys))
        for j in range(1, len(c.points)):
            if math.dist(c.points[j], c.points[j - 1]) <= tol.INTERSECT_TOL_REL * max(1.0, extent):
                problems.append(
                    (
                        where + ("points", j),
                        f"{list(c.points[j])} repeats the previous point; expected distinct "
                        "consecutive points",
                    )
                )
        if (c.normal is None) == (c.normals is None):
            problems.append(
                (
                    where,
                    "give exactly one of `normal` (one direction for all points) or `normals` "
                    "(one per point)",
                )
            )
        elif c.normals is not None:
            if len(c.normals) != len(c.points):
                problems.append(
                    (
                        where + ("normals",),
                        f"{len(c.normals)} normals for {len(c.points)} points; expected one "
                        "normal per point",
                    )
                )
            else:
                for j in range(1, len(c.normals)):
                    a, b = c.normals[j - 1], c.normals[j]
                    cos = (a[0] * b[0] + a[1] * b[1]) / (math.hypot(*a) * math.hypot(*b))
                    if cos < tol.NORMAL_FLIP_COS:
                        problems.append(
                            (
                                where + ("normals", j),
                                f"{list(b)} nearly opposes the previous normal {list(a)}; "
                                "expected normals that turn smoothly along the family",
                            )
                        )
    return problems


def points_size(model: TaskModel, contacts=None) -> float:
    """The diagonal of every contact point's bounding box (with a revolute's centre)."""
    contacts = model.contacts if contacts is None else contacts
    xs = [p[0] for c in contacts for p in c.points]
    ys = [p[1] for c in contacts for p in c.points]
    if model.mechanism.type == "revolute":
        xs.append(model.mechanism.center[0])
        ys.append(model.mechanism.center[1])
    return math.hypot(max(xs) - min(xs), max(ys) - min(ys)) if xs else 0.0
