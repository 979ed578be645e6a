# A pickup tool whose contact angle on the disk is left to the search too.
name: disk-lift-angle
units: mm
mechanism:
  type: revolute
  center: [{search: [-60, -20]}, {search: [40, 90]}]
  travel_deg: [-60, 90]
targets:
  - type: disk_lift
    name: lift
    radius: 15
    lift: 15
    contact_angle_deg: {search: [200, 240]}
    samples: 20
    start_deg: {search: auto}
gripper:
  fingers: 2
  axis_x: 0
  palm: {height: 0, thickness: 4}
export:
  formats: [svg]
  part: {thickness: 6, back_offset: 5, hub_radius: 6, bore_diameter: 4}
