"""ObjectMesh (geometry/mesh.py): the solid's volume and centroid, support points, moved
copies, the content digest and point-in-solid, against trimesh and closed forms."""

import numpy as np
import pytest

from shapecli.geometry.mesh import ObjectMesh
from shapecli.geometry.se3 import axis_rotation

trimesh = pytest.importorskip("trimesh")


def _of(m) -> ObjectMesh:
    return ObjectMesh(m.vertices, m.faces)


def test_volume_centroid_and_bounds_match_trimesh():
    box = trimesh.creation.box((1.0, 2.0, 3.0))
    box.apply_translation((0.5, -1.0, 2.0))
    mesh = _of(box)
    assert mesh.volume == pytest.approx(6.0, rel=1e-14)
    assert np.allclose(mesh.centroid, (0.5, -1.0, 2.0), atol=1e-14)
    torus = trimesh.creation.torus(1.0, 0.3)
    torus.apply_translation((0.0, 0.0, 0.3))
    t = _of(torus)
    assert t.volume == pytest.approx(torus.volume, rel=1e-12)
    assert np.allclose(t.centroid, torus.center_mass, atol=1e-12)
    assert mesh.vertices.dtype == np.float64 and mesh.faces.dtype == np.int64


def test_support_and_lowest_point():
    box = _of(trimesh.creation.box((2.0, 2.0, 2.0)))
    assert np.allclose(box.support((1.0, 0.0, 0.0)), (1.0, 0.0, 0.0))  # a face: its middle
    d = np.array([1.0, 1.0, 1.0]) / np.sqrt(3.0)
    assert np.allclose(box.support(d), (1.0, 1.0, 1.0))  # a corner
    assert np.allclose(box.lowest_point, (0.0, 0.0, -1.0))
    sphere = _of(trimesh.creation.icosphere(subdivisions=3))
    assert sphere.lowest_point[2] == pytest.approx(-1.0)


def test_moved_copies():
    box = _of(trimesh.creation.box((1.0, 1.0, 1.0)))
    big = box.scaled(2.0, about=(0.5, 0.5, 0.5))
    assert big.volume == pytest.approx(8.0)
    assert np.allclose(big.centroid, (-0.5, -0.5, -0.5))
    moved = box.moved((1.0, 2.0, 3.0))
    assert np.allclose(moved.centroid, (1.0, 2.0, 3.0))
    R = axis_rotation((0.0, 0.0, 1.0), np.pi / 4)
    turned = box.turned(R)
    assert turned.volume == pytest.approx(1.0)
    assert turned.support((1.0, 0.0, 0.0))[0] == pytest.approx(np.sqrt(0.5))
    with pytest.raises(ValueError):
        box.turned(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError):
        box.scaled(0.0)


def test_digest_is_the_content():
    a = _of(trimesh.creation.box((1.0, 1.0, 1.0)))
    b = _of(trimesh.creation.box((1.0, 1.0, 1.0)))
    assert a.digest == b.digest and len(a.digest) == 64
    assert a.moved((1e-12, 0.0, 0.0)).digest != a.digest
    assert a != b and len({a, b}) == 2  # identity: the digest is the content's key
    assert not a.vertices.flags.writeable


def test_contains_agrees_with_trimesh_on_a_non_convex_solid():
    """A torus and an L-shaped union: ray parity (half-open edge rule) against trimesh's
    own containment on random points, and points on a grid aligned with the box's edges
    (rays through shared edges and vertices of the footprint)."""
    rng = np.random.default_rng(0)
    torus = trimesh.creation.torus(1.0, 0.35, major_sections=48, minor_sections=24)
    points = rng.uniform(-1.5, 1.5, (4000, 3))
    assert np.array_equal(_of(torus).contains(points), torus.contains(points))
    a = trimesh.creation.box((2.0, 0.5, 0.5))
    b = trimesh.creation.box((0.5, 0.5, 2.0))
    b.apply_translation((0.75, 0.0, 0.75))
    ell = a.union(b)
    assert ell.is_watertight
    mesh = _of(ell)
    assert mesh.volume == pytest.approx(ell.volume, rel=1e-12)
    inside = mesh.contains(np.array([[0.0, 0.0, 0.0], [0.75, 0.0, 1.5], [0.0, 0.0, 1.0]]))
    assert inside.tolist() == [True, True, False]
    g = np.linspace(-1.25, 1.25, 21)  # through the footprint's vertices and edges
    X, Y, Z = np.meshgrid(g, g * 0.4, g + 0.5, indexing="ij")
    grid = np.stack([X, Y, Z], -1).reshape(-1, 3)
    off = np.abs(grid[:, 1]) != 0.25  # leave out points on the faces themselves
    expected = (
        (np.abs(grid[:, 0]) < 1) & (np.abs(grid[:, 1]) < 0.25) & (np.abs(grid[:, 2]) < 0.25)
    ) | (
        (np.abs(grid[:, 0] - 0.75) < 0.25)
        & (np.abs(grid[:, 1]) < 0.25)
        & (np.abs(grid[:, 2] - 0.75) < 1)
    )
    on_face = (
        np.isclose(np.abs(grid[:, 0]), 1)
        | np.isclose(np.abs(grid[:, 2]), 0.25)
        | np.isclose(np.abs(grid[:, 0] - 0.75), 0.25)
        | np.isclose(np.abs(grid[:, 2] - 0.75), 1)
    )
    keep = off & ~on_face
    assert np.array_equal(mesh.contains(grid[keep]), expected[keep])


def test_samples_cover_the_faces():
    box = _of(trimesh.creation.box((1.0, 1.0, 1.0)))
    points, owners, cover = box.samples(0.1)
    assert cover <= 0.1 + 1e-12
    assert np.all(owners[: len(box.vertices)] == -1) and owners.max() == len(box.faces) - 1
    rng = np.random.default_rng(1)
    on = trimesh.sample.sample_surface(trimesh.creation.box((1.0, 1.0, 1.0)), 500, seed=rng)[0]
    from scipy.spatial import cKDTree

    assert cKDTree(points).query(on)[0].max() <= cover


def test_samples_of_slivers_are_rows_not_grids():
    """A long thin cylinder's side is slivers (CAD's faces): its samples run along their
    edges (a few per face), and still cover the surface."""
    from scipy.spatial import cKDTree

    tube = trimesh.creation.cylinder(radius=1.0, height=50.0, sections=400)
    mesh = _of(tube)
    points, _, cover = mesh.samples(1.0)
    assert cover <= 1.0
    assert len(points) < 200 * len(mesh.faces)
    on = trimesh.sample.sample_surface(tube, 5000, seed=0)[0]
    assert cKDTree(points).query(on)[0].max() <= cover
