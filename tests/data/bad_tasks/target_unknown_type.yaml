# expect: target_unknown_type.yaml:7: targets\[0\]\.type: unknown target type 'disk_size' \(did you mean 'disk_pose'\?\); expected one of disk_scale, disk_pose, disk_lift, crack, spheres_planar
name: g
mechanism:
  type: revolute
  travel_deg: [-30, 120]
targets:
  - type: disk_size
    radius: [15, 30]
