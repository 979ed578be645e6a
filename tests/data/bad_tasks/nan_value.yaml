# expect: nan_value.yaml:8: contacts\[0\]\.points\[0\]\[1\]: .*finite number.*; got nan
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, .nan], [0, 26]]
    normal: [-0.23, 0.97]
