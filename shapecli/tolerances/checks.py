"""Tolerances of the checks and the designs (local verification, first contact, body, part
clearance, margins), each with the reason for its value (see :mod:`shapecli.tolerances`)."""

__all__ = [
    "NEWTON_TOL_REL",
    "NEWTON_MAX_ITER",
    "VERIFY_NORMAL_DEG",
    "LOCUS_COARSE",
    "LOCUS_REFINE",
    "WALL_TOUCH_DEG",
    "FIRST_CONTACT_GRID",
    "FIRST_CONTACT_TOL_REL",
    "STABILITY_POSITIONS",
    "STABILITY_FIT_HALF_WIDTH",
    "STABILITY_UPSAMPLE",
    "FIRST_CONTACT_NORMAL_DEG",
    "FIRST_CONTACT_POINT_REL",
    "FIRST_CONTACT_NEWTON_ITER",
    "TRAVEL_WIDEN_MARGIN_REL",
    "TRAVEL_WIDEN_SLIDE_REL",
    "STRIP_NORMAL_DEG",
    "SURFACE_NORMAL_DEG",
    "SURFACE_POSITION_REL",
    "FIRST_CONTACT_3D_NORMAL_DEG",
    "SURFACE_EXPORT_GRID",
    "FINGER_MESH_GRID",
    "CURVATURE_GRID",
    "OUTLINE_CORNER_DEG",
    "FIRST_CONTACT_3D_COARSE",
    "LM_DAMPING",
    "FIRST_CONTACT_3D_NEWTON_MAX",
    "FIRST_CONTACT_3D_CONVERGED",
    "FIRST_CONTACT_3D_STALLED",
    "LM_STALLED",
    "BODY_SAMPLE_EDGE_REL",
    "BODY_EXACT_MARGIN",
    "POINT_CLUSTER_REL",
    "POINT_CLUSTER_SPLIT",
    "ADVANCE_SAFETY",
    "COLLISION_VOLUME_REL",
    "CROSSING_DISTINCT_REL",
    "SEED_REACH",
    "NEWTON_OVERSHOOT_REL",
    "NEWTON_ACCEPT_FACTOR",
    "TRAVEL_INSIDE_REL",
    "PART_CLEARANCE_REL",
    "PART_OBJECT_SLACK_REL",
    "TRAVEL_STOP_STEP_REL",
    "TRAVEL_STOP_HAND_STEP_REL",
    "TRAVEL_STOP_XTOL",
    "SEARCH_SWEEP_HULL_REL",
    "PIECE_END_REL",
    "SHORTFALL_FLOOR",
    "SHORTFALL_DECADES",
    "PART_SHORTFALL_DECADES",
]

# Newton iterations in the verifier stop at this step size relative to the task size;
# 1e-14 is ~50 ulp of float64 for a unit-size task.
NEWTON_TOL_REL = 1e-14

NEWTON_MAX_ITER = 50

# Quality bar of the local verification: a shipped design
# must meet its contacts to these tolerances; the CLI warns above them.
VERIFY_NORMAL_DEG = 1e-6

# The verifier screens each locus on LOCUS_COARSE configurations spread over the travel,
# then resamples each flagged interval at LOCUS_REFINE configurations to seed Newton.
# The screening rule is exact (see checks.local._seeds); two crossings of one locus closer than
# 1/LOCUS_COARSE of the travel (2.3 deg on a 150 deg travel) are reported as one. 64 is
# where `make bench` met the 20 ms core target (128: 22 ms, 48: 17 ms on the cam).
LOCUS_COARSE = 64

LOCUS_REFINE = 8

# The verifier's position error is the distance from the contact point to the nearest
# point of the moved profile whose normal matches the contact normal within this angle
# (deg): the point a wall through p would touch. It is the normal tolerance itself, so
# that a profile within the normal tolerance at p has no position error, including a flat
# face (Case III), which touches a wall along its whole length (a stricter value turns
# float64 noise in a flat face's tangent into a jump to the face's end).
WALL_TOUCH_DEG = VERIFY_NORMAL_DEG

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

