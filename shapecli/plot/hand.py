"""Renders of the hand closed on its objects (thesis Fig. 37-39): for each grasp type, the
palm, the three fingers each at its simulated first-contact configuration, and the grasp's
smallest, middle and largest object (a user's mesh: the instances at those scales).

Given the finger's solid (the exported mesh), the fingers and the palm are drawn as shaded
solids (flat Lambert shading per triangle, lit from the viewer's upper left) and the objects
as translucent shaded surfaces, so the contacts show; without it, the working surfaces.
:func:`grasp_renders` draws a design in memory (synth's), :func:`design_renders` the same
from a design file alone (``shapecli plot DESIGN.json``)."""

from __future__ import annotations

import math

import numpy as np

from shapecli import tolerances as tol
from shapecli.checks.hand_object import HandObjectCheck, strips_by_grasp
from shapecli.design.file import DesignFile
from shapecli.design.part import design_mechanism_of
from shapecli.geometry.finger_solid import finger_solid, to_trimesh
from shapecli.geometry.se2 import apply
from shapecli.geometry.se3 import rz
from shapecli.plot._mpl import figure_bytes, pyplot

__all__ = [
    "RENDER_DPI",
    "design_render_figures",
    "design_render_files",
    "design_renders",
    "grasp_renders",
    "render_files",
    "render_grasps",
]

RENDER_DPI = 110  # the renders' PNG resolution (synth's and plot's alike)


# light direction for the flat shading (towards the light, in W): from above, on the
# viewer's side of the default view (elev 22 deg, azim -60 deg)
LIGHT = np.array([0.3, -0.6, 0.75]) / np.linalg.norm([0.3, -0.6, 0.75])
FINGER_COLOURS = ("tab:blue", "tab:orange", "tab:green")


def _shaded(ax, triangles: np.ndarray, colour, alpha: float = 1.0, zorder: int = 2) -> None:
    """Triangles (m, 3, 3) in W as one flat-shaded collection (depth-sorted within itself):
    35 % ambient light plus 65 % Lambert (two-sided, so the winding does not matter).
    ``colour``: one colour, or one RGBA row per triangle (m, 4)."""
    from matplotlib.colors import to_rgba
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    n = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    shade = 0.35 + 0.65 * np.abs(n @ LIGHT)
    if np.ndim(colour) == 2:
        rgba = np.array(colour, dtype=float)
    else:
        rgba = np.tile(to_rgba(colour, alpha), (len(triangles), 1))
    rgba[:, :3] *= shade[:, None]
    coll = Poly3DCollection(triangles, facecolors=rgba, edgecolors="none", lw=0, zorder=zorder)
    ax.add_collection3d(coll)


def _quad_triangles(quads: np.ndarray) -> np.ndarray:
    """Quadrilaterals (..., 4, 3) (corners in order) as triangles (n, 3, 3): a-b-c, a-c-d."""
    quads = quads.reshape(-1, 4, 3)
    return np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])


def _grid_triangles(X: np.ndarray) -> np.ndarray:
    """A grid of points (m, k, 3) as triangles (2 (m-1)(k-1), 3, 3)."""
    return _quad_triangles(np.stack([X[:-1, :-1], X[1:, :-1], X[1:, 1:], X[:-1, 1:]], -2))


def _object_grid(check, turn: np.ndarray, reach: float) -> np.ndarray:
    """The checked object's surface in W as a grid (m, k, 3) (``turn``: finger frame ->
    W; a cylinder drawn ``reach`` either side of its centre); a prism as its six faces'
    corners (6, 4, 3)."""
    c = turn @ check.centre
    r = check.size
    if check.kind == "prism":
        half = np.asarray(check.extra["half_sizes"])
        axes = turn @ np.asarray(check.extra["box_axes"])  # columns, in W
        faces = []
        for k in range(3):
            i, j = [m for m in range(3) if m != k]
            for side in (-1.0, 1.0):
                square = np.zeros((4, 3))
                square[:, k] = side
                square[:, i] = (-1, 1, 1, -1)
                square[:, j] = (-1, -1, 1, 1)
                faces.append(c + (square * half) @ axes.T)
        return np.array(faces)
    if check.axis is not None:  # a cylinder
        a = turn @ check.axis
        e1 = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(a, e1)
        U, S = np.meshgrid(np.linspace(0, 2 * math.pi, 37), np.linspace(-reach, reach, 9))
        return c + r * (np.cos(U)[..., None] * e1 + np.sin(U)[..., None] * e2) + S[..., None] * a
    u, v = np.meshgrid(np.linspace(0, 2 * math.pi, 37), np.linspace(0, math.pi, 19))
    unit = np.stack([np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], -1)
    return c + r * unit


