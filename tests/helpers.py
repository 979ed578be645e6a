"""Helpers shared by the tests: where the shipped tasks are, and tasks built from dicts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from shapecli.config import parse_task, resolve
from shapecli.config.search import load_search_space
from shapecli.export import export_bytes, part_for_design
from shapecli.mechanisms import EllipticTrammel, FourBar, PoseTable, Prismatic, Revolute
from shapecli.mechanisms.double_revolute import DoubleRevolute
from shapecli.mechanisms.poses3d import PoseTable3D
from shapecli.mechanisms.revolute3d import Revolute3D

ROOT = Path(__file__).resolve().parent.parent
TASKS = ROOT / "tasks"
DATA = ROOT / "tests" / "data"
# planar tasks (every test of the planar pipeline runs on them), spatial hand tasks, and
# specifications (free parameters: the design search fills them in; each ships beside its
# resolved file, NAME.resolved.yaml, which the tests synthesise)
SPECS = sorted(p for p in TASKS.glob("*.yaml") if load_search_space(p) is not None)
SHIPPED = sorted(
    p for p in TASKS.glob("*.yaml") if "\nhand:" not in p.read_text() and p not in SPECS
)
SPATIAL = sorted(p for p in TASKS.glob("*.yaml") if "\nhand:" in p.read_text() and p not in SPECS)

# one planar mechanism of each kind (both branches of a four-bar), for the protocol tests
MECHANISMS = [
    Revolute(center=(3.0, -2.0), travel=(-1.0, 2.0)),
    Prismatic(direction=(0.6, -0.8), travel=(-5.0, 5.0)),
    PoseTable(
        t=(-2.0, -1.0, 0.0, 1.5, 3.0, 4.0),
        xy=((1.0, 2.0), (1.5, 2.2), (2.0, 2.0), (3.0, 1.0), (3.5, 0.0), (3.6, -1.0)),
        theta=(0.3, 0.2, 0.0, -0.4, -0.9, -1.1),
        travel=(-2.0, 4.0),
    ),
    # a crank-rocker (Grashof: 1 + 4 < 3.5 + 3) on both branches
    FourBar(
        crank_pivot=(0.0, 0.0),
        rocker_pivot=(4.0, 0.5),
        crank=1.0,
        coupler=3.5,
        rocker=3.0,
        crank_angle=0.3,
        branch="open",
        travel=(-3.0, 3.0),
    ),
    FourBar(
        crank_pivot=(0.0, 0.0),
        rocker_pivot=(4.0, 0.5),
        crank=1.0,
        coupler=3.5,
        rocker=3.0,
        crank_angle=0.3,
        branch="crossed",
        travel=(-3.0, 3.0),
    ),
    EllipticTrammel(origin=(1.0, -2.0), length=5.0, angle=0.6, travel=(-0.5, 0.9)),
    # the Hoekens preset as a task file builds it (crank 2, coupler and rocker 5, ground 4)
    FourBar(
        crank_pivot=(1.0, 1.0),
        rocker_pivot=(4.684, 2.558),
        crank=2.0,
        coupler=5.0,
        rocker=5.0,
        crank_angle=np.pi,
        branch="open",
        travel=(-1.4, 1.4),
        kind="hoekens",
    ),
]


def spatial_mechanisms():
    """One spatial mechanism of each kind, by name (for the protocol tests)."""
    travel = (-1.0, 2.0)
    finger = Revolute3D((2.0, 0.0, 0.25), (0.0, -1.0, 0.0), travel)
    wrist = Revolute3D((2.0, 0.0, 1.0), (0.0, 0.0, 1.0), travel)
    rng = np.random.default_rng(3)
    t = np.linspace(-1.0, 2.0, 9)
    rows_o = rng.normal(size=(9, 3))
    rows_r = 0.4 * rng.normal(size=(9, 3))
    return {
        "revolute3d": finger,
        "double_revolute": DoubleRevolute(finger, wrist, 0.5, travel),
        "poses3d": PoseTable3D(
            tuple(t), tuple(map(tuple, rows_o)), tuple(map(tuple, rows_r)), travel
        ),
    }


# a gripper whose joint's x is a free parameter (PALM: the palm's height, to fill in)
SEARCHED_GRIPPER = """\
name: searched-gripper
units: mm
mechanism:
  type: revolute
  center: [{search: [25, 60]}, -15]   # the joint's x, placed by the search
  travel_deg: [-20, 90]
