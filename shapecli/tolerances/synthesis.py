"""Tolerances of the geometry, the mechanisms, the targets and the synthesis (the ODE, the field
method, bridges, the finger surface), each with the reason for its value (see
:mod:`shapecli.tolerances`)."""

from shapecli.tolerances.checks import VERIFY_NORMAL_DEG

__all__ = [
    "ODE_RTOL",
    "ODE_ATOL_REL",
    "SINGULAR_COS",
    "INTERSECT_TOL_REL",
    "CONFLICT_ANGLE",
    "VERIFY_POSITION_REL",
    "VELOCITY_FLOOR_REL",
    "CUSP_SPEED_REL",
    "CUSP_CHECK_DENSITY",
    "TRAVEL_EDGE_REL",
    "PROFILE_SPLINE_DEGREE",
    "PROFILE_MAX_TURN_DEG",
    "PROFILE_MAX_POINTS",
    "PROFILE_MAX_ROUNDS",
    "PROFILE_FIT_DEG",
    "LINKAGE_CHECK_POINTS",
    "LINKAGE_DEAD_REL",
    "FIELD_CONSTRAINTS",
    "FIELD_CONFIGS",
    "FIELD_NEIGHBORS",
    "FIELD_RTOL",
    "FIELD_REACH",
    "FIELD_CONFLICT_DEG",
    "FIELD_END_MARGIN",
    "BRIDGE_QUADRATURE",
    "BRIDGE_JET_STEP",
    "BRIDGE_SPEED_XTOL",
    "BRIDGE_SPEED_LOG_RANGE",
    "BRIDGE_NEWTON_STEP",
    "BRIDGE_NEWTON_HALVINGS",
    "BRIDGE_NEWTON_ITER",
    "BRIDGE_NEWTON_XTOL",
    "BRIDGE_NEWTON_FTOL",
    "BRIDGE_EVAL_POINTS",
    "BRIDGE_MIN_SEGMENTS",
    "BRIDGE_MAX_SEGMENTS",
    "BRIDGE_START_CANDIDATES",
    "BRIDGE_START_REFINE",
    "BRIDGE_START_XTOL",
    "BRIDGE_START_STEP",
    "BRIDGE_START_TRIES",
    "PATCH_MAX_ITER",
    "PATCH_TOL",
    "SURFACE_MIN_FACING",
    "SURFACE_OUTLINE_SLACK_REL",
    "CLAIM_DEPTH_REL",
    "SURFACE_ACROSS_STIFFNESS",
    "SURFACE_LSTSQ_REFINE",
    "FINGER_MESH_SAG_REL",
    "FINGER_MESH_SAG_SPLITS",
    "FINGER_OFFSET_SHARE",
    "FINGER_OFFSET_SLOPE",
    "PLANE_TOL_REL",
    "SURFACE_POINT_WEIGHT",
    "FAN_INSIDE_REL",
    "WORKING_EDGE_KEPT_REL",
    "PART_OVERLAP_REL",
    "WEB_GRID_REL",
    "FIELD_DIFF_STEP_REL",
]

# scipy.integrate.solve_ivp relative tolerance for the scalar ODE t(l) (docs/conventions.md §2 asks
# rtol <= 1e-10). 1e-12 keeps the closed-form comparison (<= 1e-8) two orders clear.
ODE_RTOL = 1e-12

# Absolute tolerance for t, set per family as ODE_ATOL_REL * size / |v| at its start: an
# error dt moves a profile point by |v| dt, so this keeps that below 1e-13 of the task's
# size whatever the units and however far the mechanism carries the effector (a travel
# span as the scale left 1e-11 mm of noise on a 0.5 mm profile carried 95 mm, which the
# profile curve's tangent amplified to 1.5e-6 deg).
ODE_ATOL_REL = 1e-13

# The solver stops and reports a singular family when the cosine between the requested
# contact normal and the motion field falls below this value: the mechanism then moves the
# effector almost along the requested tangent and t'(l) = n.p'/n.v grows as 1/SINGULAR_COS.
# 1e-3 (the motion within 0.057 deg of the tangent) is where t' is ~1000x the geometry's own
# rate; beyond it the shape is numerically meaningless for a part that must be made.
SINGULAR_COS = 1e-3

# Two profile segments closer than this (relative to task size) are treated as touching
# when looking for self-intersections and conflicting families.
INTERSECT_TOL_REL = 1e-12

