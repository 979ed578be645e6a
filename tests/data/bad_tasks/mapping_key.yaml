# expect: mapping_key.yaml:7: gripper.palm: a key is itself a list or mapping \(stray braces or brackets\?\); expected plain key names
name: x
mechanism:
  type: revolute
  travel_deg: [-30, 120]
gripper:
  palm: {{height: 0}}
