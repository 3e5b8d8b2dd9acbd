# The blinded harness' base model (docs/diagnosis.md#the-blinded-harness): the main job's
# furrow (scenarios/furrow_uphill.yaml) at particle scale 5 (radii 25/15/5 mm) in a 400 mm
# bin (~2,600 particles, about 13 s a run on one core), so that a diagnosis of 43 runs
# (the default budget, 8 candidates) takes ~5 min on 2 cores, the harness' 183 ~20 min. Conditions (slope, speed, pre-compression) come from the
# recordings; everything else is here. `furrowsim run scenarios/diagnosis/furrow_coarse.yaml`.
kind: furrow
seed: 11
materials: clay_study
materials_set:
  - materials.clay.shear_modulus_pa=3.571e8   # the study's E = 1e9 Pa, as the main job
slope_deg: 15

planter:
  model: ../../models/planter/row_unit.yaml
  spring_precompression_mm: 30
  start_clearance_mm: 5

towing:
  speed_kmh: 5

opener:
  file: ../../models/meshes/opener_default.stl
  unit: mm
  material: steel_65Mn

bin:
  length_mm: 400
  width_mm: 160
  depth_mm: 100              # four of the largest particles at scale 5
  periodic_y: true
  particle_material: clay
  walls_material: bin_steel   # 65Mn, but not the opener's: a tool change leaves the bin as it is
  particle_scale: 5
  settle_s: 0.2
  # The field's compacted layer lies this deep (a penetrometer's finding): the plough_pan
  # candidate strengthens the bonds below it. Inert while pan_strength_factor is 1. The
  # opener runs 10-25 mm deep at this scale (docs/coupling.md#convergence), so a pan it
  # meets lies that shallow.
  pan_depth_mm: 15

travel:
  start_mm: 150
  steady_start_mm: 250
  steady_end_mm: 370
  sample_spacing_mm: 10

depth:
  target_mm: 50
  tolerance_mm: 5

coupling:
  step_s: 1.0e-4

output:
  series_interval_s: 0.001
  snapshot_interval_s: 0.05
