# Disks from 10 to 30 mm (3x), the contact angle and the joint left to the search.
name: disk-scale-wide
units: mm
mechanism:
  type: revolute
  center: [{search: [30, 90]}, {search: [-40, -5]}]
  travel_deg: [-30, 90]
targets:
  - type: disk_scale
    name: disks
    radius: [10, 30]
    contact_angle_deg: {search: [15, 45]}
    samples: 20
    start_deg: {search: auto}
gripper:
  fingers: 2
  axis_x: 0
  palm: {height: 0, half_width: 50, thickness: 6}
export:
  formats: [svg]
  part: {thickness: 8, back_offset: 6, hub_radius: 5, bore_diameter: 3}
