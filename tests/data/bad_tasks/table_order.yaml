# expect: table_order.yaml:8: mechanism\.table\[2\]\[0\]: t = 1 does not increase
name: jaw
mechanism:
  type: poses
  table:
    - [-1, 1, 0, 0]
    - [1, 0, 0, 0]
    - [1, -1, 0, 0]
contacts:
  - name: face
    points: [[0, 5], [0, 25]]
    normal: [-1, 0]
