# The MLab Hand's finger (thesis §8.2.3, Fig. 34-39) as a specification, in inches as in the
# thesis: what the hand must grasp, not how the finger does it. The design search finds the
# rest, grasp by grasp (`shapecli synth tasks/mlab_hand.yaml --jobs 2 --budget 300`, 3-5 min on
# 2 cores); tasks/mlab_hand.resolved.yaml is what it found (seed 0), which `shapecli synth`
# makes and proves without searching. Why each value is what it is: docs/mlab-hand.md.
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
  # finger 0's working surface at t = 0, up to the highest strip
  outline: {width: 0.8, tip_width: 0.4, taper_z: [1.3, 1.6], z: [0.3, auto]}
  surface: {intervals: [4, 320], smoothing: 1.0e-7, crown_radius: 0.173, lead_deg: 10}
  part: {thickness: 0.2, hub_radius: 0.2, palm_thickness: 0.25}
  grasps:
    - type: circular_enveloping         # spheres resting on the palm, proximal region
      name: enveloping
      radius: [0.75, 1.5]
      elevation_deg: {search: [20, 40]}
      samples: 40
      start_deg: 0
    - type: prismatic_fingertip         # upright cylinders on the palm's axis, square on
      name: cylinders
      radius: [0.125, 0.625]
      height: {search: [1.9, 2.4]}      # the pad above the cradle (docs/mlab-hand.md)
      samples: 40
      start_deg: {search: [-22, -2]}
    - type: circular_fingertip          # smaller spheres held higher, distal region
      name: fingertip
      radius: [0.375, 0.75]
      height: {search: [2.9, 3.4]}      # the sphere pad beyond the cylinders'
      # touched about 15 deg below the equator, the normal free within friction 0.5's cone
      # (+-26.6 deg): exactly at -15 the spheres slip with gravity pulling them away from the
      # palm; the search, judging holding, raises the contact (docs/mlab-hand.md)
      elevation_deg: -15
      friction: 0.5
      normal_offset_deg: [{search: auto}, {search: auto}]
      samples: 40
      start_deg: {search: [-20, 0]}
    - type: pinch                       # prisms between fingers 1 and 2, off the centre line
      name: pinch
      side: [0.25, 1.0]
      height: auto                      # on the cylinder pad: its height
      offset: auto                      # where the crown slopes 30 deg: 0.0999 in
      crown_radius: auto                # the crown's curvature there: 0.266 in
      samples: 49
      start_deg: auto                   # where finger 1 first touches the 0.25 in prism
    - type: prismatic_enveloping        # cylinders lying along y, proximal flanks
      name: lying
      radius: [0.75, 1.0]
      axis_x: auto                      # where all three fingers first touch them at once
      finger0: auto                     # finger 0: where the cradle first meets them
      oblique_elevation_deg: auto       # fingers 1, 2: where they first touch the cylinders
      offset: auto                      # on the finger made without these strips
      samples: 20
      oblique_start_deg: auto
