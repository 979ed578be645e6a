"""STEP of a hand's finger as a B-rep (issue "Parts a maker can build"), written with OCP.

- The **working face** is one ``Geom_BSplineSurface`` made from the fitted spline's own knots
  and coefficients: x = F(y, z) is the surface S(u, v) = (F(u, v), u, v) whose poles are
  (c_ij, g_i, g_j), g the Greville abscissae of the knots (B-splines reproduce linear
  functions, so the parametrisation is exact). It is trimmed to the outline (its taper) by
  straight lines in (u, v).
- The **back** is one bicubic B-spline fitted (tensor-product least squares, triple knots
  where the taper kinks) to the mesh's back: the surface moved in along -n by the part's
  thickness, less where it is sharply convex (:func:`shapecli.geometry.finger_solid.back_offsets`).
- The **sides** are ruled faces between each outline edge on the front and its twin on the
  back; the **hub** is a true cylinder on the joint axis; the **web** is the mesh's convex
  hull of the slab's proximal rim and the hub, as planar faces. The three are fused.

The back is checked for folds (``BOPAlgo_ArgumentAnalyzer`` on the face alone, as fits can
report success on a self-intersecting result) and for keeping within half the local
thickness of its target, which never folds onto the front (``STEP_BACK_FIT_SHARE``), and is
refitted with other knots where it fails: so the slab's faces cannot cross (the analyzer on
the whole slab took seconds). The fused finger is checked for being one valid solid
(``BRepCheck_Analyzer``); a finger that fails is written as its sewn mesh instead. The
tests run the self-intersection analyzer on the whole shipped MLab finger.
"""

from __future__ import annotations

import numpy as np

from shapecli import tolerances as tol
from shapecli.export.step import _quiet, _write, to_step_mesh
from shapecli.geometry.finger_solid import back_offsets, finger_solid, to_trimesh
from shapecli.geometry.surface import HeightSurface
from shapecli.geometry.units import UNIT_SCALE

__all__ = ["finger_brep", "self_intersections", "to_step_finger", "working_face_surface"]

# samples of the back for its fit: across the outline, and along z (per piece of the taper)
BACK_SAMPLES = (41, 201)
# interior knots of the back's fit (across, along); its fit error is ~1e-3 of the part's
# thickness where the offset's per-section limit kinks, and it is not a contact surface.
# A least-squares fit can fold where the offset's limit kinks (measured on one MLab design:
# 120 knots along folded, 100 and 160 did not): the next count is tried where one folds.
BACK_KNOTS = (6, 120)
BACK_KNOTS_ALONG_RETRY = (100, 160, 80)
# the web's hull meets the hub this far inside the cylinder (of its radius and length), so
# the hull's faces cross the cylinder instead of touching it
WEB_INSET = 1e-3
# ... and the slab's rim (of the thickness) inside the slab's faces, as the mesh's web
WEB_RIM_INSET = 0.05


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


