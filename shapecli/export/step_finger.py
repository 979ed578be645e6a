"""STEP of a hand's finger as a B-rep, written with OCP.

- The **working face** is one ``Geom_BSplineSurface`` made from the fitted spline's own knots
  and coefficients: x = F(y, z) is the surface S(u, v) = (F(u, v), u, v) whose poles are
  (c_ij, g_i, g_j), g the Greville abscissae of the knots (B-splines reproduce linear
  functions, so the parametrisation is exact). It is trimmed to the outline (its taper) by
  straight lines in (u, v).
- The **back** is one bicubic B-spline through the STL mesh's back vertices (the surface
  moved in along -n by the part's thickness, less where it is sharply convex:
  :func:`shapecli.geometry.finger_solid.back_offsets`, on the mesh's own grid,
  :func:`~shapecli.geometry.finger_solid.finger_grid`), C0 where the taper kinks and where
  the mesh's back turns a corner, C2 elsewhere.
- The **sides** are ruled faces between each outline edge on the front and its twin on the
  back; the **hub** is a true cylinder on the joint axis; the **web** is the mesh's convex
  hull of the slab's proximal rim (:func:`~shapecli.geometry.finger_solid.web_rim`) and the
  hub, as planar faces. The three are fused.

So the STEP is the STL's part: built from the same grid, offsets and hull, it differs from
the mesh by the mesh's chords alone (on the MLab finger within 0.046 mm both ways, the
working face's chords across the crown; the tests measure it).

The back is checked for folds (``BOPAlgo_ArgumentAnalyzer`` on the face alone) and for
keeping within half the local thickness of the mesh's back at its cells' centres
(``STEP_BACK_FIT_SHARE``): so the slab's faces cannot cross (the analyzer on the whole slab
took seconds). The fused finger is checked for being one valid solid
(``BRepCheck_Analyzer``); a finger that fails is written as its sewn mesh instead. The
tests run the self-intersection analyzer on the whole shipped MLab finger.
"""

from __future__ import annotations

import numpy as np

from shapecli import tolerances as tol
from shapecli.design.file import DesignFile, as_design_file
from shapecli.design.records import HandPartRecord, MechanismRecord
from shapecli.export.step import _quiet, _write, to_step_mesh
from shapecli.geometry.finger_solid import (
    back_offsets,
    finger_grid,
    finger_solid,
    hub_solid,
    to_trimesh,
    web_rim,
)
from shapecli.geometry.surface import HeightSurface
from shapecli.geometry.units import UNIT_SCALE

__all__ = [
    "finger_brep",
    "mesh_grid",
    "self_intersections",
    "to_step_finger",
    "working_face_surface",
]

# the web's hull takes the hub's vertices drawn in by this share towards its centre, so that
# its faces cross the true cylinder instead of touching it along the polygon's corners
WEB_INSET = 1e-3
# ... and every this many of them round each end circle: the hull of all 128 has a face for
# each of the polygon's corners its fans from the rim reach (180 faces, a 2 MB file, a
# 4.6 s fuse on the MLab finger); every 4th keeps its faces within r (1 - cos(4 pi / 128))
# = 4.8e-3 r of the mesh's (0.024 mm on the MLab finger's hub)
WEB_HUB_STEP = 4


def _array1(values, kind):
    from OCP.collections import Array1_double, Array1_int

    out = (Array1_double if kind is float else Array1_int)(1, len(values))
    for k, v in enumerate(values, start=1):
        out.SetValue(k, kind(v))
    return out


def _bspline(poles: np.ndarray, knots_u: np.ndarray, knots_v: np.ndarray):
    """A cubic x cubic Geom_BSplineSurface from poles (nu, nv, 3) and full knot vectors."""
    from OCP.collections import Array2_gp_Pnt
    from OCP.Geom import Geom_BSplineSurface
    from OCP.gp import gp_Pnt

    array = Array2_gp_Pnt(1, poles.shape[0], 1, poles.shape[1])
    for i in range(poles.shape[0]):
        for j in range(poles.shape[1]):
            array.SetValue(i + 1, j + 1, gp_Pnt(*map(float, poles[i, j])))
    (uk, um), (vk, vm) = (np.unique(t, return_counts=True) for t in (knots_u, knots_v))
    return Geom_BSplineSurface(
        array, _array1(uk, float), _array1(vk, float), _array1(um, int), _array1(vm, int), 3, 3
    )


