# The default 65Mn opener (models/meshes/opener_default.stl) drawn into a settled clay bed
# (about 60 mm deep) on a slanting entry path and pushed through it: a moving mesh body
# reporting its wrench (series.csv columns mesh_opener_fx … _tz: force on the opener,
# torque about its tip). Coarse particles (radius_scale 2) keep it to minutes. A flat sole
# driven straight down at speed jams the bed against the floor (overlaps beyond half a
# radius stop the run): enter at a slant, as a towed opener does.
# Schema: docs/scenario-schema.md.
kind: settle
seed: 7
materials: ../models/materials/clay_study.yaml

time:
  duration_s: 0.92
  dt_s: auto

gravity_mps2: [0, 0, -9.81]

domain:
  min_m: [0, 0, 0]
  max_m: [0.3, 0.08, 0.4]
  walls_material: steel_65Mn
  open_top: true

meshes:
  - name: opener
    file: ../models/meshes/opener_default.stl   # or, to vary its dimensions:
    unit: mm                                     # generator: {type: opener, tip_width_mm: 24}
    material: steel_65Mn
    position_m: [0.09, 0.04, 0.19]   # tip (the body origin), above the falling particles
    reference_point_m: [0, 0, 0]     # torque about the tip
    triangle_forces: true
    motion:
      - {duration_s: 0.35}                                # the bed settles
      - {duration_s: 0.12, velocity_mps: [0, 0, -1.0]}    # down to 10 mm above it
      - {duration_s: 0.30, velocity_mps: [0.3, 0, -0.1]}  # slanting in to 20 mm deep
      - {duration_s: 0.15, velocity_mps: [0.5, 0, 0]}     # 75 mm at working depth

particles:
  material: clay
  count: 8000
  radius_scale: 2.0
  size_classes:
    - {radius_mm: 5, mass_fraction: 0.2442}
    - {radius_mm: 3, mass_fraction: 0.3929}
    - {radius_mm: 1, mass_fraction: 0.3629}
  insert_min_m: [0, 0, 0]
  insert_max_m: [0.3, 0.08, 0.17]

contact:
  rolling_model: standard
  cohesion: none   # cohesionless, like the peers' baseline; the material set's gamma is unused

output:
  snapshot_interval_s: 0.02
  series_interval_s: 0.001
