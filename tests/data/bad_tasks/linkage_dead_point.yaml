# expect: linkage_dead_point.yaml:10: mechanism\.travel_deg: the linkage reaches a dead point near t = -?[0-9.]+ deg \(crank at .* deg\): coupler and rocker line up
name: rockers
mechanism:
  type: four_bar
  crank_pivot: [0, 0]
  rocker_pivot: [30, 0]
  crank: 20
  coupler: 20
  rocker: 20
  travel_deg: [-180, 180]
contacts:
  - name: face
    points: [[0, 20], [0, 26]]
    normal: [-1, 0]