def _greville(t: np.ndarray) -> np.ndarray:
    return np.array([t[i + 1 : i + 4].mean() for i in range(len(t) - 4)])


def working_face_surface(surface: HeightSurface):
    """The fitted spline as a Geom_BSplineSurface, S(u, v) = (F(u, v), u, v) exactly."""
    gy, gz = _greville(surface.knots_y), _greville(surface.knots_z)
    Y, Z = np.meshgrid(gy, gz, indexing="ij")
    poles = np.stack([surface.coefficients, Y, Z], -1)
    return _bspline(poles, surface.knots_y, surface.knots_z)


def _outline(surface: HeightSurface) -> tuple[list, list]:
    """The outline's corners in (y, z), counter-clockwise from the bottom left, and the
    heights where its sides kink (the taper)."""
    y0, y1, z0, z1 = surface.outline
    c = 0.5 * (y0 + y1)
    kinks = [] if surface.taper is None else [v for v in surface.taper[:2] if z0 < v < z1]
    breaks = [z0, *kinks, z1]
    hw = [float(surface.half_width(z)) for z in breaks]
    right = [(c + h, z) for h, z in zip(hw, breaks, strict=True)]
    left = [(c - h, z) for h, z in zip(hw[::-1], breaks[::-1], strict=True)]
    return [(c - hw[0], z0), *right, *left[:-1]], breaks


def _front(surface: HeightSurface, corners: list):
    """The trimmed working face and its edges in outline order."""
    from OCP.BRepBuilderAPI import (
        BRepBuilderAPI_MakeEdge,
        BRepBuilderAPI_MakeFace,
        BRepBuilderAPI_MakeWire,
    )
    from OCP.BRepLib import BRepLib
    from OCP.BRepTools import BRepTools_WireExplorer
    from OCP.Geom2d import Geom2d_Line
    from OCP.gp import gp_Dir2d, gp_Pnt2d

    geom = working_face_surface(surface)
    wire = BRepBuilderAPI_MakeWire()
    for (ua, va), (ub, vb) in zip(corners, corners[1:] + corners[:1], strict=True):
        length = float(np.hypot(ub - ua, vb - va))
        line = Geom2d_Line(gp_Pnt2d(ua, va), gp_Dir2d((ub - ua) / length, (vb - va) / length))
        wire.Add(BRepBuilderAPI_MakeEdge(line, geom, 0.0, length).Edge())
    outline = wire.Wire()
    BRepLib.BuildCurves3d_s(outline)
    edges = []
    walker = BRepTools_WireExplorer(outline)
    while walker.More():
        edges.append(walker.Current())
        walker.Next()
    return BRepBuilderAPI_MakeFace(geom, outline, True).Face(), edges


def _along(rows: np.ndarray, points: np.ndarray, cuts: np.ndarray):
    """Cubic B-spline (knots, poles (m, ...)) through ``points`` (rows, ...) at ``rows``:
    not-a-knot between consecutive ``cuts`` (indices into rows, both ends among them),
    joined C0 at each (a piece of two or three rows is its line or parabola, as a cubic)."""
    from scipy.interpolate import make_interp_spline

    knots, poles = None, None
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        z, p = rows[a : b + 1], points[a : b + 1]
        piece = make_interp_spline(z, p, k=min(3, len(z) - 1))
        if piece.k < 3:  # the same curve in the cubic space of one span
            z4 = np.linspace(z[0], z[-1], 4)
            piece = make_interp_spline(z4, piece(z4), k=3)
        if knots is None:
            knots, poles = piece.t, piece.c
        else:  # the pieces share the cut's point: its knot three times, one pole
            knots = np.r_[knots[:-1], piece.t[4:]]
            poles = np.concatenate([poles, piece.c[1:]])
    return knots, poles


