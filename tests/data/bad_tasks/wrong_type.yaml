# expect: wrong_type.yaml:10: contacts\[0\]\.samples: expected a whole number, got the text 'many'
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
    samples: many
