# A sliding jaw that holds a disk anywhere along the palm with the same contact angle. It
# slides in and down (a jaw sliding along the palm makes the same contact wherever the disk
# is: the profile would be one point); the slide's slope is left to the search.
name: disk-pose-prismatic
units: mm
mechanism:
  type: prismatic
  direction: [-1, {search: [-1.5, -0.2]}]
  travel: [-10, 80]
targets:
  - type: disk_pose
    name: disk
    radius: 20
    position: [-15, 15]
    contact_angle_deg: {search: [10, 50]}
    samples: 20
    start: {search: auto}
gripper:
  fingers: 2
  axis_x: 0
  palm: {height: 0, half_width: 80, thickness: 6}
export:
  formats: [svg]
  part: {thickness: 8, back_offset: 4, flange_length: 12, flange_width: 10}
