# Settle ~50,000 particles of the study's clay into a 0.1 m x 0.1 m box under gravity.
# Schema: docs/scenario-schema.md (every key, unit, default and range).
# Override any key from the command line, e.g. --set particles.count=5000
kind: settle
seed: 12345
materials: ../models/materials/clay_study.yaml   # relative to this file

time:
  duration_s: 0.35             # the bed is at rest by 0.3 s (kinetic energy < 1e-4 J)
  dt_s: auto                 # rayleigh_fraction of the Rayleigh step
  rayleigh_fraction: 0.2

gravity_mps2: [0, 0, -9.81]

domain:
  min_m: [0, 0, 0]
  max_m: [0.1, 0.1, 0.3]
  periodic: [false, false, false]
  walls_material: steel_65Mn   # floor and four side walls
  open_top: true

particles:
  material: clay
  count: 50000
  radius_scale: 1.0
  size_classes:                # the study's clay size distribution, by mass
    - {radius_mm: 5, mass_fraction: 0.2442}
    - {radius_mm: 3, mass_fraction: 0.3929}
    - {radius_mm: 1, mass_fraction: 0.3629}
  insert_min_m: [0, 0, 0]
  insert_max_m: [0.1, 0.1, 0.28]
  initial_velocity_mps: [0, 0, 0]

contact:
  rolling_model: standard
  cohesion: none   # cohesionless, like the peers' baseline; the material set's gamma is unused
  epsd_viscous_damping: 0.3

neighbor:
  skin_fraction: 0.3

output:
  snapshot_interval_s: 0.05    # HDF5 and VTK
  series_interval_s: 0.001
  hdf5: true
  vtk: true
  csv: true
