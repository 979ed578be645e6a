# expect: duplicate_family.yaml:10: contacts\[1\]\.name: 'wall' is already the name of contacts\[0\]
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
  - name: wall
    points: [[0, 30], [0, 36]]
    normal: [-0.23, 0.97]
