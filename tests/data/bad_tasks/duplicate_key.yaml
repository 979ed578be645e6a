# expect: duplicate_key.yaml:6: mechanism\.travel_deg: duplicate key
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
  travel_deg: [-30, 90]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
