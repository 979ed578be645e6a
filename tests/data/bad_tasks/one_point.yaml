# expect: one_point.yaml:8: contacts\[0\]\.points: need at least 2 points, got 1
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20]]
    normal: [0, 1]
