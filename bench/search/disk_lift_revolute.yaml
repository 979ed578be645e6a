# The pickup tool of tasks/pickup_tool.yaml with its pivot placed by the search.
name: disk-lift-revolute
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
    contact_angle_deg: 215
    samples: 20
    start_deg: {search: auto}
gripper:
  fingers: 2
  axis_x: 0
  palm: {height: 0, thickness: 4}
export:
  formats: [svg]
  part: {thickness: 6, back_offset: 5, hub_radius: 6, bore_diameter: 4}
