# Rock-climbing cam lobe (thesis §1.1, §6.1.1 Case I).
# The lobe turns about its axle at the origin. Against a crack's wall it must always push at
# the camming angle beta = 13.5 deg (Raymond Jardine's cam): the angle between the wall's
# normal and the line from the axle to the contact point. Walls of every width meet the lobe
# along one line through the axle, so the contact family is that line with a constant normal,
# and the exact shape is the logarithmic spiral r = C exp(-theta tan beta).
name: climbing-cam
units: mm
mechanism:
  type: revolute
  center: [0, 0]
  travel_deg: [-10, 140]        # the lobe opens counter-clockwise as the crack widens
contacts:
  - name: wall
    # contact points along +y from the axle: half crack widths 15 mm .. 26 mm
    # (about a #1 cam's range, 30-52 mm cracks)
    points: [[0, 15], [0, 26]]
    # effector-outward normal at 13.5 deg to the contact line: (-sin 13.5, cos 13.5)
    normal: [-0.2334453638559054, 0.9723699203976766]
    samples: 200
    start_deg: 0                # the narrowest crack is met at t = 0
export:
  formats: [svg, dxf, stl, 3mf]
  part:
    thickness: 6                # lobe thickness
    back_offset: 8              # plate width behind the working edge
    hub_radius: 6
    bore_diameter: 4            # axle
