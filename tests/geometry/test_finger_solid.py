"""The finger slab's back (geometry/finger_solid.py: back_offsets): under the convex radius's
share, changing along the finger by at most FINGER_OFFSET_SLOPE (a bumpy surface's back
does not spike towards its front), and never folding onto itself."""

import json

import numpy as np
import pytest

from shapecli import tolerances as tol
from shapecli.geometry.finger_solid import back_offsets
from shapecli.geometry.surface import HeightSurface


def _share_limit(surface, front, thickness):
    """The per-section limit alone: thickness, at most the share of the convex radius."""
    y, z = front[..., 1], front[..., 2]
    fy, fz = surface._eval(y, z, dy=1), surface._eval(y, z, dz=1)
    across = surface._eval(y, z, dy=2) / (1.0 + fy**2) ** 1.5
    along = surface._eval(y, z, dz=2) / (1.0 + fz**2) ** 1.5
    convex = np.max(np.maximum(across, along), axis=0)
    return np.minimum(thickness, tol.FINGER_OFFSET_SHARE / np.maximum(convex, 1e-300))


@pytest.mark.slow
def test_the_back_thickness_changes_gently_and_stays_under_the_share(shipped):
    for name, grid in (("spatial_contacts_example", (17, 401)), ("mlab_hand.resolved", (17, 401))):
        folder, _ = shipped.synth(name)
        design = json.loads((folder / "design.json").read_text())
        surface = HeightSurface.from_dict(design["surface"])
        thickness = design["hand"]["part"]["thickness"]
        front, _ = surface.grid(*grid)
        b = back_offsets(surface, front, thickness)
        assert np.all(b == b[:1])  # one thickness per cross-section
        z, b, limit = front[0, :, 2], b[0], _share_limit(surface, front, thickness)
        assert np.all(b <= limit) and b.min() > 0
        assert np.max(np.abs(np.diff(b) / np.diff(z))) <= tol.FINGER_OFFSET_SLOPE * (1 + 1e-9)
        # the largest such thickness: it touches the limit at its deepest dip
        assert b[np.argmin(limit)] == limit.min()
        if name == "spatial_contacts_example":  # the bumpy surface: the share alone spikes
            assert np.max(np.abs(np.diff(limit) / np.diff(z))) > 5 * tol.FINGER_OFFSET_SLOPE


@pytest.mark.slow
def test_the_mlab_mesh_back_is_the_share_limit_but_round_its_knuckle(shipped):
    """On the MLab finger's mesh grid the back is the share limit itself but where the
    limit dips steeply (the knuckle, sharply convex), and nowhere thinner than it must be:
    each section's thickness, a hair thicker, would break the share or the slope limit."""
    folder, _ = shipped.synth("mlab_hand.resolved")
    design = json.loads((folder / "design.json").read_text())
    surface = HeightSurface.from_dict(design["surface"])
    front, _ = surface.grid(*tol.FINGER_MESH_GRID)
    thickness = design["hand"]["part"]["thickness"]
    back, limit = (
        back_offsets(surface, front, thickness)[0],
        _share_limit(surface, front, thickness),
    )
    z = front[0, :, 2]
    assert np.mean(back == limit) >= 0.9
    thinned = np.flatnonzero(back < limit)
    assert np.all(np.abs(z[thinned] - z[np.argmin(limit)]) <= 0.1)  # round the dip only
    eps = 1e-9
    for i in thinned:  # a thicker section would change faster than the slope limit allows
        steps = [abs(back[i] + eps - back[j]) / abs(z[i] - z[j]) for j in (i - 1, i + 1)]
        assert max(steps) > tol.FINGER_OFFSET_SLOPE


@pytest.mark.slow
def test_the_finger_back_never_folds_onto_itself(mlab_synth):
    """The slab's back (shapecli.geometry.finger_solid.back_offsets): behind every cross-section
    by at most 0.8 of the surface's smallest convex radius there, so no grid cell of the
    back turns over (its neighbours keep their order across and along the finger); the
    plain 0.2 in offset would fold across the crown (radius 0.173 in; along the finger the
    shipped knuckle's bend is now wider than 0.2 in)."""
    from shapecli import tolerances as tol
    from shapecli.geometry.finger_solid import back_offsets
    from shapecli.geometry.surface import HeightSurface

    out, _ = mlab_synth
    s = json.loads((out / "design.json").read_text())["surface"]
    surface = HeightSurface(
        np.asarray(s["knots_y"]),
        np.asarray(s["knots_z"]),
        np.asarray(s["coefficients"]),
        tuple(s["outline"]),
        tuple(s["taper"]),
    )

    def folds(front, back):
        across = np.sum(np.diff(front, axis=0) * np.diff(back, axis=0), -1) <= 0
        along = np.sum(np.diff(front, axis=1) * np.diff(back, axis=1), -1) <= 0
        return int(across.sum()), int(along.sum())

    for grid in (tol.FINGER_MESH_GRID, (41, 801)):
        front, normals = surface.grid(*grid)
        t = back_offsets(surface, front, 0.2)
        assert folds(front, front - t[..., None] * normals) == (0, 0)
        assert 0.04 <= t.min() and t.max() <= 0.2  # at the knuckle: 0.8 x its radius
        plain_across, _ = folds(front, front - 0.2 * normals)
        assert plain_across > 0
