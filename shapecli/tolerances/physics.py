"""Tolerances of the physics check (MuJoCo), each with the reason for its value (see
:mod:`shapecli.tolerances`)."""

__all__ = [
    "SIM_COACD_THRESHOLD",
    "SIM_CONVEX_VOLUME_REL",
    "SIM_HELD_SHARE",
    "SIM_LIFT_REACHED_REL",
    "SIM_MOVED_REL",
    "SIM_PIECE_AREA_REL",
    "SIM_PIECE_VOLUME_REL",
    "SIM_PLACED_OVERLAP_REL",
    "SIM_REACH_REL",
    "SIM_SETTLED_REL",
    "SIM_SETTLE_CHUNK_S",
    "SIM_SETTLE_MAX",
]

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

# A planar finger's convex piece under 1e-7 of the finger's extent squared is a sliver of
# the outline's triangulation, not a part of the finger: MuJoCo refuses its mesh (volume
# too small) and it could carry no contact. The shipped fingers' smallest real pieces are
# 7e-6 of it; the one sliver seen (a revolute stability finger's) 4e-9.
SIM_PIECE_AREA_REL = 1e-7

# A grasp's fingers start just short of where they first touch the object
# (shapecli.sim.drive.approach); a contact planned at the travel's very end (a target
# whose first object is met at the stop: tasks/outline_gripper's smallest nut) is looked
# for 1e-6 of the travel past it: MuJoCo makes no contact between geoms that only touch
# (its margin is 0) and the kinematic touch there is ~1e-10 of the travel deep, while
# 1e-6 of it sinks a finger ~1e-7 m (a 50 mm lever), far below the settled penetration.
SIM_REACH_REL = 1e-6

# An object mesh is convex, and MuJoCo's hull of it is the object itself, when its volume
# is its convex hull's to 1e-6 (relative): a convex mesh's float64 volume matches its
# hull's to ~1e-14, and a concavity holding under 1e-6 of the volume (a cube a hundredth
# of the object's size on a side) is below the physics check's own bars (a settled
# contact within 2 % of the size). Any other mesh is cut into convex pieces by CoACD
# (shapecli.sim.convex_pieces).
SIM_CONVEX_VOLUME_REL = 1e-6

# CoACD's concavity threshold (its own default): a piece's hull lies within 0.05 of half
# the mesh's largest extent (CoACD's unit: it scales the mesh into [-1, 1]) of the part it
# hulls, as CoACD measures it on its samples of the surface. Lower it for an object whose
# concavity a finger reaches into (more pieces, slower).
SIM_COACD_THRESHOLD = 0.05

# A convex piece under 1e-9 of the object's volume is a sliver of CoACD's cuts (a plane
# grazing a face), not a part of the object: at most 1e-3 of the object's size across
# were it a cube, far under the physics check's bars, while MuJoCo refuses a mesh whose
# volume it cannot resolve. Such a piece is dropped.
SIM_PIECE_VOLUME_REL = 1e-9
