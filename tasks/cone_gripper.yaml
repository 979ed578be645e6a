# The scale-invariant gripper squeezing disks across (the stated normal horizontal: contact
# at 0 deg on the disk), its contact given as a friction cone instead of an exact normal
# (thesis §9.2): with friction 0.5 the normal may turn up to atan 0.5 = 26.6 deg from the
# stated one, and the design search chooses where in the cone, for the largest margin: at
# the smallest disk and at the largest, linear between. At the stated normal (offset 0) the
# design fails its first contact; one offset for every disk gives a smaller margin.
name: cone-gripper
units: mm
mechanism:
  type: revolute
  center: [40, -15]
  travel_deg: [-20, 90]
targets:
  - type: disk_scale
    name: disks
    radius: [15, 30]
    contact_angle_deg: 0        # the stated normal: a squeeze across the disk
    friction: 0.5               # the contact's cone: atan 0.5 = 26.6 deg about it
    normal_offset_deg: [{search: auto}, {search: auto}]   # in the cone, smallest to largest
    samples: 40
    start_deg: 20
gripper:
  fingers: 2
  symmetry: mirror
  axis_x: 0
  palm: {height: 0, half_width: 40, thickness: 6}
simulation:
  friction: 0.5
export:
  formats: [svg, stl]
  part:
    thickness: 8
    back_offset: 6
    hub_radius: 7
    bore_diameter: 5
