"""An object given as a closed triangle mesh: the solid a hand closes on when the user brings
their own object instead of a sphere, cylinder or box (thesis §8.2, the MLab Hand's grasps;
§9.2, checking a design against objects the synthesis never saw).

Numpy only, float64 throughout. The mesh is assumed closed and consistently wound with
outward normals (:func:`shapecli.config.mesh_file.read_mesh` repairs or refuses a file that is
not); the solid's volume and centroid are the divergence theorem's sums over the faces.
Point-in-solid is a ray-parity count (:meth:`ObjectMesh.contains`), the triangles binned by
their footprint across the ray so that each point meets only the few under it.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["ObjectMesh"]


@dataclass(frozen=True, eq=False)
class ObjectMesh:
    """A closed, outward-wound triangle mesh: ``vertices`` (n, 3) float64, ``faces`` (m, 3)
    int64 (vertex indices, counter-clockwise seen from outside); ``repairs``: what the reader
    had to repair in the file it came from (empty: nothing). Compared and hashed by
    identity (arrays have no single truth value): :attr:`digest` is its content's key."""

    vertices: NDArray[np.float64]
    faces: NDArray[np.int64]
    repairs: tuple[str, ...] = ()
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        v = np.ascontiguousarray(self.vertices, dtype=np.float64).reshape(-1, 3)
        f = np.ascontiguousarray(self.faces, dtype=np.int64).reshape(-1, 3)
        v.setflags(write=False)
        f.setflags(write=False)
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", f)
        object.__setattr__(self, "repairs", tuple(self.repairs))

    # --- the solid ---------------------------------------------------------------------

    @property
    def triangles(self) -> NDArray[np.float64]:
        """The faces' corners (m, 3, 3)."""
        return self.vertices[self.faces]

    @property
    def face_normals(self) -> NDArray[np.float64]:
        """Outward unit normals of the faces (m, 3) (a degenerate face's: NaN)."""
        a, b, c = np.moveaxis(self.triangles, 1, 0)
        n = np.cross(b - a, c - a)
        with np.errstate(invalid="ignore", divide="ignore"):
            return n / np.linalg.norm(n, axis=1, keepdims=True)

    @property
    def volume(self) -> float:
        """The enclosed volume (the divergence theorem: sum of a . (b x c) / 6)."""
        a, b, c = np.moveaxis(self.triangles, 1, 0)
        return float(np.sum(np.einsum("ij,ij->i", a, np.cross(b, c))) / 6.0)

    @property
    def centroid(self) -> NDArray[np.float64]:
        """The centroid of the solid (not of its vertices): the tetrahedra from the origin
        to each face, weighted by their signed volumes."""
        a, b, c = np.moveaxis(self.triangles, 1, 0)
        w = np.einsum("ij,ij->i", a, np.cross(b, c))
        total = float(w.sum())
        if total == 0.0:
            return np.full(3, np.nan)
        return np.sum(w[:, None] * (a + b + c), axis=0) / (4.0 * total)

    @property
    def lowest_point(self) -> NDArray[np.float64]:
        """The lowest point along z (where it rests on a palm in z = 0): the mean of the
        vertices of least z (a face resting flat: its vertices' mean)."""
        return self.support((0.0, 0.0, -1.0))

    @property
    def bounds(self) -> NDArray[np.float64]:
        """The axis-aligned bounding box (2, 3): least and greatest corner."""
        if "bounds" not in self._cache:
            self._cache["bounds"] = np.stack([self.vertices.min(axis=0), self.vertices.max(axis=0)])
        return self._cache["bounds"].copy()

    @property
    def size(self) -> float:
        """The bounding box's diagonal: the object's size, for relative tolerances."""
        lo, hi = self.bounds
        return float(np.linalg.norm(hi - lo))

    def support(self, direction: ArrayLike) -> NDArray[np.float64]:
        """The support point along a unit ``direction``: the vertex maximising its dot
        product with it; vertices tied to 1e-12 of the object's size, their mean (a face or
        an edge square to the direction: its middle)."""
        d = np.asarray(direction, dtype=float)
        h = self.vertices @ d
        top = h.max()
        tie = h >= top - 1e-12 * max(self.size, 1e-300) * float(np.linalg.norm(d))
        return self.vertices[tie].mean(axis=0)

    # --- moved copies ------------------------------------------------------------------

    def scaled(self, factor: float, about: ArrayLike = (0.0, 0.0, 0.0)) -> ObjectMesh:
        """The mesh scaled by ``factor`` (> 0) about the point ``about``."""
        if not factor > 0:
            raise ValueError(f"a mesh scales by a positive factor, not {factor!r}")
        c = np.asarray(about, dtype=float)
        return ObjectMesh(c + factor * (self.vertices - c), self.faces, self.repairs)

    def moved(self, offset: ArrayLike) -> ObjectMesh:
        """The mesh translated by ``offset`` (3,)."""
        return ObjectMesh(self.vertices + np.asarray(offset, dtype=float), self.faces, self.repairs)

    def turned(self, R: ArrayLike, about: ArrayLike = (0.0, 0.0, 0.0)) -> ObjectMesh:
        """The mesh rotated by the rotation matrix ``R`` (3, 3) about the point ``about``
        (a reflection would turn it inside out: refused)."""
        R = np.asarray(R, dtype=float)
        if R.shape != (3, 3) or not np.allclose(R @ R.T, np.eye(3), atol=1e-9):
            raise ValueError("a mesh turns by a 3 x 3 rotation matrix")
        if np.linalg.det(R) < 0:
            raise ValueError("a reflection would turn the mesh inside out")
        c = np.asarray(about, dtype=float)
        return ObjectMesh(c + (self.vertices - c) @ R.T, self.faces, self.repairs)

    @property
    def digest(self) -> str:
        """sha256 of the vertices' float64 and the faces' int64 bytes (little-endian): the
        content's key for caches (the same geometry, the same digest)."""
        if "digest" not in self._cache:
            h = hashlib.sha256()
            h.update(self.vertices.astype("<f8").tobytes())
            h.update(self.faces.astype("<i8").tobytes())
            self._cache["digest"] = h.hexdigest()
        return self._cache["digest"]

    # --- queries -----------------------------------------------------------------------

    @property
    def edges(self) -> NDArray[np.int64]:
        """Each undirected edge once (e, 2), the lower vertex index first."""
        if "edges" not in self._cache:
            e = np.sort(self.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
            n = max(len(self.vertices), 1)
            key = np.unique(e[:, 0] * n + e[:, 1])  # one integer an edge: a 1-D unique
            self._cache["edges"] = np.stack([key // n, key % n], -1)
        return self._cache["edges"]

    def edge_index(self, a: int, b: int) -> int:
        """The row of :attr:`edges` holding the edge between vertices a and b (-1: none)."""
        a, b = min(a, b), max(a, b)
        e = self.edges
        n = max(len(self.vertices), 1)
        key = e[:, 0] * n + e[:, 1]
        i = int(np.searchsorted(key, a * n + b))
        return i if i < len(key) and key[i] == a * n + b else -1

    def samples(self, spacing: float) -> tuple[NDArray[np.float64], NDArray[np.int64], float]:
        """Points on the surface such that every point of it lies within ``cover`` (<=
        ``spacing``, or the longest edge where none is longer) of one: the vertices first
        (owner -1); points every ``spacing`` or less along each longer edge (twice, owned by
        each of its two faces); and inside each longer face too wide for its edges' points
        to cover (inradius over spacing / 2), the corners of its pieces after halving their
        longest edges until none is longer than ``spacing`` (owner: the face). A sliver
        (CAD's long thin faces) gets its edges' points only, not a grid."""
        tri = self.triangles
        length = np.linalg.norm(tri - np.roll(tri, -1, axis=1), axis=2)
        long_ = length.max(axis=1) > spacing
        cover = float(length[~long_].max(initial=0.0))
        points, owners = [self.vertices], [np.full(len(self.vertices), -1, dtype=np.int64)]
        # along the long edges: each face's own copy, so that each face owns its points
        f, k = np.nonzero(length > spacing)
        if f.size:
            parts = np.ceil(length[f, k] / spacing).astype(np.int64)
            owner = np.repeat(f, parts - 1)
            j = np.arange((parts - 1).sum()) - np.repeat(
                np.cumsum(parts - 1) - (parts - 1), parts - 1
            )
            u = (j + 1) / np.repeat(parts, parts - 1)
            a, b = tri[f, k], tri[f, (k + 1) % 3]
            rep = np.repeat(np.arange(f.size), parts - 1)
            points.append(a[rep] + u[:, None] * (b - a)[rep])
            owners.append(owner)
            cover = max(cover, 0.5 * float((length[f, k] / parts).max()))
        # inside the long faces too wide for that
        area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
        inradius = 2.0 * area / np.maximum(length.sum(axis=1), 1e-300)
        wide = long_ & (inradius > 0.5 * spacing)
        cover = max(cover, float((inradius[long_ & ~wide] + 0.5 * spacing).max(initial=0.0)))
        T, owner = tri[wide], np.flatnonzero(wide)
        while len(T):
            e = np.linalg.norm(T - np.roll(T, -1, axis=1), axis=2)  # edge k: corner k -> k + 1
            done = e.max(axis=1) <= spacing
            if done.any():
                points.append(T[done].reshape(-1, 3))
                owners.append(np.repeat(owner[done], 3))
                cover = max(cover, float(e[done].max()))
            T, owner, e = T[~done], owner[~done], e[~done]
            j = np.argmax(e, axis=1)
            rows = np.arange(len(T))
            a, b, c = T[rows, j], T[rows, (j + 1) % 3], T[rows, (j + 2) % 3]
            m = 0.5 * (a + b)
            T = np.concatenate([np.stack([a, m, c], 1), np.stack([m, b, c], 1)])
            owner = np.concatenate([owner, owner])
        return np.concatenate(points), np.concatenate(owners), cover

    def sample_tree(self, spacing: float):
        """Cached: :meth:`samples` at ``spacing`` and a k-d tree of them (scipy's cKDTree):
        (tree, points, owners, cover). A mesh checked by several fingers or grasps builds it
        once; every spacing no shorter than the longest edge gives the vertices alone, so
        those share one (a mesh's instances at their several scales, screened in its
        frame)."""
        spacing = min(float(spacing), self._longest_edge())
        key = ("sample_tree", spacing)
        if key not in self._cache:
            from scipy.spatial import cKDTree  # heavy: imported when a mesh is screened

            points, owners, cover = self.samples(spacing)
            self._cache[key] = (cKDTree(points, balanced_tree=False), points, owners, cover)
        return self._cache[key]

    def _longest_edge(self) -> float:
        """Cached: the longest edge's length (0 without faces)."""
        if "longest_edge" not in self._cache:
            tri = self.triangles
            length = np.linalg.norm(tri - np.roll(tri, -1, axis=1), axis=2)
            self._cache["longest_edge"] = float(length.max(initial=0.0))
        return self._cache["longest_edge"]

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """Whether each point (..., 3) lies inside the solid: the parity of the faces a ray
        from it along +z crosses. The faces are binned by their (x, y) footprint on a square
        grid (about one face's width a cell), so that a point meets only its cell's faces;
        a point exactly on an edge of the footprint counts on one side only (half-open
        edge tests), so a ray through a shared edge is counted once."""
        p = np.asarray(points, dtype=float)
        shape = p.shape[:-1]
        p = p.reshape(-1, 3)
        out = np.zeros(len(p), dtype=bool)
        lo, hi = self.bounds
        inside_box = np.all((p >= lo) & (p <= hi), axis=1)
        idx = np.flatnonzero(inside_box)
        if idx.size == 0:
            return out.reshape(shape)
        bins = self._bins()
        cell = bins["cell"]
        ij = np.floor((p[idx, :2] - bins["origin"]) / cell).astype(np.int64)
        ij = np.clip(ij, 0, np.array(bins["shape"]) - 1)
        key = ij[:, 0] * bins["shape"][1] + ij[:, 1]
        starts, members = bins["starts"], bins["members"]
        count = starts[key + 1] - starts[key]
        owner = np.repeat(np.arange(len(idx)), count)
        offsets = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
        face = members[np.repeat(starts[key], count) + offsets]
        q = p[idx][owner]
        tri = bins["tri"][face]  # (pairs, 3, 3)
        a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]

        def side(u, v):
            # twice the signed area of (u, v, q) in (x, y); edge u -> v
            return (v[:, 0] - u[:, 0]) * (q[:, 1] - u[:, 1]) - (v[:, 1] - u[:, 1]) * (
                q[:, 0] - u[:, 0]
            )

        s0, s1, s2 = side(a, b), side(b, c), side(c, a)
        ccw = (s0 >= 0) & (s1 >= 0) & (s2 >= 0)
        cw = (s0 <= 0) & (s1 <= 0) & (s2 <= 0)
        hit = ccw ^ cw  # both: a face seen edge-on along the ray
        edge = hit & ((s0 == 0) | (s1 == 0) | (s2 == 0))
        if edge.any():  # on a footprint's edge: counted for one of the two faces there
            e = np.flatnonzero(edge)
            sign = np.where(ccw[e], 1.0, -1.0)
            own = np.ones(e.size, dtype=bool)
            for u, v, s in ((a, b, s0), (b, c, s1), (c, a, s2)):
                # half-open rule: a point on the edge u -> v (as the face runs it, seen
                # from +z) belongs to it when that direction is "positive" (dy > 0, or
                # dy == 0 and dx > 0); the neighbour runs the edge the other way round
                d = (v[e, :2] - u[e, :2]) * sign[:, None]
                positive = (d[:, 1] > 0) | ((d[:, 1] == 0) & (d[:, 0] > 0))
                own &= np.where(s[e] == 0, positive, True)
            hit[e] = own
        # the face's height above the point along the ray (its plane at (q_x, q_y))
        n = bins["normal"][face]
        with np.errstate(invalid="ignore", divide="ignore"):
            z = a[:, 2] - (n[:, 0] * (q[:, 0] - a[:, 0]) + n[:, 1] * (q[:, 1] - a[:, 1])) / n[:, 2]
        hit &= z > q[:, 2]
        crossings = np.bincount(owner[hit], minlength=len(idx))
        out[idx] = crossings % 2 == 1
        return out.reshape(shape)

    def _bins(self) -> dict:
        """Cached: the faces binned by their (x, y) footprint's bounding box."""
        if "bins" in self._cache:
            return self._cache["bins"]
        tri = self.triangles
        lo, hi = tri[:, :, :2].min(axis=1), tri[:, :, :2].max(axis=1)
        span = np.maximum(hi.max(axis=0) - lo.min(axis=0), 1e-300)
        # cells 1.5 x sqrt(footprint area / faces) on a side, at most 1024 a side: of
        # 1-3 measured on a 20k-face sphere, the fewest (point, face) pairs for the build
        cell = max(
            1.5 * float(np.sqrt(span[0] * span[1] / max(len(tri), 1))), float(span.max()) / 1024
        )
        origin = lo.min(axis=0)
        shape = (int(span[0] // cell) + 1, int(span[1] // cell) + 1)
        i0 = np.clip(((lo - origin) // cell).astype(np.int64), 0, np.array(shape) - 1)
        i1 = np.clip(((hi - origin) // cell).astype(np.int64), 0, np.array(shape) - 1)
        ni, nj = i1[:, 0] - i0[:, 0] + 1, i1[:, 1] - i0[:, 1] + 1
        count = ni * nj
        face = np.repeat(np.arange(len(tri)), count)
        k = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
        ii = i0[face, 0] + k // nj[face]
        jj = i0[face, 1] + k % nj[face]
        key = ii * shape[1] + jj
        order = np.argsort(key, kind="stable")
        starts = np.concatenate([[0], np.cumsum(np.bincount(key, minlength=shape[0] * shape[1]))])
        bins = {
            "tri": tri,
            "normal": np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]),
            "cell": cell,
            "origin": origin,
            "shape": shape,
            "starts": starts,
            "members": face[order],
        }
        self._cache["bins"] = bins
        return bins
