# expect: normals_count.yaml:9: contacts\[0\]\.normals: 1 normals for 2 points; expected one normal per point
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normals: [[-0.23, 0.97]]
