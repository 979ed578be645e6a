"""The smooth support point of a mesh against closed forms: a tessellated sphere's point
along a direction is the centre plus r times it; a box's is its face's middle, an edge's
middle or a corner; a tessellated cylinder's side along its axis' normal is the side's
line."""

import numpy as np
import pytest
import trimesh

from shapecli.geometry.mesh import ObjectMesh
from shapecli.geometry.mesh_support import smooth_support, turn_symmetric


def _mesh(t) -> ObjectMesh:
    return ObjectMesh(np.array(t.vertices), np.array(t.faces))


def _directions(n: int, seed: int = 0):
    d = np.random.default_rng(seed).normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


@pytest.mark.parametrize(("subdivisions", "bound"), [(3, 2e-4), (4, 5e-6), (5, 2e-7)])
def test_a_tessellated_sphere_gives_the_spheres_point(subdivisions, bound):
    r, c = 1.7, np.array([0.3, -0.2, 2.0])
    mesh = _mesh(trimesh.creation.icosphere(subdivisions=subdivisions, radius=r)).moved(c)
    worst = 0.0
    for d in _directions(60):
        s = smooth_support(mesh, d)
        assert s.how == "smooth"
        worst = max(worst, float(np.linalg.norm(s.point - (c + r * d))))
        # the vertex support is a facet's width off: what the fit is for
    assert worst <= bound * r
    vertex = max(np.linalg.norm(mesh.support(d) - (c + r * d)) for d in _directions(60))
    assert vertex > 100 * worst


def test_facets_round_the_point_bound_the_vertex_touch():
    mesh = _mesh(trimesh.creation.icosphere(subdivisions=4, radius=1.0))
    for d in _directions(20, seed=1):
        s = smooth_support(mesh, d)
        assert np.linalg.norm(mesh.support(d) - s.point) <= s.facet
        assert 0.0 < s.facet_deg < 10.0


def test_a_box_keeps_its_faces_edges_and_corners():
    mesh = _mesh(trimesh.creation.box((1.0, 2.0, 3.0)))
    face = smooth_support(mesh, (0.0, 0.0, -1.0))
    assert face.how == "face" and np.allclose(face.point, [0, 0, -1.5]) and face.facet_deg == 0
    edge = smooth_support(mesh, (1.0, 0.3, 0.0))
    assert edge.how == "edge" and np.allclose(edge.point, [0.5, 1.0, 0.0])
    corner = smooth_support(mesh, (1.0, 1.0, 0.2))
    assert corner.how == "vertex" and np.allclose(corner.point, [0.5, 1.0, 1.5])


def test_a_tessellated_spheres_facet_square_to_the_direction_is_still_a_cap():
    # an icosphere turned so that a face is at the bottom, square to -z
    s = trimesh.creation.icosphere(subdivisions=4, radius=1.0)
    ico = trimesh.creation.icosahedron()
    c = ico.triangles_center[0] / np.linalg.norm(ico.triangles_center[0])
    t = trimesh.Trimesh(np.array(s.vertices), np.array(s.faces))
    t.apply_transform(trimesh.geometry.align_vectors(c, [0, 0, -1]))
    mesh = _mesh(t)
    assert mesh.vertices[:, 2].min() > -1 + 1e-3  # the face sits a sag above the sphere's
    low = smooth_support(mesh, (0.0, 0.0, -1.0))
    assert low.how == "smooth" and np.linalg.norm(low.point - [0, 0, -1]) < 5e-6


def test_turn_symmetry():
    revolved = trimesh.creation.cylinder(radius=1.0, height=2.0, sections=48)
    assert turn_symmetric(_mesh(revolved), (0, 0, 0))
    assert not turn_symmetric(_mesh(trimesh.creation.cylinder(1.0, 2.0, sections=32)), (0, 0, 0))
    assert not turn_symmetric(_mesh(revolved).moved((0.1, 0, 0)), (0, 0, 0))
    assert turn_symmetric(_mesh(revolved).moved((0.1, 0, 0)), (0.1, 0, 0))
