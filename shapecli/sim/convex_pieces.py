"""A user's object mesh as convex pieces for MuJoCo, which collides a mesh geom by its convex
hull: a non-convex object (a mug, a torus, an L-bracket) given whole would have its
concavities filled in, so it is given as the hulls of convex pieces that cover it.

A mesh whose volume is its hull's (``tolerances.SIM_CONVEX_VOLUME_REL``) is one piece, its
hull, exactly. Any other is cut by CoACD (approximate convex decomposition, the one MuJoCo's
documentation recommends; the ``sim`` extra installs it), seeded, so the same mesh and
parameters give the same pieces, bit for bit. Each piece's hull lies within CoACD's
concavity threshold of the part of the mesh it hulls, so the pieces may fill a concavity
by up to that much; they cover the mesh to CoACD's hull precision (its float32 QuickHull,
in CoACD's [-1, 1] box, skips points within ~1e-4 of a face: measured up to 5e-5 of the
mesh's largest extent).

CoACD takes seconds a mesh at its defaults (0.5 s for an L of two boxes, 10 s for a
128-face cup, 35 pieces), so its pieces are kept in a cache (:func:`cache_folder`), a file
a (mesh digest, parameters, CoACD version), written atomically and read back (~2 ms) when
present; a file that does not read back as written is ignored and written again.
Only :func:`read_pieces`, :func:`write_pieces` and :func:`mesh_convex_pieces`, which uses
them, touch the cache; the rest is pure.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import zipfile
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from shapecli import tolerances as tol
from shapecli.atomic import write_atomic
from shapecli.errors import PhysicsError
from shapecli.geometry.mesh import ObjectMesh

__all__ = [
    "CACHE_LAYOUT",
    "CoacdParameters",
    "MeshPieces",
    "cache_folder",
    "cache_key",
    "coacd_pieces",
    "coacd_version",
    "convex_deficit",
    "hull_vertices",
    "mesh_convex_pieces",
    "read_pieces",
    "write_pieces",
]

# the cache file's layout (its arrays and record); a file of another layout is not read
CACHE_LAYOUT = 1


@dataclass(frozen=True)
class CoacdParameters:
    """CoACD's settings that shape its pieces (its own defaults; ``seed`` fixes its random
    sampling and tree search, so a run is repeatable). ``preprocess_mode`` "auto" remeshes
    only a mesh that is not manifold (remeshing moves the surface by its voxel size)."""

    threshold: float = tol.SIM_COACD_THRESHOLD
    preprocess_mode: str = "auto"
    preprocess_resolution: int = 50
    resolution: int = 2000
    mcts_nodes: int = 20
    mcts_iterations: int = 150
    mcts_max_depth: int = 3
    merge: bool = True
    max_convex_hull: int = -1
    seed: int = 0

    def to_dict(self) -> dict:
        """The parameters as CoACD's ``run_coacd`` keywords (JSON-ready)."""
        return asdict(self)


@dataclass(frozen=True, eq=False)
class MeshPieces:
    """An object mesh's convex pieces (each its hull's vertices (k, 3), float64, in the mesh's
    units and frame) and ``record``, how they were made: ``method`` "convex" (the mesh is
    its hull: one piece, with its measured ``deficit``) or "coacd" (its ``coacd`` version,
    ``parameters`` and the slivers ``dropped``), the mesh's digest and the piece count."""

    pieces: tuple[NDArray[np.float64], ...]
    record: dict

    @property
    def method(self) -> str:
        """How the pieces were made: "convex" or "coacd"."""
        return self.record["method"]


def convex_deficit(mesh: ObjectMesh) -> float:
    """How far the mesh is from convex: its hull's volume less its own, over its hull's
    (0 for a convex mesh, to float64's rounding)."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(mesh.vertices).volume
    return float((hull - mesh.volume) / hull)


def hull_vertices(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """The vertices of the convex hull of ``points`` (n, 3), in their given order: what
    MuJoCo hulls again, without the points inside it."""
    from scipy.spatial import ConvexHull

    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    return p[np.sort(ConvexHull(p).vertices)]


def coacd_version() -> str:
    """The installed CoACD's version; without it, the error that says how to install it."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("coacd")
    except PackageNotFoundError:
        raise PhysicsError(
            "a non-convex object mesh is cut into convex pieces by CoACD, which is not "
            "installed: pip install 'shapecli[sim]'"
        ) from None


def coacd_pieces(
    mesh: ObjectMesh, parameters: CoacdParameters
) -> tuple[list[NDArray[np.float64]], int]:
    """CoACD's pieces of ``mesh`` (each its hull's vertices, in CoACD's order) and how many
    slivers were dropped (hulls under ``SIM_PIECE_VOLUME_REL`` of the mesh's volume, or
    flat). CoACD scales the mesh into its own box and back: the pieces are in its units."""
    import coacd
    from scipy.spatial import ConvexHull, QhullError

    coacd.set_log_level("error")  # it logs every step to stdout otherwise
    parts = coacd.run_coacd(coacd.Mesh(mesh.vertices, mesh.faces), **parameters.to_dict())
    least = tol.SIM_PIECE_VOLUME_REL * abs(mesh.volume)
    pieces = []
    for vertices, _ in parts:
        p = np.asarray(vertices, dtype=np.float64)
        try:
            hull = ConvexHull(p)
        except (QhullError, ValueError):  # flat, or fewer than four points
            continue
        if hull.volume >= least:
            pieces.append(p[np.sort(hull.vertices)])
    if not pieces:
        raise PhysicsError("CoACD found no convex piece with a volume in the object mesh")
    return pieces, len(parts) - len(pieces)


