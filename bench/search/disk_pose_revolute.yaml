# The pose-invariant gripper of tasks/pose_invariant_gripper.yaml: one disk anywhere along
# the palm, the joint placed by the search.
name: disk-pose-revolute
units: mm
mechanism:
  type: revolute
  center: [{search: [30, 70]}, {search: [-30, -5]}]
  travel_deg: [-40, 90]
targets:
  - type: disk_pose
    name: disk
    radius: 20
    position: [-15, 15]
    contact_angle_deg: 30
    samples: 20
    start_deg: {search: auto}
gripper:
  fingers: 2
  axis_x: 0
  palm: {height: 0, half_width: 45, thickness: 6}
export:
  formats: [svg]
  part: {thickness: 8, back_offset: 6, hub_radius: 3.25, bore_diameter: 3}
