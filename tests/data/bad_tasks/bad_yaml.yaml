# expect: bad_yaml.yaml:5: not valid YAML: .*flow sequence that starts at line 4
name: cam
mechanism:
  type: [revolute
contacts: []
