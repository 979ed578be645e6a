name: climbing-cam
units: mm
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.2334453638559054, 0.9723699203976766]
    samples: 200
    start_deg: 0
