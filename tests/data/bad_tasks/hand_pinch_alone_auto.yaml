# expect: hand: a pinch's start_deg auto is found on the finger the other grasps shape; expected another grasp, or a start_deg
name: hand-pinch-alone
mechanism: {type: revolute3d, point: [2, 0, -0.5], axis: [0, -1, 0], travel_deg: [-60, 90]}
hand:
  outline: {width: 0.6}
  surface: {crown_radius: 0.173}
  grasps:
    - {type: pinch, side: [0.25, 1.0], height: 2.0, offset: auto, crown_radius: auto, start_deg: auto}
