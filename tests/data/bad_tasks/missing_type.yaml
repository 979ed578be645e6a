# expect: missing_type.yaml:3: mechanism\.type: missing; expected one of revolute, prismatic, four_bar, hoekens, elliptic_trammel, poses
name: cam
mechanism:
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
