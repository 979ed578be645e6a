# expect: hand\.grasps\[1\]\.offset\[1\]: input should be greater than 0; got -0\.3$
name: hand-offset
mechanism: {type: revolute3d, point: [2, 0, -0.5], axis: [0, -1, 0], travel_deg: [-60, 90]}
hand:
  outline: {width: 0.6}
  grasps:
    - {type: circular_enveloping, name: enveloping, radius: [0.75, 1.5], elevation_deg: 26}
    - type: prismatic_enveloping
      radius: [0.75, 1.0]
      finger0: enveloping
      offset: [0.3, -0.3]
      oblique_start_deg: 0
