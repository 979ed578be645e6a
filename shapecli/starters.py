"""Commented starter task files for `shapecli new KIND NAME.yaml`, valid as written.

Each is a shipped task (tasks/) with the name replaced; tests check that every starter
loads and synthesises.
"""

from __future__ import annotations

__all__ = ["STARTERS", "PLANNED_STARTERS", "starter"]

STARTERS = {
    "cam": """# Rock-climbing cam lobe (thesis §1.1, §6.1.1 Case I).
# The lobe turns about its axle at the origin. Against a crack's wall it must always push at
# the camming angle beta = 13.5 deg (Raymond Jardine's cam): the angle between the wall's
# normal and the line from the axle to the contact point. Walls of every width meet the lobe
# along one line through the axle, so the contact family is that line with a constant normal,
# and the exact shape is the logarithmic spiral r = C exp(-theta tan beta).
name: {name}
units: mm
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-10, 140]        # the lobe opens counter-clockwise as the crack widens
contacts:
  - name: wall
    # contact points along +y from the axle: half crack widths 15 mm .. 26 mm
    # (about a #1 cam's range, 30-52 mm cracks)
    points: [[0, 15], [0, 26]]
    # effector-outward normal at 13.5 deg to the contact line: (-sin 13.5, cos 13.5)
    normal: [-0.2334453638559054, 0.9723699203976766]
    samples: 200
    start_deg: 0                # the narrowest crack is met at t = 0
export:
  formats: [svg, dxf, stl, 3mf, step]
  part:
    thickness: 6                # lobe thickness
    back_offset: 8              # plate width behind the working edge
    hub_radius: 6
    bore_diameter: 4            # axle
""",
    "gripper": """# Scale-invariant gripper (thesis §6.2.1, Fig. 19 and 21a; Case II of §6.1.2).
# Disks of radius 15-30 mm rest on the palm (y = 0) at its centre. Each finger must touch
# every disk 30 deg above its equator, the normal through the disk's centre: with the palm
# that is the equilateral triangular grasp of Fig. 19 at every size. The right finger turns
# counter-clockwise about a joint beside and below the palm (40, -15); the left finger is its
# mirror image. The joint's height matters: on the palm line (y = 0) the distal part of the
# finger would cut into the smaller disks before the planned contact -- the first-contact
# check reports that (try it: center [40, 0]).
name: {name}
units: mm
mechanism:
  type: revolute
  center: [40, -15]
  travel_deg: [-20, 90]
targets:
  - type: disk_scale
    name: disks
    radius: [15, 30]
    contact_angle_deg: 30       # the equilateral triangular grasp (palm at -90, left at 150)
    samples: 40
    start_deg: 20               # the smallest disk is met with the finger turned 20 deg in
gripper:
  fingers: 2
  symmetry: mirror
  axis_x: 0
  palm: {height: 0, half_width: 40, thickness: 6}
export:
  formats: [svg, stl]
  part:
    thickness: 8
    back_offset: 6
    hub_radius: 7
    bore_diameter: 5
""",
    "linkage": """# A pusher on a Hoekens straight-line linkage (thesis Fig. 11-14, §7).
# Crank pivot at the origin, rocker pivot at (20, 0), links 10 : 25 : 25 mm; the effector is
# fixed to the coupler, whose point 50 mm along it runs along the line y = 40 while the
# crank turns through the half-turn away from the rocker pivot (crank angle 90..270 deg).
# The pusher must meet a wall tilted 10 deg from vertical standing further out the higher
# the contact (6 mm at 34 mm height to 16 mm at 46 mm),
# always pushing along the wall's normal: the loci are not circles, so no closed form exists.
name: {name}
units: mm
mechanism:
  type: hoekens
  origin: [0, 0]
  scale: 10                     # crank length; coupler and rocker 25, ground 20
  crank_angle_deg: 180          # t = 0 with the crank pointing away from the rocker pivot
  travel_deg: [-80, 80]
contacts:
  - name: face
    points: [[6, 34], [16, 46]]   # walls further out as they get higher
    normal: [-0.984807753012208, 0.17364817766693033]
    samples: 200
    start_deg: 30
""",
    "mlab-hand": """\
# The MLab Hand's finger (thesis §8.2.3, Fig. 34-39; DESIGN.md §6), in inches as in the thesis.
# A palm disk of radius 2 in in z = 0; three identical fingers at 120 deg, each on a joint at
# the palm's rim whose axis is tangent to the rim (finger 0: through (2, 0, -0.5), axis -y), so
# t > 0 turns the upright finger towards the palm's centre. shapecli synthesises finger 0's
# working surface x = F(y, z) (it faces the palm's centre at t = 0) through the strips the
# grasps ask for, checks it at every strip sample, and closes the finger on 157 objects of
# each grasp (4x denser than the samples); fingers 1 and 2 make the same contacts turned by
# 120 and 240 deg (the objects sit on the palm's axis).
#
# This version makes three of the thesis's five grasps at the thesis's sizes: spheres
# enveloped (0.75-1.5 in) and held at the fingertips (0.375-0.75 in), and upright cylinders
# (0.125-0.5 in) held square on. All three strips lie in the finger's centre plane, so they
# are solved and joined as the planar finger is (tasks/mlab_planar_spheres.yaml): G2 bridges.
# Along the finger: the enveloping cradle, a 0.1 in knuckle, the cylinder pad, the sphere
# pad. The numbers come from the check:
#  - the joint is 0.5 in below the palm's surface: at DESIGN.md §6's 0.25 in above it the
#    enveloping contacts first approach the joint and then recede (a cusp; tests pin it);
#  - elevation 26 deg: at 30 deg the three fingertips meet on the palm's axis round the
#    0.75 in sphere; below ~26 deg the finger's proximal end cuts the larger enveloped spheres;
#  - the cylinders are touched 1.9 in up, on a convex pad just past the knuckle, not at the
#    very tip (DESIGN.md §6 says 3.0 in): a cylinder stands the whole height of the finger,
#    so its contact must be the finger's innermost point at that t; past the sphere pad
#    (normals 2-12 deg up) a 3.0 in tip is not, and all 157 cylinders are first touched by
#    the sphere pad, 9.8 deg off. Above the knuckle the pad's normals rise steadily from the
#    knuckle (-8 deg at r = 0.5 in) through the cylinders' (to +1 deg at 0.125 in) to the
#    spheres' (3-12 deg): a convex distal finger, each object touched at its own support point;
#  - so the fingertip spheres are held 2.6 in up (2.2 in leaves no room for the cylinder pad)
#    and their start is -11.4 deg: the pads' normals must keep rising across the 0.17 in
#    bridge between them. Measured window: -11.5..-11.3 deg pass; at -11.62 (the
#    least-bending start) the bridge dips and the cylinders under 0.18 in are touched on it
#    0.15 in off, at -11.2 it bulges and the largest spheres are touched on it 4.4 deg off;
#  - the finger narrows from 1 in to 0.4 in above z = 1.45 in: closed on a 0.125 in cylinder,
#    three pads meet round it in a triangle of side 2 x 0.125 x tan 60 = 0.43 in; and a 1 in
#    wide distal part reaches into its neighbours' sectors round the 0.75 in sphere;
#  - 160 knot intervals along the finger, spaced by its turning, resolve the knuckle (with
#    128 three enveloped spheres near r = 1.48 in are touched up to 0.83 deg off; 160 and
#    224: within 0.22 deg).
# Prismatic enveloping and pinch grasps are implemented but no finger here makes them yet.
name: {name}
units: in
mechanism:
  type: revolute3d
  point: [2, 0, -0.5]
  axis: [0, -1, 0]
  travel_deg: [-60, 90]
hand:
  palm_radius: 2
  fingers: 3
  # finger 0's working surface at t = 0; its height range is that of the strips and bridge
  outline: {width: 1.0, tip_width: 0.4, taper_z: [1.45, 1.6]}
  surface: {intervals: [4, 160], smoothing: 1.0e-7}
  part: {thickness: 0.2, hub_radius: 0.2, palm_thickness: 0.25}
  grasps:
    - type: circular_enveloping         # spheres resting on the palm, proximal region
      name: enveloping
      radius: [0.75, 1.5]
      elevation_deg: 26
      samples: 40
      start_deg: 0
    - type: prismatic_fingertip         # upright cylinders on the palm's axis, square on
      name: cylinders
      radius: [0.125, 0.5]
      height: 1.9
      samples: 40
      start_deg: -8
    - type: circular_fingertip          # smaller spheres held 2.6 in up, distal region
      name: fingertip
      radius: [0.375, 0.75]
      height: 2.6
      elevation_deg: -15
      samples: 40
      start_deg: -11.4
""",
}
# Kinds named by an issue that need later work (none left).
PLANNED_STARTERS: tuple[str, ...] = ()


def starter(kind: str, name: str) -> str:
    """The starter text of ``kind`` with its task name set to ``name``."""
    return STARTERS[kind].replace("{name}", name)