def _mesh_instance(check, meshes: dict):
    """The user's mesh a check (kind ``mesh``) closed on, in finger 0's frame: its strip's
    object (``meshes``: family -> the mesh at scale 1 on the palm) scaled and lifted as the
    check's instance (as :meth:`shapecli.design.file.DesignFile.mesh_object` places it)."""
    mesh = meshes[check.family].scaled(float(check.extra["scale"]))
    return mesh.moved((0.0, 0.0, float(check.extra["lift"])))


def _draw_object(ax, check, turn: np.ndarray, solid: bool, reach: float, meshes: dict) -> None:
    """The checked object: translucent shaded surface (``solid``) or a wireframe (a
    cylinder ``reach`` either side of its centre); a user's mesh as its triangles."""
    if check.kind == "mesh":
        mesh = _mesh_instance(check, meshes)
        points = mesh.vertices @ turn.T
        if solid:
            _shaded(ax, points[mesh.faces], "0.75", 0.3, 3)
        else:
            ax.plot_trisurf(*points.T, triangles=mesh.faces, color="0.75", alpha=0.3, lw=0)
        return
    X = _object_grid(check, turn, reach)
    if check.kind == "prism":
        if solid:
            _shaded(ax, _quad_triangles(X), "0.7", 0.45, 3)
        for face in X:
            ax.plot(*np.vstack([face, face[:1]]).T, color="0.35", lw=0.6, zorder=3)
        return
    if solid:
        _shaded(ax, _grid_triangles(X), "0.75", 0.3, 3)
    else:
        ax.plot_wireframe(X[..., 0], X[..., 1], X[..., 2], color="0.5", lw=0.4)


def _draw_palm(ax, radius: float, thickness: float, solid: bool) -> None:
    """The palm: a shaded disk of ``thickness`` below z = 0, or its rim."""
    a = np.linspace(0, 2 * math.pi, 73)
    rim = np.stack([radius * np.cos(a), radius * np.sin(a), 0 * a], -1)
    if not solid:
        ax.plot(*rim.T, color="0.4")
        return
    centre = np.zeros(3)
    top = np.stack([np.broadcast_to(centre, rim[:-1].shape), rim[:-1], rim[1:]], 1)
    side = rim - [0.0, 0.0, thickness]
    wall = np.stack([rim[:-1], side[:-1], side[1:], rim[1:]], 1)
    _shaded(ax, np.concatenate([top, _quad_triangles(wall)]), "0.6", 0.55, 1)


# the sizes the thesis shows (Fig. 37-39, inches): enveloped spheres, fingertip cylinders,
# pinched prisms
THESIS_SIZES = {
    "circular_enveloping": (0.75, 1.125, 1.5),
    "prismatic_fingertip": (0.125, 0.25, 0.5),
    "pinch": (0.25, 0.5, 1.0),
}


