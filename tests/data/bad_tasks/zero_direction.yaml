# expect: zero_direction.yaml:5: mechanism\.direction: zero vector
name: jaw
mechanism:
  type: prismatic
  direction: [0, 0]
  travel: [-5, 5]
contacts:
  - name: face
    points: [[0, 5], [0, 25]]
    normal: [-1, 0]
