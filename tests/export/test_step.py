"""A part's STEP and its STL are the same part: every STL vertex lies within 0.05 mm of the
STEP's faces and every point of the STEP's tessellation within 0.05 mm of the STL's
triangles, for the MLab hand's finger (its STL is what the first-contact and clearance
checks use) and for planar parts (the climbing cam, the scale-invariant gripper's finger
and its assembly). The gripper's assembly STEP names its products as the GLB names its
nodes, under an assembly named for the design, and its bytes do not depend on what the
process wrote before. A planar part's STEP (export/step.py) is one valid solid with the
STL's volume, its working edge the profile, in inches with an inch unit."""

import io
import os
import tempfile

import numpy as np
import pytest
import trimesh

from shapecli.export import export_bytes, part_for_design

pytest.importorskip("OCP")

from shapecli.export import export_files  # noqa: E402
from shapecli.export.step import read_step_shape, step_tessellation  # noqa: E402

# the bar, and the deflection of the STEP's tessellation (mm): its nodes lie on the STEP's
# faces, its triangles within the deflection of them, so a distance to the tessellation
# plus the deflection bounds the distance to the faces
BAR_MM = 0.05
DEFLECTION_MM = 0.005
MM = {"mm": 1.0, "in": 1.0 / 25.4}  # a millimetre in the part's units


def _read(data: bytes, units: str):
    return read_step_shape(data, units)


def _point_triangle(p, a, b, c):
    """Each point's distance to its triangle (all (n, 3)): to the plane where the point's
    foot falls inside, else to the nearest edge (degenerate triangles by their edges)."""

    def segment(a, b):
        ab = b - a
        length2 = np.einsum("ij,ij->i", ab, ab)
        t = np.einsum("ij,ij->i", p - a, ab) / np.where(length2 > 0, length2, 1.0)
        return np.linalg.norm(p - a - np.clip(t, 0.0, 1.0)[:, None] * ab, axis=1)

    n = np.cross(b - a, c - a)
    norm = np.linalg.norm(n, axis=1)
    inside = norm > 0
    for u, v in ((a, b), (b, c), (c, a)):
        inside &= np.einsum("ij,ij->i", np.cross(v - u, p - u), n) >= 0
    plane = np.abs(np.einsum("ij,ij->i", p - a, n)) / np.where(norm > 0, norm, 1.0)
    edges = np.minimum(np.minimum(segment(a, b), segment(b, c)), segment(c, a))
    return np.where(inside, plane, edges)


