# expect: singular.yaml:7: contacts\[0\]: family 'wall', sample 0: the contact normal is perpendicular to the motion field
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [0, 1]
