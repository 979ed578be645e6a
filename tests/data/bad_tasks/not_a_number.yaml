# expect: not_a_number.yaml:5: mechanism\.center\[0\]: expected a number, got the text 'left'
name: cam
mechanism:
  type: revolute
  center: [left, 0]
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
