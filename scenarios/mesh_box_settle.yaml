# Settle clay into an open-top box made of one triangle mesh (models/meshes/open_box.stl,
# 100 x 100 x 100 mm, 65Mn) instead of analytic planes: the mesh carries the bed's weight.
# Schema: docs/scenario-schema.md. Try: --set particles.count=2000 for a quick look.
kind: settle
seed: 2024
materials: ../models/materials/clay_study.yaml

time:
  duration_s: 0.5              # particles fall from up to 0.19 m; at rest by ~0.45 s
  dt_s: auto
  rayleigh_fraction: 0.2

gravity_mps2: [0, 0, -9.81]

domain:
  min_m: [0, 0, 0]
  max_m: [0.1, 0.1, 0.2]
  walls: none                   # the mesh below is the box

meshes:
  - name: box
    file: ../models/meshes/open_box.stl
    unit: mm
    material: steel_65Mn
    sides: auto                 # an open sheet: both sides touch
    position_m: [0.05, 0.05, 0]  # the box's floor centre
    triangle_forces: true       # per-triangle force and pressure in meshes/box.pvd

particles:
  material: clay
  count: 10000
  size_classes:
    - {radius_mm: 5, mass_fraction: 0.2442}
    - {radius_mm: 3, mass_fraction: 0.3929}
    - {radius_mm: 1, mass_fraction: 0.3629}
  insert_min_m: [0.001, 0.001, 0.001]
  insert_max_m: [0.099, 0.099, 0.19]

contact:
  rolling_model: standard
  cohesion: none   # cohesionless, like the peers' baseline; the material set's gamma is unused

output:
  snapshot_interval_s: 0.05
  series_interval_s: 0.001