# A travel that widens to what the families need (shapecli.design.travel): by 2 % of the
# given travel's span beyond the families' configurations (the open finger then clears the
# first family's start), a slide at most 10 x the task's size either way.
TRAVEL_WIDEN_MARGIN_REL = 0.02

TRAVEL_WIDEN_SLIDE_REL = 10.0

# The spatial finger's bars: exact strips within 1e-6 deg before
# fitting; after fitting every constraint within 0.25 deg of its normal and 0.01 in of its
# point (2.3e-3 of the MLab task's 4.28 in size -- its strips' extent: 0.0098 in; relative
# here so mm tasks get the same share); first contacts within 0.5 deg of plan (and of the
# sphere's centre) and that share of the size of the planned point.
STRIP_NORMAL_DEG = 1e-6

SURFACE_NORMAL_DEG = 0.25

SURFACE_POSITION_REL = 2.3e-3

FIRST_CONTACT_3D_NORMAL_DEG = 0.5

# The working surface's mesh in design.json and the exports (across, along): 0.025 in across
# a 1 in finger, 0.01 in along 2 in.
SURFACE_EXPORT_GRID = (41, 201)

# The spatial finger's solid for STL and STEP (across, along): 0.05 x 0.031 in on the MLab
# finger, whose working face its chords then leave by up to 1.8e-3 in (0.046 mm) across the
# crown (radius 0.173 in); coarse enough that sewing the fallback STEP's ~7k planar faces
# takes ~8 s (measured: 1.4 ms per triangle).
FINGER_MESH_GRID = (17, 81)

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

# Whole-part clearance: a gripper's part keeps this gap (of the finger's extent, profile
# and joint) to the palm over the configurations it uses; 1 % is 0.5-0.6 mm on the shipped
# grippers, above a printer's or a laser's kerf, so the printed fingers close freely.
PART_CLEARANCE_REL = 1e-2

# At its first contact an object may meet the part only at the working profile: the disk,
# shrunk by this (of the finger's extent), must not overlap the part. The profile's
# polyline cuts its curve by less (its chords' sag is under 1e-6 of the size).
PART_OBJECT_SLACK_REL = 1e-4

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

# First contact on a polyline: a foot point this close (of the piece's length) to a piece's
# end is at the end (the piece's normal there is the end normal, not the segment's).
PIECE_END_REL = 1e-12

# A failing search candidate is scored by how far each object misses its check
# (shapecli.checks.shortfall): any failure counts at least SHORTFALL_FLOOR, rising with the
# decades its worst error exceeds the limit, up to 1 at SHORTFALL_DECADES decades (the
# planar point limit is 1e-6 of the size: a contact on the wrong family is ~6 decades off).
SHORTFALL_FLOOR = 0.25

SHORTFALL_DECADES = 6.0

# ... and a whole-part clearance row by its largest overlap's decades over the check's limit
# up to this many: the limit is 1e-9 of the size squared (PART_OVERLAP_REL), so an overlap
# of the size squared counts 1 and the search can follow a hub or a plate out of the palm.
PART_SHORTFALL_DECADES = 9.0

# The working surface's curvature is sampled on this grid (across, along) over its outline:
# the MLab finger's knot cells are 0.2 in across and ~0.01 in along (320 intervals over
# 2.5 in): 21 points across and 1001 along put 5 and 3 points in each, enough to find the
# tightest bend of a bicubic to a few per cent.
CURVATURE_GRID = (21, 1001)

# A planar part's outline is polygons: its curves are sampled finely (the hub's and bore's
# 128-gons turn 2.8 deg a vertex; the back edge turns as the working profile's samples,
# measured up to 4.6 deg on the shipped parts), its pieces meet at corners (the strip's
# ends, the web's and the flange's roots: 19-91 deg on the shipped parts). A vertex that
# turns more than this is a corner (radius 0), not a sample of a curve.
OUTLINE_CORNER_DEG = 10.0
