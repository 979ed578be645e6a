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
# The MLab Hand's finger (thesis §8.2.3, Fig. 34-39; docs/conventions.md §6) as a specification, in
# inches as in the thesis: what the hand must grasp, not how the finger does it. The design
# search finds the rest, grasp by grasp (`shapecli synth tasks/mlab_hand.yaml --jobs 2 --budget
# 300`, 3 min on 2 cores); tasks/mlab_hand.resolved.yaml is what it found (seed 0), which
# `shapecli synth` makes and proves without searching.
#
# A palm disk of radius 2 in in z = 0; three identical fingers at 120 deg, each on a joint at
# the palm's rim whose axis is tangent to the rim (finger 0: through (2, 0, -0.5), axis -y), so
# t > 0 turns the upright finger towards the palm's centre. shapecli synthesises finger 0's
# working surface x = F(y, z) (it faces the palm's centre at t = 0) through the strips the
# grasps ask for, checks it at every strip sample, and closes the fingers on 1088 objects
# (4x denser than the samples): fingers 1 and 2 make the same contacts turned by 120 and
# 240 deg (spheres and cylinders on the palm's axis); a pinch is made by fingers 1 and 2.
#
# The thesis's five grasps at the thesis's sizes: spheres enveloped (0.75-1.5 in) and held at
# the fingertips (0.375-0.75 in), upright cylinders (0.125-0.625 in) held square on, square
# prisms (0.25-1 in) pinched between fingers 1 and 2, and cylinders (0.75-1 in) lying on the
# palm, enveloped by all three fingers. Along the finger: the proximal flanks (the lying
# cylinders' fingers 1 and 2), the enveloping cradle, a knuckle, the cylinder pad, a bridge,
# the sphere pad. The three centre-line strips are solved and joined as the planar finger
# is (tasks/mlab_planar_spheres.yaml: G2 bridges).
#
# Searched ({search: [min, max]}): the elevation at which the spheres are enveloped, and the
# configurations at which the cylinder pad and the sphere pad start, each over a range 20
# deg wide. Each start passes only within ~0.1-0.2 deg (the fit of the strips to one
# surface and the first touches decide it), so they are left to the search. Found by the
# finger itself (auto): the lying cylinders' contacts on fingers 1 and 2 and the pinch's
# start (where those fingers first touch them on the finger made without these strips),
# the pinch's offset and crown (where the crown slopes 30 deg), the surface's top (the
# highest strip's).
# The design choices kept, and why:
#  - the joint is 0.5 in below the palm's surface: at docs/conventions.md §6's 0.25 in above it the
#    enveloping contacts first approach the joint and then recede (a cusp; tests pin it);
#  - the enveloping elevation is searched in 20-40 deg: towards 30 deg the three fingertips
#    meet on the palm's axis round the 0.75 in sphere; low, the finger's proximal end cuts
#    the enveloped spheres (the cradle osculates the 0.75 in sphere: curvature 1 / 0.75 in);
#    with the palm 2 in it passes near 26 deg, a larger palm needs it higher;
#  - the cylinders are touched 2.0 in up on a convex pad past the knuckle, not at the very
#    tip (docs/conventions.md §6: 3.0 in): a cylinder stands the whole height of the finger, so its
#    contact must be the finger's innermost point at that t; a 3.0 in tip beyond the sphere
#    pad (normals 2-12 deg up) is not. From the knuckle to the tip the normals rise
#    steadily: a convex distal finger, each object touched at its own support point;
#  - the pinch uses the same pad off its centre line: the finger is crowned across
#    (cross-sections x = y^2 / (2 x 0.173 in), surface.crown_radius: the pinch 0.1 in off
#    the centre line), so a face of normal +-y is touched where the crown's slope is tan 30
#    deg (the pinch's offset: auto), and there the pad's support point is at the cylinders'
#    height: the pinch's height is 2.0 in too, and the pad's own first touch of the
#    smallest prism gives the pinch's start (auto: it lands on the planned point). The pad
#    must reach as far as a 0.61 in cylinder would (the 1 in prism's contact), hence the
#    cylinders up to 0.625 in (a grid on which the thesis's 0.25 and 0.5 in are checked
#    sizes); 49 samples: with 25, 310 knot intervals let the pad wave between them;
#  - the cylinder pad at 2.0 in, not 1.9 in, leaves a knuckle below it: with the pad at
#    1.9 in the pad touches enveloped spheres over 1.03 in first, 0.67 in off their plan;
#  - the fingertip spheres are held 3.0 in up (docs/conventions.md §6);
#  - lying cylinders (docs/conventions.md §6 item 4) from 0.75 in, not 0.5: in finger 0's plane a
#    cylinder lying along y on the palm's axis is the circle of the sphere of its radius, so
#    finger 0 makes them with the enveloping strip (finger0: enveloping); below 0.75 in that
#    strip's cradle is tighter than the sphere. Fingers 1 and 2 meet such a cylinder across
#    their bases (in their plane it is an ellipse 2r wide): they touch it with the flank of
#    the proximal part, opened by 35-55 deg, 0.36-0.38 in off the centre line (auto);
#    planned elsewhere they fight the cradle;
#  - the working surface reaches down to z = 0.3 in for those flanks and is 0.8 in wide
#    there, narrowing to 0.4 in between z 1.3 and 1.6 in: the flank contacts need a crown
#    slope of ~65 deg, 0.37 in out. Below the cradle the centre line follows a lead turned
#    10 deg away from the palm (lead_deg; 15: the flank contacts reach the outline's edge);
#  - 320 knot intervals along the finger, spaced by its turning, resolve the knuckle and the
#    cradle's start (280-380 pass; 224 leaves two spheres near 1.48 in 0.6-0.8 deg off);
#  - the part is at most 0.2 in thick: behind the crown (radius 0.173 in) and the knuckle
#    the back keeps to 0.8 of the convex radius.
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
  # finger 0's working surface at t = 0, up to the highest strip
  outline: {width: 0.8, tip_width: 0.4, taper_z: [1.3, 1.6], z: [0.3, auto]}
  surface: {intervals: [4, 320], smoothing: 1.0e-7, crown_radius: 0.173, lead_deg: 10}
  part: {thickness: 0.2, hub_radius: 0.2, palm_thickness: 0.25}
  grasps:
    - type: circular_enveloping         # spheres resting on the palm, proximal region
      name: enveloping
      radius: [0.75, 1.5]
      elevation_deg: 26.235619674712225
      samples: 40
      start_deg: 0
    - type: prismatic_fingertip         # upright cylinders on the palm's axis, square on
      name: cylinders
      radius: [0.125, 0.625]
      height: 2.0
      samples: 40
      start_deg: -11.658930485596706
    - type: circular_fingertip          # smaller spheres held 3.0 in up, distal region
      name: fingertip
      radius: [0.375, 0.75]
      height: 3.0
      elevation_deg: -15
      samples: 40
      start_deg: -10.655620981174222
    - type: pinch                       # prisms between fingers 1 and 2, off the centre line
      name: pinch
      side: [0.25, 1.0]
      height: 2.0
      offset: auto                      # where the crown slopes 30 deg: 0.0999 in
      crown_radius: auto                # the crown's curvature there: 0.266 in
      samples: 49
      start_deg: auto                   # where finger 1 first touches the 0.25 in prism
    - type: prismatic_enveloping        # cylinders lying along y, proximal flanks
      name: lying
      radius: [0.75, 1.0]
      finger0: enveloping               # finger 0 touches them with the enveloping strip
      oblique_elevation_deg: auto       # fingers 1, 2: where they first touch the cylinders
      offset: auto                      # on the finger made without these strips
      samples: 20
      oblique_start_deg: auto
""",
}
# Kinds planned but not yet written (none left).
PLANNED_STARTERS: tuple[str, ...] = ()


def starter(kind: str, name: str) -> str:
    """The starter text of ``kind`` with its task name set to ``name``."""
    return STARTERS[kind].replace("{name}", name)
