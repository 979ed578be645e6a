"""Every numerical tolerance shapecli uses, each with the reason for its value.

Lengths are relative to the task's size (the largest extent of its contact points and
mechanism geometry) unless the name says otherwise; angles are in radians.
"""

__all__ = [
    "ODE_RTOL",
    "ODE_ATOL_REL",
    "SINGULAR_COS",
    "NORMAL_MIN_NORM",
    "NORMAL_FLIP_COS",
    "TRAVEL_MIN_SPAN",
    "NEWTON_TOL_REL",
    "NEWTON_MAX_ITER",
    "INTERSECT_TOL_REL",
    "CONFLICT_ANGLE",
    "VERIFY_NORMAL_DEG",
    "VERIFY_POSITION_REL",
    "LOCUS_COARSE",
    "LOCUS_REFINE",
    "VELOCITY_FLOOR_REL",
    "CUSP_SPEED_REL",
    "CUSP_CHECK_DENSITY",
    "TRAVEL_EDGE_REL",
    "PROFILE_SPLINE_DEGREE",
    "PROFILE_MAX_TURN_DEG",
    "PROFILE_MAX_POINTS",
    "PROFILE_MAX_ROUNDS",
    "WALL_TOUCH_DEG",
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
    "FIRST_CONTACT_GRID",
    "FIRST_CONTACT_TOL_REL",
    "STABILITY_POSITIONS",
    "STABILITY_FIT_HALF_WIDTH",
    "STABILITY_UPSAMPLE",
    "FIRST_CONTACT_NORMAL_DEG",
    "FIRST_CONTACT_POINT_REL",
    "FIRST_CONTACT_NEWTON_ITER",
    "BRIDGE_QUADRATURE",
    "BRIDGE_JET_STEP",
    "BRIDGE_SPEED_XTOL",
    "BRIDGE_NEWTON_STEP",
    "BRIDGE_NEWTON_HALVINGS",
    "BRIDGE_NEWTON_ITER",
    "BRIDGE_NEWTON_XTOL",
    "BRIDGE_NEWTON_FTOL",
    "BRIDGE_SPEED_LOG_RANGE",
    "BRIDGE_EVAL_POINTS",
    "BRIDGE_MIN_SEGMENTS",
    "BRIDGE_MAX_SEGMENTS",
    "BRIDGE_START_CANDIDATES",
    "BRIDGE_START_REFINE",
    "BRIDGE_START_XTOL",
    "BRIDGE_START_STEP",
    "BRIDGE_START_TRIES",
    "TRAVEL_WIDEN_MARGIN_REL",
    "TRAVEL_WIDEN_SLIDE_REL",
    "PATCH_MAX_ITER",
    "SURFACE_MIN_FACING",
    "SURFACE_ACROSS_STIFFNESS",
    "STRIP_NORMAL_DEG",
    "SURFACE_NORMAL_DEG",
    "SURFACE_POSITION_REL",
    "FIRST_CONTACT_3D_NORMAL_DEG",
    "SURFACE_EXPORT_GRID",
    "FINGER_MESH_GRID",
    "FINGER_MESH_SAG_REL",
    "FINGER_MESH_SAG_SPLITS",
    "FIRST_CONTACT_3D_COARSE",
    "LM_DAMPING",
    "PATCH_TOL",
    "PLANE_TOL_REL",
    "SURFACE_POINT_WEIGHT",
    "BODY_SAMPLE_EDGE_REL",
    "BODY_EXACT_MARGIN",
    "POINT_CLUSTER_REL",
    "POINT_CLUSTER_SPLIT",
    "ADVANCE_SAFETY",
    "COLLISION_VOLUME_REL",
    "SURFACE_OUTLINE_SLACK_REL",
    "SURFACE_LSTSQ_REFINE",
    "FINGER_OFFSET_SHARE",
    "FINGER_OFFSET_SLOPE",
    "FINGER_RENDER_GRID",
    "FIRST_CONTACT_3D_NEWTON_MAX",
    "FIRST_CONTACT_3D_CONVERGED",
    "FIRST_CONTACT_3D_STALLED",
    "LM_STALLED",
    "CROSSING_DISTINCT_REL",
    "SEED_REACH",
    "NEWTON_OVERSHOOT_REL",
    "NEWTON_ACCEPT_FACTOR",
    "TRAVEL_INSIDE_REL",
    "STRAIGHT_REL",
    "FAN_INSIDE_REL",
    "PART_CLEARANCE_REL",
    "PART_OVERLAP_REL",
    "PART_OBJECT_SLACK_REL",
    "SEARCH_PART_STEP_REL",
    "TRAVEL_STOP_STEP_REL",
    "TRAVEL_STOP_HAND_STEP_REL",
    "TRAVEL_STOP_XTOL",
    "SEARCH_SWEEP_HULL_REL",
    "SEARCH_CONTACT_GRID",
    "SIM_SETTLED_REL",
    "SIM_MOVED_REL",
    "SIM_SETTLE_CHUNK_S",
    "SIM_SETTLE_MAX",
    "SIM_HELD_SHARE",
    "SIM_LIFT_REACHED_REL",
    "SIM_PLACED_OVERLAP_REL",
    "CLAIM_DEPTH_REL",
    "SHORTFALL_FLOOR",
    "SHORTFALL_DECADES",
    "WEB_GRID_REL",
    "WORKING_EDGE_KEPT_REL",
    "PIECE_END_REL",
    "FIELD_DIFF_STEP_REL",
    "STEP_FIT_REL",
    "STEP_CORNER_DEG",
    "STEP_ARC_REL",
    "STEP_RUN_FIT_REL",
    "STEP_FUSE_FUZZY_REL",
    "STEP_BACK_FIT_SHARE",
    "STEP_BACK_CORNER_SLOPE",
    "STEP_VOLUME_DEFLECTION_REL",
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

# A normal given in a task file is unit-able only if its length exceeds this (task files
# give directions like [0, 1]; anything shorter than 1e-9 is a typo or a zero vector).
NORMAL_MIN_NORM = 1e-9
# Two consecutive normals of a family whose cosine is below this point in nearly opposite
# directions: interpolating between them passes through zero length.
NORMAL_FLIP_COS = -0.9

# A travel shorter than this (radians for angular mechanisms, fraction of the task size for
# lengths) is degenerate: the mechanism does not move.
TRAVEL_MIN_SPAN = 1e-9

# Newton iterations in the verifier stop at this step size relative to the task size;
# 1e-14 is ~50 ulp of float64 for a unit-size task.
NEWTON_TOL_REL = 1e-14
NEWTON_MAX_ITER = 50

# Two profile segments closer than this (relative to task size) are treated as touching
# when looking for self-intersections and conflicting families.
INTERSECT_TOL_REL = 1e-12
# Two families claiming the same orbit conflict when their normals there differ by more
# than this angle (radians): 1e-6 rad is far below any manufacturing tolerance yet far
# above the solver's own error (~1e-10 rad).
CONFLICT_ANGLE = 1e-6

# Quality bar of the local verification: a shipped design
# must meet its contacts to these tolerances; the CLI warns above them.
VERIFY_NORMAL_DEG = 1e-6
VERIFY_POSITION_REL = 1e-9

# The verifier screens each locus on LOCUS_COARSE configurations spread over the travel,
# then resamples each flagged interval at LOCUS_REFINE configurations to seed Newton.
# The screening rule is exact (see checks.local._seeds); two crossings of one locus closer than
# 1/LOCUS_COARSE of the travel (2.3 deg on a 150 deg travel) are reported as one. 64 is
# where `make bench` met the 20 ms core target (128: 22 ms, 48: 17 ms on the cam).
LOCUS_COARSE = 64
LOCUS_REFINE = 8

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

# The verifier's position error is the distance from the contact point to the nearest
# point of the moved profile whose normal matches the contact normal within this angle
# (deg): the point a wall through p would touch. It is the normal tolerance itself, so
# that a profile within the normal tolerance at p has no position error, including a flat
# face (Case III), which touches a wall along its whole length (a stricter value turns
# float64 noise in a flat face's tangent into a jump to the face's end).
WALL_TOUCH_DEG = VERIFY_NORMAL_DEG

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

# First-contact simulation (shapecli.checks.first_contact): the closing effector is screened on
# FIRST_CONTACT_GRID configurations and the first touch bisected to this fraction of the
# travel (the quality bar: <= 1e-9 of the travel).
FIRST_CONTACT_GRID = 512
FIRST_CONTACT_TOL_REL = 1e-10

# Grasp-stability study (shapecli.checks.stability): disk positions on the energy curve (odd, so
# that x = 0 is one of them; 4x denser than the 41 of the thesis's Fig. 26 resolution), and
# the half-width over which a parabola is fitted to measure the well's curvature U''(0).
STABILITY_POSITIONS = 161
STABILITY_FIT_HALF_WIDTH = 0.05
STABILITY_UPSAMPLE = 8

# A planned first contact is met when the simulated contact normal is within this angle of
# the planned one and the contact point within FIRST_CONTACT_POINT_REL x the object's size
# (disk radius, crack width) of it: the quality bar for "geometrically correct grasps"
# (thesis §8.2.2), two orders above what the exact solver leaves (~1e-8 deg, ~1e-12).
FIRST_CONTACT_NORMAL_DEG = 0.05
FIRST_CONTACT_POINT_REL = 1e-6
# Newton steps for the closest point of the smooth profile curve to an object, started at
# the nearest polyline vertex (quadratic convergence: 8 steps take a vertex-spacing start to
# round-off).
FIRST_CONTACT_NEWTON_ITER = 8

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

# A travel that widens to what the families need (shapecli.design.travel): by 2 % of the
# given travel's span beyond the families' configurations (the open finger then clears the
# first family's start), a slide at most 10 x the task's size either way.
TRAVEL_WIDEN_MARGIN_REL = 0.02
TRAVEL_WIDEN_SLIDE_REL = 10.0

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
# The spatial finger's bars: exact strips within 1e-6 deg before
# fitting; after fitting every constraint within 0.25 deg of its normal and 0.01 in of its
# point (2.3e-3 of the MLab task's 4.28 in size -- its strips' extent: 0.0098 in; relative
# here so mm tasks get the same share); first contacts within 0.5 deg of plan (and of the
# sphere's centre) and that share of the size of the planned point.
STRIP_NORMAL_DEG = 1e-6
SURFACE_NORMAL_DEG = 0.25
SURFACE_POSITION_REL = 2.3e-3
# Two grasps claim one part of the finger (shapecli.synth.claims) when a strip's point lies
# deeper than 1e-3 of the hand's size inside another grasp's object where the finger
# touches it: far above the strips' accuracy (1e-8), below the surface check's 2.3e-3.
CLAIM_DEPTH_REL = 1e-3
FIRST_CONTACT_3D_NORMAL_DEG = 0.5
# The working surface's mesh in design.json and the exports (across, along): 0.025 in across
# a 1 in finger, 0.01 in along 2 in.
SURFACE_EXPORT_GRID = (41, 201)
# Weight of F_yy^2 (bending across the finger) in the surface's smoothing relative to the
# thin-plate terms: 1e3 keeps cross-sections straight to ~1e-3 of the along-finger bending
# where only centre-line strips constrain the surface (measured: the MLab spheres' fill
# wrapped round them with weight 1 and touched 0.02 in off the centre line).
SURFACE_ACROSS_STIFFNESS = 1e3
# Refinement steps of the surface fit's banded normal equations (shapecli.geometry.surface.
# banded_least_squares): each gains back digits the squared condition number cost; two bring
# the MLab finger's coefficients within 2e-11 of a dense QR's (measured).
SURFACE_LSTSQ_REFINE = 2
# The spatial finger's solid for STL and STEP (across, along): 0.05 x 0.031 in on the MLab
# finger, whose working face its chords then leave by up to 1.8e-3 in (0.046 mm) across the
# crown (radius 0.173 in); coarse enough that sewing the fallback STEP's ~7k planar faces
# takes ~8 s (measured: 1.4 ms per triangle).
FINGER_MESH_GRID = (17, 81)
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
# The same solid for the grasp renders: 0.12 x 0.05 in on the MLab finger (2.3k triangles
# instead of 6.4k; the fifteen panels take 2.1 s instead of 2.8 s, measured) — finer than a
# 110 dpi panel shows.
FINGER_RENDER_GRID = (9, 41)
# Cylinders are screened against a coarser vertex grid of the finger (a line has no k-d
# tree query): 13 x 81 vertices, 0.08 x 0.025 in on the MLab finger; the smooth refinement
# that follows does not depend on it.
FIRST_CONTACT_3D_COARSE = (13, 81)
# Levenberg-Marquardt damping of the closest-point iteration, relative to trace(J^T J):
# negligible where the closest point is unique (quadratic convergence kept to ~1e-6), and
# bounded steps where it is not (a cylinder along a line contact).
LM_DAMPING = 1e-6
# Damped Newton steps of that iteration (its Hessian made positive where it is not:
# shapecli.checks.first_contact3d._saddle_free): a row stops once its residual is within
# FIRST_CONTACT_3D_CONVERGED rad of the surface's normal (the closest point), or once a
# step is rejected with the residual within FIRST_CONTACT_3D_STALLED of it (the squared
# distance then changes below float64's resolution: rows end at 1e-9-3e-9 rad), or once
# its damping reaches LM_STALLED (five rejected steps in a row, 1e-6 x 100^5: a closest
# point held on the outline's edge by the clipping never gets its residual along the
# normal); at most FIRST_CONTACT_3D_NEWTON_MAX steps (a lying cylinder started from a far
# coarse vertex takes 20-30).
FIRST_CONTACT_3D_NEWTON_MAX = 64
FIRST_CONTACT_3D_CONVERGED = 1e-10
FIRST_CONTACT_3D_STALLED = 1e-7
LM_STALLED = 1e4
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
# The finger body check (shapecli.checks.body) samples the solid's boundary with its mesh
# subdivided to edges of at most 2% of the part's size (0.09 in on the MLab finger, 40k
# points: a flat face's sag into a 0.375 in sphere between samples is then <= 3e-3 in).
BODY_SAMPLE_EDGE_REL = 0.02
# With exact entry angles (revolute joint, spheres) the body must not enter an object more
# than 1e-6 rad before the working surface's first touch (that touch is bisected to 1e-10
# of the travel; the margin only absorbs round-off of points on the surface's edge).
BODY_EXACT_MARGIN = 1e-6
# Points measured against cylinders' lines and boxes (the body check's points, the box
# screening's vertices; shapecli.checks.screen.lines_reach / boxes_reach) are grouped in
# cubes of this fraction of their extent: exact at any size; 0.1 (~0.35 in cubes on the
# MLab finger) measured fastest among 0.02-0.2 (0.17 s for 157 cylinders against 49k body
# points, 53 s measuring every point; 77 prisms 0.13 s vs 22 s with a k-d tree ball query).
POINT_CLUSTER_REL = 0.1
# ... and those cubes in turn in cubes 4x smaller, measured first (a lying cylinder's line
# passes within reach of most coarse cubes: 0.63 -> 0.10 s on the MLab body check; 2, 3, 6
# measured 3.48, 3.38, 3.78 s against 3.32 s for the whole verification).
POINT_CLUSTER_SPLIT = 4
# The screening skips the configurations an object's clearance d cannot close (d over the
# finger points' largest speed; screen.first_entries): only 0.999 of that span, so
# round-off in d, the speed and the grid step never skips the configuration of the entry.
ADVANCE_SAFETY = 0.999
# Two closed fingers collide when their solids overlap by more than 1e-9 x size^3 (4e-8 in^3
# on the MLab hand: round-off of manifold3d's booleans on touching faces is far below it).
COLLISION_VOLUME_REL = 1e-9


# --- strays gathered from the checks, the exporters and the field method ------------------
# Verification: two crossings of one contact point closer than this fraction of the travel
# are one crossing seen twice by the seeding (float64 noise on t, far below any real gap).
CROSSING_DISTINCT_REL = 1e-9
# Verification seeds: a seed's search reach is half the configuration step plus half the
# curve's point spacing, with this 20% margin so neighbouring seeds' reaches overlap.
SEED_REACH = 1.2
# Verification Newton: a step may leave the travel by this fraction of it (the crossing may
# sit on the travel's end); a converged crossing counts when its residual is within
# NEWTON_ACCEPT_FACTOR x NEWTON_TOL_REL x size and it lies inside the travel up to
# TRAVEL_INSIDE_REL of it (rounding of t on the travel's ends).
NEWTON_OVERSHOOT_REL = 0.01
NEWTON_ACCEPT_FACTOR = 1e3
TRAVEL_INSIDE_REL = 1e-12
# Exports: a family whose points lie this close to their chord (relative to its length
# squared) and whose normals vary by less than this is drawn as one straight segment.
STRAIGHT_REL = 1e-9
# Part outline: the web's fan must contain no working-edge point by more than this (of the
# part's size): rounding of the 2D booleans, not a real overlap.
FAN_INSIDE_REL = 1e-9
# Part outline: every working-edge point stays on the outline within this (of the size);
# manifold3d's CrossSection rounds to a 1e-8 grid in task units, so 1e-6 is far above that
# and far below anything a maker can see.
WORKING_EDGE_KEPT_REL = 1e-6
# Whole-part clearance: a gripper's part keeps this gap (of the finger's extent, profile
# and joint) to the palm over the configurations it uses; 1 % is 0.5-0.6 mm on the shipped
# grippers, above a printer's or a laser's kerf, so the printed fingers close freely.
PART_CLEARANCE_REL = 1e-2
# An overlap of two outlines counts when its area exceeds this (of the size squared): far
# below a clearance's, far above manifold3d's 1e-8 rounding of the booleans.
PART_OVERLAP_REL = 1e-9
# At its first contact an object may meet the part only at the working profile: the disk,
# shrunk by this (of the finger's extent), must not overlap the part. The profile's
# polyline cuts its curve by less (its chords' sag is under 1e-6 of the size).
PART_OBJECT_SLACK_REL = 1e-4
# The design search screens a candidate's whole part on a coarser sweep: its vertices move
# by at most this (of the task's size) between the configurations checked (the full check:
# a quarter of PART_OBJECT_SLACK_REL). An overlap missed between them is caught when the
# best candidates are verified in full.
SEARCH_PART_STEP_REL = 2e-3
# A robot file's joint stops where the whole part first meets the palm or the other finger
# (shapecli.checks.stops): the outlines are intersected at configurations between which
# the part's vertices move at most this (of the size; 0.08 mm on an 80 mm gripper: an
# overlap that starts and ends between two samples would be a sliver thinner than that),
# the finger solids of a hand at configurations its farthest point moves this far
# between (0.03 in on the MLab Hand; each boolean of its solids takes ~4 ms), ...
TRAVEL_STOP_STEP_REL = 1e-3
TRAVEL_STOP_HAND_STEP_REL = 5e-3
# ... and the first overlap is bisected to this (of the travel's span: ~2e-9 rad on a
# 110 deg travel, far below the joint limit's own give of ~1e-3 rad under the motor).
TRAVEL_STOP_XTOL = 1e-9
# ... and the palm keep-out it routes the web round from poses whose vertices move by up to
# this (of the finger's extent), with the convex hull between consecutive ones
# (shapecli.geometry.sweep.swept_hulls: the exact sweep grown as before, plus the arcs'
# sagitta): ~10x fewer poses than the full keep-out's half-clearance steps.
SEARCH_SWEEP_HULL_REL = 5e-2
# The routed web's grid cell (of the extent of the hub and the strip): 0.4 mm on a 60 mm
# finger. Its centre line keeps one cell more than the arm's half-width from the keep-out,
# so the cell sets only how close to shortest the route is, not the clearance.
WEB_GRID_REL = 6.7e-3
# First contact on a polyline: a foot point this close (of the piece's length) to a piece's
# end is at the end (the piece's normal there is the end normal, not the segment's).
PIECE_END_REL = 1e-12
# Field method (thesis §7.1): the step (of the loci's spacing) across the start point at
# which the interpolated field's t is compared to orient the integral curve.
FIELD_DIFF_STEP_REL = 1e-3
# STEP: the working edge's B-spline fit, relative to the part's size: far inside the 1e-4
# bar for the exported working edge, far above float64 noise; also the sewing tolerance.
STEP_FIT_REL = 1e-6
# STEP of a planar part: the outline's runs break at a turn above this (a polygon of the
# hub's 128 segments turns 2.8 deg per vertex, the back edge less; corners turn 45-180)
STEP_CORNER_DEG = 15.0
# ... and a vertex within this (of the part's size) of the hub's circle is on it (manifold3d
# keeps the circle's vertices to 1e-8 units)
STEP_ARC_REL = 1e-6
# ... and a curved run becomes a B-spline when the fit stays this close (of the part's size)
# to the polyline (else its halves are fitted, down to straight segments): 10x the working
# edge's fit, still under a thousandth of a millimetre on the shipped parts
STEP_RUN_FIT_REL = 1e-5
# The hand finger's B-rep: where the exact fuse of the slab with the web and hub is not one
# valid solid, the fuse fuzzy by this (of the finger's length) is tried (the exact one makes
# every shipped finger; the fuzzy one split the MLab and spatial_revolute_example fingers in
# two solids once the web took the mesh's whole rim)
STEP_FUSE_FUZZY_REL = 1e-4
# STEP of a hand finger: the back's B-spline, through the mesh's back vertices, keeps within
# this share of the local thickness of the mesh's back at its cells' centres: so the slab's
# front and back cannot meet (the shipped fingers' keep within 0.025 of it; a fold or a
# wave is far beyond)
STEP_BACK_FIT_SHARE = 0.5
# ... and is C0 (as the mesh) at rows where its offset changes slope by more than this (a
# length per length): where the offset leaves its share limit for FINGER_OFFSET_SLOPE
# (0.36-2 on the MLab finger) a C2 spline through the mesh's vertices swung 0.07 mm out of
# the mesh; elsewhere the slope changes by at most 0.04 a row there.
STEP_BACK_CORNER_SLOPE = 0.1
# STEP volume read-back: measured on OCP's tessellation of the solid with this deflection (of
# its size): within 1e-4 of the STL's on the shipped parts, 3.5 s and 0.5 GB on the MLab
# finger (1e-6 took 260 s and 21 GB); OCP's integration, BRepGProp, drifted by 3 % on a
# plate bounded by long B-spline edges.
STEP_VOLUME_DEFLECTION_REL = 1e-4
# A failing search candidate is scored by how far each object misses its check
# (shapecli.checks.shortfall): any failure counts at least SHORTFALL_FLOOR, rising with the
# decades its worst error exceeds the limit, up to 1 at SHORTFALL_DECADES decades (the
# planar point limit is 1e-6 of the size: a contact on the wrong family is ~6 decades off).
SHORTFALL_FLOOR = 0.25
SHORTFALL_DECADES = 6.0
# The search screens a hand's first touches on this many configurations (the full check:
# FIRST_CONTACT_GRID): a touch that starts and ends between two of them can be missed by
# the screen, never by the verification of the best candidates.
SEARCH_CONTACT_GRID = 128
# The physics check (shapecli.sim): an object rests once it moves less than 1e-3 of its
# radius per second (and turns less than 1e-3 rad/s), looked at every 0.05 s from the
# closing time on, for at most 5 closing times (a disk jammed off its plan by friction
# creeps on at ~1e-2 r/s and is waited for); it is still where it was placed until it has
# moved 1e-3 of its radius (a first touch after that is another finger's push, not the
# plan's); a hold keeps it when every finger still touches it over the hold's last fifth
# (a contact between a mesh piece and the object can flicker off for a single step).
SIM_SETTLED_REL = 1e-3
SIM_MOVED_REL = 1e-3
SIM_SETTLE_CHUNK_S = 0.05
SIM_SETTLE_MAX = 5
SIM_HELD_SHARE = 0.2
# A lifted disk (shapecli.sim.lift) has reached its planned lift when it rests within 2 % of
# its radius of it: the quality bar for a settled contact, in the lift's one coordinate.
SIM_LIFT_REACHED_REL = 0.02
# An object placed where it overlaps a finger or the palm by more than 2 % of its radius
# (the open hand's fingers, a turned long object) is not simulated: MuJoCo would throw it
# out of the overlap, not grasp it. An object resting on the palm, as planned, overlaps it
# by the contact's margin only (~1e-4 of the radius).
SIM_PLACED_OVERLAP_REL = 0.02