def _distances(points, mesh, exact_above: float, samples: int = 400_000, near: int = 12):
    """Each point's distance to the mesh's triangles, or an upper bound on it below
    ``exact_above``: the least distance to the triangles owning the point's ``near``
    nearest of about ``samples`` points spread over the triangles (on each, rows from the
    vertex opposite its shortest edge to that edge, no farther apart than the spacing the
    count allows, so a sliver gets few), and, for the points whose bound is above
    ``exact_above``, the least distance to every triangle."""
    from scipy.spatial import cKDTree

    tri = np.asarray(mesh.vertices, dtype=float)[np.asarray(mesh.faces)]
    edges = np.linalg.norm(tri[:, [2, 0, 1]] - tri[:, [1, 2, 0]], axis=-1)  # opposite each
    order = (np.argmin(edges, axis=1)[:, None] + np.arange(3)) % 3
    tri = np.take_along_axis(tri, order[:, :, None], axis=1)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    spacing = np.sqrt(2.0 * mesh.area / samples)
    along = np.ceil(
        np.maximum(np.linalg.norm(b - a, axis=1), np.linalg.norm(c - a, axis=1)) / spacing
    )
    across = np.ceil(np.linalg.norm(c - b, axis=1) / spacing)
    along, across = np.maximum(along, 1).astype(int), np.maximum(across, 1).astype(int)
    counts = (along + 1) * (across + 1)
    owner = np.repeat(np.arange(len(tri)), counts)
    k = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    t = (k // (across[owner] + 1)) / along[owner]
    w = (k % (across[owner] + 1)) / across[owner]
    spread = a[owner] + t[:, None] * (b[owner] - a[owner] + w[:, None] * (c[owner] - b[owner]))
    _, nearest = cKDTree(spread).query(points, near)
    best = np.full(len(points), np.inf)
    for j in range(near):
        t = tri[owner[nearest[:, j]]]
        best = np.minimum(best, _point_triangle(points, t[:, 0], t[:, 1], t[:, 2]))
    loose = np.flatnonzero(best > exact_above)
    for chunk in np.array_split(loose, max(1, len(loose) * len(tri) // 2_000_000)):
        p = np.repeat(points[chunk], len(tri), axis=0)
        t = np.tile(tri, (len(chunk), 1, 1))
        d = _point_triangle(p, t[:, 0], t[:, 1], t[:, 2]).reshape(len(chunk), len(tri))
        best[chunk] = d.min(axis=1)
    return best


def _agreement(step: bytes, stl: bytes, units: str):
    """(max over the STL's vertices of their distance to the STEP's faces, max over the
    STEP's tessellation nodes of their distance to the STL's triangles), in mm. The STEP is
    in ``units``, the STL in millimetres (the exports' default)."""
    mesh = trimesh.load(io.BytesIO(stl), file_type="stl")
    mesh.apply_scale(MM[units])
    faces = step_tessellation(_read(step, units), DEFLECTION_MM * MM[units])
    exact = 0.8 * BAR_MM * MM[units]  # bounds below this pass as they are
    to_step = _distances(np.asarray(mesh.vertices, dtype=float), faces, exact) / MM[units]
    to_stl = _distances(np.asarray(faces.vertices, dtype=float), mesh, exact) / MM[units]
    return float(to_step.max()) + DEFLECTION_MM, float(to_stl.max())


@pytest.mark.slow  # needs an exported design (a hand's takes seconds)
def test_the_hand_finger_step_is_its_stl(shipped):
    """The MLab finger (inches) as synth writes it: the B-rep is built from the mesh's
    grid, offsets and hull, so only the mesh's chords part them (0.045 mm, across the
    crown)."""
    folder, _ = shipped.synth("mlab_hand.resolved")
    step, stl = ((folder / f"mlab-hand.{ext}").read_bytes() for ext in ("step", "stl"))
    to_step, to_stl = _agreement(step, stl, "in")
    assert to_step <= BAR_MM and to_stl <= BAR_MM


def _planar_files(shipped, name: str) -> dict:
    return export_files(
        shipped.outcome(name).design_dict, shipped.task(name).export.part, ("stl", "step")
    )


@pytest.mark.slow  # needs an exported design (a hand's takes seconds)
@pytest.mark.parametrize(
    ("task", "part"),
    [
        ("climbing_cam", "climbing-cam"),
        ("scale_invariant_gripper", "scale-invariant-gripper"),
        ("scale_invariant_gripper", "scale-invariant-gripper-assembly"),
    ],
)
def test_a_planar_step_is_its_stl(shipped, task, part):
    """The plate's outline as B-splines and the hub's and bore's true arcs against the
    STL's polygons (128 segments a circle: 3e-4 of a radius)."""
    files = _planar_files(shipped, task)
    to_step, to_stl = _agreement(files[f"{part}.step"], files[f"{part}.stl"], "mm")
    assert to_step <= BAR_MM and to_stl <= BAR_MM


def _name(label):
    from OCP.TDataStd import TDataStd_Name

    attribute = TDataStd_Name()
    assert label.FindAttribute(TDataStd_Name.GetID_s(), attribute)
    return attribute.Get().ToExtString()


@pytest.mark.slow  # needs an exported design (a hand's takes seconds)
def test_the_assembly_step_names_its_parts_as_the_glb_does(shipped):
    """Read back with OCCT's XCAF reader (as a CAD tool's tree shows it): one assembly named
    for the design holding finger-0, finger-1 and palm, each a solid; the single part's
    product is the design's name."""
    from OCP.collections import Sequence_TDF_Label
    from OCP.STEPCAFControl import STEPCAFControl_Reader
    from OCP.TCollection import TCollection_ExtendedString
    from OCP.TDF import TDF_Label
    from OCP.TDocStd import TDocStd_Document
    from OCP.TopAbs import TopAbs_SOLID
    from OCP.XCAFDoc import XCAFDoc_DocumentTool

    files = _planar_files(shipped, "scale_invariant_gripper")
    name = "scale-invariant-gripper"
    assert b"PRODUCT('scale-invariant-gripper','scale-invariant-gripper'" in files[f"{name}.step"]
    fd, path = tempfile.mkstemp(suffix=".step")
    with os.fdopen(fd, "wb") as fh:
        fh.write(files[f"{name}-assembly.step"])
    document = TDocStd_Document(TCollection_ExtendedString("MDTV-XCAF"))
    reader = STEPCAFControl_Reader()
    reader.SetNameMode(True)
    try:
        reader.ReadFile(path)
        assert reader.Transfer(document)
    finally:
        os.unlink(path)
    tool = XCAFDoc_DocumentTool.ShapeTool_s(document.Main())
    free = Sequence_TDF_Label()
    tool.GetFreeShapes(free)
    assert free.Length() == 1
    top = free.Value(1)
    assert tool.IsAssembly_s(top) and _name(top) == name
    components = Sequence_TDF_Label()
    tool.GetComponents_s(top, components, False)
    names = []
    for k in range(1, components.Length() + 1):
        component, part = components.Value(k), TDF_Label()
        assert tool.GetReferredShape_s(component, part)
        assert tool.GetShape_s(part).ShapeType() == TopAbs_SOLID
        names.append((_name(component), _name(part)))
    assert names == [(n, n) for n in ("finger-0", "finger-1", "palm")]


@pytest.mark.slow  # needs an exported design (a hand's takes seconds)
def test_step_bytes_depend_on_the_part_alone(shipped, monkeypatch):
    """Written twice in one process (OCCT numbers an assembly's occurrences by the files the
    process wrote) the assembly's bytes are the same; with SOURCE_DATE_EPOCH set, the
    header's time stamp too."""
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    first, second = (_planar_files(shipped, "scale_invariant_gripper") for _ in range(2))
    assert first == second
    assembly = first["scale-invariant-gripper-assembly.step"]
    assert b"'2023-11-14T22:13:20'" in assembly
    assert b"NEXT_ASSEMBLY_USAGE_OCCURRENCE('1','finger-0'" in assembly


@pytest.mark.parametrize("name", ["climbing_cam", "scale_invariant_finger", "prismatic_jaw"])
def test_step_is_one_valid_solid_with_the_stl_volume(name, design_of):
    from shapecli.export.step import step_solids

    task, design = design_of(name)
    part, units = part_for_design(design, task.export.part)
    solids, volume, valid = step_solids(export_bytes(part, "step", name, units))
    stl = trimesh.load(io.BytesIO(export_bytes(part, "stl", name, units)), file_type="stl")
    assert solids == 1 and valid
    assert abs(volume - stl.volume) <= 5e-3 * stl.volume


def test_step_working_edge_is_the_profile(design_of):
    from OCP.GeomAPI import GeomAPI_ProjectPointOnCurve
    from OCP.gp import gp_Pnt

    from shapecli.export.step import fit_working_edge

    _, design = design_of("climbing_cam")
    points = np.asarray(design["profile"]["points"])
    size = float(np.max(np.ptp(points, axis=0)))
    curve = fit_working_edge(points, size)
    far = max(
        GeomAPI_ProjectPointOnCurve(gp_Pnt(x, y, 0.0), curve).LowerDistance() for x, y in points
    )
    assert far <= 1e-4 * size


def test_step_in_inches_has_an_inch_length_unit(design_of):
    from shapecli.export.step import step_solids

    task, design = design_of("climbing_cam")
    part_in, units = part_for_design(design, task.export.part, "in")
    data = export_bytes(part_in, "step", "cam", units)
    assert b"CONVERSION_BASED_UNIT('INCH'" in data
    solids, volume, valid = step_solids(data, "in")
    assert solids == 1 and valid
    assert volume == pytest.approx(part_in.area * part_in.thickness, rel=5e-3)
