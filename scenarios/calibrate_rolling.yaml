# Calibration of the clay–65Mn rolling friction by the rolling test (study §3, Table 3):
# μ_r and γ of the clay–65Mn pair over the study's ranges, to the measured 197.97 mm.
#   build/app/furrowsim calibrate scenarios/calibrate_rolling.yaml
# One sphere, a second or so per run. Results: docs/calibration.md#results.
kind: calibration
scenario: rolling_65mn.yaml
set: [output.hdf5=false, output.vtk=false]
response: rolling_distance_mm
target: 197.97                # the study's measured rolling distance
factors:                      # Table 3 ranges; clay–65Mn is interactions[1] of clay_study.yaml
  - {name: mu_r, material_key: "interactions[1].rolling_friction", low: 0.04, high: 0.08}
  - {name: gamma_J_m2, material_key: "interactions[1].surface_energy_jm2", low: 2, high: 12}
design: {type: ccf, center_points: 3, seed: 1}
model: quadratic
parallel: {jobs: 2, threads_per_job: 1}
