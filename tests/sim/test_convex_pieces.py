"""An object mesh as convex pieces for MuJoCo (sim/convex_pieces.py), held to facts found
without it: a convex mesh is its own hull (trimesh's); a non-convex one's pieces are convex,
cover it, stay within CoACD's threshold of it and load in MuJoCo as one body of their
volume; CoACD's pieces repeat and are cached by content.

CoACD runs at a low resolution (``FAST``) on an L of two boxes (2 pieces, ~0.1 s) and a
16 x 8 torus (8 pieces, ~0.4 s), each once a module and again for the cache's tests: ~3.5 s
of tests, ~7 s with the imports on one core."""

from __future__ import annotations

import dataclasses
import importlib.metadata
import os

import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull

from shapecli.errors import PhysicsError
from shapecli.geometry.mesh import ObjectMesh
from shapecli.sim import convex_pieces as cp
from shapecli.sim.convex_pieces import CoacdParameters, cache_folder, mesh_convex_pieces

FAST = CoacdParameters(
    threshold=0.1,
    preprocess_resolution=30,
    resolution=500,
    mcts_nodes=10,
    mcts_iterations=40,
    mcts_max_depth=2,
)

# CoACD hulls each part with a float32 QuickHull that skips points within 1e-4 of a face
# in its [-1, 1] box: up to 5e-5 of the largest extent; the pieces cover the mesh to twice it
COVER_REL = 1e-4


def _mesh(solid: trimesh.Trimesh) -> ObjectMesh:
    return ObjectMesh(solid.vertices, solid.faces)


def _l_shape() -> trimesh.Trimesh:
    """An L: a 2 x 1 x 1 and a 1 x 2 x 1 box overlapping in a unit cube (volume 3)."""
    a = trimesh.creation.box((2.0, 1.0, 1.0))
    a.apply_translation((0.5, 0.0, 0.0))
    b = trimesh.creation.box((1.0, 2.0, 1.0))
    b.apply_translation((0.0, 0.5, 0.0))
    return trimesh.boolean.union([a, b], engine="manifold")


def _torus() -> trimesh.Trimesh:
    return trimesh.creation.torus(1.0, 0.35, major_sections=16, minor_sections=8)


def _extent(solid: trimesh.Trimesh) -> float:
    return float(np.ptp(solid.vertices, axis=0).max())


def _outside(points, pieces) -> np.ndarray:
    """How far each point lies outside the nearest piece's hull (<= 0: inside one)."""
    far = np.full(len(points), np.inf)
    for p in pieces:
        eq = ConvexHull(p).equations
        far = np.minimum(far, (points @ eq[:, :3].T + eq[:, 3]).max(axis=1))
    return far


# --- a convex mesh: its hull, no CoACD -----------------------------------------------------


@pytest.mark.parametrize(
    "solid",
    [trimesh.creation.icosphere(subdivisions=2, radius=0.03), trimesh.creation.box((1, 2, 3))],
    ids=["icosphere", "box"],
)
def test_a_convex_mesh_is_one_piece_its_hull(solid, monkeypatch):
    def no_coacd(*args, **kwargs):
        raise AssertionError("a convex mesh needs no CoACD")

    monkeypatch.setattr(cp, "coacd_pieces", no_coacd)
    made = mesh_convex_pieces(_mesh(solid), use_cache=False)
    assert made.method == "convex" and len(made.pieces) == 1
    assert made.record["deficit"] <= 1e-12  # float64's rounding of the two volumes
    hull = solid.convex_hull
    assert sorted(map(tuple, made.pieces[0])) == sorted(map(tuple, hull.vertices))
    assert ConvexHull(made.pieces[0]).volume == pytest.approx(solid.volume, rel=1e-12)


def test_a_non_convex_mesh_without_coacd_says_to_install_the_sim_extra(monkeypatch):
    metadata = importlib.metadata
    real = metadata.version

    def version(name):
        if name == "coacd":
            raise metadata.PackageNotFoundError(name)
        return real(name)

    monkeypatch.setattr(metadata, "version", version)
    with pytest.raises(PhysicsError, match=r"pip install 'shapecli\[sim\]'"):
        mesh_convex_pieces(_mesh(_l_shape()), FAST, use_cache=False)
    box = trimesh.creation.box((1, 1, 1))  # a convex one needs no CoACD
    assert mesh_convex_pieces(_mesh(box), use_cache=False).method == "convex"