targets:
  - type: disk_scale
    name: disks
    radius: [15, 30]
    contact_angle_deg: 30
    samples: 6
    start_deg:
      search: auto
gripper:
  fingers: 2
  symmetry: mirror
  axis_x: 0
  palm: {height: PALM, half_width: 40, thickness: 6}
export:
  formats: [svg]
  part: {thickness: 8, back_offset: 6, hub_radius: 7, bore_diameter: 5}
"""


def simulate_thesis_objects(shipped, name: str, out, *options):
    """`shapecli simulate --objects thesis` of a shipped task's design (synthesised once by
    the session's ``shipped`` fixture) into ``out``: (the CLI result, simulation.json's
    contents or None)."""
    import json

    from typer.testing import CliRunner

    from shapecli.cli import app

    folder, _ = shipped.synth(name)
    args = ["simulate", str(folder / "design.json"), "--objects", "thesis", "--out", str(out)]
    result = CliRunner().invoke(app, [*args, *options])
    written = out / "simulation.json"
    return result, json.loads(written.read_text()) if written.exists() else None


def write_task(tmp_path, text, name="task.yaml"):
    """``text`` written as ``tmp_path / name``."""
    path = tmp_path / name
    path.write_text(text)
    return path


def make_task(data: dict, source: str = "<test>"):
    """Validate and resolve a task given as a dict (as if read from YAML)."""
    model, lines = parse_task(yaml.safe_dump(data, sort_keys=False), source)
    return resolve(model, source, lines)


def revolute_task(
    points, normal, travel_deg=(-180, 180), center=(0, 0), start_deg=0.0, samples=200, normals=None
):
    contact = {
        "name": "f",
        "points": [list(map(float, p)) for p in points],
        "samples": samples,
        "start_deg": float(start_deg),
    }
    if normals is None:
        contact["normal"] = list(map(float, normal))
    else:
        contact["normals"] = [list(map(float, n)) for n in normals]
    return make_task(
        {
            "name": "t",
            "mechanism": {
                "type": "revolute",
                "center": list(map(float, center)),
                "travel_deg": list(map(float, travel_deg)),
            },
            "contacts": [contact],
        }
    )


def rigid(theta: float, shift, scale: float = 1.0):
    """A similarity transform x -> scale * R(theta) x + shift, for points and directions."""
    c, s = np.cos(theta), np.sin(theta)
    R = np.array([[c, -s], [s, c]])
    shift = np.asarray(shift, dtype=float)
    return (lambda x: scale * np.asarray(x) @ R.T + shift), (lambda d: np.asarray(d) @ R.T), R


GOLDEN = DATA / "golden"
GOLDEN_TASKS = ("climbing_cam", "prismatic_jaw", "scale_invariant_finger")


def svg_of(task, design_dict: dict) -> str:
    """The SVG export of a design, as the golden files hold it."""
    part, units = part_for_design(design_dict, task.export.part)
    return export_bytes(part, "svg", task.name, units).decode()


def read_glb(data: bytes) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """An independent GLB reader (the glTF 2.0 container read with struct and json): each
    named node's mesh as (min, max) of its POSITION accessor, in the file's metres."""
    import json
    import struct

    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2 and length == len(data)
    chunk_length, chunk_type = struct.unpack_from("<II", data, 12)
    assert chunk_type == 0x4E4F534A  # "JSON"
    gltf = json.loads(data[20 : 20 + chunk_length])
    out = {}
    for node in gltf["nodes"]:
        if "mesh" not in node:
            continue
        (primitive,) = gltf["meshes"][node["mesh"]]["primitives"]
        accessor = gltf["accessors"][primitive["attributes"]["POSITION"]]
        out[node["name"]] = (np.array(accessor["min"]), np.array(accessor["max"]))
    return out


# a small hand task enveloping the user's own mesh (the finger of
# tasks/spatial_revolute_example.yaml's kind, three fingers): an icosphere, written beside it
MESH_HAND_TASK = """\
name: mesh-hand
units: in
mechanism:
  type: revolute3d
  point: [2, 0, -0.5]
  axis: [0, -1, 0]
  travel_deg: [-60, 90]