def _back(surface: HeightSurface, thickness: float, breaks: list, along: int = BACK_KNOTS[1]):
    """The back's B-spline (parameters: s across the outline in [-1, 1], z; ``along``
    interior knots in z) and its face, with its edges in the front's outline order."""
    from OCP.BRepBuilderAPI import (
        BRepBuilderAPI_MakeEdge,
        BRepBuilderAPI_MakeFace,
        BRepBuilderAPI_MakeWire,
    )
    from OCP.Geom import Geom_TrimmedCurve
    from scipy.interpolate import make_lsq_spline

    y0, y1, z0, z1 = surface.outline
    c = 0.5 * (y0 + y1)
    ns, nz = BACK_SAMPLES
    front, normals = surface.grid(ns, nz)
    b_of_z = back_offsets(surface, front, thickness)[0]
    z_nodes = front[0, :, 2]
    pieces = list(zip(breaks[:-1], breaks[1:], strict=True))
    zs = np.unique(
        np.concatenate(
            [np.linspace(a, b, max(8, int(nz * (b - a) / (z1 - z0)))) for a, b in pieces]
        )
    )
    s = np.linspace(-1.0, 1.0, ns)
    S, Z = np.meshgrid(s, zs, indexing="ij")
    Y = c + S * surface.half_width(Z)
    points = surface.point(Y, Z) - np.interp(Z, z_nodes, b_of_z)[..., None] * surface.normal(Y, Z)

    def knots(a, b, inner, triple=()):
        t = np.linspace(a, b, inner + 2)[1:-1]
        t = [x for x in t if all(abs(x - k) > 0.5 * (b - a) / (inner + 1) for k in triple)]
        return np.r_[[a] * 4, np.sort([*t, *(k for k in triple for _ in range(3))]), [b] * 4]

    ts, tz = knots(-1.0, 1.0, BACK_KNOTS[0]), knots(z0, z1, along, breaks[1:-1])
    rows = np.stack([make_lsq_spline(zs, points[i], tz, k=3).c for i in range(ns)])
    poles = np.stack(
        [make_lsq_spline(s, rows[:, j], ts, k=3).c for j in range(rows.shape[1])], axis=1
    )
    geom = _bspline(poles, ts, tz)

    def iso(u=None, v=None, lo=-1.0, hi=1.0, reverse=False):
        curve = Geom_TrimmedCurve(geom.UIso(u) if u is not None else geom.VIso(v), lo, hi)
        return BRepBuilderAPI_MakeEdge(curve.Reversed() if reverse else curve).Edge()

    n = len(pieces)
    edges = [None] * (2 * n + 2)
    edges[0] = iso(v=z0)
    edges[n + 1] = iso(v=z1, reverse=True)
    for k, (a, b) in enumerate(pieces):
        edges[1 + k] = iso(u=1.0, lo=a, hi=b)
        edges[2 * n + 1 - k] = iso(u=-1.0, lo=a, hi=b, reverse=True)
    wire = BRepBuilderAPI_MakeWire()
    for edge in edges:
        wire.Add(edge)
    face = BRepBuilderAPI_MakeFace(geom, wire.Wire(), True).Face()
    return face, edges, _fit_share(surface, (poles, ts, tz), (z_nodes, b_of_z))


def _fit_share(surface: HeightSurface, spline, offsets) -> float:
    """The back spline's largest distance from its target (the front moved in along -n by
    the back's offset) over that offset, on a grid 4x denser than the fit's samples."""
    from scipy.interpolate import BSpline

    poles, ts, tz = spline
    z_nodes, b_of_z = offsets
    y0, y1, z0, z1 = surface.outline
    c = 0.5 * (y0 + y1)
    ns, nz = BACK_SAMPLES
    s = np.linspace(-1.0, 1.0, 4 * (ns - 1) + 1)
    zs = np.linspace(z0, z1, 4 * (nz - 1) + 1)
    ms = BSpline.design_matrix(s, ts, 3).toarray()
    mz = BSpline.design_matrix(zs, tz, 3).toarray()
    fitted = np.einsum("ajk,bj->abk", np.tensordot(ms, poles, axes=1), mz)
    S, Z = np.meshgrid(s, zs, indexing="ij")
    Y = c + S * surface.half_width(Z)
    b = np.interp(Z, z_nodes, b_of_z)
    target = surface.point(Y, Z) - b[..., None] * surface.normal(Y, Z)
    return float(np.max(np.linalg.norm(fitted - target, axis=-1) / b))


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


