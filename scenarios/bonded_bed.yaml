# A bed of the study's wet clay: settled with JKR cohesion (clay-clay 6.520 J/m2, clay-65Mn
# 2.798 J/m2), then bonded (Bonding V2, the study's Table 16) once at rest. The soil bin of the
# furrow runs is prepared this way. Schema: docs/scenario-schema.md; physics:
# docs/dem-physics.md (#jkr, #bonds). Outputs include bonds_intact / bonds_broken in
# series.csv and bond_breaks.csv.
#   build/app/furrowsim run scenarios/bonded_bed.yaml --out out/bonded_bed
kind: settle
seed: 2026
materials: clay_study          # models/materials/clay_study.yaml, by name

time:
  duration_s: 0.4
  dt_s: auto
  rayleigh_fraction: 0.2

domain:
  min_m: [0, 0, 0]
  max_m: [0.1, 0.05, 0.2]
  periodic: [false, true, false]
  walls_material: steel_65Mn
  open_top: true

particles:
  material: clay
  count: 6000
  radius_scale: 1.0
  size_classes:                # the study's clay size distribution, by mass
    - {radius_mm: 5, mass_fraction: 0.2442}
    - {radius_mm: 3, mass_fraction: 0.3929}
    - {radius_mm: 1, mass_fraction: 0.3629}
  insert_max_m: [0.1, 0.05, 0.19]

contact:
  rolling_model: standard
  cohesion: jkr

bonds:
  form_at_s: 0.3               # once the bed is at rest
  disk_radius_ratio: 1.1       # the study's lambda
  contact_radius_ratio: 1.0    # the pairs that touch
  base_contact_while_bonded: true

output:
  snapshot_interval_s: 0.05
  series_interval_s: 0.002
