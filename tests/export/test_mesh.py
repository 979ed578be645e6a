"""The mesh exports (export/mesh.py), read back by trimesh: the plate's analytic volume, STL
and 3MF the same watertight solid, the STL's working edge."""

import io

import numpy as np
import pytest
import trimesh

from shapecli.config import PartModel, spec_of
from shapecli.export import export_bytes, part_for_design


def test_plate_volume_matches_the_analytic_volume(design_of):
    """A straight chamfer of length L, plate width w, thickness h, no flange: V = L w h."""
    _, design = design_of("prismatic_jaw")
    part_model = spec_of(PartModel(thickness=10, back_offset=5, flange_length=0))
    part, _ = part_for_design(design, part_model)
    edge = np.asarray(design["profile"]["points"])
    length = np.linalg.norm(edge[-1] - edge[0])
    mesh = trimesh.load(io.BytesIO(export_bytes(part, "stl", "jaw", "mm")), file_type="stl")
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    assert abs(mesh.volume - length * 5 * 10) <= 1e-3 * length * 5 * 10


@pytest.mark.parametrize("name", ["climbing_cam", "scale_invariant_finger", "prismatic_jaw"])
def test_stl_and_3mf_are_the_same_watertight_solid(name, design_of):
    task, design = design_of(name)
    part, _ = part_for_design(design, task.export.part)
    stl = trimesh.load(io.BytesIO(export_bytes(part, "stl", name, "mm")), file_type="stl")
    three = trimesh.load(io.BytesIO(export_bytes(part, "3mf", name, "mm")), file_type="3mf")
    three = three.to_geometry() if hasattr(three, "to_geometry") else three.dump(concatenate=True)
    assert stl.is_watertight and stl.is_winding_consistent
    # STL stores float32 vertices (7 significant digits)
    assert stl.volume == pytest.approx(part.area * part.thickness, rel=1e-6)
    assert three.volume == pytest.approx(stl.volume, rel=1e-6)


def test_stl_carries_the_working_edge(design_of):
    task, design = design_of("climbing_cam")
    part, _ = part_for_design(design, task.export.part)
    mesh = trimesh.load(io.BytesIO(export_bytes(part, "stl", "cam", "mm")), file_type="stl")
    from scipy.spatial import cKDTree

    bottom = mesh.vertices[np.abs(mesh.vertices[:, 2]) < 1e-9][:, :2]
    d, _ = cKDTree(bottom).query(np.asarray(design["profile"]["points"]))
    size = float(np.max(np.ptp(mesh.vertices, axis=0)))
    assert d.max() <= 1e-4 * size
