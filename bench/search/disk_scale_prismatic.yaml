# A parallel-jaw gripper whose jaws slide towards the axis: the jaw's profile and where it
# starts are left to the search.
name: disk-scale-prismatic
units: mm
mechanism:
  type: prismatic
  direction: [-1, 0]
  travel: [-10, 60]
targets:
  - type: disk_scale
    name: disks
    radius: [10, 25]
    contact_angle_deg: {search: [10, 50]}
    samples: 20
    start: {search: auto}
gripper:
  fingers: 2
  axis_x: 0
  palm: {height: 0, half_width: 60, thickness: 6}
export:
  formats: [svg]
  part: {thickness: 8, back_offset: 6, flange_length: 12, flange_width: 10}
