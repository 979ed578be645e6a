"""The contact a finger makes on a disk at a fixed angle (thesis §6.2: grasp invariance).

A disk of centre c and radius r touched at angle psi (about c, from +x) is touched at
p = c + r u(psi), u = (cos psi, sin psi), where the finger's outward normal is n = -u (it
points into the disk, through its centre). When c moves linearly with the target's varying
quantity (radius, position, lift), so does p, and n is constant: a straight contact line
with a constant normal, the setting of thesis §6.1's closed forms.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np

from shapecli.targets.cone import offset_varies
from shapecli.targets.family import along_family
from shapecli.targets.objects import Disk

__all__ = ["contact_at_angle", "disk_contacts", "disk_family_line", "planned_angle"]


def planned_angle(model) -> float:
    """The contact angle (rad) a disk target plans: the stated one, turned by its cone's
    normal offset (the normal -u(psi) turns with psi)."""
    return math.radians(model.contact_angle_deg + model.normal_offset_deg)


def disk_contacts(model, values: tuple[float, float]):
    """A disk target's (contact_on, contact_for) for
    :func:`~shapecli.targets.plan.line_target_plan`: one angle for every disk, or -- its
    cone's offset a list along the family -- the angle at each value of its varying
    quantity (``values``: its first and last)."""
    offset = model.normal_offset_deg
    if not offset_varies(offset):
        return partial(contact_at_angle, planned_angle(model)), None
    lo, hi = (float(v) for v in values)  # lo < hi (the loader's rule)

    def contact_for(value: float):
        turn = float(along_family(offset, (value - lo) / (hi - lo), 0.0, 1.0))
        return partial(contact_at_angle, math.radians(model.contact_angle_deg + turn))

    return contact_for(lo), contact_for


def contact_at_angle(psi: float, disk: Disk):
    """(point, normal) of the contact at angle psi (rad) on a disk."""
    u = np.array([math.cos(psi), math.sin(psi)])
    return disk.center + disk.radius * u, -u


def disk_family_line(shape_at, psi: float, values: tuple[float, float]):
    """Endpoints (2, 2) and normals (2, 2) of the contact line over the varying quantity."""
    contact = partial(contact_at_angle, psi)
    (p0, n0), (p1, n1) = contact(shape_at(values[0])), contact(shape_at(values[1]))
    return np.stack([p0, p1]), np.stack([n0, n1]), contact
