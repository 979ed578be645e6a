# expect: linkage_unassembled.yaml:10: mechanism\.travel_deg: the linkage cannot be assembled at t = 0 \(crank at 0 deg\): the coupler and rocker cannot reach each other
name: apart
mechanism:
  type: four_bar
  crank_pivot: [0, 0]
  rocker_pivot: [100, 0]
  crank: 10
  coupler: 30
  rocker: 30
  travel_deg: [-10, 10]
contacts:
  - name: face
    points: [[0, 20], [0, 26]]
    normal: [-1, 0]
