# expect: travel_without_zero.yaml:5: mechanism\.travel_deg: \[10, 120\] deg does not contain 0
name: cam
mechanism:
  type: revolute
  travel_deg: [10, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
