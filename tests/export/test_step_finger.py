"""The hand finger's STEP is a B-rep whose working face is the fitted spline itself: read
back with OCP, one valid solid without self-intersections, the STL's volume, and every
sampled point of the design file's spline on its working face."""

import json

import numpy as np
import pytest
import trimesh

from shapecli.export.step import step_solids
from shapecli.export.step_finger import self_intersections
from shapecli.geometry.surface import HeightSurface


def _read(data: bytes):
    import os
    import tempfile

    from OCP.STEPControl import STEPControl_Reader

    fd, path = tempfile.mkstemp(suffix=".step")
    with os.fdopen(fd, "wb") as fh:
        fh.write(data)
    try:
        reader = STEPControl_Reader()
        reader.ReadFile(path)
        reader.TransferRoots()
        return reader.OneShape()
    finally:
        os.unlink(path)


def _bspline_faces(shape):
    from OCP.BRep import BRep_Tool
    from OCP.GeomAbs import GeomAbs_BSplineSurface
    from OCP.GeomAdaptor import GeomAdaptor_Surface
    from OCP.TopAbs import TopAbs_FACE
    from OCP.TopExp import TopExp_Explorer
    from OCP.TopoDS import TopoDS

    out, count = [], 0
    explorer = TopExp_Explorer(shape, TopAbs_FACE)
    while explorer.More():
        count += 1
        face = TopoDS.Face(explorer.Current())
        surface = BRep_Tool.Surface_s(face)
        if GeomAdaptor_Surface(surface).GetType() == GeomAbs_BSplineSurface:
            out.append(GeomAdaptor_Surface(surface).BSpline())
        explorer.Next()
    return out, count


@pytest.mark.slow  # needs the MLab Hand synthesised
def test_the_finger_step_carries_the_fitted_spline(shipped):
    from OCP.GeomAPI import GeomAPI_ProjectPointOnSurf
    from OCP.gp import gp_Pnt

    folder, _ = shipped.synth("mlab_hand.resolved")
    design = json.loads((folder / "design.json").read_text())
    data = (folder / "mlab-hand.step").read_bytes()
    assert len(data) < 2_000_000
    solids, volume, valid = step_solids(data, "in")
    stl = trimesh.load(folder / "mlab-hand.stl")  # in millimetres
    assert solids == 1 and valid
    # the B-rep is built from the mesh's grid: 8e-5 apart (the read-back's tessellation);
    # the STL is in millimetres
    assert volume * 25.4**3 == pytest.approx(stl.volume, rel=1e-3)
    shape = _read(data)
    assert self_intersections(shape) == 0
    splines, faces = _bspline_faces(shape)
    assert faces < 400  # a B-rep, not the mesh's thousands of triangles
    surface = HeightSurface.from_dict(design["surface"])
    ny, nz = surface.coefficients.shape
    (working,) = [s for s in splines if (s.NbUPoles(), s.NbVPoles()) == (ny, nz)]
    assert (working.UDegree(), working.VDegree()) == (3, 3)
    rng = np.random.default_rng(7)
    y0, y1, z0, z1 = surface.outline
    z = rng.uniform(z0, z1, 1200)
    y = 0.5 * (y0 + y1) + rng.uniform(-1, 1, 1200) * surface.half_width(z)
    points = surface.point(y, z)
    far = max(
        GeomAPI_ProjectPointOnSurf(gp_Pnt(*map(float, p)), working).LowerDistance() for p in points
    )
    assert far <= 1e-6


@pytest.mark.slow  # needs a spatial design synthesised
def test_a_finger_whose_brep_fails_is_written_as_its_sewn_mesh(shipped, monkeypatch):
    """Where the B-rep fails its checks the finger is still one valid solid: its mesh's
    triangles sewn, the STL's volume, no B-spline surface."""
    from shapecli.export import step_finger
    from shapecli.geometry.finger_solid import finger_solid, to_trimesh

    folder, _ = shipped.synth("spatial_revolute_example")
    design = json.loads((folder / "design.json").read_text())
    monkeypatch.setattr(step_finger, "finger_brep", lambda design: None)
    monkeypatch.setattr("shapecli.tolerances.FINGER_MESH_GRID", (9, 41))  # sewn in ~2 s
    data = step_finger.to_step_finger(design)
    assert b"B_SPLINE_SURFACE_WITH_KNOTS" not in data
    solids, volume, valid = step_solids(data, design["units"])
    surface = HeightSurface.from_dict(design["surface"])
    mesh = to_trimesh(finger_solid(surface, design["mechanism"], design["hand"]["part"], (9, 41)))
    assert solids == 1 and valid and volume == pytest.approx(mesh.volume, rel=1e-6)


@pytest.mark.slow  # needs the MLab Hand synthesised
def test_a_back_that_strays_from_its_target_is_refused(shipped):
    """The back passes through the mesh's back vertices and is checked against the mesh's
    back at its cells' centres: the shipped finger's keeps within a small share of the
    local thickness; the same spline with one interior pole pushed forward by three
    thicknesses is far outside the limit (the slab's front and back could then meet), so
    finger_brep would fall back to the mesh."""
    from shapecli import tolerances as tol
    from shapecli.export import step_finger as sf

    folder, _ = shipped.synth("mlab_hand.resolved")
    design = json.loads((folder / "design.json").read_text())
    surface = HeightSurface.from_dict(design["surface"])
    thickness = float(design["hand"]["part"]["thickness"])
    _, breaks = sf._outline(surface)
    mesh = sf.mesh_grid(surface, thickness)
    captured = {}
    real = sf._fit_share

    def keep(spline, mesh):
        captured.update(spline=spline)
        return real(spline, mesh)

    sf._fit_share = keep
    try:
        _, _, share = sf._back(mesh, breaks)
    finally:
        sf._fit_share = real
    assert share < 0.1 * tol.STEP_BACK_FIT_SHARE  # 0.017 of the thickness at the knuckle
    poles, ts, tz = captured["spline"]
    bent = poles.copy()
    i, j = poles.shape[0] // 2, poles.shape[1] // 2
    bent[i, j, 0] -= 3.0 * thickness  # towards the working side (-x)
    assert real((bent, ts, tz), mesh) > tol.STEP_BACK_FIT_SHARE


@pytest.mark.slow
def test_finger_step_reimports_as_one_solid_with_the_stl_volume(mlab_synth):
    import trimesh

    from shapecli.export.step import step_solids

    out, _ = mlab_synth
    solids, volume, valid = step_solids((out / "mlab-hand.step").read_bytes(), "in")
    assert solids == 1 and valid
    stl_mm = trimesh.load(out / "mlab-hand.stl").volume  # STL in millimetres
    assert volume * 25.4**3 == pytest.approx(stl_mm, rel=1e-2)
