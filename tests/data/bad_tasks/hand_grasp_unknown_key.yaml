# expect: hand\.grasps\[1\]\.oblique_start: unknown key \(did you mean 'oblique_start_deg'\?\); expected one of: .*oblique_elevation_deg.*finger0
name: hand-key
mechanism: {type: revolute3d, point: [2, 0, -0.5], axis: [0, -1, 0], travel_deg: [-60, 90]}
hand:
  outline: {width: 0.6}
  grasps:
    - {type: circular_enveloping, name: enveloping, radius: [0.75, 1.5], elevation_deg: 26}
    - {type: prismatic_enveloping, radius: [0.75, 1.0], finger0: enveloping, oblique_start: 0}
