# expect: target_start_outside.yaml:9: targets\[0\]\.start_deg: 150 deg is outside the travel \[-30, 120\] deg
name: g
mechanism:
  type: revolute
  travel_deg: [-30, 120]
targets:
  - type: disk_scale
    radius: [15, 30]
    start_deg: 150
