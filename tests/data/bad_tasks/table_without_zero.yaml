# expect: table_without_zero.yaml:5: mechanism\.table: the table covers t in \[1, 3\], which does not contain 0
name: jaw
mechanism:
  type: poses
  table:
    - [1, 1, 0, 0]
    - [2, 0, 0, 0]
    - [3, -1, 0, 0]
contacts:
  - name: face
    points: [[0, 5], [0, 25]]
    normal: [-1, 0]
