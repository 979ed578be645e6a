# expect: target_cone_list_lift.yaml:11: targets\[0\].normal_offset_deg: \[-5.0, 5.0\]: a lift's one contact takes one normal offset
name: lift
mechanism: {type: revolute, center: [40, -15], travel_deg: [-20, 90]}
gripper: {fingers: 2, axis_x: 0, palm: {height: 0, half_width: 40, thickness: 6}}
targets:
  - type: disk_lift
    name: d
    radius: 20
    lift: 10
    friction: 0.5
    normal_offset_deg: [-5, 5]