def _back(mesh: tuple, breaks: list):
    """The back's B-spline through the mesh's back vertices (parameters: s across the
    outline in [-1, 1], z) and its face, with its edges in the front's outline order.

    ``mesh`` is :func:`mesh_grid`'s. Along z the spline is C2 but at the taper's kinks and
    where the back's offset changes its slope by more than ``STEP_BACK_CORNER_SLOPE`` (the
    mesh's back turns a corner there: a smooth curve through its vertices would swing
    out), where it is C0, as the mesh; across it is C2."""
    from OCP.BRepBuilderAPI import (
        BRepBuilderAPI_MakeEdge,
        BRepBuilderAPI_MakeFace,
        BRepBuilderAPI_MakeWire,
    )
    from OCP.Geom import Geom_TrimmedCurve
    from scipy.interpolate import make_interp_spline

    front, _, back, offsets = mesh
    rows, b = front[0, :, 2], offsets[0]
    slope = np.diff(b) / np.diff(rows)
    corners = 1 + np.flatnonzero(np.abs(np.diff(slope)) > tol.STEP_BACK_CORNER_SLOPE)
    cuts = np.union1d(np.flatnonzero(np.isin(rows, breaks)), corners)
    tz, along = _along(rows, np.swapaxes(back, 0, 1), cuts)
    s = np.linspace(-1.0, 1.0, back.shape[0])
    across = make_interp_spline(s, np.swapaxes(along, 0, 1), k=3)
    ts, poles = across.t, across.c
    geom = _bspline(poles, ts, tz)

    def iso(u=None, v=None, lo=-1.0, hi=1.0, reverse=False):
        curve = Geom_TrimmedCurve(geom.UIso(u) if u is not None else geom.VIso(v), lo, hi)
        return BRepBuilderAPI_MakeEdge(curve.Reversed() if reverse else curve).Edge()

    pieces = list(zip(breaks[:-1], breaks[1:], strict=True))
    n = len(pieces)
    edges = [None] * (2 * n + 2)
    edges[0] = iso(v=breaks[0])
    edges[n + 1] = iso(v=breaks[-1], reverse=True)
    for k, (a, c) in enumerate(pieces):
        edges[1 + k] = iso(u=1.0, lo=a, hi=c)
        edges[2 * n + 1 - k] = iso(u=-1.0, lo=a, hi=c, reverse=True)
    wire = BRepBuilderAPI_MakeWire()
    for edge in edges:
        wire.Add(edge)
    face = BRepBuilderAPI_MakeFace(geom, wire.Wire(), True).Face()
    return face, edges, _fit_share((poles, ts, tz), mesh)


def _fit_share(spline, mesh: tuple) -> float:
    """The back spline's largest distance from the mesh's back at its cells' centres (the
    mean of each cell's four vertices) over the offset there."""
    from scipy.interpolate import BSpline

    poles, ts, tz = spline
    front, _, back, offsets = mesh
    s = np.linspace(-1.0, 1.0, back.shape[0])
    rows = front[0, :, 2]
    ms = BSpline.design_matrix(0.5 * (s[1:] + s[:-1]), ts, 3).toarray()
    mz = BSpline.design_matrix(0.5 * (rows[1:] + rows[:-1]), tz, 3).toarray()
    fitted = np.einsum("ajk,bj->abk", np.tensordot(ms, poles, axes=1), mz)
    centres = 0.25 * (back[1:, 1:] + back[1:, :-1] + back[:-1, 1:] + back[:-1, :-1])
    b = 0.5 * (offsets[1:, 1:] + offsets[:-1, :-1])
    return float(np.max(np.linalg.norm(fitted - centres, axis=-1) / b))


