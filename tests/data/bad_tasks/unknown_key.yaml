# expect: unknown_key.yaml:9: contacts\[0\]\.normall: unknown key \(did you mean 'normal'\?\); expected one of: name, points
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normall: [0, 1]
