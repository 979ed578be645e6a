# expect: quoted_number.yaml:6: mechanism\.travel_deg\[1\]: expected a number, got the text '120' \(quoted in YAML a number is text: leave out the quotes\)
name: cam
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-30, "120"]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
