# expect: spatial_missing_axis.yaml:3: mechanism\.axis: missing required key
name: finger
mechanism:
  type: revolute3d
  point: [0, 0, 0]
  travel_deg: [-30, 90]
hand:
  outline: {z: [1, 3]}
  grasps:
    - {type: circular_enveloping, radius: [0.75, 1.5], elevation_deg: 30}
