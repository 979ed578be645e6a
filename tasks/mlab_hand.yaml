# The MLab Hand's finger (thesis §8.2.3, Fig. 34-39; DESIGN.md §6), in inches as in the thesis.
# A palm disk of radius 2 in in z = 0; three identical fingers at 120 deg, each on a joint at
# the palm's rim whose axis is tangent to the rim (finger 0: through (2, 0, -0.5), axis -y), so
# t > 0 turns the upright finger towards the palm's centre. shapecli synthesises finger 0's
# working surface x = F(y, z) (it faces the palm's centre at t = 0) through the strips the
# grasps ask for, checks it at every strip sample, and closes the finger on 157 spheres of
# each grasp (4x denser than the samples); fingers 1 and 2 make the same contacts turned by
# 120 and 240 deg (the spheres sit on the palm's axis).
#
# This version makes the circular grasps. Enveloped spheres start at 0.95 in, not the
# thesis's 0.75 in: closed on a smaller sphere this finger's distal (fingertip) region
# crosses into its neighbours' sectors (the check: "reaches N deg past its sector of the
# palm"; at 0.75 in the tips meet on the palm's axis). The enveloping start (-7.928451 deg)
# keeps the strip where it lies in the 0.75-1.5 in design, so the fingertip start still
# fits. The joint is 0.5 in below the palm's surface: at
# DESIGN.md §6's 0.25 in above it the enveloping contacts first approach the joint and then
# recede (a contact line tangent to a motion orbit: no smooth finger; tests pin it). The
# fingertip grasp's start is the one tasks/mlab_planar_spheres.yaml chooses for the smoothest
# bridge (-15.818487 deg). Prismatic and pinch grasps are not available yet.
name: mlab-hand
units: in
mechanism:
  type: revolute3d
  point: [2, 0, -0.5]
  axis: [0, -1, 0]
  travel_deg: [-60, 90]
hand:
  palm_radius: 2
  fingers: 3
  outline: {width: 1.0, z: [0.9, 2.9]}   # finger 0's working surface at t = 0
  surface: {intervals: [4, 32], smoothing: 1.0e-7}
  part: {thickness: 0.2, hub_radius: 0.2, palm_thickness: 0.25}
  grasps:
    - type: circular_enveloping         # spheres resting on the palm, proximal region
      name: enveloping
      radius: [0.95, 1.5]
      elevation_deg: 30
      samples: 40
      start_deg: -7.928451
    - type: circular_fingertip          # smaller spheres held 2.5 in up, distal region
      name: fingertip
      radius: [0.375, 0.75]
      height: 2.5
      elevation_deg: -15
      samples: 40
      start_deg: -15.818487
