# Hex-nut gripper: the scale-invariant grasp of tasks/scale_invariant_gripper.yaml on the
# user's own outline. parts/hex-nut.dxf is an M6 nut (10 mm across flats, layer OUTLINE);
# scaled 1-3x about the middle of its lower flat it is every nut M6-M20 resting on the palm.
# Each finger pushes the flat 30 deg above the equator, so the palm and the two fingers
# hold three flats of the hexagon. The joint sits out and low so that the finger stays
# convex across the flat (a finger cupped across it touches the nut's corners first).
name: outline-gripper
units: mm
mechanism:
  type: revolute
  center: [44, 9]
  travel_deg: [-40, 90]
targets:
  - type: outline
    name: nuts
    object: {dxf: parts/hex-nut.dxf, layer: OUTLINE}
    scale: [1.0, 3.0]           # M6 (10 mm across flats) to M20 (30 mm)
    contact: {support_deg: 30}  # the upper right flat's middle (finger 1: the upper left)
    samples: 40
    start_deg: {search: [0, 80]}  # at most 80: travel left past the smallest nut
gripper:
  fingers: 2
  symmetry: mirror
  axis_x: 0
  palm: {height: 0, half_width: 17, thickness: 5}
export:
  formats: [svg, stl]
  part:
    thickness: 6
    back_offset: 1
    hub_radius: 5
    bore_diameter: 3
