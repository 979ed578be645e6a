# expect: :8: hand\.grasps\[1\]\.type: unknown grasp type 'circular_fingertp' \(did you mean 'circular_fingertip'\?\); expected one of circular_enveloping, circular_fingertip, prismatic_fingertip, prismatic_enveloping, pinch, mesh$
name: hand-grasp-type
mechanism: {type: revolute3d, point: [2, 0, -0.5], axis: [0, -1, 0], travel_deg: [-60, 90]}
hand:
  outline: {width: 0.6}
  grasps:
    - {type: circular_enveloping, name: enveloping, radius: [0.75, 1.5], elevation_deg: 26}
    - {type: circular_fingertp, radius: [0.375, 0.75], height: 2.2, elevation_deg: -15}
