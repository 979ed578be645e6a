# Scale-invariant finger (thesis §6.2.1, Fig. 19 and 21a; §6.1.2 Case II).
# Disks of radius 15..30 mm rest on a palm (the x axis) touching it at the origin. The right
# finger turns counter-clockwise about a joint on the palm at (40, 0) and must touch every
# disk at 30 deg above its equator, with the normal through the disk's centre: together with
# the mirrored left finger and the palm, an equilateral triangular grasp at every size.
# Disk of radius r: centre (0, r), contact (r cos 30, r + r sin 30) = r (0.866, 1.5), so the
# contacts lie on a line through the origin at a distance from the joint (Case II), with the
# constant normal -(cos 30, sin 30).
name: scale-invariant-finger
units: mm
mechanism:
  type: revolute
  center: [40, 0]
  travel_deg: [-20, 90]
contacts:
  - name: disk-contact
    points: [[12.990381056766580, 22.5], [25.980762113533160, 45.0]]   # r = 15 .. 30 mm
    normal: [-0.8660254037844386, -0.5]
    samples: 200
    start_deg: 20               # the smallest disk is met with the finger turned 20 deg in
export:
  formats: [svg, stl]
  part:
    thickness: 8
    back_offset: 6
    hub_radius: 7
    bore_diameter: 5