# Two families claiming the same orbit conflict when their normals there differ by more
# than this angle (radians): 1e-6 rad is far below any manufacturing tolerance yet far
# above the solver's own error (~1e-10 rad).
CONFLICT_ANGLE = 1e-6

VERIFY_POSITION_REL = 1e-9

# A motion field slower than this (relative to size / travel span, the speed of a mechanism
# that moves the effector by its own size over the travel) counts as no motion at all: the
# point sits on the instantaneous centre of rotation and cannot be pushed into a contact.
VELOCITY_FLOOR_REL = 1e-9

# The profile's speed |d alpha/dl| relative to the contact points' |dp/dl| below which the
# profile counts as having a cusp (the contacts follow one effector point's orbit). Near
# a cusp the profile's curvature grows as 1/speed and no polyline in float64 represents
# its tangent: measured (property tests, 10 samples) a speed of 2.5e-3 left the best
# refined profile 1.05e-6 deg off, above VERIFY_NORMAL_DEG; 1e-2 keeps a margin.
CUSP_SPEED_REL = 1e-2

# The cusp test samples the family this many times per sample interval, so that a speed
# that dips through zero between two samples is not missed.
CUSP_CHECK_DENSITY = 8

# A start closer than this (relative to the travel span) to an end of the travel counts as
# on it.
TRAVEL_EDGE_REL = 1e-9

# Degree of the spline through the profile points (chord-length parameter) that the
# verifier and the solver's refinement use. Truncation error falls with the degree, but
# float64 round-off in the points is amplified more at the profile's ends: measured on a
# 0.5 mm straight profile carried 95 mm (property tests), degree 7 read 1.0e-6 deg of pure
# round-off at an end, degree 5 4.9e-7 deg, degree 3 6e-8 deg; degree 3 needs ~10x the
# points for the same truncation error. Degree 5, with the solver's refinement
# (PROFILE_FIT_DEG), keeps both below VERIFY_NORMAL_DEG.
PROFILE_SPLINE_DEGREE = 5

# The exported and verified profile gets extra points (from the ODE's dense output) wherever
# its normal turns by more than this between consecutive points, so a coarse `samples`
# still yields a profile that follows the exact shape; capped at PROFILE_MAX_POINTS.
# Measured on a 10-sample spiral turning 250 deg: 1.0 deg leaves a worst verifier tangent
# error of 1.1e-7 deg, 0.5 deg leaves 4.5e-10 deg.
PROFILE_MAX_TURN_DEG = 0.5

PROFILE_MAX_POINTS = 50_000

# Each refinement round halves every interval; 10 rounds allow 1024x the sample density.
PROFILE_MAX_ROUNDS = 10

# ... and wherever the profile curve through its points (shapecli.geometry.profile) misses the exact
# normal at a point by more than this (deg): 1e-2 of VERIFY_NORMAL_DEG, so that the
# verifier's figures measure the design, not the polyline's resolution. The turning rule
# alone is not enough near a singularity, where the curvature changes fast: measured on a
# Case II spiral (beta = 60 deg, 200 samples) it left 3.9e-7 deg; with this rule 5e-9 deg.
PROFILE_FIT_DEG = 1e-2 * VERIFY_NORMAL_DEG

# A linkage's travel is checked for assembly and dead points on this many configurations.
LINKAGE_CHECK_POINTS = 4001

# A four-bar is at a dead point when the closure's half-chord y (the distance of C from the
# line B-D) falls below this fraction of its shorter floating link: there the rocker's
# rate w_r = B'.(C-B) / (J(C-D)).(C-B) has a near-zero denominator and the crank cannot
# drive the linkage through.
LINKAGE_DEAD_REL = 1e-3

# The vector-field method (synth/field.py, thesis §7.1): loci of FIELD_CONSTRAINTS
# constraints at FIELD_CONFIGS configurations (the 100 x 240 samples of the
# reference measurement), a thin-plate RBF on the FIELD_NEIGHBORS nearest samples, the
# integral curve traced at this relative tolerance.
FIELD_CONSTRAINTS = 100

FIELD_CONFIGS = 240

FIELD_NEIGHBORS = 30

FIELD_RTOL = 1e-10

# The curve must stay within FIELD_REACH typical sample spacings of the scattered loci.
FIELD_REACH = 3.0

