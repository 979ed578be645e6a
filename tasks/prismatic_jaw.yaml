# Chamfered jaw of a parallel gripper (thesis §6.1.3, Case III).
# The jaw slides towards -x. Disks of radius 5..20 mm sit on the palm (the x axis) against a
# fixed stop at x = 0; the jaw must touch each one at 45 deg above its equator, with the
# normal through its centre. The exact shape is a straight 45-degree chamfer.
# Disk of radius r: centre (0, r), contact (0.7071 r, 1.7071 r).
name: prismatic-jaw
units: mm
mechanism:
  type: prismatic
  direction: [-1, 0]
  travel: [-5, 45]
contacts:
  - name: chamfer
    points: [[14.142135623730951, 34.14213562373095], [3.5355339059327378, 8.535533905932738]]
    normal: [-0.7071067811865476, -0.7071067811865476]
    samples: 200
    start: 0                    # the largest disk (r = 20) is met at t = 0
