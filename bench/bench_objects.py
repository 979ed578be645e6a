"""``make bench``'s objects section: the first-contact check's cost per object, the user's
outlines against the disks they stand for (the same gripper, the same family), and the
user's meshes against the spheres they stand for (the same hand finger, the same family)."""

from __future__ import annotations

import statistics

import numpy as np
import yaml
from bench_tables import Table, median_time, verdict

__all__ = ["hold_costs", "mesh_costs", "object_costs"]

_HOLD_BAR_MS = 5.0  # the holding analysis's cost per object
_SCREEN_BAR = 1.2  # a hand candidate's screen with holding judged, against without
_SCREEN_ROUNDS = 5  # rounds of the two screens in turn

# the scale-invariant gripper of tasks/scale_invariant_gripper.yaml, on disks and on
# regular polygons standing for them (an edge's middle where the disk is touched)
_MECHANISM = {"type": "revolute", "center": [40, -15], "travel_deg": [-20, 90]}
_GRIPPER = {"fingers": 2, "axis_x": 0, "palm": {"height": 0, "half_width": 40, "thickness": 6}}
_R = 20.0
_BAR = 5.0  # an outline's check costs at most this many times a disk's, per object


def _polygon(n: int) -> list:
    a = np.radians(30.0) + (np.arange(n) + 0.5) * 2 * np.pi / n
    return np.stack([_R * np.cos(a), _R * np.sin(a)], 1).tolist()


def _task(target: dict):
    from shapecli.config.load import parse_task
    from shapecli.config.resolve import resolve

    data = {"name": "bench", "mechanism": _MECHANISM, "targets": [target], "gripper": _GRIPPER}
    model, lines = parse_task(yaml.safe_dump(data, sort_keys=False), "<bench>")
    return resolve(model, "<bench>", lines)


def object_costs(tables: list) -> bool:
    from shapecli.app.pipeline import synthesize_design
    from shapecli.design import check_targets

    table = Table(
        "Objects: the first-contact check per object",
        ["object", "edges", "objects", "failed", "per object (ms)", "x disk", ""],
        f"The scale-invariant gripper closed on every object (radius 15..30 mm, both "
        f"fingers) of a disk target and of outline targets of regular polygons standing for "
        f"the disks; median of 3. Bar: an outline at most {_BAR:g} x a disk's time per object.",
    )
    tables.append(table)
    base = {"name": "o", "samples": 40, "start_deg": 20}
    cases = [("disk", 0, {"type": "disk_scale", "radius": [15, 30], **base})]
    for n in (256, 2000):
        outline = {
            "type": "outline",
            "object": {"polygon": _polygon(n)},
            "scale": [15 / _R, 30 / _R],
            "contact": {"support_deg": 30},
            **base,
        }
        cases.append((f"{n}-gon", n, outline))
    ok, disk_ms = True, None
    for label, edges, target in cases:
        task = _task(target)
        design = synthesize_design(task, first_contact=False)
        checks = check_targets(task.mechanism, design)
        seconds = median_time(lambda t=task, d=design: check_targets(t.mechanism, d), 3)
        ms = 1e3 * seconds / len(checks)
        disk_ms = ms if disk_ms is None else disk_ms
        ratio = ms / disk_ms
        within = label == "disk" or ratio <= _BAR
        ok &= within
        table.row(
            label,
            edges or "-",
            len(checks),
            sum(not c.ok for c in checks),
            f"{ms:.2f}",
            f"x{ratio:.1f}",
            verdict(within),
        )
    return ok & mesh_costs(tables) & hold_costs(tables)


# the MLab finger on one enveloping grasp of spheres, and of icospheres standing for them
_HAND_TASK = """
name: bench-hand
units: in
mechanism: {type: revolute3d, point: [2, 0, -0.5], axis: [0, -1, 0], travel_deg: [-60, 90]}
hand:
  palm_radius: 2
  outline: {width: 0.8, tip_width: 0.4, taper_z: [1.3, 1.6], z: [0.3, auto]}
  surface: {intervals: [4, 320], smoothing: 1.0e-7, crown_radius: 0.173}
  grasps:
    - {type: circular_enveloping, name: balls, radius: [0.75, 1.5], elevation_deg: 26,
       samples: 20, start_deg: 0}
"""


def _icosphere_objects(task, subdivisions: int, folder):
    """The sphere grasp's family as MeshObjects of an icosphere (a 3-fold axis upright)."""
    import trimesh

    from shapecli.config.hand import MeshGraspModel
    from shapecli.geometry.mesh import ObjectMesh
    from shapecli.targets.hand_mesh import mesh_strips

    s = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    t = trimesh.Trimesh(np.array(s.vertices), np.array(s.faces))
    c = trimesh.creation.icosahedron().triangles_center[0]
    t.apply_transform(trimesh.geometry.align_vectors(c / np.linalg.norm(c), [0, 0, -1]))
    grasp = MeshGraspModel(
        type="mesh",
        name="balls",
        object={"mesh": "ball.stl"},
        scale=(0.75, 1.5),
        elevation_deg=26.0,
        samples=20,
        start_deg=0.0,
    )
    _, objects = mesh_strips(grasp, "balls", ObjectMesh(t.vertices, t.faces), 3)
    return objects, len(t.faces)


