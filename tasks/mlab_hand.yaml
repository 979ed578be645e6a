# The MLab Hand's finger (thesis §8.2.3, Fig. 34-39; DESIGN.md §6), in inches as in the thesis.
# A palm disk of radius 2 in in z = 0; three identical fingers at 120 deg, each on a joint at
# the palm's rim whose axis is tangent to the rim (finger 0: through (2, 0, -0.5), axis -y), so
# t > 0 turns the upright finger towards the palm's centre. shapecli synthesises finger 0's
# working surface x = F(y, z) (it faces the palm's centre at t = 0) through the strips the
# grasps ask for, checks it at every strip sample, and closes the finger on 157 objects of
# each grasp (4x denser than the samples); fingers 1 and 2 make the same contacts turned by
# 120 and 240 deg (the objects sit on the palm's axis).
#
# This version makes three of the thesis's five grasps at the thesis's sizes: spheres
# enveloped (0.75-1.5 in) and held at the fingertips (0.375-0.75 in), and upright cylinders
# (0.125-0.5 in) held square on. All three strips lie in the finger's centre plane, so they
# are solved and joined as the planar finger is (tasks/mlab_planar_spheres.yaml): G2 bridges.
# Along the finger: the enveloping cradle, a 0.1 in knuckle, the cylinder pad, the sphere
# pad. The numbers come from the check:
#  - the joint is 0.5 in below the palm's surface: at DESIGN.md §6's 0.25 in above it the
#    enveloping contacts first approach the joint and then recede (a cusp; tests pin it);
#  - elevation 26 deg: at 30 deg the three fingertips meet on the palm's axis round the
#    0.75 in sphere; below ~26 deg the finger's proximal end cuts the larger enveloped spheres;
#  - the cylinders are touched 1.9 in up, on a convex pad just past the knuckle, not at the
#    very tip (DESIGN.md §6 says 3.0 in): a cylinder stands the whole height of the finger,
#    so its contact must be the finger's innermost point at that t; past the sphere pad
#    (normals 2-12 deg up) a 3.0 in tip is not, and all 157 cylinders are first touched by
#    the sphere pad, 9.8 deg off. Above the knuckle the pad's normals rise steadily from the
#    knuckle (-8 deg at r = 0.5 in) through the cylinders' (to +1 deg at 0.125 in) to the
#    spheres' (3-12 deg): a convex distal finger, each object touched at its own support point;
#  - so the fingertip spheres are held 2.6 in up (2.2 in leaves no room for the cylinder pad)
#    and their start is -11.4 deg: the pads' normals must keep rising across the 0.17 in
#    bridge between them. Measured window: -11.5..-11.3 deg pass; at -11.62 (the
#    least-bending start) the bridge dips and the cylinders under 0.18 in are touched on it
#    0.15 in off, at -11.2 it bulges and the largest spheres are touched on it 4.4 deg off;
#  - the finger narrows from 1 in to 0.4 in above z = 1.45 in: closed on a 0.125 in cylinder,
#    three pads meet round it in a triangle of side 2 x 0.125 x tan 60 = 0.43 in; and a 1 in
#    wide distal part reaches into its neighbours' sectors round the 0.75 in sphere;
#  - 160 knot intervals along the finger, spaced by its turning, resolve the knuckle (with
#    128 three enveloped spheres near r = 1.48 in are touched up to 0.83 deg off; 160 and
#    224: within 0.22 deg).
# Prismatic enveloping and pinch grasps are implemented but no finger here makes them yet.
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
  outline: {width: 1.0, tip_width: 0.4, taper_z: [1.45, 1.6]}
  surface: {intervals: [4, 160], smoothing: 1.0e-7}
  part: {thickness: 0.2, hub_radius: 0.2, palm_thickness: 0.25}
  grasps:
    - type: circular_enveloping         # spheres resting on the palm, proximal region
      name: enveloping
      radius: [0.75, 1.5]
      elevation_deg: 26
      samples: 40
      start_deg: 0
    - type: prismatic_fingertip         # upright cylinders on the palm's axis, square on
      name: cylinders
      radius: [0.125, 0.5]
      height: 1.9
      samples: 40
      start_deg: -8
    - type: circular_fingertip          # smaller spheres held 2.6 in up, distal region
      name: fingertip
      radius: [0.375, 0.75]
      height: 2.6
      elevation_deg: -15
      samples: 40
      start_deg: -11.4
