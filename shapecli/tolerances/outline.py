"""Tolerances of outline targets (a user's polygon, DXF or SVG outline: reading the file,
planning the contact on it), each with the reason for its value (see
:mod:`shapecli.tolerances`). Lengths are shares of the outline's size (its largest
distance from its centroid) or of the drawing's extent, as named."""

__all__ = [
    "OUTLINE_CENTROID_REL",
    "OUTLINE_CLOSE_REL",
    "OUTLINE_COPY_REL",
    "OUTLINE_DUPLICATE_REL",
    "OUTLINE_FLATTEN_REL",
    "OUTLINE_NORMAL_DEG",
    "OUTLINE_ON_REL",
    "OUTLINE_SEATED_REL",
    "OUTLINE_SMOOTH_CORNER_DEG",
    "OUTLINE_VERTEX_REL",
]

# A path or a chain of DXF entities closes when its ends are this close (share of the
# drawing's extent): CAD programs write joined ends to ~1e-9 relative (a float's printed
# digits); 1e-6 accepts every real file's joints and still refuses a visible gap (1 um on a
# 1 m drawing).
OUTLINE_CLOSE_REL = 1e-6

# Consecutive vertices closer than this (share of the extent) are one vertex: a closed
# LWPOLYLINE that also repeats its first vertex, flattened curves meeting at a joint.
OUTLINE_DUPLICATE_REL = 1e-9

# Curves (arcs, circles, ellipses, bulges, splines, Bezier segments) are flattened to chords
# whose sagitta (a chord's largest distance from its curve) is at most this share of the
# outline's extent (DXF: of the layer's; SVG: of the element's where it is drawn), whatever
# their radius: each curve's chord count follows from a bound on its second derivative
# (shapecli.geometry.flatten: a chord over a parameter step h is within h^2 max|c''| / 8),
# the SVG transforms' largest stretch included; a DXF SPLINE takes ezdxf's adaptive
# flattening to this distance. The vertices lie on the curve (its exact geometry, not a
# Bezier approximation of it, which is off a circle by 2.7e-4 of its radius). A chord's
# normal is off the curve's by at most sqrt(2 x sagitta / radius): ~0.4 deg on a circle
# filling the drawing, at ~454 chords a circle -- below the first-contact check's normal
# limit, and few enough edges for the check (vectorised over points x edges) to stay quick.
# A fillet of radius r turns from chord to chord by sqrt(8 x sagitta / r): a contact on a
# fillet under ~8 % of the extent meets corners, not a smooth curve
# (OUTLINE_SMOOTH_CORNER_DEG).
OUTLINE_FLATTEN_REL = 1.2e-5

# A contact point within this share of the size of the outline lies on it (the user types
# a vertex's coordinates to ~7 digits); farther, it is refused.
OUTLINE_ON_REL = 1e-6

# A contact within this share of the size of a vertex is at the vertex, whose normal is
# undefined (an edge's normal within this of its end would be a guess between two).
OUTLINE_VERTEX_REL = 1e-6

# A normal given for a contact on an edge (not a vertex) must be the edge's to this angle:
# the finger touches an edge flat, with the edge's normal (a normal typed to 4 digits is
# ~0.006 deg off; the first-contact check's own normal limit is 0.05 deg).
OUTLINE_NORMAL_DEG = 0.01

# An outline's planned contact lies on an edge. A finger slightly concave across that edge
# touches the edge's ends (or the next corner) first and the object settles on them: it is
# seated as planned when, at that first touch, the planned point is within this share of
# the size of the finger. A 256-gon of a disk on the disk's finger is seated to ~4.5e-5 (a
# chord of 1.4 deg against the finger's curvature); 1e-4 of a 10 mm nut is 1 um, below any
# part's tolerance. A finger that really cups the edge (a larger gap) fails: the object is
# held by its corners, not where planned.
OUTLINE_SEATED_REL = 1e-4

# A ray of ``support_deg`` through a vertex that turns the outline by at most this is a point
# of a smooth curve flattened to chords (OUTLINE_FLATTEN_REL turns a drawing-sized circle's
# chords by ~0.6 deg, a 256-gon's by 1.4 deg): its normal is the bisector of the two chords'.
# A sharper corner (a hexagon's 60 deg) has no one normal, and the contact is refused.
OUTLINE_SMOOTH_CORNER_DEG = 2.0

# The first-contact check takes polygons that are copies of one outline (scaled, turned,
# moved or mirrored, vertex for vertex: a target's family on both fingers) as one
# reference and a similarity each, and computes what it needs of the shape (centroid,
# circumscribed and inner circles, run lengths, vertex tree) once per reference. A polygon
# is a copy when each vertex is within this share of its size (the distance between two of
# its vertices) of the reference's image; making a copy rounds its vertices by ~1e-15 of
# the size (~1e-13 for an outline placed ~100 sizes from the origin), and the check's bounds
# add the distance found. The bounds' own slack is 1e-12 of the size: a copy's rounding
# stays below it. A polygon that is not a copy is its own reference (only slower).
OUTLINE_COPY_REL = 1e-13

# The first-contact check moves an outline's centroid alone into the effector frame (not
# its every vertex) to ask whether the profile reaches the disk inside it about the
# centroid. On outlines of few edges (up to LOCAL_EDGES), whose every other distance is
# measured on the moved vertices, so is this one where its value counts (it is the gap)
# or its sign is rounding: within this share of the outline's size of zero (an edge flat
# on a straight finger: the inner disk touches the finger). Moving the centroid or the
# vertices differs by ~1e-15 of the size; 1e-9 is far above that and still picks out only
# touching outlines.
OUTLINE_CENTROID_REL = 1e-9