def mesh_costs(tables: list) -> bool:
    from shapecli.checks.hand import HandSetting, first_contact_checks
    from shapecli.config.load import load_text
    from shapecli.synth.hand import synthesize_hand

    table = Table(
        "Objects: the hand's first-contact check per object",
        ["object", "triangles", "objects", "failed", "per object (ms)", "x sphere", ""],
        f"The MLab finger made for spheres (r 0.75..1.5 in, 77 objects) closed on them and on "
        f"icospheres standing for them (the working surface's first contact; the body's and "
        f"the neighbours' checks apart); median of 3. Bar: a mesh at most {_BAR:g} x a "
        f"sphere's time per object.",
    )
    tables.append(table)
    task = load_text(_HAND_TASK)
    surface = synthesize_hand(task).surface
    setting = HandSetting.of(task)
    ok, sphere_ms = True, None
    cases = [("sphere", 0, setting.objects)]
    for sub in (4, 5):
        objects, faces = _icosphere_objects(task, sub, None)
        cases.append((f"icosphere {sub}", faces, objects))
    for label, faces, objects in cases:
        s = HandSetting(setting.mechanism, setting.size, objects, setting.fingers, setting.units)
        checks = first_contact_checks(s, surface)
        seconds = median_time(lambda s=s: first_contact_checks(s, surface), 3)
        ms = 1e3 * seconds / len(checks)
        sphere_ms = ms if sphere_ms is None else sphere_ms
        ratio = ms / sphere_ms
        within = label == "sphere" or ratio <= _BAR
        ok &= within
        table.row(
            label,
            faces or "-",
            len(checks),
            sum(not c.ok for c in checks),
            f"{ms:.2f}",
            f"x{ratio:.1f}",
            verdict(within),
        )
    return ok


def hold_costs(tables: list) -> bool:
    from bench_tables import ROOT

    from shapecli.app.pipeline import synthesize_design
    from shapecli.checks.hand import HandSetting
    from shapecli.checks.hand_hold import hand_holds
    from shapecli.checks.hold_conditions import HoldConditions
    from shapecli.config import load_task

    table = Table(
        "Objects: the holding analysis per object",
        ["design", "objects", "per object (ms)", ""],
        f"The shipped MLab Hand's sampled objects (every grasp): the ten loads' LPs and the "
        f"epsilon's hull; median of 3. Bar: {_HOLD_BAR_MS:g} ms an object.",
    )
    tables.append(table)
    task = load_task(str(ROOT / "tasks" / "mlab_hand.resolved.yaml"))
    design = synthesize_design(task)
    setting = HandSetting.of(task)

    def run():
        return hand_holds(setting, design.first_contact, HoldConditions())

    count = len(run())
    ms = 1e3 * median_time(run, 3) / count
    ok = ms <= _HOLD_BAR_MS
    table.row("mlab_hand.resolved", count, f"{ms:.2f}", verdict(ok))
    return ok & screen_costs(tables)


def screen_costs(tables: list) -> bool:
    """A passing MLab candidate's screen (the specification at the resolved values) judged by
    holding and by first contact alone (``search: {hold: false}``), in the same minutes."""
    from bench_tables import ROOT

    from shapecli.app.search import screen
    from shapecli.config.search import load_search_space, parse_search_space

    table = Table(
        "Objects: a hand candidate's screen with holding",
        ["screen", "seconds", "x first contact alone", ""],
        f"tasks/mlab_hand.yaml's search screening the values of mlab_hand.resolved.yaml (all "
        f"its contacts pass), judged by holding and with `search: {{hold: false}}`; the two "
        f"screened in turn {_SCREEN_ROUNDS} times, the median of the rounds' ratios, one "
        f"core. Bar: holding at most x{_SCREEN_BAR:g}.",
    )
    tables.append(table)
    spec = ROOT / "tasks" / "mlab_hand.yaml"
    held = load_search_space(spec)
    text = spec.read_text().replace("\nmechanism:", "\nsearch: {hold: false}\nmechanism:", 1)
    alone = parse_search_space(text, str(spec))
    resolved = yaml.safe_load((ROOT / "tasks" / "mlab_hand.resolved.yaml").read_text())
    values = tuple(_at(resolved, p.path) for p in held.parameters)
    spaces = {"first contact alone": alone, "holding judged": held}
    for label, space in spaces.items():
        assert screen(space, values).passed, label
    # the two in turn, round by round: the machine's speed drifts over minutes, and a
    # round's ratio is taken within it (the median of the rounds' ratios)
    times: dict[str, list[float]] = {label: [] for label in spaces}
    for _ in range(_SCREEN_ROUNDS):
        for label, space in spaces.items():
            times[label].append(median_time(lambda s=space: screen(s, values), 1))
    seconds = {label: statistics.median(t) for label, t in times.items()}
    ratio = statistics.median(
        h / a for h, a in zip(times["holding judged"], times["first contact alone"], strict=True)
    )
    ok = ratio <= _SCREEN_BAR
    table.row("first contact alone", f"{seconds['first contact alone']:.2f}", "x1.0", "")
    table.row("holding judged", f"{seconds['holding judged']:.2f}", f"x{ratio:.2f}", verdict(ok))
    return ok


def _at(data, path):
    for key in path:
        data = data[key]
    return float(data)
