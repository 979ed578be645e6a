"""The exact solver against the thesis's closed forms (§6.1, Cases I-III).

Each task is built in the thesis's normalised frame, then moved by a similarity transform
(rotation, translation, scale) before solving, and the solver's profile is mapped back: the
closed form must hold to a relative radius error <= 1e-8 after fitting its free constant C.
"""

import math

import numpy as np
import pytest

from shapecli.synth import synthesize
from shapecli.synth.closed_form import (
    case_ii_singular_radius,
    case_ii_theta,
    case_iii_direction,
    fit_case_i,
    fit_case_ii,
    normal_for_beta,
)
from tests.helpers import make_task, revolute_task, rigid

POSES = [(0.0, (0.0, 0.0), 1.0), (0.7, (12.0, -3.0), 17.0), (-2.1, (-40.0, 8.0), 0.02)]


def _solve_moved(points, normal, pose, travel_deg=(-300, 300)):
    theta, shift, scale = pose
    move_p, move_d, R = rigid(theta, shift, scale)
    task = revolute_task(
        move_p(points), move_d(normal), travel_deg=travel_deg, center=move_p([0.0, 0.0])
    )
    shape = synthesize(task).families[0].shape
    back = ((shape - np.asarray(shift)) @ R) / scale
    return back


@pytest.mark.parametrize("pose", POSES)
@pytest.mark.parametrize("beta_deg", [5.0, 13.5, 30.0])
def test_case_i_log_spiral(beta_deg, pose):
    beta = math.radians(beta_deg)
    shape = _solve_moved([[0.0, 20.0], [0.0, 26.0]], normal_for_beta(beta), pose)
    C, rel = fit_case_i(shape, beta)
    assert rel.max() <= 1e-8
    # the spiral starts at the first contact point (t = 0 there)
    assert np.allclose(shape[0], [0.0, 20.0], atol=1e-9)


@pytest.mark.parametrize("pose", POSES)
@pytest.mark.parametrize("beta_deg", [-30.0, 0.0, 30.0, 60.0])
def test_case_ii_spiral_family(beta_deg, pose):
    beta = math.radians(beta_deg)
    # lower half of the contact line x = 1, inside r < 1/sin(beta) (0.577 for 60 deg)
    shape = _solve_moved([[1.0, -0.05], [1.0, -0.5]], normal_for_beta(beta), pose)
    C, rel = fit_case_ii(shape, beta)
    assert rel.max() <= 1e-8


def test_case_ii_closed_form_is_not_fitted_to_anything():
    """A profile for a different beta does not fit: the comparison can fail."""
    shape = _solve_moved([[1.0, -0.05], [1.0, -0.5]], normal_for_beta(math.radians(30)), POSES[0])
    _, rel = fit_case_ii(shape, math.radians(35))
    assert rel.max() > 1e-4


def test_case_ii_singularity_is_reported():
    """Beyond r = 1/sin(beta) the normal turns radial: the solver stops with that reason."""
    from shapecli.errors import InfeasibleFamily

    beta = math.radians(60.0)
    y_singular = -math.sqrt(case_ii_singular_radius(beta) ** 2 - 1)  # -0.577
    task = revolute_task([[1.0, -0.05], [1.0, -0.9]], normal_for_beta(beta), travel_deg=(-300, 300))
    with pytest.raises(InfeasibleFamily, match="perpendicular to the motion field") as e:
        synthesize(task)
    # the failing sample is where the contact line passes y = -cot(beta)
    l_stop = (-0.05 - y_singular) / (0.9 - 0.05)
    assert abs(e.value.sample / 199 - l_stop) < 0.01


def test_case_ii_formula_derivative_matches_thesis_ode():
    """Eq. (14) differentiates to 1/g(r) of eq. (12): an independent check of the formula."""
    beta = math.radians(30)
    r = np.linspace(1.05, 1.9, 50)
    h = 1e-6
    dtheta = (case_ii_theta(r + h, beta) - case_ii_theta(r - h, beta)) / (2 * h)
    u = np.sqrt(r**2 - 1)
    g = r * (math.cos(beta) - u * math.sin(beta)) / (math.sin(beta) + u * math.cos(beta))
    assert np.allclose(dtheta, 1 / g, rtol=1e-6)


@pytest.mark.parametrize("direction", [(-1.0, 0.0), (0.3, -1.0), (1.0, 1.0)])
def test_case_iii_prismatic_is_straight(direction):
    normal = np.array([-0.7071067811865476, -0.7071067811865476])
    if np.dot(normal, direction) < 0:
        normal = -normal
    task = make_task(
        {
            "name": "jaw",
            "mechanism": {"type": "prismatic", "direction": list(direction), "travel": [-100, 100]},
            "contacts": [
                {
                    "name": "f",
                    "points": [[14.1, 34.1], [3.5, 8.5]],
                    "normal": normal.tolist(),
                    "samples": 200,
                }
            ],
        }
    )
    shape = synthesize(task).families[0].shape
    chord = shape[-1] - shape[0]
    length = np.linalg.norm(chord)
    d = shape - shape[0]
    off_line = np.abs(chord[0] * d[:, 1] - chord[1] * d[:, 0]) / length
    assert off_line.max() <= 1e-10 * length
    # along the contact tangent, whatever the direction of travel
    tangent = case_iii_direction(normal)
    assert abs(abs(np.dot(chord / length, tangent)) - 1) <= 1e-12
