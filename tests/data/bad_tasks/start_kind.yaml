# expect: start_kind.yaml:10: contacts\[0\]\.start: a revolute mechanism's configuration is an angle; use start_deg
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
    start: 3
