# Second stage of calibrate_rolling.yaml: μ_r over a narrow range around the first stage's
# optimum (0.069), γ over the study's whole range. The first stage's quadratic in μ_r cannot
# follow the distance's 1/μ_r shape between its levels 0.04/0.06/0.08 (its verification run
# missed by 3 %); over 0.064–0.074 it can. docs/calibration.md#results.
#   build/app/furrowsim calibrate scenarios/calibrate_rolling_refined.yaml
kind: calibration
scenario: rolling_65mn.yaml
set: [output.hdf5=false, output.vtk=false]
response: rolling_distance_mm
target: 197.97                # the study's measured rolling distance
factors:                      # Table 3 ranges; clay–65Mn is interactions[1] of clay_study.yaml
  - {name: mu_r, material_key: "interactions[1].rolling_friction", low: 0.064, high: 0.074}
  - {name: gamma_J_m2, material_key: "interactions[1].surface_energy_jm2", low: 2, high: 12}
design: {type: ccf, center_points: 3, seed: 1}
model: quadratic
parallel: {jobs: 2, threads_per_job: 1}
