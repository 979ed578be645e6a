"""Outline targets (type: outline): a polygon, DXF or SVG outline planned like the disk
targets -- a 256-gon of a disk gives the disk's design -- and every bad file refused with
its file, element and reason."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from shapecli import tolerances as tol
from shapecli.app.pipeline import synthesize_design
from shapecli.cli import app
from shapecli.config import design_mechanism, load_task
from shapecli.design.recheck import check_design_file
from shapecli.errors import TaskError
from shapecli.geometry.polygon import nearest_on_boundary
from shapecli.targets.objects import Outline, shape_from_dict
from tests.helpers import make_task

MECHANISM = {"type": "revolute", "center": [40, -15], "travel_deg": [-20, 90]}
GRIPPER = {"fingers": 2, "axis_x": 0, "palm": {"height": 0, "half_width": 40, "thickness": 6}}
R = 20.0  # the reference polygon's circumradius


def polygon(n: int = 256, r: float = R, at_deg: float = 30.0) -> np.ndarray:
    """A regular n-gon inscribed in the circle of radius r about the origin, an edge's
    middle in direction ``at_deg`` (where support_deg meets it, with the disk's normal)."""
    a = np.radians(at_deg) + (np.arange(n) + 0.5) * 2 * np.pi / n
    return np.stack([r * np.cos(a), r * np.sin(a)], 1)


def hexagon(across_flats: float = 10.0) -> np.ndarray:
    """A hex nut resting on a flat: corners at 0, 60, ... deg."""
    a = np.radians(60.0 * np.arange(6))
    return across_flats / math.sqrt(3) * np.stack([np.cos(a), np.sin(a)], 1)


def task_of(target: dict, **extra):
    return make_task(
        {"name": "t", "mechanism": MECHANISM, "targets": [target], "gripper": GRIPPER, **extra}
    )


def outline_target(**keys) -> dict:
    out = {"type": "outline", "name": "o", "samples": 12, "start_deg": 20}
    out.update(keys)
    return out


DISK = {"type": "disk_scale", "name": "o", "radius": [15, 30], "samples": 40, "start_deg": 20}
GON = outline_target(
    object={"polygon": polygon().tolist()},
    scale=[15 / R, 30 / R],
    contact={"support_deg": 30},
    samples=40,
)


@pytest.fixture(scope="module")
def disk_and_gon():
    disk, gon = task_of(DISK), task_of(GON)
    return disk, gon, synthesize_design(disk), synthesize_design(gon)


@pytest.mark.slow
def test_a_256_gon_gives_the_disk_design_and_the_same_verdicts(disk_and_gon):
    disk, gon, d_disk, d_gon = disk_and_gon
    a, b = d_disk.to_dict(), d_gon.to_dict()
    pa, pb = np.array(a["profile"]["points"]), np.array(b["profile"]["points"])
    assert pa.shape == pb.shape
    # the polygon's contacts are r cos(pi/256) from its centre: 7.5e-5 r inside the disk's
    assert np.max(np.linalg.norm(pa - pb, axis=1)) < 1e-3 * 15
    fa, fb = a["checks"]["first_contact"], b["checks"]["first_contact"]
    assert [x["ok"] for x in fa] == [x["ok"] for x in fb]
    assert d_disk.passed and d_gon.passed
    # design.json lists the outline's vertices, and they read back
    obj = b["targets"][0]["objects"][0]
    assert obj["type"] == "outline" and len(obj["vertices"]) == 256
    shape = shape_from_dict(obj)
    assert isinstance(shape, Outline) and np.allclose(shape.vertices, obj["vertices"])
    # and the check re-runs from the design file alone (`shapecli check`)
    rechecked = check_design_file(b, design_mechanism(b["mechanism"]))
    assert [c.ok for c in rechecked] == [x["ok"] for x in fb]


def test_a_circle_outline_reduces_to_each_disk_family():
    cases = [
        (
            {"type": "disk_pose", "radius": 15, "position": [-5, 5]},
            {"position": [-5, 5]},
            15 / R,
        ),
        ({"type": "disk_lift", "radius": 15, "lift": 8, "contact_angle_deg": -40}, {"lift": 8}, 1),
    ]
    for disk, family, _ in cases:
        disk = {"name": "o", "samples": 12, "start_deg": 20, "contact_angle_deg": 30, **disk}
        angle = disk["contact_angle_deg"]
        gon = outline_target(
            object={"polygon": polygon(r=15.0, at_deg=angle).tolist()},
            contact={"support_deg": angle},
            **family,
        )
        (fd,), (fo,) = task_of(disk).families, task_of(gon).families
        assert np.max(np.abs(fd.points - fo.points)) < 1e-3 * 15
        assert np.max(np.abs(fd.normals - fo.normals)) < 1e-12
        plans = task_of(disk).targets[0], task_of(gon).targets[0]
        for od, og in zip(plans[0].objects, plans[1].objects, strict=True):
            assert od.finger == og.finger
            assert np.linalg.norm(od.planned_point - og.planned_point) < 1e-3 * 15


def test_hex_nut_flat_contact_and_the_mirror_finger():
    task = task_of(outline_target(object={"polygon": hexagon().tolist()}, scale=[1, 3], samples=5))
    (fam,) = task.families
    # the flat 30 deg up: its middle at the apothem (5 x scale) from the centre (0, 5 x s)
    s = np.linspace(1, 3, 5)
    expected = np.stack([5 * s * math.cos(math.radians(30)), 5 * s * (1 + 0.5)], 1)
    assert np.allclose(fam.points, expected, atol=1e-12)
    assert np.allclose(fam.normals, [-math.cos(math.radians(30)), -0.5], atol=1e-12)
    mirror = [o for o in task.targets[0].objects if o.finger == 1 and o.sampled]
    for o, p in zip(mirror, expected, strict=True):
        assert np.allclose(o.planned_point, [-p[0], p[1]], atol=1e-12)


def test_a_point_contact_at_a_vertex_needs_its_normal():
    corner = hexagon()[0].tolist()  # (5.77, 0) in the polygon's own coordinates
    base = {"object": {"polygon": hexagon().tolist()}, "scale": [1, 2]}
    with pytest.raises(TaskError) as e:
        task_of(outline_target(contact={"point": corner}, **base))
    text = str(e.value)
    assert "targets[0].contact.point" in text and "vertex" in text and "normal" in text
    task = task_of(outline_target(contact={"point": corner, "normal": [1, 0]}, **base))
    assert np.allclose(task.families[0].normals, [-1, 0])
    with pytest.raises(TaskError, match="no outward normal of the corner"):
        task_of(outline_target(contact={"point": corner, "normal": [-1, 0]}, **base))


def test_contacts_the_finger_cannot_make_are_refused_naming_the_point():
    # a U open upward: its inner wall at x = 4 faces the wall at x = 6
    u = [[0, 0], [10, 0], [10, 10], [6, 10], [6, 5], [4, 5], [4, 10], [0, 10]]
    with pytest.raises(TaskError) as e:
        task_of(outline_target(object={"polygon": u}, scale=[1, 2], contact={"point": [4, 7.5]}))
    assert "(4, 7.5) lies in a concavity the finger cannot reach" in str(e.value)
    # the ray through a corner: no normal there
    with pytest.raises(TaskError, match="vertex .* where the normal is undefined"):
        task_of(
            outline_target(
                object={"polygon": hexagon().tolist()}, scale=[1, 2], contact={"support_deg": 0}
            )
        )
    with pytest.raises(TaskError, match="is not on the outline"):
        task_of(outline_target(object={"polygon": u}, scale=[1, 2], contact={"point": [3, 3]}))


def test_a_list_of_outlines_is_a_discrete_family():
    nuts = [{"polygon": hexagon(s).tolist()} for s in (10, 13, 17)]
    task = task_of(outline_target(object=nuts, samples=9))
    objects = task.targets[0].objects
    assert len(objects) == 6 and {o.finger for o in objects} == {0, 1}
    (fam,) = task.families
    assert np.allclose(fam.points[[0, -1]], [[4.330127, 7.5], [7.361216, 12.75]], atol=1e-6)


def test_key_rules():
    poly = {"polygon": hexagon().tolist()}
    for target, expect in (
        (outline_target(object=poly), "expected exactly one family"),
        (outline_target(object=poly, scale=[1, 2], lift=3), "got scale and lift"),
        (outline_target(object=poly, scale=[2, 1]), "expected 0 < min < max"),
        (outline_target(object={**poly, "dxf": "a.dxf"}, scale=[1, 2]), "exactly one of"),
        (outline_target(object={"svg": "a.svg"}, scale=[1, 2]), "the id of the outline"),
        (outline_target(object=poly, scale=[1, 2], contact={}), "one of support_deg and point"),
    ):
        with pytest.raises(TaskError, match=expect):
            task_of(target)


# -- files -------------------------------------------------------------------------------


def write_task(tmp_path, obj: dict, **keys):
    path = tmp_path / "task.yaml"
    target = outline_target(object=obj, scale=[1, 2], **keys)
    data = {"name": "t", "mechanism": MECHANISM, "targets": [target], "gripper": GRIPPER}
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def dxf_file(path, entities, insunits: int = 4, layer: str = "OUTLINE"):
    import ezdxf

    doc = ezdxf.new("R2010", setup=False)
    doc.header["$INSUNITS"] = insunits
    doc.layers.add(layer)
    msp = doc.modelspace()
    for add in entities:
        add(msp, {"layer": layer})
    doc.saveas(path)
    return path


def test_dxf_polyline_arc_chain_units_and_holes(tmp_path):
    hexa = hexagon().tolist()
    dxf_file(
        tmp_path / "nut.dxf",
        [
            lambda m, a: m.add_lwpolyline(hexa, close=True, dxfattribs=a),
            lambda m, a: m.add_circle((0, 0), 3, dxfattribs=a),  # the bore: a hole, ignored
        ],
    )
    task = load_task(write_task(tmp_path, {"dxf": "nut.dxf", "layer": "OUTLINE"}))
    v = task.targets[0].objects[0].shape.vertices
    assert len(v) == 6 and np.isclose(np.ptp(v[:, 1]), 10.0)
    # in inches, read into a mm task: 25.4 x
    dxf_file(
        tmp_path / "inch.dxf",
        [lambda m, a: m.add_lwpolyline((hexagon() / 25.4).tolist(), close=True, dxfattribs=a)],
        insunits=1,
    )
    task = load_task(write_task(tmp_path, {"dxf": "inch.dxf", "layer": "OUTLINE"}))
    assert np.isclose(np.ptp(task.targets[0].objects[0].shape.vertices[:, 1]), 10.0)
    # a D: a LINE and an ARC joined end to end (the half disk of radius 5)
    dxf_file(
        tmp_path / "d.dxf",
        [
            lambda m, a: m.add_line((0, -5), (0, 5), dxfattribs=a),
            lambda m, a: m.add_arc((0, 0), 5, -90, 90, dxfattribs=a),
        ],
    )
    task = load_task(
        write_task(tmp_path, {"dxf": "d.dxf", "layer": "OUTLINE"}, contact={"support_deg": 0})
    )
    v = task.targets[0].objects[0].shape.vertices
    assert len(v) > 100 and np.isclose(np.ptp(v[:, 0]), 5.0, rtol=1e-4)


def svg_file(path, body: str, size: str = 'width="40mm" height="40mm" viewBox="0 0 40 40"'):
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" {size}>{body}</svg>')
    return path


def test_svg_paths_by_id_at_true_size(tmp_path):
    # a 10 x 10 square in a 40 mm drawing of 80 user units: 5 mm, y turned up
    svg_file(
        tmp_path / "s.svg",
        '<g transform="translate(10,0)"><path id="sq" d="M 0 0 L 10 0 L 10 10 L 0 10 Z"/></g>'
        '<circle id="c" cx="20" cy="20" r="8"/>',
        'width="40mm" height="40mm" viewBox="0 0 80 80"',
    )
    task = load_task(write_task(tmp_path, {"svg": "s.svg", "id": "sq"}))
    v = task.targets[0].objects[0].shape.vertices
    assert len(v) == 4 and np.allclose(np.ptp(v, axis=0), [5, 5])
    task = load_task(write_task(tmp_path, {"svg": "s.svg", "id": "c"}))
    v = task.targets[0].objects[0].shape.vertices
    # flattened to chords whose sagitta is at most OUTLINE_FLATTEN_REL of its 8 mm
    assert abs(np.ptp(v[:, 1]) - 8.0) <= 2 * tol.OUTLINE_FLATTEN_REL * 8


BAD = {
    "missing file": ({"dxf": "none.dxf"}, None, ["none.dxf", "file", "no such file"]),
    "open polyline": (
        {"dxf": "open.dxf", "layer": "OUTLINE"},
        lambda p: dxf_file(
            p / "open.dxf",
            [lambda m, a: m.add_lwpolyline([(0, 0), (5, 0), (5, 5)], dxfattribs=a)],
        ),
        ["open.dxf", "layer 'OUTLINE', LWPOLYLINE", "open path"],
    ),
    "missing layer": (
        {"dxf": "nut.dxf", "layer": "CUT"},
        lambda p: dxf_file(
            p / "nut.dxf",
            [lambda m, a: m.add_lwpolyline(hexagon().tolist(), close=True, dxfattribs=a)],
        ),
        ["nut.dxf", "layer 'CUT'", "no such layer", "OUTLINE"],
    ),
    "empty layer": (
        {"dxf": "empty.dxf", "layer": "OUTLINE"},
        lambda p: dxf_file(p / "empty.dxf", []),
        ["empty.dxf", "layer 'OUTLINE'", "empty"],
    ),
    "no units": (
        {"dxf": "nounits.dxf"},
        lambda p: dxf_file(
            p / "nounits.dxf",
            [lambda m, a: m.add_lwpolyline(hexagon().tolist(), close=True, dxfattribs=a)],
            insunits=0,
        ),
        ["nounits.dxf", "$INSUNITS", "declares no units", "object.units"],
    ),
    "self-intersecting dxf": (
        {"dxf": "bow.dxf"},
        lambda p: dxf_file(
            p / "bow.dxf",
            [
                lambda m, a: m.add_lwpolyline(
                    [(0, 0), (10, 10), (10, 0), (0, 6)], close=True, dxfattribs=a
                )
            ],
        ),
        ["bow.dxf", "modelspace", "self-intersection at (3.75, 3.75)"],
    ),
    "self-intersecting polygon": (
        {"polygon": [[0, 0], [10, 10], [10, 0], [0, 6]]},
        None,
        ["targets[0].object", "polygon", "self-intersection at (3.75, 3.75)"],
    ),
    "svg without units": (
        {"svg": "plain.svg", "id": "a"},
        lambda p: svg_file(
            p / "plain.svg", '<rect id="a" width="5" height="5"/>', 'width="40" height="40"'
        ),
        ["plain.svg", "<svg> width", "no units"],
    ),
    "svg unknown units": (
        {"svg": "em.svg", "id": "a"},
        lambda p: svg_file(
            p / "em.svg", '<rect id="a" width="5" height="5"/>', 'width="4em" height="4em"'
        ),
        ["em.svg", "<svg> width", "unknown units 'em'"],
    ),
    "svg open path": (
        {"svg": "open.svg", "id": "p"},
        lambda p: svg_file(p / "open.svg", '<path id="p" d="M 0 0 L 10 0 L 10 10"/>'),
        ["open.svg", "<path id='p'>", "open path"],
    ),
    "svg missing id": (
        {"svg": "ids.svg", "id": "nut"},
        lambda p: svg_file(p / "ids.svg", '<rect id="bolt" width="5" height="5"/>'),
        ["ids.svg", "id 'nut'", "no element with this id", "bolt"],
    ),
}


@pytest.mark.parametrize("case", BAD, ids=list(BAD))
def test_bad_files_name_the_file_the_element_and_the_reason(case, tmp_path):
    obj, make, words = BAD[case]
    if make is not None:
        make(tmp_path)
    path = write_task(tmp_path, obj)
    with pytest.raises(TaskError) as e:
        load_task(path)
    text = str(e.value)
    assert text.startswith(f"{path}:"), text  # the task file and the line
    assert "targets[0].object" in text, text
    for word in words:
        assert word in text, text


def test_the_cli_refuses_a_bad_file_with_exit_2_and_writes_nothing(runner, tmp_path):
    path = write_task(tmp_path, {"dxf": "none.dxf"})
    out = tmp_path / "out"
    result = runner.invoke(app, ["synth", str(path), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert "none.dxf: file: no such file" in result.output
    assert not out.exists()


def test_a_turned_outline_carries_its_contact():
    flat = [5 * math.cos(math.radians(30)), 5 * math.sin(math.radians(30))]  # a flat's middle
    task = task_of(
        outline_target(
            object={"polygon": hexagon().tolist()},
            angle_deg=[-10, 10],
            contact={"point": flat},
            samples=5,
        )
    )
    (fam,) = task.families
    for end, a in ((0, -10), (-1, 10)):
        u = [math.cos(math.radians(30 + a)), math.sin(math.radians(30 + a))]
        assert np.allclose(fam.normals[end], -np.array(u), atol=1e-9)
    for o in task.targets[0].objects:
        v = o.shape.vertices
        assert np.isclose(v[:, 1].min(), 0.0)  # resting on the palm at every angle
        d = nearest_on_boundary(o.planned_point, v)[0][0]
        assert d < 1e-9  # the planned point is on the turned outline (finger 1's too)


def test_a_point_contact_on_an_asymmetric_outline_has_no_mirror_contact():
    # a right triangle: finger 1's mirror image of the point is off it
    tri = [[0, 0], [10, 0], [0, 6]]
    with pytest.raises(TaskError, match="finger 1's mirror contact .* is not on"):
        task_of(outline_target(object={"polygon": tri}, scale=[1, 2], contact={"point": [5, 3]}))
    one = make_task(
        {
            "name": "t",
            "mechanism": MECHANISM,
            "targets": [
                outline_target(object={"polygon": tri}, scale=[1, 2], contact={"point": [5, 3]})
            ],
            "gripper": {**GRIPPER, "fingers": 1},
        }
    )
    assert {o.finger for o in one.targets[0].objects} == {0}
