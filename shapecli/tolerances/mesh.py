"""Tolerances of mesh objects (a user's STL, OBJ or PLY for the hand: planning the contact
on it, checking the finger against its facets), each with the reason for its value (see
:mod:`shapecli.tolerances`). Lengths are shares of the mesh's size (its bounding box's
diagonal) unless named otherwise."""

__all__ = [
    "BODY_MESH_SAMPLE_REL",
    "MESH_ON_REL",
    "MESH_PALM_SPAN_MAX",
    "MESH_PLANE_SNAP_DEG",
    "MESH_PLANE_SNAP_REL",
    "MESH_SUPPORT_FIT_REL",
    "MESH_SUPPORT_NEIGHBOURS",
    "MESH_SUPPORT_REFITS",
    "MESH_SWEEP_CELLS",
    "MESH_SWEEP_SAFETY",
    "MESH_SYMMETRY_REL",
]

# The smooth support point's quartic height field (15 terms) is fitted to this many
# vertices nearest the support vertex: its 1- to 3-rings on a regular triangulation
# (1 + 6 + 12 + 18 = 37). Measured on an icosphere of subdivision 4, 200 directions: a
# quartic on 36 vertices finds the sphere's point to 1.9e-6 r (a quadratic on 12: 3.3e-5 r;
# a cubic on 24: 2.5e-4 r, its odd terms taking up the quartic's asymmetrically).
MESH_SUPPORT_NEIGHBOURS = 36

# The fit follows the mesh when no fitted vertex is off it by more than this share of
# the size: on a tessellated sphere of 20-200 facets round its circumference the quartic
# terms a quartic misses are below 1e-6 of the size; a box's corner or an edge's crease
# is off by its whole facet (0.05 and more), and so is kept polyhedral.
MESH_SUPPORT_FIT_REL = 2e-4

# A mesh is unchanged by the hand's 120 deg turn when every turned vertex lands on a vertex
# to this share of its size: a revolved solid sampled at a multiple of 3 segments maps onto
# itself to rounding (1e-15); a file's printed digits (STL's float32) to ~1e-7.
MESH_SYMMETRY_REL = 1e-6

# The height field is fitted round the support vertex, then again round the point found:
# a neighbourhood centred on the stationary point cancels the slope of the terms the fit
# misses; a third fit moves the point by rounding only.
MESH_SUPPORT_REFITS = 2

# The finger's body is screened against a user's mesh by points covering the mesh's surface
# (its vertices, and points on faces longer than this share of its size): the clearance
# bound is the nearest point's distance less their cover, so coarser points only skip
# fewer configurations, never miss an entry (that is tested by ray parity).
BODY_MESH_SAMPLE_REL = 0.02

# A mesh's support point this close to finger 0's plane (share of the mesh's size) is put in
# it: the smooth support point is found to ~2e-6 of the radius on a tessellated sphere, so a
# point nearer the plane than 5x that is in it as far as the fit can tell; in the plane, the
# strip is solved and joined with the centre-line strips (synthesis' PLANE_TOL_REL is 1e-9).
MESH_PLANE_SNAP_REL = 1e-5

# A contact the user places on a mesh is on it when within this share of its size of the
# surface: a point read off a CAD model to 3-4 digits (1e-4 of a 50 mm part), the fit's own
# projection (5e-5 r on a tessellated sphere), with room; a point a visible distance off
# (1 mm on a 50 mm part) is refused.
MESH_ON_REL = 1e-3

# ... and a given point's normal (the fitted surface's) this close to finger 0's plane is
# turned into it: the fit's normal is the sphere's to 0.002 deg on a tessellated sphere.
MESH_PLANE_SNAP_DEG = 0.01

# The revolute finger's surface is tabulated as its angle about the joint's axis over
# (radius, axial) on square cells of this share of the outline's larger side (1/256: 0.006
# in on the MLab finger, a bilinear error bound of ~1e-6 rad there), so that a mesh's first
# touch is bracketed to its faces' sag (checks.mesh_sweep); finer costs the table's
# inversion (4x the nodes), coarser widens the bracket.
MESH_SWEEP_CELLS = 256

# The table's error and the turn's curvature are bounded by its second differences' largest
# values times this: a difference averages the derivative over two cells, so a peak
# narrower than that is underestimated, by at most half on the smoothed (1e-7) surfaces
# the fits give (their curvature varies over tens of cells).
MESH_SWEEP_SAFETY = 2.0

# A mesh object more than this many times the palm's diameter across in the palm's plane
# (at its largest scale) is refused as read in the wrong units: fingers standing on the
# palm's rim close on objects about the palm's size, and a file 25.4 or 1000 times too big
# (an STL or PLY has no units) lands far past it, where a long bar across the palm (twice
# its diameter) does not.
MESH_PALM_SPAN_MAX = 5.0
