# expect: target_fingertip_height.yaml:11: targets\[0\]\.fingertip: missing height: the height of the held spheres' centres above the palm
name: g
units: in
mechanism:
  type: revolute
  center: [2, -0.5]
  travel_deg: [-90, 120]
targets:
  - type: spheres_planar
    enveloping: {radius: [0.75, 1.5], contact_angle_deg: 30}
    fingertip: {radius: [0.375, 0.75], contact_angle_deg: -15}
