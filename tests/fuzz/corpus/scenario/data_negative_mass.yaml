name: negative_mass
vehicle:
  name: broken
  mass_kg: -1.1
duration_s: 5
