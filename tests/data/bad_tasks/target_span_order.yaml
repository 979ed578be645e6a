# expect: target_span_order.yaml:8: targets\[0\]\.radius: \[30, 15\]: expected \[min, max\] radii with min < max
name: g
mechanism:
  type: revolute
  travel_deg: [-30, 120]
targets:
  - type: disk_scale
    radius: [30, 15]
