# Calibration of the clay–clay friction by the angle of repose with cohesion off: μ_s and μ_r
# over the study's Table 2 ranges, with the reduced lifted-cylinder test. Why cohesion is off:
# with the study's γ (Table 2: 6–10 J/m²) the reduced test's 2.5–3.5 mm grains stand as a
# column in most runs (calibrate_repose.yaml gives no angle for them; docs/calibration.md
# #results), so a surface cannot be fitted to piles there. This calibrates what the reduced
# rig can measure; the cohesive calibration needs the full-size rig.
#   build/app/furrowsim calibrate scenarios/calibrate_repose_dry.yaml
kind: calibration
scenario: repose_cylinder.yaml
set: [contact.cohesion=none, fill.height_mm=30, fill.settle_s=0.3, lift.speed_mmps=50,
      stop.max_settle_s=1, output.hdf5=false, output.vtk=false]
response: angle_of_repose_deg
target: 34.85                 # the study's measured AOR
factors:                      # Table 2 ranges; clay–clay is interactions[0] of clay_study.yaml
  - {name: mu_s, material_key: "interactions[0].static_friction", low: 0.2, high: 0.92}
  - {name: mu_r, material_key: "interactions[0].rolling_friction", low: 0.05, high: 0.2}
design:
  type: ccf
  center_points: 3
  seed: 1
  seed_per_run: seed          # replicates differ by their packing, like lab repeats
model: quadratic
verify_replicates: 4        # the optimum rerun with 4 new seeds: a single run scatters by ~4°
parallel: {jobs: 2, threads_per_job: 1}