hand:
  palm_radius: 2
  fingers: 3
  outline: {width: 0.8, tip_width: 0.4, taper_z: [1.3, 1.6], z: [0.3, auto]}
  surface: {intervals: [4, 320], smoothing: 1.0e-7, crown_radius: 0.173, lead_deg: 10}
  part: {thickness: 0.2, hub_radius: 0.2, palm_thickness: 0.25}
  grasps:
    - type: mesh
      name: enveloping
      object: {mesh: ball.stl, units: in}
      scale: [0.75, 1.5]
      elevation_deg: 26.235619674712225
      samples: 10
      start_deg: 0
"""


def small_mesh_hand_design(folder: Path):
    """(task, design, design.json's path) of :data:`MESH_HAND_TASK` synthesised and checked
    in ``folder``: its object a unit icosphere (subdivision 3) turned so that a 3-fold axis
    of its icosahedron stands upright (the 120 deg turn leaves it unchanged: one strip)."""
    import trimesh

    from shapecli.app.pipeline import synthesize_design
    from shapecli.config import load_task

    base = trimesh.creation.icosahedron()
    axis = base.triangles_center[0] / np.linalg.norm(base.triangles_center[0])
    ball = trimesh.creation.icosphere(subdivisions=3)
    ball.apply_transform(trimesh.geometry.align_vectors(axis, [0.0, 0.0, 1.0]))
    ball.export(folder / "ball.stl")
    task = load_task(write_task(folder, MESH_HAND_TASK))
    design = synthesize_design(task)
    path = folder / "design.json"
    path.write_text(design.to_json())
    return task, design, path


# A three-finger hand enveloping one object at 26.2 deg (a sphere grasp, or the user's mesh
# of the same object): its grasp's own keys added (mesh_hand_design)
ENVELOPING_HAND = {
    "units": "in",
    "mechanism": {
        "type": "revolute3d",
        "point": [2, 0, -0.5],
        "axis": [0, -1, 0],
        "travel_deg": [-60, 90],
    },
    "hand": {
        "palm_radius": 2,
        "fingers": 3,
        "outline": {"width": 0.8, "tip_width": 0.4, "taper_z": [1.3, 1.6], "z": [0.3, "auto"]},
        "surface": {
            "intervals": [4, 320],
            "smoothing": 1.0e-7,
            "crown_radius": 0.173,
            "lead_deg": 10,
        },
        "part": {"thickness": 0.2, "hub_radius": 0.2, "palm_thickness": 0.25},
    },
}
ENVELOPING_GRASP = {
    "name": "enveloping",
    "elevation_deg": 26.235619674712225,
    "samples": 20,  # (at 12 or fewer the spheres' finger fails its smallest: too coarse)
    "start_deg": 0,
}


def peanut_mesh(radius=0.75, apart=0.45, segments=24, rings=13):
    """A peanut (vertices, faces): two balls of ``radius`` ``2 apart`` apart along z, their
    union's surface of revolution about z (``segments`` round it, a multiple of 3: the
    hand's 120 deg turn maps it onto itself), not convex at its waist."""
    waist = np.arccos(apart / radius)
    profile = [
        (radius * np.sin(a), -apart + radius * np.cos(a)) for a in np.linspace(np.pi, waist, rings)
    ]
    profile += [
        (radius * np.sin(a), apart + radius * np.cos(a))
        for a in np.linspace(np.pi - waist, 0.0, rings)[1:]
    ]
    ring = np.array(profile[1:-1])
    phi = 2 * np.pi * np.arange(segments) / segments
    vertices = [[0.0, 0.0, profile[0][1]]]
    vertices += [[r * np.cos(p), r * np.sin(p), z] for r, z in ring for p in phi]
    vertices.append([0.0, 0.0, profile[-1][1]])
    top, m = len(vertices) - 1, len(ring)

    def at(i, j):
        return 1 + i * segments + j % segments

    faces = [[0, at(0, j + 1), at(0, j)] for j in range(segments)]
    for i in range(m - 1):
        for j in range(segments):
            a, b, c, d = at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j)
            faces += [[a, b, c], [a, c, d]]
    faces += [[top, at(m - 1, j), at(m - 1, j + 1)] for j in range(segments)]
    return np.asarray(vertices, dtype=float), np.asarray(faces, dtype=np.int64)


