"""Tolerances of the task file and the design search, each with the reason for its value (see
:mod:`shapecli.tolerances`)."""

__all__ = [
    "NORMAL_MIN_NORM",
    "NORMAL_FLIP_COS",
    "TRAVEL_MIN_SPAN",
    "SEARCH_PART_STEP_REL",
    "SEARCH_CONTACT_GRID",
    "SEARCH_AT_END_REL",
    "SEARCH_FAILED_AT_END_REL",
    "SEARCH_PROBE_STEPS_REL",
    "SEARCH_EPSILON_WEIGHT",
    "SEARCH_PUSH_WEIGHT",
    "SEARCH_SIM_CANDIDATES",
]

# A normal given in a task file is unit-able only if its length exceeds this (task files
# give directions like [0, 1]; anything shorter than 1e-9 is a typo or a zero vector).
NORMAL_MIN_NORM = 1e-9

# Two consecutive normals of a family whose cosine is below this point in nearly opposite
# directions: interpolating between them passes through zero length.
NORMAL_FLIP_COS = -0.9

# A travel shorter than this (radians for angular mechanisms, fraction of the task size for
# lengths) is degenerate: the mechanism does not move.
TRAVEL_MIN_SPAN = 1e-9

# The design search screens a candidate's whole part on a coarser sweep: its vertices move
# by at most this (of the task's size) between the configurations checked (the full check:
# a quarter of PART_OBJECT_SLACK_REL). An overlap missed between them is caught when the
# best candidates are verified in full.
SEARCH_PART_STEP_REL = 2e-3

# The search screens a hand's first touches on this many configurations (the full check:
# FIRST_CONTACT_GRID): a touch that starts and ends between two of them can be missed by
# the screen, never by the verification of the best candidates.
SEARCH_CONTACT_GRID = 128

# A chosen value within 1e-3 of its range's span from an end presses against that end (the
# search's polish stops within ~1e-4 of the span; a value that close is where the range cut
# the search off, not where the objective peaked): the report says so.
SEARCH_AT_END_REL = 1e-3
# Where no candidate passes, a best value within this share of its range's span from an end
# presses against it: a failing candidate's objective is graded towards passing, so a best
# this near an end says the passing values may lie past it.
SEARCH_FAILED_AT_END_REL = 0.05
# Where no candidate passes, each free value is screened this far past each end of its
# range (shares of its span), the others at the best candidate's: a quarter span to see
# the next stretch, a whole span for a range set far too narrow (two screens an end).
SEARCH_PROBE_STEPS_REL = (0.25, 1.0)

# A passing candidate's search margin is its check margin (capped at 1) plus this times the
# least holding epsilon of its sampled objects (L1 Ferrari-Canny, torque over the object's
# size: 0.12-0.57 on the shipped designs). The check margin stays the first criterion (a
# contact that misses its plan drops no object only if it holds): an epsilon 0.1 better is
# worth 0.025 of the check's slack, enough to choose between candidates whose contacts are
# equally safe (the egg hand's margin is ~0.99 over a wide range of elevations).
SEARCH_EPSILON_WEIGHT = 0.25

# ... and this times the mean over its sampled objects of how much of the physics check's
# pushes the analysis holds (each object's least push margin, capped at 1): a push is a
# load 3x the weight (1.5 N on 0.05 kg) that the screen does not require; where pushes
# can be held a candidate that holds them wins over one whose contacts are a little safer
# (every object pushed out at 0.8 of the push costs 0.2 of the check's slack). The pushes
# share their LPs with the weight along the same axis: no extra LP in the screen. The
# check margin and the pushes weigh alike; the epsilon separates candidates close in both.
SEARCH_PUSH_WEIGHT = 1.0

# The search's best candidates that pass in full are closed on in MuJoCo best first, at
# most this many (each grasp's smallest, middle and largest object: ~20 s for the egg hand,
# ~1-2 min for the MLab Hand's five grasps on one core), until one holds under gravity.
SEARCH_SIM_CANDIDATES = 2
