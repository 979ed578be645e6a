# expect: target_cone_no_cone.yaml:9: targets\[0\].normal_offset_deg: 10: a normal offset needs the contact.s cone; expected normal_tolerance_deg or friction
name: cone
mechanism: {type: revolute, center: [40, -15], travel_deg: [-20, 90]}
gripper: {fingers: 2, axis_x: 0, palm: {height: 0, half_width: 40, thickness: 6}}
targets:
  - type: disk_scale
    name: d
    radius: [15, 30]
    normal_offset_deg: 10