def _solid_of(faces, tolerance: float):
    """Faces sewn into one closed shell, made a solid and oriented outwards."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeSolid, BRepBuilderAPI_Sewing
    from OCP.ShapeFix import ShapeFix_Solid
    from OCP.TopAbs import TopAbs_SHELL
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    sewing = BRepBuilderAPI_Sewing(tolerance)
    for face in faces:
        sewing.Add(face)
    sewing.Perform()
    if sewing.NbFreeEdges():
        raise RuntimeError(f"STEP export: the finger's faces leave {sewing.NbFreeEdges()} gaps")
    shell = TopoDS.Shell(TopExp_Explorer(sewing.SewedShape(), TopAbs_SHELL).Current())
    fix = ShapeFix_Solid(BRepBuilderAPI_MakeSolid(shell).Solid())
    fix.Perform()
    return fix.Solid()


def _web(surface, mesh: tuple, mechanism: MechanismRecord, part: HandPartRecord):
    """The mesh's web: the convex hull of the slab's :func:`web_rim` and every
    ``WEB_HUB_STEP``-th of the hub's vertices, drawn in towards the hub's centre by
    ``WEB_INSET``, as a solid of planar faces (coplanar triangles merged)."""
    import manifold3d
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakePolygon
    from OCP.gp import gp_Pnt
    from OCP.ShapeUpgrade import ShapeUpgrade_UnifySameDomain

    front, normals, back, _ = mesh
    point, axis = mechanism.point, mechanism.axis
    axis = axis / np.linalg.norm(axis)
    width = surface.outline[1] - surface.outline[0]
    hub = hub_solid(surface, mechanism.spec, part.spec).to_mesh().vert_properties[:, :3]
    hub = hub.astype(float)
    rim = web_rim(front, normals, back, part.thickness)
    # every WEB_HUB_STEP-th of the hub's vertices round each of its end circles
    rel = hub - point
    e1 = np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 0.0, 1.0])
    angle = np.arctan2(rel @ np.cross(axis, e1), rel @ e1)
    order = np.lexsort((angle, rel @ axis > 0))
    half = len(hub) // 2
    ring = hub[np.r_[order[:half][::WEB_HUB_STEP], order[half:][::WEB_HUB_STEP]]]
    cloud = np.concatenate([rim, point + (1.0 - WEB_INSET) * (ring - point)])
    hull = manifold3d.Manifold.hull_points(cloud.tolist()).to_mesh()
    vertices = hull.vert_properties[:, :3].astype(float)
    faces = []
    for tri in hull.tri_verts:
        polygon = BRepBuilderAPI_MakePolygon(*(gp_Pnt(*map(float, vertices[k])) for k in tri), True)
        faces.append(BRepBuilderAPI_MakeFace(polygon.Wire(), True).Face())
    unify = ShapeUpgrade_UnifySameDomain(_solid_of(faces, 1e-9 * width), True, True, False)
    unify.Build()
    return unify.Shape(), point - 0.5 * width * axis, axis, width, part.hub_radius


def _fuse(a, b, fuzzy: float):
    from OCP.BRepAlgoAPI import BRepAlgoAPI_Fuse
    from OCP.collections import List_TopoDS_Shape

    first, second = List_TopoDS_Shape(), List_TopoDS_Shape()
    first.Append(a)
    second.Append(b)
    fuse = BRepAlgoAPI_Fuse()
    fuse.SetArguments(first)
    fuse.SetTools(second)
    fuse.SetFuzzyValue(fuzzy)
    fuse.SetUseOBB(True)  # oriented boxes rule out more face pairs: a quarter faster here
    fuse.Build()
    return fuse.Shape()


def mesh_grid(surface, thickness: float) -> tuple:
    """The STL mesh's slab on its grid: (front, normals, back, offsets), each (ny, rows, ...):
    the working surface's vertices and normals, the back's vertices and their offsets."""
    front, normals = finger_grid(surface, *tol.FINGER_MESH_GRID)
    offsets = back_offsets(surface, front, thickness)
    return front, normals, front - offsets[..., None] * normals, offsets


def finger_brep(design: DesignFile | dict):
    """Finger 0 of a hand design file as one OCP solid in W at t = 0 (task units), or None
    when the construction fails its checks: a back that folds or strays from the mesh's,
    or a fused result that is not one valid solid (the fuse is exact, and fuzzy by
    ``STEP_FUSE_FUZZY_REL`` of the finger's length where the exact one fails)."""
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.BRepFill import BRepFill
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeCylinder
    from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt
    from OCP.ShapeUpgrade import ShapeUpgrade_UnifySameDomain
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    design = as_design_file(design)
    surface = design.surface
    part = design.hand.part
    corners, breaks = _outline(surface)
    front, front_edges = _front(surface, corners)
    mesh = mesh_grid(surface, part.thickness)
    back, back_edges, share = _back(mesh, breaks)
    # the face alone (a hundredth of a second), and its distance from the mesh's back
    if self_intersections(back) or share > tol.STEP_BACK_FIT_SHARE:
        return None
    sides = [BRepFill.Face_s(f, b) for f, b in zip(front_edges, back_edges, strict=True)]
    size = float(np.ptp(surface.outline[2:]))
    slab = _solid_of([front, back, *sides], tol.STEP_FIT_REL * size * 10)
    web, start, axis, width, r = _web(surface, mesh, design.mechanism, part)
    hub = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(*start), gp_Dir(*axis)), r, width).Shape()
    rest = _fuse(web, hub, 0.0)
    for fuzzy in (0.0, tol.STEP_FUSE_FUZZY_REL * size):  # the exact fuse, else the fuzzy one
        unify = ShapeUpgrade_UnifySameDomain(_fuse(slab, rest, fuzzy), True, True, False)
        unify.Build()
        shape = unify.Shape()
        explorer, solids = TopExp_Explorer(shape, TopAbs_SOLID), 0
        while explorer.More():
            solids += 1
            explorer.Next()
        if solids == 1 and BRepCheck_Analyzer(shape).IsValid():
            return shape
    return None


