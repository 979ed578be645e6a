# expect: hand\.outline\.z\[1\]: input should be a valid number; got None
name: hand-outline-top
mechanism: {type: revolute3d, point: [2, 0, -0.5], axis: [0, -1, 0], travel_deg: [-60, 90]}
hand:
  outline: {width: 0.6, z: [0.3, null]}
  grasps:
    - {type: circular_enveloping, radius: [0.75, 1.5], elevation_deg: 20}
