# expect: missing_contacts.yaml:2: contacts: missing required key
name: cam
mechanism:
  type: revolute
  travel_deg: [-30, 120]
