# The climbing cam of tasks/climbing_cam_targets.yaml with its start and camming angle
# left to the search.
name: crack-revolute
units: mm
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-10, 140]
targets:
  - type: crack
    name: crack
    width: [29.171097612, 44.729016338]
    camming_angle_deg: {search: [10, 20]}
    samples: 20
    start_deg: {search: [-10, 40]}
gripper:
  fingers: 2
  coplanar: false
  axis_x: 0
export:
  formats: [svg]
  part: {thickness: 6, back_offset: 8, hub_radius: 6, bore_diameter: 4}
