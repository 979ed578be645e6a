# expect: repeated_point.yaml:8: contacts\[0\]\.points\[1\]: \[0\.0, 20\.0\] repeats the previous point
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 20], [0, 26]]
    normal: [-0.23, 0.97]
