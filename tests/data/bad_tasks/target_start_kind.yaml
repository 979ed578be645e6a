# expect: target_start_kind.yaml:9: targets\[0\]\.start: a revolute mechanism's configuration is an angle; use start_deg
name: g
mechanism:
  type: revolute
  travel_deg: [-30, 120]
targets:
  - type: disk_scale
    radius: [15, 30]
    start: 0.2
