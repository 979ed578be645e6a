# The scale-invariant gripper in inches (0.6-1.2 in disks).
name: disk-scale-inches
units: in
mechanism:
  type: revolute
  center: [{search: [0.8, 2.8]}, {search: [-1.6, -0.2]}]
  travel_deg: [-20, 90]
targets:
  - type: disk_scale
    name: disks
    radius: [0.6, 1.2]
    contact_angle_deg: 30
    samples: 20
    start_deg: {search: auto}
gripper:
  fingers: 2
  axis_x: 0
  palm: {height: 0, half_width: 1.6, thickness: 0.25}
export:
  formats: [svg]
  part: {thickness: 0.3, back_offset: 0.25, hub_radius: 0.2, bore_diameter: 0.12}