def self_intersections(shape) -> int:
    """How many self-intersecting sub-shape pairs ``BOPAlgo_ArgumentAnalyzer`` finds (on
    every core)."""
    from OCP.BOPAlgo import BOPAlgo_ArgumentAnalyzer

    BOPAlgo_ArgumentAnalyzer.SetParallelMode_s(True)
    analyzer = BOPAlgo_ArgumentAnalyzer()
    analyzer.SetShape1(shape)
    analyzer.SelfInterMode = True
    for mode in ("ArgumentTypeMode", "SmallEdgeMode", "RebuildFaceMode", "TangentMode"):
        setattr(analyzer, mode, False)
    for mode in ("MergeVertexMode", "MergeEdgeMode", "ContinuityMode", "CurveOnSurfaceMode"):
        setattr(analyzer, mode, False)
    analyzer.Perform()
    return len(analyzer.GetCheckResult()) if analyzer.HasFaulty() else 0


def to_step_finger(design: DesignFile | dict, units: str | None = None) -> bytes:
    """The finger's STEP (AP214) bytes, in ``units`` (the design's by default): the B-rep of
    :func:`finger_brep`, or, where that fails its checks, the finger's mesh sewn into one
    faceted solid (valid and free of self-intersections, but triangles)."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
    from OCP.gp import gp_Pnt, gp_Trsf

    design = as_design_file(design)
    from_units = design.units
    to_units = units or from_units
    scale = UNIT_SCALE[(from_units, to_units)]
    shape = finger_brep(design)
    if shape is None:
        solid = finger_solid(
            design.surface, design.mechanism.spec, design.hand.part.spec, tol.FINGER_MESH_GRID
        )
        mesh = to_trimesh(solid)
        return to_step_mesh(mesh.vertices * scale, mesh.faces, design.name, to_units)
    if scale != 1.0:
        move = gp_Trsf()
        move.SetScale(gp_Pnt(0.0, 0.0, 0.0), scale)
        shape = BRepBuilderAPI_Transform(shape, move, True).Shape()
    _quiet()
    return _write(shape, design.name, to_units)