def _shown(checks, units: str) -> list[int]:
    """Which of a grasp's checks to draw: the thesis's three sizes where the grasp has them
    and they are among the checked sizes, else the smallest, middle and largest."""
    sizes = np.array([c.size for c in checks])
    thesis = THESIS_SIZES.get(checks[0].grasp) if units == "in" else None
    if thesis is not None:
        picks = [int(np.argmin(np.abs(sizes - v))) for v in thesis]
        if all(abs(sizes[i] - v) <= 1e-9 for i, v in zip(picks, thesis, strict=True)):
            return picks
    order = np.argsort(sizes)
    return [int(order[0]), int(order[len(order) // 2]), int(order[-1])]


def _groups(checks) -> dict:
    """{grasp name: {finger: [checks]}}: a grasp made by several fingers has a strip per
    finger ("NAME.fingerK"); the others' checks (finger None) stand for every finger."""
    return {
        grasp: {None if s[0].family == grasp else s[0].finger: s for s in strips}
        for grasp, strips in strips_by_grasp(checks).items()
    }


def render_grasps(design) -> list[str]:
    """The grasps a hand design's renders show, in their order."""
    return list(_groups(design.first_contact))


def grasp_renders(task, design, finger_mesh=None, only=None) -> dict:
    """{grasp name: matplotlib Figure}, one panel per shown object: the smallest, middle
    and largest of each grasp, every finger at its own simulated first contact (a pinch:
    fingers 1 and 2 at the pinch, finger 0 where it first touches the prism, or open).

    ``finger_mesh``: (vertices (n, 3), faces (m, 3)) of finger 0's solid in W at t = 0 (the
    exported STL's), drawn shaded; None: the working surface. ``only``: these grasps'."""
    meshes = {m.family: m.mesh for m in getattr(design, "meshes", None) or []}
    return _renders(
        task.name,
        design.units,
        task.mechanism,
        design.hand,
        design.first_contact,
        meshes,
        design.surface,
        finger_mesh,
        only,
    )


def design_renders(design: DesignFile, finger_mesh=None, only=None) -> dict:
    """:func:`grasp_renders` of a hand design file alone: its mechanism, hand section,
    surface, user's meshes and first-contact rows as the file records them."""
    checks = [_check_of_row(c) for c in design.contacts]
    return _renders(
        design.name,
        design.units,
        design_mechanism_of(design),
        design.hand.spec,
        checks,
        dict(design.meshes),
        design.surface,
        finger_mesh,
        only,
    )


def _check_of_row(row) -> HandObjectCheck:
    """A hand design file's first-contact row (:class:`~shapecli.design.records.
    ContactRecord`) as the check that wrote it, for drawing (its extra keys: the row's)."""

    def vec(key):
        return np.array([math.nan if x is None else float(x) for x in row.spec[key]])

    kind = row.kind if row.kind in ("prism", "mesh") else ""
    size = {"prism": row.side, "mesh": row.spec.get("scale")}.get(kind, row.radius)
    return HandObjectCheck(
        row.family,
        row.target,
        float(size),
        row.center,
        row.sampled,
        row.t,
        vec("point"),
        vec("normal"),
        row.planned_point,
        row.planned_normal,
        math.nan,
        math.nan,
        math.nan,
        row.ok,
        str(row.spec.get("reason") or ""),
        row.axis,
        kind,
        dict(row.spec),
    )


def _renders(
    design_name, units, mechanism, hand, checks, meshes, surface, finger_mesh, only
) -> dict:
    """The renders' figures (:func:`grasp_renders`) from their parts: the design's name and
    units, finger 0's joint, the hand section, the checks, the users' meshes by family and
    the working surface (drawn when no ``finger_mesh``)."""

    plt = pyplot()
    from matplotlib.ticker import MaxNLocator

    solid = finger_mesh is not None
    verts, faces = (
        (np.asarray(finger_mesh[0], float), np.asarray(finger_mesh[1]))
        if solid
        else surface.mesh(13, 41)
    )
    palm_th = float(hand.get("part", {}).get("palm_thickness", 0.25))
    palm_r = float(hand["palm_radius"])
    fingers = int(hand.get("fingers", 3))
    out = {}
    for name, by_finger in _groups(checks).items():
        if only is not None and name not in only:
            continue
        lead_k = min(k for k in by_finger if k is not None) if None not in by_finger else None
        lead = by_finger[lead_k]
        picks = _shown(lead, units)
        fig = plt.figure(figsize=(13, 4.6))
        # fixed panel positions: a layout engine draws every figure twice to place them
        fig.subplots_adjust(left=0.0, right=1.0, bottom=0.03, top=0.9, wspace=0.02)
        for j, i in enumerate(picks):
            check = lead[i]
            ax = fig.add_subplot(1, 3, j + 1, projection="3d")
            # drawn in a fixed order (palm, fingers, translucent object, contacts): mplot3d's
            # depth sort between collections hides the contact marks inside the objects
            ax.computed_zorder = not solid
            _draw_palm(ax, palm_r, palm_th, solid)
            solids = []  # every finger's triangles and colours: one collection, so that
            # the fingers hide each other by depth, not by the order they are drawn in
            for k in range(fingers):
                own = by_finger.get(k, by_finger.get(None))
                if own is not None:
                    t = own[i].t
                else:  # a pinch's finger 0 closes on its own
                    f0 = check.extra.get("finger0")
                    t = math.radians(f0["t_deg"]) if f0 else mechanism.travel[0]
                if not math.isfinite(t):
                    continue
                moved = apply(mechanism.pose(t), verts)
                finger = moved @ rz(2 * math.pi * k / 3).T
                if solid:
                    solids.append((finger[faces], FINGER_COLOURS[k]))
                else:
                    ax.plot_trisurf(
                        finger[:, 0],
                        finger[:, 1],
                        finger[:, 2],
                        triangles=faces,
                        color=FINGER_COLOURS[k],
                        alpha=0.8,
                        lw=0,
                    )
                mine = own[i] if own is not None else None
                if mine is not None and math.isfinite(mine.t):
                    ax.scatter(
                        *(rz(2 * math.pi * k / 3) @ mine.point),
                        color="red",
                        edgecolors="k",
                        s=20,
                        depthshade=False,
                        zorder=4,
                    )
            if solids:
                from matplotlib.colors import to_rgba

                _shaded(
                    ax,
                    np.concatenate([tri for tri, _ in solids]),
                    np.concatenate([np.tile(to_rgba(c), (len(tri), 1)) for tri, c in solids]),
                )
            made_by = lead_k or 0
            span = 1.1 * palm_r  # a cube round the palm: the fingers and objects fit in it
            _draw_object(ax, check, rz(2 * math.pi * made_by / 3), solid, span, meshes)
            ax.set_xlim(-span, span)
            ax.set_ylim(-span, span)
            ax.set_zlim(-0.3 * span, 1.7 * span)
            ax.view_init(elev=22, azim=-60)
            ax.set_box_aspect((1, 1, 1))
            ax.grid(False)  # the panes and a few ticks give the scale: each tick and
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # grid line costs a draw
                axis.set_major_locator(MaxNLocator(4))
            ok = all(by_finger[k][i].ok for k in by_finger)
            size = check.size_label
            unit = "" if check.kind == "mesh" else f" {units}"  # a mesh's scale: a ratio
            ax.set_title(
                f"{check.grasp}, {size} = {check.size:.4g}{unit}: {'OK' if ok else 'FAIL'}",
                fontsize=9,
            )
        label = lead[0].extra.get("mesh") if lead[0].kind == "mesh" else None
        what = f"{name}, {label}" if label else name
        fig.suptitle(f"{design_name}: {what} (fingers at their simulated first contact)")
        out[name] = fig
    return out


def render_files(task, design, design_dict: dict, only=None) -> dict[str, bytes]:
    """{``NAME-FAMILY.png``: bytes}: a render per grasp type (``only``: these grasps'), the
    fingers' solids shaded (a coarser build of the exported solid)."""
    coarse = to_trimesh(
        finger_solid(
            design.surface, design_dict["mechanism"], design.hand["part"], tol.FINGER_RENDER_GRID
        )
    )
    renders = grasp_renders(task, design, (coarse.vertices, coarse.faces), only)
    return {
        f"{task.name}-{fam}.png": figure_bytes(fig, "png", RENDER_DPI)
        for fam, fig in renders.items()
    }


def design_render_figures(design: DesignFile, only=None) -> dict:
    """{grasp name: Figure} of a hand design file, the fingers' solids shaded (the coarser
    build :func:`render_files` draws)."""
    coarse = to_trimesh(
        finger_solid(
            design.surface, design.mechanism.spec, design.hand.part.spec, tol.FINGER_RENDER_GRID
        )
    )
    return design_renders(design, (coarse.vertices, coarse.faces), only)


def design_render_files(design: DesignFile, only=None) -> dict[str, bytes]:
    """{``NAME-GRASP.png``: bytes} of a hand design file: :func:`render_files`' renders
    from the file alone."""
    return {
        f"{design.name}-{fam}.png": figure_bytes(fig, "png", RENDER_DPI)
        for fam, fig in design_render_figures(design, only).items()
    }
