# expect: target_cone_list_short.yaml:10: targets\[0\].normal_offset_deg: .*expected at least two values
name: cone
mechanism: {type: revolute, center: [40, -15], travel_deg: [-20, 90]}
gripper: {fingers: 2, axis_x: 0, palm: {height: 0, half_width: 40, thickness: 6}}
targets:
  - type: disk_scale
    name: d
    radius: [15, 30]
    friction: 0.5
    normal_offset_deg: [10]