def test_the_cache_folder_follows_the_environment(tmp_path, monkeypatch):
    monkeypatch.delenv("SHAPECLI_CACHE", raising=False)
    monkeypatch.delenv("XDG_CACHE_HOME", raising=False)
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache_folder() == tmp_path / "home" / ".cache" / "shapecli" / "convex-pieces"
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_folder() == tmp_path / "xdg" / "shapecli" / "convex-pieces"
    monkeypatch.setenv("SHAPECLI_CACHE", str(tmp_path / "own"))
    assert cache_folder() == tmp_path / "own" / "convex-pieces"
    assert cache_folder(tmp_path / "given") == tmp_path / "given" / "convex-pieces"


# --- a non-convex mesh: CoACD's pieces ----------------------------------------------------


@pytest.fixture(scope="module")
def cut():
    """The L and the torus with their CoACD pieces (FAST, not cached), made once."""
    pytest.importorskip("coacd")
    out = {}
    for name, solid in (("L", _l_shape()), ("torus", _torus())):
        out[name] = (solid, mesh_convex_pieces(_mesh(solid), FAST, use_cache=False))
    return out


@pytest.mark.parametrize("name", ["L", "torus"])
def test_a_non_convex_mesh_is_several_convex_pieces_that_cover_it(cut, name):
    """Each piece is its own hull; points inside the mesh (and its vertices) lie in some
    piece's hull to COVER_REL of its extent; the pieces' total volume is at least the
    mesh's (less the QuickHull's skin) and at most the mesh's and each piece's hull area
    x CoACD's threshold (half the extent is its unit: each hull lies within that of the
    part it hulls, so it adds at most its area x that; measured 1.00002 x the L's volume,
    1.077 x the torus's, against bounds of 1.53 and 2.25)."""
    solid, made = cut[name]
    assert made.method == "coacd" and made.record["dropped"] == 0
    assert len(made.pieces) == {"L": 2, "torus": 8}[name]
    hulls = [ConvexHull(p) for p in made.pieces]
    for p, hull in zip(made.pieces, hulls, strict=True):
        assert p.dtype == np.float64 and len(hull.vertices) == len(p)  # no point inside
    extent = _extent(solid)
    rng = np.random.default_rng(0)
    lo, hi = solid.bounds
    inside = rng.uniform(lo, hi, (4000, 3))
    inside = inside[solid.contains(inside)]
    assert len(inside) > 1000
    assert _outside(inside, made.pieces).max() <= COVER_REL * extent
    assert _outside(solid.vertices, made.pieces).max() <= COVER_REL * extent
    total = sum(h.volume for h in hulls)
    area = sum(h.area for h in hulls)
    assert total >= solid.volume - area * COVER_REL * extent
    assert total <= solid.volume + area * FAST.threshold * extent / 2


@pytest.mark.parametrize("name", ["L", "torus"])
def test_the_pieces_stay_within_the_threshold_of_the_mesh(cut, name):
    """Every point of a piece's hull lies within CoACD's threshold (x half the extent) of
    the mesh: the torus's hole stays open (its centre in no piece). Measured: the farthest
    sampled point 7e-5 of the extent out of the L, 0.039 out of the torus (bound 0.05)."""
    solid, made = cut[name]
    points = np.concatenate(
        [trimesh.convex.convex_hull(p).sample(400, seed=k) for k, p in enumerate(made.pieces)]
    )
    depth = trimesh.proximity.signed_distance(solid, points)  # > 0 inside
    assert -depth.min() <= FAST.threshold * _extent(solid) / 2
    if name == "torus":
        assert _outside(np.zeros((1, 3)), made.pieces)[0] > 0.5  # the hole's radius: 0.65


@pytest.mark.parametrize("name", ["L", "torus"])
def test_coacd_seeded_gives_the_same_pieces_every_run(cut, name):
    solid, made = cut[name]
    again = mesh_convex_pieces(_mesh(solid), FAST, use_cache=False)
    assert again.record == made.record and made.record["parameters"]["seed"] == FAST.seed
    assert len(again.pieces) == len(made.pieces)
    for a, b in zip(again.pieces, made.pieces, strict=True):
        assert np.array_equal(a, b)


@pytest.mark.parametrize("name", ["L", "torus", "box"])
def test_the_pieces_load_in_mujoco_as_one_body_of_their_volume(cut, name):
    """A free body carrying each piece as a mesh geom compiles; its mass (density 1000) is
    the pieces' hull volumes' (to 1e-6: MuJoCo keeps mesh vertices in float32), which the
    test above bounds by the mesh's; a box's is the box's."""
    mujoco = pytest.importorskip("mujoco")
    if name == "box":
        solid = trimesh.creation.box((0.1, 0.2, 0.3))
        made = mesh_convex_pieces(_mesh(solid), use_cache=False)
    else:
        solid, made = cut[name]
    spec = mujoco.MjSpec()
    body = spec.worldbody.add_body(name="object", pos=[0, 0, 1])
    body.add_freejoint()
    for k, p in enumerate(made.pieces):
        spec.add_mesh(name=f"piece{k}", uservert=p.ravel().tolist())
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"piece{k}", density=1000.0)
    model = spec.compile()
    assert model.ngeom == len(made.pieces)
    mass = float(model.body_mass[model.body("object").id])
    volumes = sum(ConvexHull(p).volume for p in made.pieces)
    assert mass == pytest.approx(1000.0 * volumes, rel=1e-6)
    if name == "box":
        assert mass == pytest.approx(1000.0 * solid.volume, rel=1e-6)


