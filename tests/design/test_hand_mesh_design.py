"""A hand finger designed for a user's mesh against the same finger designed for the
analytic objects it tessellates: an icosphere of subdivision 4 gives the sphere's finger
(the working surface within 1e-3 in) and the same first-contact verdicts; the design file
alone re-runs the mesh's check."""

import numpy as np
import pytest
import yaml

from shapecli.app.pipeline import synthesize_design
from shapecli.config import load_task
from shapecli.design.file import design_file_of
from shapecli.design.part import design_mechanism_of
from shapecli.design.recheck import check_hand_design_file
from tests.targets.test_hand_mesh import HAND, MECHANISM, _sphere_stl

GRASP = {"elevation_deg": 26.0, "samples": 20, "start_deg": 0}


def _design(tmp_path, grasp: dict):
    data = {"name": "m", "units": "in", "mechanism": MECHANISM, "hand": {**HAND, "grasps": [grasp]}}
    path = tmp_path / f"{grasp['type']}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    task = load_task(str(path))
    return task, synthesize_design(task)


@pytest.fixture(scope="module")
def designs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("mesh-design")
    _sphere_stl(1.0).export(tmp / "ball.stl")
    mesh = {"type": "mesh", "name": "balls", "object": {"mesh": "ball.stl", "units": "in"}}
    sphere = {"type": "circular_enveloping", "name": "balls", "radius": [0.75, 1.5]}
    return _design(tmp, {**sphere, **GRASP}), _design(tmp, {**mesh, "scale": [0.75, 1.5], **GRASP})


@pytest.mark.slow
def test_an_icosphere_gives_the_spheres_finger(designs):
    (_, sphere), (_, mesh) = designs
    a, b = sphere.surface, mesh.surface
    top = min(a.outline[3], b.outline[3])
    y, z = np.meshgrid(np.linspace(-0.4, 0.4, 41), np.linspace(a.outline[2], top, 301))
    gap = np.abs(a.point(y.ravel(), z.ravel())[:, 0] - b.point(y.ravel(), z.ravel())[:, 0])
    assert gap.max() < 1e-3
    assert abs(a.outline[3] - b.outline[3]) < 1e-3
    verdicts = [c.ok for c in sphere.first_contact], [c.ok for c in mesh.first_contact]
    assert verdicts[0] == verdicts[1] and all(verdicts[0])
    # the faceted object is touched at t within what its facets allow of the sphere's
    t = np.array([[c.t for c in d.first_contact] for d in (sphere, mesh)])
    assert np.degrees(np.abs(t[0] - t[1])).max() < 0.05


@pytest.mark.slow
def test_the_file_alone_rechecks_the_mesh(designs):
    _, (task, mesh) = designs
    file = design_file_of(mesh.to_dict())
    assert set(file.meshes) == {"balls"}
    again = check_hand_design_file(file, design_mechanism_of(file))
    assert [c.ok for c in again] == [c.ok for c in mesh.first_contact]
    assert np.allclose([c.t for c in again], [c.t for c in mesh.first_contact], atol=1e-12)
    c = file.contacts[-1]
    inst = file.mesh_object(c)
    assert np.isclose(inst.vertices[:, 2].min(), 0.0, atol=2e-3)  # on the palm, by the sag
    assert np.allclose(inst.centroid, c.center, atol=1e-9)
