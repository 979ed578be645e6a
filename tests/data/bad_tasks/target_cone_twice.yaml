# expect: target_cone_twice.yaml:9: targets\[0\].friction: the cone is given twice; expected one of normal_tolerance_deg and friction
name: cone
mechanism: {type: revolute, center: [40, -15], travel_deg: [-20, 90]}
gripper: {fingers: 2, axis_x: 0, palm: {height: 0, half_width: 40, thickness: 6}}
targets:
  - type: disk_scale
    name: d
    radius: [15, 30]
    friction: 0.5
    normal_tolerance_deg: 10
