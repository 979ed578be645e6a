# expect: number_for_switch.yaml:12: search\.hold: expected true or false, got 1
name: cam
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
search:
  hold: 1
