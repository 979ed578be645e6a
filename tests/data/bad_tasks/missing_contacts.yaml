# expect: missing_contacts.yaml:2: contacts: missing; give contact families, targets or a grasp_stability section
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