# Loci of different constraints within that reach of the curve whose normals differ by
# more than this (deg) make the field ambiguous there: a conflict. Adjacent loci of a
# smooth family differ by far less at the sample spacing.
FIELD_CONFLICT_DEG = 5.0

# Fraction of the family by which its loci are sampled beyond each end.
FIELD_END_MARGIN = 0.02

# Bridges between families (shapecli.synth.bridge). Gauss-Legendre nodes for the bending
# energy of a quintic (the integrand is smooth; 64 nodes integrate it to ~1e-12 relative for
# bridges that turn less than a full circle).
BRIDGE_QUADRATURE = 64

# Step in l for the start jet's quartic fit: its curvature error is O(h^3) ~ 1e-9 relative
# and round-off (eps / h^2 ~ 2e-10) stays below it.
BRIDGE_JET_STEP = 1e-3

# Nelder-Mead tolerance on the log end speeds (1e-6: the energy is flat to 1e-12 there) and
# the range they may take (e^4 ~ 55 x the chord: beyond that the bridge is a loop).
BRIDGE_SPEED_XTOL = 1e-6

BRIDGE_SPEED_LOG_RANGE = 4.0

# The start search's batched Newton on the log end speeds (synth/bridge_start.py): central
# differences 1e-4 apart (truncation ~1e-9 in the gradient, round-off eps/1e-8 ~ 2e-8 of the
# measure in the Hessian), steps shortened by up to 2^-7 until the measure falls, and done
# when a step is below 1e-9 or the measure falls by less than 1e-15 of itself (it is then
# at its minimum to round-off).
BRIDGE_NEWTON_STEP = 1e-4

BRIDGE_NEWTON_HALVINGS = 8

BRIDGE_NEWTON_ITER = 60

BRIDGE_NEWTON_XTOL = 1e-9

BRIDGE_NEWTON_FTOL = 1e-15

# Points on the quintic for arc length, and the fewest segments of a bridge's polyline.
BRIDGE_EVAL_POINTS = 2001

BRIDGE_MIN_SEGMENTS = 16

# ... and the most: 2000 segments keep a bridge's turn per segment <= 0.5 deg up to a total
# turning of 1000 deg, far beyond any bridge that makes a part (a sharper one is a kink the
# checks and the part builder report).
BRIDGE_MAX_SEGMENTS = 2000

# A later family's free start: candidates across the travel (every ~3 deg of a 150 deg
# travel), the best few refined (Newton on the bending measure) to this fraction of it.
BRIDGE_START_CANDIDATES = 48

BRIDGE_START_REFINE = 3

BRIDGE_START_XTOL = 1e-8

# ... by Newton on the measure with its slope from central differences 2e-5 of the travel
# apart: the start jet's curvature carries round-off ~eps / BRIDGE_JET_STEP^2, so the measure
# is noisy at ~1e-9; its slope is then good to ~2e-5 and the start to ~1e-8 of the travel.
BRIDGE_START_STEP = 2e-5

# How many of the best candidate starts are solved in full before giving up (a candidate can
# be smooth at l = 0 and still leave the travel later in the family).
BRIDGE_START_TRIES = 8

# Spatial patches (shapecli.synth.spatial): the least-squares configuration field is iterated
# (n . v depends on t except for a revolute joint) until it changes by less than PATCH_TOL
# relative (1e-13, round-off of the lsqr solution) or PATCH_MAX_ITER times.
PATCH_MAX_ITER = 50

PATCH_TOL = 1e-13

# A constraint normal on the spatial working surface x = F(y, z) must face -x by at least
# this (cos of 84 deg): steeper, the slope n_y / -n_x exceeds ~10 and the graph is a wall.
SURFACE_MIN_FACING = 0.1

# A constraint counts as inside the finger's outline to this share of the task's size: a
# contact placed on the outline's edge by design (an offset equal to the half width) lands
# there only to rounding (~1e-16), which must not refuse it.
SURFACE_OUTLINE_SLACK_REL = 1e-12

# Two grasps claim one part of the finger (shapecli.synth.claims) when a strip's point lies
# deeper than 1e-3 of the hand's size inside another grasp's object where the finger
# touches it: far above the strips' accuracy (1e-8), below the surface check's 2.3e-3.
CLAIM_DEPTH_REL = 1e-3

