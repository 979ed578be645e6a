"""STEP (AP214) of a planar part as a B-rep solid, written with OCP (cadquery-ocp-novtk).

The plate's outline becomes a planar face: the working edge is one B-spline curve fitted
through the profile points (``GeomAPI_PointsToBSpline``, C2, within ``STEP_FIT_REL`` of the
part's size), the rest of the outline straight edges, the bore a true circle. The face is
extruded by the part's thickness. The STEP file's length unit is the part's (mm or in).
"""

from __future__ import annotations

import os
import tempfile

import numpy as np

from shapecli import tolerances as tol
from shapecli.geometry.part import PartError, signed_area

__all__ = [
    "to_step",
    "to_step_assembly",
    "to_step_mesh",
    "STEP_FIT_REL",
    "fit_working_edge",
    "step_solids",
]

STEP_FIT_REL = tol.STEP_FIT_REL
STEP_UNITS = {"mm": "MM", "in": "INCH"}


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


def _outer_wire(outer: np.ndarray, edge: np.ndarray, size: float):
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeWire
    from OCP.gp import gp_Pnt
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
    for a, b in zip(rest[:-1], rest[1:], strict=True):
        if np.linalg.norm(np.asarray(b) - np.asarray(a)) > 0:
            wire.Add(
                BRepBuilderAPI_MakeEdge(
                    gp_Pnt(float(a[0]), float(a[1]), 0.0), gp_Pnt(float(b[0]), float(b[1]), 0.0)
                ).Edge()
            )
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
    face = BRepBuilderAPI_MakeFace(_outer_wire(outer, part.working_edge, size), True)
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
    """Several parts ((name, Part) pairs: fingers, palm) as one STEP compound of solids."""
    from OCP.BRep import BRep_Builder
    from OCP.TopoDS import TopoDS_Compound

    _quiet()
    builder = BRep_Builder()
    compound = TopoDS_Compound()
    builder.MakeCompound(compound)
    for _, part in parts:
        solid = _solid(part) if len(part.working_edge) >= 4 else _polygon_solid(part)
        builder.Add(compound, solid)
    return _write(compound, name, units)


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


def _write(shape, name: str, units: str) -> bytes:
    from OCP.Interface import Interface_Static
    from OCP.STEPControl import STEPControl_AsIs, STEPControl_Writer

    writer = STEPControl_Writer()
    Interface_Static.SetCVal_s("write.step.schema", "AP214IS")
    # the shape's coordinates are in `units` already: tell OCP so, or it converts from mm
    Interface_Static.SetCVal_s("xstep.cascade.unit", STEP_UNITS[units])
    Interface_Static.SetCVal_s("write.step.unit", STEP_UNITS[units])
    Interface_Static.SetCVal_s("write.step.product.name", name)
    writer.Transfer(shape, STEPControl_AsIs)
    fd, tmp = tempfile.mkstemp(suffix=".step")
    os.close(fd)
    try:
        if not writer.Write(tmp):
            raise RuntimeError("STEP export: OCP could not write the file")
        with open(tmp, "rb") as fh:
            return fh.read()
    finally:
        os.unlink(tmp)


def step_solids(data: bytes, units: str = "mm"):
    """Read STEP bytes back with OCP: (solids, volume in ``units``^3, valid)."""
    from OCP.BRepCheck import BRepCheck_Analyzer
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps
    from OCP.Interface import Interface_Static
    from OCP.STEPControl import STEPControl_Reader
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.TopExp import TopExp_Explorer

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
        shape = reader.OneShape()
    finally:
        os.unlink(tmp)
    explorer = TopExp_Explorer(shape, TopAbs_SOLID)
    solids = 0
    while explorer.More():
        solids += 1
        explorer.Next()
    props = GProp_GProps()
    # explicit eps: the default is ~0.5% off (issue "Exports", known pitfalls)
    BRepGProp.VolumeProperties_s(shape, props, tol.STEP_VOLUME_EPS)
    return solids, props.Mass(), BRepCheck_Analyzer(shape).IsValid()
