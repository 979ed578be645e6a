# The MLab Hand's finger (thesis §8.2.3, Fig. 34-39; DESIGN.md §6), in inches as in the thesis.
# A palm disk of radius 2 in in z = 0; three identical fingers at 120 deg, each on a joint at
# the palm's rim whose axis is tangent to the rim (finger 0: through (2, 0, -0.5), axis -y), so
# t > 0 turns the upright finger towards the palm's centre. shapecli synthesises finger 0's
# working surface x = F(y, z) (it faces the palm's centre at t = 0) through the strips the
# grasps ask for, checks it at every strip sample, and closes the fingers on 665 objects
# (4x denser than the samples): fingers 1 and 2 make the same contacts turned by 120 and
# 240 deg (spheres and cylinders on the palm's axis); a pinch is made by fingers 1 and 2.
#
# Four of the thesis's five grasps at the thesis's sizes: spheres enveloped (0.75-1.5 in)
# and held at the fingertips (0.375-0.75 in), upright cylinders (0.125-0.625 in) held square
# on, and square prisms (0.25-1 in) pinched between fingers 1 and 2. Along the finger: the
# enveloping cradle, a 0.13 in knuckle, the cylinder pad, a 0.52 in bridge, the sphere pad.
# The three centre-line strips are solved and joined as the planar finger is
# (tasks/mlab_planar_spheres.yaml: G2 bridges). The numbers come from the check:
#  - the joint is 0.5 in below the palm's surface: at DESIGN.md §6's 0.25 in above it the
#    enveloping contacts first approach the joint and then recede (a cusp; tests pin it);
#  - elevation 26 deg: at 30 deg the three fingertips meet on the palm's axis round the
#    0.75 in sphere; below ~26 deg the finger's proximal end cuts the enveloped spheres;
#  - the cylinders are touched 2.0 in up on a convex pad past the knuckle, not at the very
#    tip (DESIGN.md §6: 3.0 in): a cylinder stands the whole height of the finger, so its
#    contact must be the finger's innermost point at that t; a 3.0 in tip beyond the sphere
#    pad (normals 2-12 deg up) is not, and all 157 cylinders are first touched by the sphere
#    pad, 9.8 deg off. From the knuckle to the tip the normals rise steadily (the pad from
#    -11.09 deg at r = 0.625 in to +0.37 deg at 0.125 in, then the spheres'): a convex distal
#    finger, each object touched at its own support point;
#  - the pinch uses the same pad off its centre line: the finger is crowned across
#    (cross-sections x = y^2 / (2 x 0.173 in), surface.crown_radius), so a face of normal
#    +-y is touched where the crown's slope is tan 30 deg, 0.1 in off the centre line (the
#    pinch's offset), and there the pad's support point is at the cylinders' height: the
#    pinch's height is 2.0 in too. The pad must reach as far as a 0.61 in cylinder would
#    (the 1 in prism's contact), hence the cylinders up to 0.625 in (a grid on which the
#    thesis's 0.25 and 0.5 in are checked sizes); the pinch start -0.74 deg puts the
#    contacts 0.029 in behind the centre line, the crown's sag at 0.1 in (on a 1.9 in pad a
#    start of 1 deg asked for a concave cross-section: prisms touched 0.13 in off);
#  - the cylinder pad at 2.0 in, not 1.9 in, leaves a 0.13 in knuckle below it: with the
#    pad at 1.9 in extended to 0.61 in cylinders the knuckle is 0.04 in and the pad touches
#    enveloped spheres over 1.03 in first, 0.67 in off their plan;
#  - the fingertip spheres are held 3.0 in up, start -9.6 deg: the normals must keep rising
#    across the bridge from the cylinder pad. Measured: -10.1, -9.6 and -8.6 pass; at -10.6
#    the bridge dips and 22 cylinders and 4 prisms are touched on it, 0.38 in off; at -9.1
#    one enveloped sphere (r = 1.47 in) lands 0.0124 in off (bar 0.0117): the knuckle's fit
#    moves with the knots, the tightest spot of this finger;
#  - 0.6 in wide, narrowing to 0.4 in above z = 1.45 in: closed on a 1 in wide finger the
#    fingers' solids overlap round the smaller spheres and cylinders (test);
#  - 224 knot intervals along the finger, spaced by its turning, resolve the knuckle (with
#    160, fingertip start -10.1: one enveloped sphere, r = 1.486 in, touched 0.64 deg off).
# Prismatic enveloping is implemented but no finger here makes it yet.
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
  # finger 0's working surface at t = 0; its height range is that of the strips and bridges
  outline: {width: 0.6, tip_width: 0.4, taper_z: [1.45, 1.6]}
  surface: {intervals: [4, 224], smoothing: 1.0e-7, crown_radius: 0.173}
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
      radius: [0.125, 0.625]
      height: 2.0
      samples: 40
      start_deg: -11.09
    - type: circular_fingertip          # smaller spheres held 3.0 in up, distal region
      name: fingertip
      radius: [0.375, 0.75]
      height: 3.0
      elevation_deg: -15
      samples: 40
      start_deg: -9.6
    - type: pinch                       # prisms between fingers 1 and 2, off the centre line
      name: pinch
      side: [0.25, 1.0]
      height: 2.0
      offset: 0.1
      crown_radius: 0.267               # the crown's curvature at its 30 deg slope
      samples: 25
      start_deg: -0.74