# Weight of F_yy^2 (bending across the finger) in the surface's smoothing relative to the
# thin-plate terms: 1e3 keeps cross-sections straight to ~1e-3 of the along-finger bending
# where only centre-line strips constrain the surface (measured: the MLab spheres' fill
# wrapped round them with weight 1 and touched 0.02 in off the centre line).
SURFACE_ACROSS_STIFFNESS = 1e3

# Refinement steps of the surface fit's banded normal equations (shapecli.geometry.surface.
# banded_least_squares): each gains back digits the squared condition number cost; two bring
# the MLab finger's coefficients within 2e-11 of a dense QR's (measured).
SURFACE_LSTSQ_REFINE = 2

# ... and rows are added (shapecli.geometry.finger_solid.mesh_rows) at the taper's kinks and
# where the chord between two rows leaves the surface by more than this (of the outline's
# length): 5e-4 in on the MLab finger, whose uniform rows keep within 4.5e-4 in but round
# the taper's kinks and at the knuckle (radius 0.054 in between rows 0.031 in apart:
# 1.9e-3 in, 0.048 mm), where five rows are added (all within 4.8e-4 in, 0.012 mm, then);
# at most FINGER_MESH_SAG_SPLITS halvings of a row interval.
FINGER_MESH_SAG_REL = 2e-4

FINGER_MESH_SAG_SPLITS = 6

# The finger's back lies at most this share of the local convex radius behind its working
# surface (shapecli.geometry.finger_solid.back_offsets): an offset past the centre of curvature
# folds the back onto itself. Measured on the MLab finger with its 0.2 in thickness, on a
# 17 x 401 grid: 784 folded cells across the crown (radius 0.173 in) and 122 along the
# knuckle (radius ~0.1 in); 0.8 leaves a fifth of the radius in hand for the mesh's chords.
FINGER_OFFSET_SHARE = 0.8

# ... and its thickness changes along the finger by at most this much per unit length: the
# largest offset within the share limit with this slope (a lower envelope). A thickness that
# dips within a few grid cells where a bumpy surface is sharply convex spikes the back
# towards the front, and its rulings cross (spatial_contacts_example: 0.2 -> 0.03 in within
# 0.05 in). 1 (45 deg) leaves the MLab finger's mesh as it was (its steepest change on the
# mesh grid: 0.78).
FINGER_OFFSET_SLOPE = 1.0

# A spatial strip lies in the joint's plane (and is solved and bridged as a planar family,
# shapecli.synth.centre_line) when its points are within 1e-9 of the task's size of the plane
# and its normals within 1e-9 rad of it: round-off of strips built in the plane.
PLANE_TOL_REL = 1e-9

# Weight of the surface fit's point rows (divided by the task's size) against its slope rows.
# Where a finger conforms to a sphere (enveloping), neighbouring points are nearly as close as
# the planned one: a position error e moves the first touch by ~sqrt(2 e r) (0.0093 in for
# e = 1e-4 in on the 0.75 in sphere, 0.7 deg off). Measured on tasks/mlab_hand.yaml: weight 1
# left 4e-4 in next to the knuckle and 14 spheres failed; 300 holds the points to 3e-5 in
# with the normals within 0.06 deg.
SURFACE_POINT_WEIGHT = 300.0

# Part outline: the web's fan must contain no working-edge point by more than this (of the
# part's size): rounding of the 2D booleans, not a real overlap.
FAN_INSIDE_REL = 1e-9

# Part outline: every working-edge point stays on the outline within this (of the size);
# manifold3d's CrossSection rounds to a 1e-8 grid in task units, so 1e-6 is far above that
# and far below anything a maker can see.
WORKING_EDGE_KEPT_REL = 1e-6

# An overlap of two outlines counts when its area exceeds this (of the size squared): far
# below a clearance's, far above manifold3d's 1e-8 rounding of the booleans.
PART_OVERLAP_REL = 1e-9

# The routed web's grid cell (of the extent of the hub and the strip): 0.4 mm on a 60 mm
# finger. Its centre line keeps one cell more than the arm's half-width from the keep-out,
# so the cell sets only how close to shortest the route is, not the clearance.
WEB_GRID_REL = 6.7e-3

# Field method (thesis §7.1): the step (of the loci's spacing) across the start point at
# which the interpolated field's t is compared to orient the integral curve.
FIELD_DIFF_STEP_REL = 1e-3
