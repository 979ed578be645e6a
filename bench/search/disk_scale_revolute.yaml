# The scale-invariant gripper of tasks/scale_invariant_gripper.yaml with its joint placed
# by the search anywhere below and beside the palm's end, and its start free.
name: disk-scale-revolute
units: mm
mechanism:
  type: revolute
  center: [{search: [20, 70]}, {search: [-40, -5]}]
  travel_deg: [-20, 90]
targets:
  - type: disk_scale
    name: disks
    radius: [15, 30]
    contact_angle_deg: 30
    samples: 20
    start_deg: {search: auto}
gripper:
  fingers: 2
  axis_x: 0
  palm: {height: 0, half_width: 40, thickness: 6}
export:
  formats: [svg]
  part: {thickness: 8, back_offset: 6, hub_radius: 5, bore_diameter: 3}
