# expect: leaves_travel.yaml:7: contacts\[0\]: family 'wall', sample \d+: the configuration leaves the travel at l = .*the travel ends at 40 deg
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 40]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.2334453638559054, 0.9723699203976766]
