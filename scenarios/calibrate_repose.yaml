# Calibration of the clay–clay contact by the angle of repose (study §1 and Table 2), with
# the reduced lifted-cylinder test (30 mm fill, 50 mm/s lift: docs/calibration-lab.md (angle of repose),
# "Cost, and the reduced default"). Three of Table 2's four factors over its ranges; the
# restitution (least influential on a pile at rest) stays at the study's calibrated 0.355.
#   build/app/furrowsim calibrate scenarios/calibrate_repose.yaml
# Results and what they mean: docs/calibration.md#results.
kind: calibration
scenario: repose_cylinder.yaml
set: [fill.height_mm=30, fill.settle_s=0.3, lift.speed_mmps=50, stop.max_settle_s=1,
      output.hdf5=false, output.vtk=false]
response: angle_of_repose_deg
target: 34.85                 # the study's measured AOR
factors:                      # Table 2 ranges; clay–clay is interactions[0] of clay_study.yaml
  - {name: gamma_J_m2, material_key: "interactions[0].surface_energy_jm2", low: 6, high: 10}
  - {name: mu_s, material_key: "interactions[0].static_friction", low: 0.2, high: 0.92}
  - {name: mu_r, material_key: "interactions[0].rolling_friction", low: 0.05, high: 0.2}
design:
  type: bbd                   # 12 edge runs + centre replicates
  center_points: 3
  seed: 1
  seed_per_run: seed          # replicates differ by their packing, like lab repeats
model: quadratic
parallel: {jobs: 2, threads_per_job: 1}
