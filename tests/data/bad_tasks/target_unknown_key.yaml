# expect: target_unknown_key.yaml:8: targets\[0\]\.radii: unknown key \(did you mean 'radius'\?\)
name: g
mechanism:
  type: revolute
  travel_deg: [-30, 120]
targets:
  - type: disk_scale
    radii: [15, 30]
