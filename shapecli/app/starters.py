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
# The MLab Hand's finger (thesis §8.2.3, Fig. 34-39) as a specification, in inches as in the
# thesis: what the hand must grasp, not how the finger does it. The design search finds the
# rest, grasp by grasp (`shapecli synth tasks/mlab_hand.yaml --jobs 2 --budget 300`, 3 min on
# 2 cores); tasks/mlab_hand.resolved.yaml is what it found (seed 0), which `shapecli synth`
# makes and proves without searching. Why each value is what it is: docs/mlab-hand.md.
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
