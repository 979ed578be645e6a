# expect: not_mapping.yaml:2: expected a mapping of task keys, got list
- name: cam
