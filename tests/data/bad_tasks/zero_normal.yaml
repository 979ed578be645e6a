# expect: zero_normal.yaml:9: contacts\[0\]\.normal: zero vector; expected a direction like \[0, 1\]
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [0, 0]
