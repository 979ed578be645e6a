"""Write tasks/parts/egg.stl: a chicken egg for the MLab Hand to grasp, a solid of
revolution in millimetres.

The profile is Hügelschäffer's egg curve: for x in [-L/2, L/2] along the axis, the radius

    r(x) = (B / 2) sqrt((L^2 - 4 x^2) / (L^2 + 8 w x + 4 w^2)),

an ellipse of length L and breadth B whose widest section is shifted by w towards the
blunt end (the breadth is B exactly, at x = -w). Here L = 57 mm, B = 44 mm, w = 3 mm: the
size of a large hen's egg. The egg stands on its blunt end: z = x + L/2, so its lowest
point is z = 0 and its axis is x = y = 0; its widest section is at z = L/2 - w = 25.5 mm.

Its volume has a closed form (the integral of pi r(x)^2 of a rational function):

    V = (pi B^2 / 4) [c L / (16 w^2) + (L^2 - c^2 / (16 w^2)) / (4 w) ln((L + 2w) / (L - 2w))],
    c = L^2 + 4 w^2,

which tends to the ellipsoid's pi B^2 L / 6 as w -> 0 (V = 57 651.9 mm^3 here; the
ellipsoid's 57 780.2).

The mesh: RINGS parallels at equal steps of phi in z = (L/2)(1 - cos phi) (denser towards
the poles, where the curve turns fastest), a vertex at each pole, and SEGMENTS meridians at
equal angles; SEGMENTS is a multiple of 3, so the mesh is the same after a turn of 120 deg
about z (the hand's three fingers). Each ring-to-ring quad is planar (its two horizontal
edges are parallel), so the mesh is exactly the profile's polyline revolved with regular
SEGMENTS-gon sections: its volume is SEGMENTS sin(2 pi / SEGMENTS) / (2 pi) times the
polyline's volume of revolution. 2 x SEGMENTS x RINGS triangles (6912), wound
counter-clockwise seen from outside, written as binary STL (float32) with numpy alone, so
the bytes depend on nothing but this file.

Run from the repository: ``python tasks/parts/make_egg.py`` (writes egg.stl beside it;
``--check`` compares instead and exits 1 when the shipped file differs). Needs numpy;
trimesh, where installed, checks the mesh is watertight before it is written.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

LENGTH, BREADTH, SHIFT = 57.0, 44.0, 3.0  # mm: L, B, w
SEGMENTS, RINGS = 72, 48
HEADER = b"shapecli tasks/parts/egg.stl: Hugelschaffer egg L 57 B 44 w 3 mm, make_egg.py"
OUT = Path(__file__).resolve().parent / "egg.stl"


def egg_radius(x: NDArray, length: float = LENGTH, breadth: float = BREADTH, shift: float = SHIFT):
    """Hügelschäffer's egg curve: the radius at x in [-L/2, L/2] (the blunt end at -L/2)."""
    x = np.asarray(x, dtype=np.float64)
    num = np.clip(length**2 - 4 * x**2, 0.0, None)
    return 0.5 * breadth * np.sqrt(num / (length**2 + 8 * shift * x + 4 * shift**2))


def egg_volume(length: float = LENGTH, breadth: float = BREADTH, shift: float = SHIFT) -> float:
    """The closed-form volume of revolution of the egg curve (shift > 0)."""
    c = length**2 + 4 * shift**2
    w2 = 16 * shift**2
    log = math.log((length + 2 * shift) / (length - 2 * shift))
    return (
        math.pi * breadth**2 / 4 * (c * length / w2 + (length**2 - c**2 / w2) / (4 * shift) * log)
    )


def profile(rings: int = RINGS) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The profile's vertices, pole to pole: heights z (0 at the blunt end) and radii (0 at
    the poles), at equal steps of phi in z = (L/2)(1 - cos phi)."""
    phi = np.pi * np.arange(rings + 2) / (rings + 1)
    x = -0.5 * LENGTH * np.cos(phi)
    x[0], x[-1] = -0.5 * LENGTH, 0.5 * LENGTH
    r = egg_radius(x)
    r[0] = r[-1] = 0.0
    return x + 0.5 * LENGTH, r


def egg_mesh(segments: int = SEGMENTS, rings: int = RINGS):
    """Vertices (n, 3) float64 and faces (m, 3) of the egg: the bottom pole, the rings
    (each ``segments`` vertices from angle 0, counter-clockwise about z), the top pole;
    faces wound counter-clockwise seen from outside."""
    if segments % 3:
        raise ValueError(f"{segments} segments: expected a multiple of 3 (120 deg symmetry)")
    z, r = profile(rings)
    theta = 2 * np.pi * np.arange(segments) / segments
    ring = np.stack(
        [
            (r[1:-1, None] * np.cos(theta)).ravel(),
            (r[1:-1, None] * np.sin(theta)).ravel(),
            np.repeat(z[1:-1], segments),
        ],
        axis=1,
    )
    vertices = np.concatenate([[[0.0, 0.0, z[0]]], ring, [[0.0, 0.0, z[-1]]]])
    top = len(vertices) - 1
    j = np.arange(segments)
    nxt = (j + 1) % segments
    faces = [np.stack([np.zeros(segments, int), 1 + nxt, 1 + j], 1)]  # the bottom fan
    for k in range(rings - 1):
        a, b = 1 + k * segments + j, 1 + k * segments + nxt
        c, d = b + segments, a + segments
        faces += [np.stack([a, b, c], 1), np.stack([a, c, d], 1)]
    last = 1 + (rings - 1) * segments
    faces.append(np.stack([np.full(segments, top), last + j, last + nxt], 1))  # the top fan
    return vertices, np.concatenate(faces).astype(np.int64)


def stl_bytes(vertices: NDArray, faces: NDArray) -> bytes:
    """A binary STL of the mesh: an 80-byte header, the count, then each triangle's unit
    normal and corners as little-endian float32 (normals from the float64 corners)."""
    tri = np.asarray(vertices, dtype=np.float64)[faces]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    record = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
    rows = np.zeros(len(faces), dtype=record)
    rows["normal"], rows["corners"] = n, tri
    head = HEADER.ljust(80, b" ")[:80]
    return head + np.uint32(len(faces)).astype("<u4").tobytes() + rows.tobytes()


def egg_stl() -> bytes:
    """The shipped file's bytes."""
    return stl_bytes(*egg_mesh())


def main(argv: list[str]) -> int:
    data = egg_stl()
    if "--check" in argv:
        same = OUT.is_file() and OUT.read_bytes() == data
        print(f"{OUT}: {'up to date' if same else 'differs from make_egg.py'}")
        return 0 if same else 1
    try:
        import trimesh
    except ImportError:
        trimesh = None
    if trimesh is not None:
        mesh = trimesh.Trimesh(*egg_mesh())
        if not (mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0):
            print("the egg is not a closed outward-wound solid", file=sys.stderr)
            return 1
    OUT.write_bytes(data)
    print(f"wrote {OUT} ({len(egg_mesh()[1])} triangles)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
