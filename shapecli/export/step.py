"""STEP (AP214) of a planar part as a B-rep solid, written with OCP (cadquery-ocp-novtk).

The plate's outline becomes a planar face: the working edge is one B-spline curve fitted
through the profile points (``GeomAPI_PointsToBSpline``, C2, within ``STEP_FIT_REL`` of the
part's size); the rest of the outline is cut at its corners into runs: arcs where it runs
on the hub's circle, B-splines through curved runs (the back edge, a routed web's rounds),
straight edges elsewhere; the bore a true circle. The face is
extruded by the part's thickness. The STEP file's length unit is the part's (mm or in).
A gripper's assembly is one STEP assembly named for the design whose products are its
parts, named as the GLB's nodes (``finger-0``, ``finger-1``, ``palm``).
"""

from __future__ import annotations

import os
import re
import tempfile
import time

import numpy as np

from shapecli import tolerances as tol
from shapecli.geometry.part import PartError, signed_area

__all__ = [
    "to_step",
    "to_step_assembly",
    "to_step_mesh",
    "STEP_FIT_REL",
    "fit_working_edge",
    "read_step_shape",
    "step_solids",
    "step_tessellation",
]

STEP_FIT_REL = tol.STEP_FIT_REL
STEP_UNITS = {"mm": "MM", "in": "INCH"}
METRES_PER_UNIT = {"mm": 1e-3, "in": 0.0254}


def _quiet() -> None:
    """Silence OCP's transfer banners on stdout (only failures are printed)."""
    from OCP.Message import Message, Message_Gravity

    printers = Message.DefaultMessenger_s().Printers()
    for i in range(1, printers.Length() + 1):
        printers.Value(i).SetTraceLevel(Message_Gravity.Message_Fail)


def fit_working_edge(points: np.ndarray, size: float):
    """The B-spline curve (Geom_BSplineCurve) through the working edge's points, C2, within
    ``STEP_FIT_REL * size`` of every point."""
    from OCP.collections import Array1_gp_Pnt
    from OCP.GeomAbs import GeomAbs_C2
    from OCP.GeomAPI import GeomAPI_PointsToBSpline
    from OCP.gp import gp_Pnt

    array = Array1_gp_Pnt(1, len(points))
    for k, (x, y) in enumerate(points, start=1):
        array.SetValue(k, gp_Pnt(float(x), float(y), 0.0))
    return GeomAPI_PointsToBSpline(array, 3, 8, GeomAbs_C2, STEP_FIT_REL * size).Curve()


def _runs(points: np.ndarray, joint, hub_radius: float, size: float) -> list:
    """The outline from the working edge's end round to its start, cut into runs: at
    corners (a turn over ``STEP_CORNER_DEG``) and where it goes on or off the hub's circle.
    Each run is (points, on_hub)."""
    n = len(points)
    if joint is None or hub_radius <= 0:
        on = np.zeros(n, dtype=bool)
    else:
        gap = np.abs(np.linalg.norm(points - joint, axis=1) - hub_radius)
        on = gap <= tol.STEP_ARC_REL * size
    d = np.diff(points, axis=0)
    turn = np.degrees(
        np.abs(
            np.arctan2(
                d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0], np.einsum("ij,ij->i", d[:-1], d[1:])
            )
        )
    )
    cut = {0, n - 1}
    cut |= {k + 1 for k in np.flatnonzero(turn > tol.STEP_CORNER_DEG)}
    # a run on the circle is the vertices on it: cut where a segment leaves or joins it
    cut |= {k for k in range(1, n - 1) if on[k] and not (on[k - 1] and on[k + 1])}
    cuts = sorted(cut)
    runs = []
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        run = points[a : b + 1]
        runs.append((run, bool(np.all(on[a : b + 1])) and len(run) >= 3))
    return runs


def _distance_to_polyline(points: np.ndarray, run: np.ndarray) -> np.ndarray:
    """Each point's distance to the polyline ``run``."""
    a, b = run[:-1], run[1:]
    ab = b - a
    u = np.einsum("pkj,kj->pk", points[:, None] - a[None], ab) / np.einsum("kj,kj->k", ab, ab)
    foot = a[None] + np.clip(u, 0.0, 1.0)[..., None] * ab[None]
    return np.min(np.linalg.norm(points[:, None] - foot, axis=-1), axis=1)


