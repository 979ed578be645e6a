# expect: switch_for_number.yaml:12: simulation\.friction: expected a number, got true
name: cam
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
simulation:
  friction: yes