# --- the cache ----------------------------------------------------------------------------


def _files(tmp_path):
    return sorted((tmp_path / "convex-pieces").glob("*.npz"))


def _same(a, b) -> bool:
    return a.record == b.record and all(
        np.array_equal(p, q) for p, q in zip(a.pieces, b.pieces, strict=True)
    )


def test_the_second_call_reads_the_cache(tmp_path, monkeypatch):
    coacd = pytest.importorskip("coacd")
    mesh = _mesh(_l_shape())
    first = mesh_convex_pieces(mesh, FAST, cache_dir=tmp_path)
    assert len(_files(tmp_path)) == 1

    def fail(*args, **kwargs):
        raise AssertionError("CoACD ran again")

    monkeypatch.setattr(coacd, "run_coacd", fail)
    second = mesh_convex_pieces(mesh, FAST, cache_dir=tmp_path)
    assert _same(first, second) and second.record["coacd"] == importlib.metadata.version("coacd")
    assert all(p.dtype == np.float64 for p in second.pieces)
    assert not list((tmp_path / "convex-pieces").glob(".*"))  # no temporary file left


def test_another_mesh_parameter_or_version_is_another_file(tmp_path, monkeypatch):
    pytest.importorskip("coacd")
    mesh = _mesh(_l_shape())
    mesh_convex_pieces(mesh, FAST, cache_dir=tmp_path)
    mesh_convex_pieces(mesh.moved((1.0, 0.0, 0.0)), FAST, cache_dir=tmp_path)
    mesh_convex_pieces(mesh, dataclasses.replace(FAST, seed=1), cache_dir=tmp_path)
    mesh_convex_pieces(mesh, dataclasses.replace(FAST, threshold=0.2), cache_dir=tmp_path)
    monkeypatch.setattr(cp, "coacd_version", lambda: "99.0")  # another CoACD
    mesh_convex_pieces(mesh, FAST, cache_dir=tmp_path)
    files = _files(tmp_path)
    assert len(files) == 5
    assert sum(f.name.startswith(mesh.digest) for f in files) == 4  # the digest leads


@pytest.mark.parametrize("damage", ["garbage", "truncated", "empty", "another key"])
def test_a_damaged_cache_file_is_ignored_and_rewritten(tmp_path, monkeypatch, damage):
    coacd = pytest.importorskip("coacd")
    mesh = _mesh(_l_shape())
    first = mesh_convex_pieces(mesh, FAST, cache_dir=tmp_path)
    (path,) = _files(tmp_path)
    good = path.read_bytes()
    if damage == "another key":  # a file of other parameters under this one's name
        other = dataclasses.replace(FAST, seed=1)
        mesh_convex_pieces(mesh, other, cache_dir=tmp_path)
        (foreign,) = set(_files(tmp_path)) - {path}
        path.write_bytes(foreign.read_bytes())
    else:
        path.write_bytes(
            {"garbage": b"not a zip" * 10, "truncated": good[:200], "empty": b""}[damage]
        )
    runs = []
    real = coacd.run_coacd
    monkeypatch.setattr(coacd, "run_coacd", lambda *a, **k: runs.append(1) or real(*a, **k))
    again = mesh_convex_pieces(mesh, FAST, cache_dir=tmp_path)
    assert runs == [1] and _same(first, again)
    assert path.read_bytes() == good  # rewritten as it was
    assert _same(first, mesh_convex_pieces(mesh, FAST, cache_dir=tmp_path)) and runs == [1]


def test_a_cache_that_cannot_be_written_costs_only_time(tmp_path, monkeypatch):
    pytest.importorskip("coacd")

    def refuse(*args):
        raise OSError("read-only")

    monkeypatch.setattr(os, "replace", refuse)
    made = mesh_convex_pieces(_mesh(_l_shape()), FAST, cache_dir=tmp_path)
    assert len(made.pieces) == 2
    assert not list((tmp_path / "convex-pieces").iterdir())  # the temporary file removed
