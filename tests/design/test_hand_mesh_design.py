"""A hand finger designed for a user's mesh against the same finger designed for the
analytic objects it tessellates: an icosphere of subdivision 4 gives the sphere's finger
(the working surface within 1e-3 in) and the same first-contact verdicts; the design file
alone re-runs the mesh's check. (The designs: conftest's ``mesh_hands``, shared with the
physics check's tests.)"""

import numpy as np
import pytest

from shapecli.design.file import design_file_of
from shapecli.design.part import design_mechanism_of
from shapecli.design.recheck import check_hand_design_file


@pytest.mark.slow
def test_an_icosphere_gives_the_spheres_finger(mesh_hands):
    sphere, mesh = design_file_of(mesh_hands("sphere")), design_file_of(mesh_hands("ico"))
    a, b = sphere.surface, mesh.surface
    top = min(a.outline[3], b.outline[3])
    y, z = np.meshgrid(np.linspace(-0.4, 0.4, 41), np.linspace(a.outline[2], top, 301))
    gap = np.abs(a.point(y.ravel(), z.ravel())[:, 0] - b.point(y.ravel(), z.ravel())[:, 0])
    assert gap.max() < 1e-3
    assert abs(a.outline[3] - b.outline[3]) < 1e-3
    verdicts = [c.ok for c in sphere.contacts], [c.ok for c in mesh.contacts]
    assert verdicts[0] == verdicts[1] and sum(verdicts[0]) >= 0.9 * len(verdicts[0])
    # the faceted object is touched at t within what its facets allow of the sphere's
    t = np.array([[c.t for c in d.contacts] for d in (sphere, mesh)])
    assert np.degrees(np.abs(t[0] - t[1])).max() < 0.05


@pytest.mark.slow
def test_the_file_alone_rechecks_the_mesh(mesh_hands):
    file = design_file_of(mesh_hands("ico"))
    (family,) = file.meshes
    again = check_hand_design_file(file, design_mechanism_of(file))
    assert [c.ok for c in again] == [c.ok for c in file.contacts]
    assert np.allclose([c.t for c in again], [c.t for c in file.contacts], atol=1e-9)
    c = file.contacts[-1]
    inst = file.mesh_object(c)
    assert np.isclose(inst.vertices[:, 2].min(), 0.0, atol=2e-3)  # on the palm, by the sag
    assert np.allclose(inst.centroid, c.center, atol=1e-9)
