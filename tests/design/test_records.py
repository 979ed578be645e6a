"""A design file's outline objects read into records: each first-contact row's outline."""

import numpy as np

from shapecli.design.file import as_design_file
from shapecli.geometry.polygon import centroid


def test_an_outline_objects_contact_record_has_its_vertices_and_centroid(shipped):
    """outline_gripper's checks: every row's record carries its target object's vertices
    (the file's, exactly) and their centroid as its centre; no radius (not a disk)."""
    data = shipped.outcome("outline_gripper.resolved").design_dict
    design = as_design_file(data)
    rows = [o for t in data["targets"] for o in t["objects"]]
    assert len(design.contacts) == len(rows)
    for record, row in zip(design.contacts, rows, strict=True):
        assert record.kind == "outline" and record.radius is None
        assert np.array_equal(record.vertices, np.asarray(row["vertices"], dtype=float))
        assert np.array_equal(record.center, centroid(record.vertices))


def test_a_disk_objects_contact_record_has_no_vertices(shipped):
    design = as_design_file(shipped.outcome("scale_invariant_gripper").design_dict)
    assert all(c.kind == "disk" and c.vertices is None for c in design.contacts)
