# Rock-climbing cam lobe from the cracks it must hold (thesis §1.1, Fig. 2-4; §6.1.1 Case I).
# The same lobe as climbing_cam.yaml, specified the way a climber thinks of it: cracks of
# width 29.2-50.6 mm, gripped at Raymond Jardine's camming angle beta = 13.5 deg. The crack's
# walls are x = +-w/2 about the axle; the lobe pushes the right wall, the line from the axle
# to the contact at beta to the wall's normal. shapecli turns that into the contact line
# (a ray from the axle at -beta with the constant normal +x) and checks the lobe by closing
# it on cracks of every width (157 cracks, 4x denser than the samples). The lobe comes out
# as climbing_cam.yaml's, turned by -(90 + 13.5) deg about the axle (tests pin it).
name: climbing-cam-targets
units: mm
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-10, 140]        # the lobe turns counter-clockwise as the crack widens
targets:
  - type: crack
    name: crack
    # 2 x 15 mm x cos(13.5 deg) .. 2 x 23 mm x cos(13.5 deg): contacts 15..23 mm from the axle
    width: [29.172394, 44.731004]
    camming_angle_deg: 13.5
    samples: 40
    start_deg: 0                # the narrowest crack is met at t = 0
gripper:
  fingers: 2                    # the opposing lobe, mirrored about the crack's axis x = 0
  coplanar: false               # the lobes sit side by side on the axle: they may overlap in view
  axis_x: 0
export:
  formats: [svg, stl]
  part:
    thickness: 6
    back_offset: 8
    hub_radius: 6
    bore_diameter: 4
