"""Tolerances of the exports (STEP fits, meshes, drawings), each with the reason for its value (see
:mod:`shapecli.tolerances`)."""

__all__ = [
    "FINGER_RENDER_GRID",
    "STRAIGHT_REL",
    "STEP_FIT_REL",
    "STEP_CORNER_DEG",
    "STEP_ARC_REL",
    "STEP_RUN_FIT_REL",
    "STEP_FUSE_FUZZY_REL",
    "STEP_BACK_FIT_SHARE",
    "STEP_BACK_CORNER_SLOPE",
    "STEP_VOLUME_DEFLECTION_REL",
]

# The same solid for the grasp renders: 0.12 x 0.05 in on the MLab finger (2.3k triangles
# instead of 6.4k; the fifteen panels take 2.1 s instead of 2.8 s, measured) — finer than a
# 110 dpi panel shows.
FINGER_RENDER_GRID = (9, 41)

# Exports: a family whose points lie this close to their chord (relative to its length
# squared) and whose normals vary by less than this is drawn as one straight segment.
STRAIGHT_REL = 1e-9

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
