# The study's cone penetrometer (§4): a steel cone 125 mm high x 10 mm diameter (read
# literally: a 4.58 deg included tip angle, far more slender than the ASABE S313 30 deg cone)
# driven down at 0.06 m/s into a levelled, bonded clay tank until it is fully embedded;
# P = F / A, F the vertical force when the cone stops, A its section level with the surface.
# Procedure and choices: docs/calibration-lab.md (cone penetrometer). Schema: docs/scenario-schema.md.
#   build/app/furrowsim run scenarios/cone_penetrometer.yaml --threads 2
# Bond calibration (Table 4 ranges), e.g.:
#   --set 'materials_set=["interactions[0].bond.normal_stiffness_npm3=3e7"]'
kind: penetrometer
seed: 1
materials: clay_study          # Table 7 / 10 / 16 (models/materials/clay_study.yaml)
materials_set: []

particles:
  material: clay
  particle_scale: 1
  # One class of 4 mm radius (between the study's 3 and 5 mm classes), for a run of minutes at
  # the small step below; the study's three classes (5, 3, 1 mm) at a feasible coarse-graining
  # (scale 3: 15, 9, 3 mm) gave a bed not at rest once bonded. A 3 mm class is
  # --set 'particles.size_classes=[{radius_mm: 3, mass_fraction: 1}]' (about 4 x the time).
  # See docs/calibration-lab.md (cone penetrometer) (resolution).
  size_classes: [{radius_mm: 4, mass_fraction: 1}]

time:
  # A quarter of the usual 0.2: at 0.2 the bonded JKR bed goes numerically unstable once the
  # cone touches it (it rings, bonds break all through the tank); at 0.05 it stays at rest.
  rayleigh_fraction: 0.05

contact:
  rolling_model: standard
  cohesion: jkr                # JKR on during the penetration (the bed settles without it)

bonds:
  enabled: true                # Bonding V2, Table 16, formed when the penetration starts
  disk_radius_ratio: 1.1

tank:                          # the study's is 400 x 400 x 300 mm; reduced (docs: tank study)
  width_mm: 60
  depth_mm: 160
  walls_material: steel_65Mn
  settle_s: 0.3
  relax_s: 0.02

cone:
  height_mm: 125
  diameter_mm: 10
  material: steel_65Mn         # the study's steel is unnamed; clay-steel contact is 65Mn's
  speed_mps: 0.06
  start_gap_mm: 5
  final_depth_mm: 125          # fully embedded
  report_depth_mm: 50          # the field reading's "5 cm"
  force_window_mm: 5

measured:
  value_kPa: 310.7
  source: "study: field cone-penetrometer reading at 5 cm depth, mean of 25"

output:
  series_interval_s: 0.002
  snapshot_interval_s: 0.1
  depth_bin_mm: 1
