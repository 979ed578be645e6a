"""The shipped part files are what tasks/parts/README.md says: the egg is its generator's
output, a watertight outward solid of the closed-form volume (within the mesh's own bound),
symmetric under turns of 120 deg about z and standing at z = 0, read with no repairs; the
hex nut is the hexagon and bore described."""

from __future__ import annotations

import importlib.util
import math

import ezdxf
import numpy as np
import pytest
import trimesh
from scipy.integrate import quad
from scipy.spatial import cKDTree

from shapecli.config.mesh_file import read_mesh
from tests.helpers import TASKS

PARTS = TASKS / "parts"


@pytest.fixture(scope="module")
def make_egg():
    spec = importlib.util.spec_from_file_location("make_egg", PARTS / "make_egg.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_shipped_egg_is_its_generators_output(make_egg):
    assert (PARTS / "egg.stl").read_bytes() == make_egg.egg_stl(), (
        "run: python tasks/parts/make_egg.py"
    )


def test_the_egg_is_a_watertight_outward_solid_of_the_stated_size(make_egg):
    mesh = trimesh.load(PARTS / "egg.stl", force="mesh")
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    assert 5000 <= len(mesh.faces) <= 8000 and len(mesh.faces) == 2 * 72 * 48
    # every face's normal points away from the axis point at its height (convex solid)
    centre = mesh.triangles_center * [0, 0, 1]
    assert np.all(np.sum(mesh.face_normals * (mesh.triangles_center - centre), axis=1) > 0)
    lo, hi = mesh.bounds
    assert lo[2] == 0.0 and np.isclose(hi[2], 57.0, atol=1e-5)  # float32: 57 is exact
    assert np.all(np.abs(lo[:2] + 22) < 5e-3) and np.all(np.abs(hi[:2] - 22) < 5e-3)
    bottom = mesh.vertices[mesh.vertices[:, 2] == 0.0]
    assert np.array_equal(bottom, [[0.0, 0.0, 0.0]])  # one lowest point, on the axis


def test_the_egg_volume_is_the_closed_forms_within_the_meshs_bound(make_egg):
    L, B, w = make_egg.LENGTH, make_egg.BREADTH, make_egg.SHIFT
    exact = make_egg.egg_volume()
    numeric, _ = quad(lambda x: math.pi * float(make_egg.egg_radius(x)) ** 2, -L / 2, L / 2)
    assert math.isclose(exact, numeric, rel_tol=1e-12)
    assert math.isclose(make_egg.egg_volume(shift=0.05), math.pi * B**2 * L / 6, rel_tol=1e-5)
    assert np.isclose(2 * float(make_egg.egg_radius(-w)), B, rtol=1e-15)  # breadth at -w
    # the mesh is the profile's polyline revolved with regular 72-gon sections: its volume
    # is f x the polyline's (frusta), f = M sin(2 pi / M) / (2 pi)
    z, r = make_egg.profile()
    frusta = math.pi * np.sum(np.diff(z) * (r[:-1] ** 2 + r[:-1] * r[1:] + r[1:] ** 2) / 3)
    m = make_egg.SEGMENTS
    f = m * math.sin(2 * math.pi / m) / (2 * math.pi)
    mesh = trimesh.load(PARTS / "egg.stl", force="mesh")
    assert math.isclose(mesh.volume, f * frusta, rel_tol=2e-7)  # float32 corners
    # the polyline is inside the convex curve: each chord cuts off at most chord x sagitta
    # of the meridian, revolved at most at radius B / 2 (sagittas measured on the curve)
    sag = []
    for k in range(len(z) - 1):
        x = np.linspace(z[k], z[k + 1], 2001) - L / 2
        curve = np.stack([x + L / 2, make_egg.egg_radius(x)], 1)
        a, b = np.array([z[k], r[k]]), np.array([z[k + 1], r[k + 1]])
        n = np.array([-(b - a)[1], (b - a)[0]]) / np.linalg.norm(b - a)
        sag.append(float(np.max(np.abs((curve - a) @ n))) * float(np.linalg.norm(b - a)))
    profile_bound = 2 * math.pi * (B / 2) * sum(sag)
    bound = (1 - f) * exact + profile_bound
    error = exact - mesh.volume
    assert 0 < error <= bound, (error, bound)
    assert error / exact < 3e-3  # 132 mm^3 of 57 652 (2.3e-3)


def test_the_egg_is_the_same_after_a_turn_of_120_deg(make_egg):
    c, s = math.cos(2 * math.pi / 3), math.sin(2 * math.pi / 3)
    turn = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    vertices, faces = make_egg.egg_mesh()
    d, image = cKDTree(vertices).query(vertices @ turn.T)
    assert np.max(d) < 1e-9 and len(set(image)) == len(vertices)
    # and its faces map onto its faces (the vertices' permutation keeps the triangles)
    turned = {tuple(np.roll(t, -int(np.argmin(t)))) for t in image[faces]}
    assert turned == {tuple(np.roll(t, -int(np.argmin(t)))) for t in faces}
    # the file's float32 corners: to their rounding (2 ulp of 57 mm)
    mesh = trimesh.load(PARTS / "egg.stl", force="mesh")
    d, _ = cKDTree(mesh.vertices).query(mesh.vertices @ turn.T)
    assert np.max(d) < 2 * float(np.spacing(np.float32(57.0))) * math.sqrt(3)
    with pytest.raises(ValueError, match="multiple of 3"):
        make_egg.egg_mesh(segments=64)


def test_the_egg_reads_as_a_mesh_object_with_no_repairs():
    obj = read_mesh(PARTS / "egg.stl", "mm", "mm", where="object.mesh")
    assert obj.repairs == ()
    assert len(obj.faces) == 6912 and np.isclose(obj.vertices[:, 2].min(), 0.0)
    inches = read_mesh(PARTS / "egg.stl", "mm", "in")
    assert np.allclose(inches.vertices * 25.4, obj.vertices, rtol=1e-12)


def test_the_hex_nut_is_the_hexagon_and_bore_described():
    doc = ezdxf.readfile(PARTS / "hex-nut.dxf")
    assert doc.header["$INSUNITS"] == 4 and doc.dxfversion == "AC1024"
    entities = {e.dxftype(): e for e in doc.modelspace()}
    assert sorted(entities) == ["CIRCLE", "LWPOLYLINE"] and len(doc.modelspace()) == 2
    assert {e.dxf.layer for e in entities.values()} == {"OUTLINE"}
    hexagon = entities["LWPOLYLINE"]
    assert hexagon.closed
    pts = np.array(list(hexagon.get_points("xyb")))
    a = np.radians(60 * np.arange(6))
    corners = 10 / math.sqrt(3) * np.stack([np.cos(a), np.sin(a)], 1)
    assert np.allclose(pts[:, :2], corners, atol=1e-12) and not pts[:, 2].any()
    bore = entities["CIRCLE"]
    assert bore.dxf.radius == 3.0 and np.allclose(bore.dxf.center, 0)
