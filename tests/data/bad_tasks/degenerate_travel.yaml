# expect: degenerate_travel.yaml:5: mechanism\.travel_deg: degenerate travel \[10, 10\] deg; expected \[min, max\] with min < max
name: cam
mechanism:
  type: revolute
  travel_deg: [10, 10]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
