"""Tolerances of the holding analysis (shapecli.checks.hold: friction cones, contact-force
LPs, the grasp's Ferrari-Canny epsilon), each with the reason for its value (see
:mod:`shapecli.tolerances`)."""

__all__ = [
    "HOLD_CONE_EDGES",
    "HOLD_LP_TOL",
    "HOLD_LOAD_REL",
    "HOLD_MARGIN_CAP",
    "HOLD_FRICTION_MAX",
    "HOLD_FRICTION_TOL",
    "HOLD_FRICTION_ITER",
    "HOLD_GRAVITY",
    "HOLD_PUSH_N",
    "HOLD_PALM_REL",
    "HOLD_EPSILON_EDGES",
    "HOLD_PALM_CORNERS",
    "HOLD_PALM_FLAT_REL",
    "HOLD_BATCH",
    "HOLD_SCREEN_EDGES",
]

# A spatial contact's circular friction cone is replaced by the pyramid of 24 edges
# inscribed in it: its tangential reach is mu cos(pi/24) = 0.9914 mu at worst (between two
# edges) and mu along an edge, so every margin and friction the LPs give is within 0.86 %
# of the circular cone's (>= 23 edges are needed for 1 %; 16 leave 1.9 %). 24 is a multiple
# of 4, so a tangent along either axis of a contact's frame is an edge (exact), and the LP
# stays small (3 fingers: 72 columns a load).
HOLD_CONE_EDGES = 24

# HiGHS's primal and dual feasibility tolerances (its default is 1e-7): the LPs' columns are
# unit normal forces and the rows are scaled to forces (torques over the contacts' length),
# so 1e-10 leaves a load factor or a friction exact to ~1e-9, far below what is asked of it.
HOLD_LP_TOL = 1e-10

# A load is held when the largest factor it can be scaled by and still be balanced is at
# least 1 - 1e-7: the LP's round-off (above) must not turn a load that closed forms hold on
# their boundary into a failure, and no physical margin is that thin.
HOLD_LOAD_REL = 1e-7

# The largest load factor an LP looks for: a load a million times larger that is still
# held (a palm or another contact without a force bound takes it, or the load is a
# millionth of the grip) is reported with an infinite margin. Capping keeps the LP bounded,
# so that the loads can share one LP.
HOLD_MARGIN_CAP = 1e6

# The least friction is sought in [0, 10]: rubber on glass reaches ~2; a load that needs
# more than 10 is reported as needing infinite friction (it is not held by friction).
HOLD_FRICTION_MAX = 10.0

# ... to within 1e-9 of the friction coefficient (absolute: mu is dimensionless and ~0.1-1),
# found by a safeguarded false position on the load factor in at most 60 LPs (bisection's
# 34 steps for 1e-9 over [0, 10], with room for the false position's slow side).
HOLD_FRICTION_TOL = 1e-9

HOLD_FRICTION_ITER = 60

# The six gravity loads' acceleration (m/s^2) and the four pushes' force (N): the physics
# check's (shapecli.sim: 9.81 m/s^2, Fit2Form's 1.5 N pushes), so the two can be compared.
HOLD_GRAVITY = 9.81

HOLD_PUSH_N = 1.5

# An object rests on the palm (a palm contact, unbounded, at its lowest points) when its
# lowest point is within this share of its size of the palm: the checks place the objects
# on it exactly, a mesh's facets clear it by their sag (~1e-3 of the size on a fine one).
HOLD_PALM_REL = 5e-3

# The grasp's epsilon is measured on cones of 8 edges (the hull of 8 wrenches a contact in
# 6-D: qhull's cost grows fast with the points; 24 edges took 37 ms a sphere grasp): a
# lower bound of the circular cones' epsilon, cos(pi/8) = 0.92 of their tangential reach.
HOLD_EPSILON_EDGES = 8

# A face resting on the palm (a bottle's bottom) is held by its footprint's corners: at most
# this many, evenly round it (each a cone of HOLD_CONE_EDGES columns in every load's LP and
# of HOLD_EPSILON_EDGES points in the epsilon's hull, whose cost grows fast with them).
HOLD_PALM_CORNERS = 8

# ... the vertices that make that face: within this share of the mesh's size of its lowest
# (a flat bottom's corners tie to rounding, 1e-7 in an STL's float32; a curved bottom's next
# ring of vertices is a facet's sag higher, 1e-4 and more).
HOLD_PALM_FLAT_REL = 1e-6

# Objects whose load LPs are solved as one HiGHS LP (block-diagonal), sharing a call's
# setting up. With HiGHS called directly the size barely matters (1 to 32: within 10 % on
# the MLab Hand's 189 objects), but the margins' last digits do (~1e-10 apart between
# sizes: another pivoting order), so it stays where the designs were made.
HOLD_BATCH = 16

# The design search's screen reads a load's margin only up to 1 (held, and the pushes' share
# capped at 1): its LPs are first solved on cones of this many edges (every sixth of
# HOLD_CONE_EDGES, along the contact frame's axes: the square pyramid inscribed in theirs,
# so its margin is a lower bound, at least 0.71 of the whole cone's reach), and only the
# loads whose bound is below 1 again on the whole cones (a sixth of the columns; on an MLab
# candidate the same loads are solved again as on 8-edge pyramids, in 0.7 of the time).
HOLD_SCREEN_EDGES = 4