# --- the cache ---------------------------------------------------------------------------


def cache_folder(cache_dir: str | Path | None = None) -> Path:
    """Where the pieces are cached: ``convex-pieces`` under ``cache_dir``, else under
    ``$SHAPECLI_CACHE``, ``$XDG_CACHE_HOME/shapecli`` or ``~/.cache/shapecli``."""
    if cache_dir is not None:
        root = Path(cache_dir)
    elif os.environ.get("SHAPECLI_CACHE"):
        root = Path(os.environ["SHAPECLI_CACHE"])
    elif os.environ.get("XDG_CACHE_HOME"):
        root = Path(os.environ["XDG_CACHE_HOME"]) / "shapecli"
    else:
        root = Path.home() / ".cache" / "shapecli"
    return root / "convex-pieces"


def cache_key(digest: str, parameters: CoacdParameters, version: str) -> dict:
    """What a cached file's pieces depend on: the mesh's content, CoACD's parameters and
    version, and the file's layout (the file's name is its hash, its record holds it)."""
    return {
        "layout": CACHE_LAYOUT,
        "mesh": digest,
        "coacd": version,
        "parameters": parameters.to_dict(),
    }


def _cache_path(folder: Path, key: dict) -> Path:
    """The file of ``key`` in ``folder``: the mesh's digest, then its parameters' hash."""
    text = json.dumps(key, sort_keys=True)
    return folder / f"{key['mesh']}-{hashlib.sha256(text.encode()).hexdigest()[:16]}.npz"


def write_pieces(path: Path, pieces: list[NDArray[np.float64]], record: dict) -> None:
    """Write ``pieces`` and ``record`` to ``path`` (npz: the vertices stacked, each piece's
    count, the record as JSON) atomically (:func:`shapecli.atomic.write_atomic`), so a
    reader sees the whole file or none (two processes writing it write the same bytes)."""
    buffer = io.BytesIO()
    np.savez(
        buffer,
        vertices=np.concatenate(pieces).astype("<f8"),
        counts=np.array([len(p) for p in pieces], dtype="<i8"),
        record=np.array(json.dumps(record, sort_keys=True)),
    )
    write_atomic(path, buffer.getvalue())


def read_pieces(path: Path, key: dict) -> tuple[list[NDArray[np.float64]], dict] | None:
    """The pieces and record cached in ``path``, when it holds them for ``key``; None when it
    is missing, unreadable, of another key, or not a set of pieces (a truncated or foreign
    file: the caller makes the pieces again and rewrites it)."""
    try:
        with np.load(path, allow_pickle=False) as data:
            record = json.loads(str(data["record"][()]))
            vertices = np.asarray(data["vertices"], dtype=np.float64)
            counts = np.asarray(data["counts"], dtype=np.int64)
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None
    if not isinstance(record, dict) or any(record.get(k) != v for k, v in key.items()):
        return None
    if (
        vertices.ndim != 2
        or vertices.shape[1] != 3
        or counts.ndim != 1
        or len(counts) != record.get("pieces")
        or np.any(counts < 4)
        or int(counts.sum()) != len(vertices)
        or not np.all(np.isfinite(vertices))
    ):
        return None
    return np.split(vertices, np.cumsum(counts)[:-1]), record


def mesh_convex_pieces(
    mesh: ObjectMesh,
    parameters: CoacdParameters | None = None,
    *,
    cache_dir: str | Path | None = None,
    use_cache: bool = True,
) -> MeshPieces:
    """``mesh`` as convex pieces for MuJoCo: its hull when it is convex (no CoACD needed),
    else CoACD's pieces with ``parameters`` (None: :class:`CoacdParameters`'s defaults),
    read from the cache (:func:`cache_folder` of ``cache_dir``) when they are there and
    written to it when not (``use_cache`` False: neither). A cache that cannot be written
    only costs the next call the time again."""
    deficit = convex_deficit(mesh)
    if deficit <= tol.SIM_CONVEX_VOLUME_REL:
        record = {"method": "convex", "mesh": mesh.digest, "pieces": 1, "deficit": deficit}
        return MeshPieces((hull_vertices(mesh.vertices),), record)
    parameters = CoacdParameters() if parameters is None else parameters
    key = cache_key(mesh.digest, parameters, coacd_version())
    path = _cache_path(cache_folder(cache_dir), key)
    if use_cache and (cached := read_pieces(path, key)) is not None:
        pieces, record = cached
        return MeshPieces(tuple(pieces), record)
    pieces, dropped = coacd_pieces(mesh, parameters)
    record = {"method": "coacd", **key, "pieces": len(pieces), "dropped": dropped}
    if use_cache:
        try:
            write_pieces(path, pieces, record)
        except OSError:
            pass  # a read-only or full cache: the pieces are still right
    return MeshPieces(tuple(pieces), record)
