"""Property tests: random planar tasks either solve exactly or fail with a named reason.

Random revolute and prismatic mechanisms, straight contact lines and constant normals in
every orientation (docs/conventions.md §2): the result is a design whose local check meets the
quality bar (normal error <= 1e-6 deg, every contact reached, at the planned t) or one of
the solver's infeasibility errors -- never another exception.
"""

import math
import os

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from shapecli.app.pipeline import synthesize_design
from shapecli.errors import ConflictingFamilies, InfeasibleFamily, SelfIntersection
from tests.helpers import make_task

coord = st.floats(-50, 50, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


@st.composite
def planar_tasks(draw):
    kind = draw(st.sampled_from(["revolute", "prismatic"]))
    p0 = np.array([draw(coord), draw(coord)])
    direction = draw(angle)
    length = draw(st.floats(0.5, 60))
    p1 = p0 + length * np.array([math.cos(direction), math.sin(direction)])
    phi = draw(angle)
    normal = [math.cos(phi), math.sin(phi)]
    lo = draw(st.floats(-200, 0))
    hi = draw(st.floats(1, 200))
    start = draw(st.floats(lo, hi))
    contact = {
        "name": "f",
        "points": [p0.tolist(), p1.tolist()],
        "normal": normal,
        "samples": draw(st.integers(10, 300)),
    }
    if kind == "revolute":
        mech = {"type": "revolute", "center": [draw(coord), draw(coord)], "travel_deg": [lo, hi]}
        contact["start_deg"] = start
    else:
        d = draw(angle)
        mech = {"type": "prismatic", "direction": [math.cos(d), math.sin(d)], "travel": [lo, hi]}
        contact["start"] = start
    return {"name": "random", "mechanism": mech, "contacts": [contact]}


@settings(
    max_examples=int(os.environ.get("SHAPECLI_EXAMPLES", 150)),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(planar_tasks())
@example(  # a full turn of travel: the start and the end of the travel are one pose
    {
        "name": "random",
        "mechanism": {"type": "revolute", "center": [0.0, 0.0], "travel_deg": [-162.0, 198.0]},
        "contacts": [
            {
                "name": "f",
                "points": [[3.0, 0.0], [4.0, 0.0]],
                "normal": [0.5403023058681398, 0.8414709848078965],
                "samples": 10,
                "start_deg": -162.0,
            }
        ],
    }
)
def test_random_tasks_solve_exactly_or_fail_by_name(data):
    task = make_task(data)
    try:
        design = synthesize_design(task)
    except InfeasibleFamily as e:
        assert e.family == "f" and 0 <= e.sample < data["contacts"][0]["samples"]
        assert e.reason
        return
    except (SelfIntersection, ConflictingFamilies):  # pragma: no cover - named failures
        return
    assert design.missed == 0
    assert design.max_normal_error_deg <= 1e-6
    span = task.mechanism.travel[1] - task.mechanism.travel[0]
    assert design.max_t_disagreement <= 1e-8 * span
