# expect: planned_mechanism.yaml:4: mechanism\.type: mechanism type 'four_bar' is not available in this version
name: linkage
mechanism:
  type: four_bar
  crank: 1
contacts:
  - name: wall
    points: [[0, 20], [0, 26]]
    normal: [-0.23, 0.97]
