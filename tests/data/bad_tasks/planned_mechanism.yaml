# expect: planned_mechanism.yaml:4: mechanism\.type: mechanism type 'revolute3d' is not available in this version
name: finger
mechanism:
  type: revolute3d
  point: [0, 0, 0]
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
