# expect: bad_name.yaml:2: name: 'my cam/v2' cannot name output files; expected letters, digits
name: "my cam/v2"
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
