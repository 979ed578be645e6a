"""A hand design's file (design/hand.py): the surface rebuilt from design.json alone
holds the strips, the bridges and the mesh."""

from __future__ import annotations

import json

import numpy as np
import pytest


@pytest.mark.slow
def test_surface_from_the_file_holds_every_strip_sample(mlab_synth):
    """Rebuild F(y, z) from design.json alone and re-measure the strips against it."""
    from shapecli.geometry.surface import HeightSurface

    out, _ = mlab_synth
    design = json.loads((out / "design.json").read_text())
    s = design["surface"]
    surface = HeightSurface(
        np.asarray(s["knots_y"]),
        np.asarray(s["knots_z"]),
        np.asarray(s["coefficients"]),
        tuple(s["outline"]),
        None if s["taper"] is None else tuple(s["taper"]),
    )
    for fam in design["families"]:
        shape = np.array([x["shape_point"] for x in fam["samples"]])
        x = surface.point(shape[:, 1], shape[:, 2])[:, 0]
        assert np.max(np.abs(x - shape[:, 0])) <= 0.01
    verts = np.asarray(s["vertices"])
    assert np.allclose(surface.point(verts[:, 1], verts[:, 2]), verts, atol=1e-12)
    # the mesh keeps to the tapered outline: 0.8 in wide at the base, 0.4 in at the tip
    assert np.all(surface.inside(verts[:, 1], verts[:, 2], slack=1e-12))
    top = verts[:, 2] >= verts[:, 2].max() - 1e-12
    assert np.ptp(verts[top, 1]) == pytest.approx(0.4)
    assert np.ptp(verts[verts[:, 2] <= verts[:, 2].min() + 1e-12, 1]) == pytest.approx(0.8)
    # the bridges between the grasps are in the file and the surface follows them too
    names = [b["name"] for b in design["bridges"]]
    assert names == ["lead -> enveloping", "enveloping -> cylinders", "cylinders -> fingertip"]
    for bridge in design["bridges"]:
        bp = np.asarray(bridge["points"])
        assert np.max(np.abs(surface.point(bp[:, 1], bp[:, 2])[:, 0] - bp[:, 0])) <= 1e-3
    assert np.asarray(s["faces"]).max() < len(verts)
