# expect: few_samples.yaml:10: contacts\[0\]\.samples: input should be greater than or equal to 10; got 3
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
    samples: 3
