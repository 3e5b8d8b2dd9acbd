# Bad input: a number too large for a double (overflows to infinity).
kind: settle
materials: clay_study
time:
  duration_s: 1e400
gravity_mps2: [0, 0, -9.81]
domain:
  min_m: [0, 0, 0]
  max_m: [0.1, 0.1, 0.3]
  walls_material: steel_65Mn
  open_top: true
particles:
  material: clay
  count: 1000
  radius_scale: 1.0
  size_classes:
    - {radius_mm: 2, mass_fraction: 0.25}
    - {radius_mm: 1, mass_fraction: 0.75}
