# expect: unknown_mechanism.yaml:4: mechanism\.type: unknown mechanism type 'gear'; expected one of revolute, prismatic, four_bar, hoekens, elliptic_trammel, poses
name: cam
mechanism:
  type: gear
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
