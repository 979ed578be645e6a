# expect: target_crack_prismatic.yaml:8: targets\[0\]\.type: a crack target needs a revolute mechanism \(the cam's axle\); the mechanism is prismatic
name: g
mechanism:
  type: prismatic
  direction: [1, 0]
  travel: [-5, 20]
targets:
  - type: crack
    width: [20, 30]