def mesh_hand_design(folder: Path, name: str, grasp: dict, mesh=None) -> dict:
    """The design dict of :data:`ENVELOPING_HAND` enveloping with ``grasp`` (its type and
    object keys, e.g. ``{"type": "mesh", "object": {"mesh": "NAME.stl"}, "scale": [1, 2]}``),
    synthesised in ``folder``; ``mesh`` (vertices, faces) is written there as ``NAME.stl``
    first."""
    import trimesh

    from shapecli.app.pipeline import Options, run
    from shapecli.config import load_task

    folder.mkdir(parents=True, exist_ok=True)
    if mesh is not None:
        trimesh.Trimesh(*mesh, process=False).export(folder / f"{name}.stl")
    task = {"name": name, **ENVELOPING_HAND}
    task["hand"] = {**task["hand"], "grasps": [{**grasp, **ENVELOPING_GRASP}]}
    path = folder / f"{name}.yaml"
    path.write_text(yaml.safe_dump(task, sort_keys=False))
    return run(load_task(path), Options(export=False)).design_dict


def synth_outline_task(runner, tmp_path, source: dict):
    """``synth`` of a two-finger gripper on one outline target whose object is ``source``
    (e.g. ``{"svg": "e.svg", "id": "egg"}``, a path relative to ``tmp_path``), written to
    ``tmp_path/task.yaml``, its output to ``tmp_path/out``: the CLI's result."""
    from shapecli.cli import app

    task = {
        "name": "t",
        "mechanism": {"type": "revolute", "center": [40, -15], "travel_deg": [-20, 90]},
        "targets": [
            {
                "type": "outline",
                "name": "o",
                "object": source,
                "scale": [1, 2],
                "contact": {"support_deg": 30},
            }
        ],
        "gripper": {"fingers": 2, "axis_x": 0, "palm": {"height": 0, "thickness": 6}},
    }
    path = tmp_path / "task.yaml"
    path.write_text(yaml.safe_dump(task, sort_keys=False))
    return runner.invoke(app, ["synth", str(path), "--out", str(tmp_path / "out")])


def upright_icosphere(subdivisions: int = 4, radius: float = 1.0, face_to=(0.0, 0.0, -1.0)):
    """A trimesh icosphere turned so that a 3-fold axis (an icosahedron face's centre) points
    along ``face_to`` (z either way): the hand's 120 deg turn about z leaves it unchanged."""
    import trimesh

    s = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    t = trimesh.Trimesh(np.array(s.vertices), np.array(s.faces))
    c = trimesh.creation.icosahedron().triangles_center[0]
    t.apply_transform(trimesh.geometry.align_vectors(c / np.linalg.norm(c), face_to))
    return t
