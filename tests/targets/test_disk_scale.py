"""The disk_scale target (targets/disk_scale.py): its family is the contact line of thesis Fig.
19."""

from __future__ import annotations

import math

import numpy as np

from shapecli.targets import CHECK_DENSITY
from tests.helpers import make_task


def test_disk_scale_family_is_the_contact_line_of_fig_19():
    task = make_task(
        {
            "name": "s",
            "mechanism": {"type": "revolute", "center": [40, -15], "travel_deg": [-20, 90]},
            "targets": [{"type": "disk_scale", "radius": [15, 30], "samples": 11, "position": 2.0}],
            "gripper": {"fingers": 2, "axis_x": 1.0, "palm": {"height": -1.0}},
        }
    )
    (fam,) = task.families
    psi = math.radians(30)
    r = np.linspace(15, 30, 11)
    # disk of radius r resting on the palm (y = -1) at x = 2: contact 30 deg up its side
    expected = np.stack([2 + r * math.cos(psi), -1 + r + r * math.sin(psi)], -1)
    assert np.allclose(fam.points, expected, atol=1e-12)
    assert np.allclose(fam.normals, [-math.cos(psi), -math.sin(psi)], atol=1e-15)
    (plan,) = task.targets
    finger0 = [o for o in plan.objects if o.finger == 0]
    finger1 = [o for o in plan.objects if o.finger == 1]
    assert len(finger0) == len(finger1) == CHECK_DENSITY * 10 + 1
    assert [o.sampled for o in finger0].count(True) == 11
    for o in finger1:  # the mirror finger touches the mirror angle, 150 deg (axis x = 1)
        c = o.shape.center
        mirrored = np.array([2 * 1.0 - c[0], c[1]])  # the disk finger 0 sees
        p0 = mirrored + o.shape.radius * np.array([math.cos(psi), math.sin(psi)])
        assert np.allclose(o.planned_point, [2 * 1.0 - p0[0], p0[1]], atol=1e-12)
        assert np.allclose(o.planned_normal, [math.cos(psi), -math.sin(psi)], atol=1e-15)