def _run_edges(run: np.ndarray, on_hub: bool, size: float) -> list:
    """One run's edges: an arc of the hub's circle, a B-spline through a smooth curved run,
    or straight segments."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge
    from OCP.GC import GC_MakeArcOfCircle
    from OCP.gp import gp_Pnt

    def pnt(p):
        return gp_Pnt(float(p[0]), float(p[1]), 0.0)

    if on_hub:
        arc = GC_MakeArcOfCircle(pnt(run[0]), pnt(run[len(run) // 2]), pnt(run[-1])).Value()
        return [BRepBuilderAPI_MakeEdge(arc).Edge()]
    if len(run) >= 6:
        curve = fit_working_edge(run, size)
        # the fit must follow the polyline (an unevenly sampled run can make it swing wide)
        u = np.linspace(curve.FirstParameter(), curve.LastParameter(), 4 * len(run))
        on = np.array([[curve.Value(float(t)).X(), curve.Value(float(t)).Y()] for t in u])
        if _distance_to_polyline(on, run).max() <= tol.STEP_RUN_FIT_REL * size:
            return [BRepBuilderAPI_MakeEdge(curve).Edge()]
        if len(run) >= 12:  # fit the halves (they share the middle vertex)
            half = len(run) // 2
            return _run_edges(run[: half + 1], False, size) + _run_edges(run[half:], False, size)
    return [
        BRepBuilderAPI_MakeEdge(pnt(a), pnt(b)).Edge()
        for a, b in zip(run[:-1], run[1:], strict=True)
        if np.linalg.norm(np.asarray(b) - np.asarray(a)) > 0
    ]


def _outer_wire(outer: np.ndarray, edge: np.ndarray, size: float, joint=None, hub=0.0):
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeWire
    from scipy.spatial import cKDTree

    n = len(outer)
    _, idx = cKDTree(outer).query(edge)
    first, last = int(idx[0]), int(idx[-1])
    forward = (first + 1) % n == int(idx[1])
    run = edge if forward else edge[::-1]
    start, stop = (first, last) if forward else (last, first)
    # the rest of the outline: from the working edge's end round to its start
    rest = [run[-1]]
    i = (stop + 1) % n
    while i != start:
        rest.append(outer[i])
        i = (i + 1) % n
    rest.append(run[0])
    wire = BRepBuilderAPI_MakeWire()
    wire.Add(BRepBuilderAPI_MakeEdge(fit_working_edge(run, size)).Edge())
    for piece, on_hub in _runs(np.asarray(rest, dtype=float), joint, hub, size):
        for e in _run_edges(piece, on_hub, size):
            wire.Add(e)
    if not wire.IsDone():
        raise RuntimeError("STEP export: the outline does not close into a wire")
    return wire.Wire()


def _solid(part):
    from OCP.BRepBuilderAPI import (
        BRepBuilderAPI_MakeEdge,
        BRepBuilderAPI_MakeFace,
        BRepBuilderAPI_MakeWire,
    )
    from OCP.BRepPrimAPI import BRepPrimAPI_MakePrism
    from OCP.gp import gp_Ax2, gp_Circ, gp_Dir, gp_Pnt, gp_Vec

    outers = [p for p in part.polygons if signed_area(p) > 0]
    if len(outers) != 1:
        raise PartError("segments", f"the part has {len(outers)} separate pieces; expected one")
    outer = outers[0]
    size = float(np.max(np.ptp(outer, axis=0)))
    wire = _outer_wire(outer, part.working_edge, size, part.joint, part.hub_radius)
    face = BRepBuilderAPI_MakeFace(wire, True)
    if part.bore_radius > 0:
        axis = gp_Ax2(gp_Pnt(float(part.joint[0]), float(part.joint[1]), 0.0), gp_Dir(0, 0, 1))
        circle = BRepBuilderAPI_MakeEdge(gp_Circ(axis, part.bore_radius)).Edge()
        hole = BRepBuilderAPI_MakeWire(circle).Wire()
        hole.Reverse()
        face.Add(hole)
    return BRepPrimAPI_MakePrism(face.Face(), gp_Vec(0, 0, part.thickness)).Shape()


def _polygon_solid(part):
    """A plain plate (e.g. the palm): its outline as line segments, extruded."""
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakePolygon
    from OCP.BRepPrimAPI import BRepPrimAPI_MakePrism
    from OCP.gp import gp_Pnt, gp_Vec

    polygon = BRepBuilderAPI_MakePolygon()
    for x, y in part.polygons[0]:
        polygon.Add(gp_Pnt(float(x), float(y), 0.0))
    polygon.Close()
    face = BRepBuilderAPI_MakeFace(polygon.Wire(), True)
    return BRepPrimAPI_MakePrism(face.Face(), gp_Vec(0, 0, part.thickness)).Shape()


def to_step(part, name: str, units: str) -> bytes:
    """The part as STEP AP214 bytes, length unit ``units``."""
    _quiet()
    return _write(_solid(part), name, units)


def to_step_assembly(parts, name: str, units: str) -> bytes:
    """Several parts ((label, Part) pairs: fingers, palm) as one STEP assembly named
    ``name``: one product per part, named by its label (the GLB's node names), each with
    its solid in place."""
    _quiet()
    solids = [
        (label, _solid(part) if len(part.working_edge) >= 4 else _polygon_solid(part))
        for label, part in parts
    ]
    return _write(None, name, units, solids)


def to_step_mesh(vertices: np.ndarray, faces: np.ndarray, name: str, units: str) -> bytes:
    """A closed triangle mesh as one STEP solid (planar faces sewn into a shell): the
    spatial finger, whose surface is already a fine mesh. Slower than a B-rep built from
    curves (about 0.5 ms per triangle), so callers pass a coarser mesh than the STL's."""
    from OCP.BRepBuilderAPI import (
        BRepBuilderAPI_MakeFace,
        BRepBuilderAPI_MakePolygon,
        BRepBuilderAPI_MakeSolid,
        BRepBuilderAPI_Sewing,
    )
    from OCP.gp import gp_Pnt
    from OCP.TopoDS import TopoDS

    _quiet()
    span = float(np.max(np.ptp(vertices, axis=0)))
    sewing = BRepBuilderAPI_Sewing(STEP_FIT_REL * span)
    for a, b, c in faces:
        polygon = BRepBuilderAPI_MakePolygon(
            gp_Pnt(*map(float, vertices[a])),
            gp_Pnt(*map(float, vertices[b])),
            gp_Pnt(*map(float, vertices[c])),
            True,
        )
        sewing.Add(BRepBuilderAPI_MakeFace(polygon.Wire(), True).Face())
    sewing.Perform()
    solid = BRepBuilderAPI_MakeSolid(TopoDS.Shell(sewing.SewedShape())).Solid()
    return _write(solid, name, units)


def _write(shape, name: str, units: str, parts=None) -> bytes:
    """STEP AP214 bytes of ``shape`` as one product named ``name``, or, with ``parts``
    ((label, shape) pairs), of an assembly named ``name`` whose components are one product
    per part named by its label, written through an XCAF document (the names are its
    labels'). The bytes depend on the shapes and names alone: OCCT numbers the assembly's
    occurrences by the files this process has written, here by their order in the file;
    the header's time stamp is the time of writing, or ``SOURCE_DATE_EPOCH``'s where that
    is set (reproducible builds)."""
    from OCP.Interface import Interface_Static
    from OCP.STEPCAFControl import STEPCAFControl_Writer
    from OCP.STEPControl import STEPControl_AsIs
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDataStd import TDataStd_Name
    from OCP.TDocStd import TDocStd_Document
    from OCP.TopLoc import TopLoc_Location
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    document = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
    # the shape's coordinates are in `units`: the document says so (in metres), or the
    # writer takes them for millimetres
    XCAFDoc_DocumentTool.SetLengthUnit_s(document, METRES_PER_UNIT[units])
    tool = XCAFDoc_DocumentTool.ShapeTool_s(document.Main())

    def named(label, text):
        TDataStd_Name.Set_s(label, TCollection_ExtendedString(text))
        return label

    if parts is None:
        named(tool.AddShape(shape, False), name)
    else:
        top = named(tool.NewShape(), name)
        for label, solid in parts:
            part = named(tool.AddShape(solid, False), label)
            named(tool.AddComponent(top, part, TopLoc_Location()), label)
        tool.UpdateAssemblies()
    # the first writer of a process initialises the STEP parameters to their defaults
    # (millimetres): create it before setting them
    writer = STEPCAFControl_Writer()
    Interface_Static.SetCVal_s("write.step.schema", "AP214IS")
    # the shape's coordinates are in `units` already: tell OCP so, or it converts from mm
    Interface_Static.SetCVal_s("xstep.cascade.unit", STEP_UNITS[units])
    Interface_Static.SetCVal_s("write.step.unit", STEP_UNITS[units])
    writer.SetNameMode(True)
    writer.SetColorMode(False)
    writer.SetLayerMode(False)
    if not writer.Transfer(document, STEPControl_AsIs):
        raise RuntimeError("STEP export: OCP could not transfer the shape")
    fd, tmp = tempfile.mkstemp(suffix=".step")
    os.close(fd)
    try:
        if not writer.Write(tmp):
            raise RuntimeError("STEP export: OCP could not write the file")
        with open(tmp, "rb") as fh:
            data = fh.read()
    finally:
        os.unlink(tmp)
    count = iter(range(1, len(parts or ()) + 1))
    data = re.sub(
        rb"NEXT_ASSEMBLY_USAGE_OCCURRENCE\('\d+'",
        lambda m: b"NEXT_ASSEMBLY_USAGE_OCCURRENCE('%d'" % next(count),
        data,
    )
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch:
        stamp = time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(int(epoch))).encode()
        named_file = re.compile(rb"(FILE_NAME\('[^']*',')[^']*'")
        data = named_file.sub(lambda m: m[1] + stamp + b"'", data, count=1)
    return data


