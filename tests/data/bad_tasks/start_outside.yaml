# expect: start_outside.yaml:10: contacts\[0\]\.start_deg: 150 deg is outside the travel \[-30, 120\] deg
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
    start_deg: 150