def _web(surface, front_points, back_points, mechanism: dict, part: dict):
    """The mesh's web: the convex hull of the slab's proximal rim (``front_points``: points
    and normals, ``back_points``, on a grid across x along the finger) and the hub, as a
    solid of planar faces (coplanar triangles merged)."""
    import manifold3d
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakePolygon
    from OCP.gp import gp_Pnt
    from OCP.ShapeUpgrade import ShapeUpgrade_UnifySameDomain

    thickness = float(part["thickness"])
    point, axis = (np.asarray(mechanism[k], dtype=float) for k in ("point", "axis"))
    axis = axis / np.linalg.norm(axis)
    width = surface.outline[1] - surface.outline[0]
    r = float(part["hub_radius"])
    front, normals = front_points
    inset, row = WEB_RIM_INSET * thickness, min(3, front.shape[1] - 1)
    rim = np.concatenate(
        [
            front[1:-1:2, row] - inset * normals[1:-1:2, row],
            back_points[1:-1:2, row] + inset * normals[1:-1:2, row],
        ]
    )
    helper = [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 0.0, 1.0]
    e1 = np.cross(axis, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    angle = np.linspace(0.0, 2 * np.pi, 48, endpoint=False)
    ring = (1 - WEB_INSET) * r * (np.cos(angle)[:, None] * e1 + np.sin(angle)[:, None] * e2)
    start = point - 0.5 * width * axis
    ends = [start + WEB_INSET * width * axis, start + (1 - WEB_INSET) * width * axis]
    cloud = np.concatenate([rim, ends[0] + ring, ends[1] + ring])
    hull = manifold3d.Manifold.hull_points(cloud.tolist()).to_mesh()
    vertices = hull.vert_properties[:, :3].astype(float)
    faces = []
    for tri in hull.tri_verts:
        polygon = BRepBuilderAPI_MakePolygon(*(gp_Pnt(*map(float, vertices[k])) for k in tri), True)
        faces.append(BRepBuilderAPI_MakeFace(polygon.Wire(), True).Face())
    unify = ShapeUpgrade_UnifySameDomain(_solid_of(faces, 1e-9 * width), True, True, False)
    unify.Build()
    return unify.Shape(), start, axis, width, r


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


def finger_brep(design: dict):
    """Finger 0 of a hand design file as one OCP solid in W at t = 0 (task units), or None
    when the construction fails its checks: a back that folds or strays from its target
    (with every knot count tried), or a fused result that is not one valid solid (the fuse
    is fuzzy, ``STEP_FUSE_FUZZY_REL`` of the finger's length, and exact where the fuzzy one
    splits the finger in two)."""
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.BRepFill import BRepFill
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeCylinder
    from OCP.gp import gp_Ax2, gp_Dir, gp_Pnt
    from OCP.ShapeUpgrade import ShapeUpgrade_UnifySameDomain
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    surface = HeightSurface.from_dict(design["surface"])
    part = design["hand"]["part"]
    thickness = float(part["thickness"])
    corners, breaks = _outline(surface)
    front, front_edges = _front(surface, corners)
    for along in (BACK_KNOTS[1], *BACK_KNOTS_ALONG_RETRY):
        back, back_edges, share = _back(surface, thickness, breaks, along)
        # the face alone (a hundredth of a second), and its fit against its target
        if not self_intersections(back) and share <= tol.STEP_BACK_FIT_SHARE:
            break
    else:
        return None
    sides = [BRepFill.Face_s(f, b) for f, b in zip(front_edges, back_edges, strict=True)]
    size = float(np.ptp(surface.outline[2:]))
    slab = _solid_of([front, back, *sides], tol.STEP_FIT_REL * size * 10)
    grid = surface.grid(*tol.FINGER_MESH_GRID)
    mesh_back = grid[0] - back_offsets(surface, grid[0], thickness)[..., None] * grid[1]
    web, start, axis, width, r = _web(surface, grid, mesh_back, design["mechanism"], part)
    hub = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(*start), gp_Dir(*axis)), r, width).Shape()
    rest = _fuse(web, hub, 0.0)
    for fuzzy in (tol.STEP_FUSE_FUZZY_REL * size, 0.0):  # the fuzzy fuse, else the exact one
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


def to_step_finger(design: dict, units: str | None = None) -> bytes:
    """The finger's STEP (AP214) bytes, in ``units`` (the design's by default): the B-rep of
    :func:`finger_brep`, or, where that fails its checks, the finger's mesh sewn into one
    faceted solid (valid and free of self-intersections, but triangles)."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_Transform
    from OCP.gp import gp_Pnt, gp_Trsf

    from_units = design["units"]
    to_units = units or from_units
    scale = UNIT_SCALE[(from_units, to_units)]
    shape = finger_brep(design)
    if shape is None:
        surface = HeightSurface.from_dict(design["surface"])
        part = design["hand"]["part"]
        solid = finger_solid(surface, design["mechanism"], part, tol.FINGER_MESH_GRID)
        mesh = to_trimesh(solid)
        return to_step_mesh(mesh.vertices * scale, mesh.faces, design["name"], to_units)
    if scale != 1.0:
        move = gp_Trsf()
        move.SetScale(gp_Pnt(0.0, 0.0, 0.0), scale)
        shape = BRepBuilderAPI_Transform(shape, move, True).Shape()
    _quiet()
    return _write(shape, design["name"], to_units)
