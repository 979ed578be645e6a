# expect: both_normals.yaml:7: contacts\[0\]: give exactly one of `normal`
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
    normals: [[-0.23, 0.97], [-0.23, 0.97]]
