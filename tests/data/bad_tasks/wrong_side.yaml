# expect: wrong_side.yaml:7: contacts\[0\]: family 'wall', sample 0: n \. v < 0 .*; flip the normal
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [0.23, -0.97]
