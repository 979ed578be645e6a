# A cam that must cover 30-50 mm cracks within 100 deg of turn: the camming angle and the
# start are left to the search (a small angle turns the lobe too far).
name: crack-short-travel
units: mm
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-10, 100]
targets:
  - type: crack
    name: crack
    width: [30, 50]
    camming_angle_deg: {search: [8, 25]}
    samples: 20
    start_deg: {search: [-10, 40]}
gripper:
  fingers: 2
  coplanar: false
  axis_x: 0
export:
  formats: [svg]
  part: {thickness: 6, back_offset: 8, hub_radius: 4, bore_diameter: 3}
