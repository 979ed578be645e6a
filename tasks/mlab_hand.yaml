# The MLab Hand's finger (thesis §8.2.3, Fig. 34-39; DESIGN.md §6), in inches as in the thesis.
# A palm disk of radius 2 in in z = 0; three identical fingers at 120 deg, each on a joint at
# the palm's rim whose axis is tangent to the rim (finger 0: through (2, 0, -0.5), axis -y), so
# t > 0 turns the upright finger towards the palm's centre. shapecli synthesises finger 0's
# working surface x = F(y, z) (it faces the palm's centre at t = 0) through the strips the
# grasps ask for, checks it at every strip sample, and closes the finger on 157 spheres of
# each grasp (4x denser than the samples); fingers 1 and 2 make the same contacts turned by
# 120 and 240 deg (the spheres sit on the palm's axis).
#
# This version makes the circular grasps at the thesis's sizes (enveloping 0.75-1.5 in).
# Both strips lie in the finger's centre plane, so they are solved and joined as the planar
# finger is (tasks/mlab_planar_spheres.yaml): a G2 bridge, the fingertip start chosen for the
# least-bending bridge. The numbers come from the check:
#  - the joint is 0.5 in below the palm's surface: at DESIGN.md §6's 0.25 in above it the
#    enveloping contacts first approach the joint and then recede (a cusp; tests pin it);
#  - elevation 26 deg, fingertip spheres at 2.2 in: at 30 deg / 2.5 in (the planar task) the
#    three fingertips meet on the palm's axis round the 0.75 in sphere; below ~26 deg the
#    finger's proximal end cuts the larger enveloped spheres;
#  - the finger narrows from 1 in to 0.6 in above z = 1.45 in: closed on the 0.75 in sphere,
#    a 1 in wide distal part would reach into its neighbours' sectors of the palm;
#  - 160 knot intervals along the finger, spaced by its turning, resolve the 0.08 in knuckle
#    between the regions (with 96-128 a few enveloped spheres are touched 0.5-0.9 deg off).
# Prismatic (cylinder) and pinch grasps are not available yet.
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
  # finger 0's working surface at t = 0; its height range is that of the strips and bridge
  outline: {width: 1.0, tip_width: 0.6, taper_z: [1.45, 1.6]}
  surface: {intervals: [4, 160], smoothing: 1.0e-7}
  part: {thickness: 0.2, hub_radius: 0.2, palm_thickness: 0.25}
  grasps:
    - type: circular_enveloping         # spheres resting on the palm, proximal region
      name: enveloping
      radius: [0.75, 1.5]
      elevation_deg: 26
      samples: 40
      start_deg: 0
    - type: circular_fingertip          # smaller spheres held 2.2 in up, distal region
      name: fingertip                   # start: chosen for the least-bending bridge
      radius: [0.375, 0.75]
      height: 2.2
      elevation_deg: -15
      samples: 40
