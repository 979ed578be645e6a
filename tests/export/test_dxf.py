"""The DXF export (export/dxf.py), read back by ezdxf: layers, units, the profile."""

import io

import numpy as np

from shapecli.export import export_bytes, part_for_design


def test_dxf_reads_back_with_layers_units_and_the_profile(design_of):
    import ezdxf

    task, design = design_of("climbing_cam")
    part, _ = part_for_design(design, task.export.part)
    doc = ezdxf.read(io.StringIO(export_bytes(part, "dxf", "climbing-cam", "mm").decode()))
    assert doc.header["$INSUNITS"] == 4
    assert {"OUTLINE", "WORKING_EDGE", "JOINT"} <= {layer.dxf.name for layer in doc.layers}
    msp = doc.modelspace()
    edges = msp.query('LWPOLYLINE[layer=="WORKING_EDGE"]')
    pts = np.array([p[:2] for p in edges[0].get_points()])
    assert np.max(np.abs(pts - np.asarray(design["profile"]["points"]))) <= 1e-9
    assert len(msp.query('LWPOLYLINE[layer=="OUTLINE"]')) == len(part.polygons)
