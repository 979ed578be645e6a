# tasks/egg_hand.yaml with the values chosen by `shapecli synth --seed 0 --budget 60` written in; `shapecli synth` of this file makes the same design without searching.
# The MLab Hand's finger (docs/mlab-hand.md) shaped for hens' eggs, a user's own object
# given as a mesh: parts/egg.stl (57 x 44 mm, Hugelschaffer's egg curve; parts/README.md),
# standing on its blunt end on the palm. Eggs from 0.8 to 1.2 times that size (small to
# very large) are enveloped by the three fingers, each touching the egg where its closing
# direction, raised elevation_deg above the palm's plane, meets the egg's supporting plane.
# The design search chooses the elevation (`shapecli synth tasks/egg_hand.yaml --jobs 2
# --budget 60`, 2-3 min on 2 cores); the value it found is in tasks/egg_hand.resolved.yaml,
# which `shapecli synth` makes and proves without searching.
name: egg-hand
units: in
mechanism:
  type: revolute3d
  point: [2, 0, -0.5]
  axis: [0, -1, 0]
  travel_deg: [-60, 90]
hand:
  palm_radius: 2
  fingers: 3
  outline: {width: 0.8, tip_width: 0.4, taper_z: [1.3, 1.6], z: [0.3, 1.9]}  # past the largest egg's contact
  surface: {intervals: [4, 320], smoothing: 1.0e-7, crown_radius: 0.173, lead_deg: 10}
  part: {thickness: 0.2, hub_radius: 0.2, palm_thickness: 0.25}
  grasps:
    - type: mesh
      name: eggs
      object: {mesh: parts/egg.stl, units: mm}   # an STL has no units: millimetres
      scale: [0.8, 1.2]                          # about the palm point under the egg
      elevation_deg: 26.583450076165327           # where each finger presses on the egg
      samples: 20
      start_deg: 0