def read_step_shape(data: bytes, units: str = "mm"):
    """STEP bytes read back with OCP's reader, its coordinates in ``units``."""
    from OCP.Interface import Interface_Static
    from OCP.STEPControl import STEPControl_Reader

    _quiet()
    # the first reader of a process initialises the STEP parameters to their defaults
    # (millimetres): create it before setting the unit, or an inch file reads as mm
    reader = STEPControl_Reader()
    Interface_Static.SetCVal_s("xstep.cascade.unit", STEP_UNITS[units])
    fd, tmp = tempfile.mkstemp(suffix=".step")
    with os.fdopen(fd, "wb") as fh:
        fh.write(data)
    try:
        reader.ReadFile(tmp)
        reader.TransferRoots()
        return reader.OneShape()
    finally:
        os.unlink(tmp)


def step_solids(data: bytes, units: str = "mm"):
    """Read STEP bytes back with OCP: (solids, volume in ``units``^3, valid)."""
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

    shape = read_step_shape(data, units)
    explorer = TopExp_Explorer(shape, TopAbs_SOLID)
    solids = 0
    while explorer.More():
        solids += 1
        explorer.Next()
    return solids, _tessellated_volume(shape), BRepCheck_Analyzer(shape).IsValid()


def _tessellated_volume(shape) -> float:
    """The solid's volume from OCP's own tessellation of it (``STEP_VOLUME_DEFLECTION_REL``),
    read with trimesh: OCP's volume integration (BRepGProp) drifts by percents on planar
    faces bounded by long B-spline edges, its tessellation does not."""
    from OCP.Bnd import Bnd_Box
    from OCP.BRepBndLib import BRepBndLib

    box = Bnd_Box()
    BRepBndLib.Add_s(shape, box)
    lo, hi = box.CornerMin(), box.CornerMax()
    size = max(hi.X() - lo.X(), hi.Y() - lo.Y(), hi.Z() - lo.Z())
    return float(step_tessellation(shape, tol.STEP_VOLUME_DEFLECTION_REL * size).volume)


def step_tessellation(shape, deflection: float):
    """OCP's own tessellation of a B-rep (within ``deflection`` of its faces, in its
    units), read as a trimesh: its nodes lie on the faces."""
    import trimesh
    from OCP.BRepMesh import BRepMesh_IncrementalMesh
    from OCP.StlAPI import StlAPI_Writer

    BRepMesh_IncrementalMesh(shape, deflection, False, 0.1, True)
    fd, tmp = tempfile.mkstemp(suffix=".stl")
    os.close(fd)
    try:
        StlAPI_Writer().Write(shape, tmp)
        return trimesh.load(tmp, file_type="stl")
    finally:
        os.unlink(tmp)
